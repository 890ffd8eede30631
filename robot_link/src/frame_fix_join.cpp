#include "apscr/link/frame_fix_join.hpp"

#include <algorithm>

namespace apscr::link {

void FrameFixJoin::addFix(const core::LocalizationFix& fix) {
  const auto same = std::find_if(fixes_.begin(), fixes_.end(),
                                 [&](const auto& f) { return f.robot_ns == fix.robot_ns; });
  if (same != fixes_.end()) {
    *same = fix;
    return;
  }
  fixes_.push_back(fix);
  if (fixes_.size() > kKept) fixes_.pop_front();
}

std::optional<core::LocalizationFix> FrameFixJoin::fixOf(std::int64_t robot_ns) const {
  // The newest first: a frame comes just after its fix.
  const auto it = std::find_if(fixes_.rbegin(), fixes_.rend(),
                               [&](const auto& f) { return f.robot_ns == robot_ns; });
  if (it == fixes_.rend()) return std::nullopt;
  return *it;
}

}  // namespace apscr::link
