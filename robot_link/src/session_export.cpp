#include "apscr/link/session_export.hpp"

#include "cdr.hpp"
#include "conversions.hpp"
#include "dds_participant.hpp"

#include <memory>
#include <vector>

namespace apscr::link {
namespace {

/// Every message of `topic`, decoded as `Msg` and handed to `fn`; the reading's counts.
template <typename Msg, typename Fn>
core::Expected<ExportCount> forEachOf(const recording::McapReader& reader, detail::Topic topic,
                                      Fn&& fn, std::vector<recording::Damage>* damage) {
  ExportCount count;
  const std::string name = detail::topicName(topic);
  const dds_topic_descriptor_t* desc = detail::topicDescriptor(topic);
  auto msg = std::make_unique<Msg>();  // a frame is 76 kB: never on the stack
  std::vector<std::uint8_t> scratch;
  const core::Status st = reader.readAll(
      [&](const recording::Channel& c, const recording::MessageView& m) {
        if (c.topic != name) return true;
        if (!detail::decodeCdrAs(desc, m.data, *msg, scratch)) {
          ++count.undecodable;
          return true;
        }
        switch (fn(*msg, m.log_time)) {
          case 1: ++count.handed; return true;
          case 0: ++count.undecodable; return true;  // decoded, but its fields were refused
          default: ++count.handed; return false;     // the caller stops
        }
      },
      damage);
  if (!st.ok()) return st;
  return count;
}

}  // namespace

core::Expected<ExportCount> forEachRecordedPose(const recording::McapReader& reader,
                                                const std::function<bool(const RecordedPose&)>& fn,
                                                std::vector<recording::Damage>* damage) {
  return forEachOf<apscr_msg_RobotPose>(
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
  return forEachOf<apscr_msg_CameraFrame>(
      reader, detail::Topic::CameraFrame,
      [&](const apscr_msg_CameraFrame& msg, recording::TimeNs log_time) {
        const auto frame = detail::frameFromWire(msg, core::SteadyTime{});
        if (!frame) return 0;
        return fn(*frame, log_time) ? 1 : 2;
      },
      damage);
}

}  // namespace apscr::link
