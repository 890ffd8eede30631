#include "apscr/widgets/model/auto_record.hpp"

namespace apscr::widgets::model {

RecordAction AutoRecord::update(std::optional<core::Mode> mode, bool recording, bool automatic,
                                core::SteadyTime now) {
  const bool autonomous = mode == core::Mode::Autonomous;
  const bool entered = autonomous && !was_autonomous_;
  if (mode) was_autonomous_ = autonomous;  // without a state, nothing is known to have changed
  if (autonomous) left_autonomous_.reset();
  if (entered && !recording) return RecordAction::StartAutomatic;
  if (recording && automatic && mode && !autonomous) {
    if (!left_autonomous_) left_autonomous_ = now;
    if (now - *left_autonomous_ >= linger_) {
      left_autonomous_.reset();
      return RecordAction::StopAutomatic;
    }
  }
  return RecordAction::None;
}

}  // namespace apscr::widgets::model
