#include "apscr/link/session_export.hpp"

#include "conversions.hpp"
#include "recorded_messages.hpp"

namespace apscr::link {

core::Expected<ExportCount> forEachRecordedPose(const recording::McapReader& reader,
                                                const std::function<bool(const RecordedPose&)>& fn,
                                                std::vector<recording::Damage>* damage) {
  return detail::forEachRecorded<apscr_msg_RobotPose>(
      reader, detail::Topic::Pose,
      [&](const apscr_msg_RobotPose& msg, recording::TimeNs log_time) {
        const auto pose = detail::fromWire(msg);
        if (!pose) return 0;
        return fn(RecordedPose{msg.stamp_ns, log_time, *pose}) ? 1 : 2;
      },
      damage);
}

core::Expected<ExportCount> forEachRecordedFrame(
    const recording::McapReader& reader,
    const std::function<bool(const FrameSample&, recording::TimeNs log_time)>& fn,
    std::vector<recording::Damage>* damage) {
  return detail::forEachRecorded<apscr_msg_CameraFrame>(
      reader, detail::Topic::CameraFrame,
      [&](const apscr_msg_CameraFrame& msg, recording::TimeNs log_time) {
        const auto frame = detail::frameFromWire(msg, core::SteadyTime{});
        if (!frame) return 0;
        return fn(*frame, log_time) ? 1 : 2;
      },
      damage);
}

}  // namespace apscr::link
