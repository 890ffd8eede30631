#include "apscr/presenter/live_session.hpp"

#include "apscr/link/station_link.hpp"

namespace apscr::presenter {

SessionFrame LiveSession::take(core::SteadyTime live_now) {
  SessionFrame f;
  f.now = live_now;
  f.state = link_.latestState();
  f.pose = link_.latestPose();
  f.fix = link_.latestFix();
  f.frame = link_.lastFrameArrival();
  if (f.frame && (!frame_ || frame_->received != *f.frame)) frame_ = link_.latestFrame();
  f.frame_sample = frame_;
  f.preview = link_.latestRgbdPreview();
  f.sensor_health = link_.latestSensorHealth();
  f.robot_heartbeat = link_.lastRobotHeartbeat();
  return f;
}

}  // namespace apscr::presenter
