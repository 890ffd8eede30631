#include "apscr/widgets/model/hold_to_confirm.hpp"

#include <algorithm>

namespace apscr::widgets::model {

void HoldToConfirm::press(core::SteadyTime now) {
  if (!offered_ || since_ || fired_) return;
  since_ = now;
}

void HoldToConfirm::release() {
  since_.reset();
  fired_ = false;
}

void HoldToConfirm::setOffered(bool offered) {
  if (!offered) since_.reset();
  offered_ = offered;
}

bool HoldToConfirm::update(core::SteadyTime now) {
  if (!since_ || !offered_ || now - *since_ < hold_) return false;
  since_.reset();
  fired_ = true;  // held on after confirming: nothing more until let go
  return true;
}

double HoldToConfirm::progress(core::SteadyTime now) const {
  if (!since_) return fired_ ? 1.0 : 0.0;
  return std::clamp(core::toSeconds(now - *since_) / core::toSeconds(hold_), 0.0, 1.0);
}

}  // namespace apscr::widgets::model
