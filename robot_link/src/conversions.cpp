#include "conversions.hpp"

#include "apscr/core/commands.hpp"
#include "dds_participant.hpp"

#include <cmath>

namespace apscr::link::detail {

apscr_msg_RobotPose toWire(const core::Pose2WithCovariance& pose, std::int64_t robot_ns) {
  apscr_msg_RobotPose msg{};
  msg.stamp_ns = robot_ns;
  msg.x_m = pose.pose.x_m;
  msg.y_m = pose.pose.y_m;
  msg.yaw_rad = pose.pose.yaw_rad;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) msg.covariance[3 * r + c] = pose.covariance(r, c);
  }
  return msg;
}

std::optional<core::Pose2WithCovariance> fromWire(const apscr_msg_RobotPose& msg) {
  core::Pose2WithCovariance out;
  out.pose = {msg.x_m, msg.y_m, msg.yaw_rad};
  if (!out.pose.isFinite()) return std::nullopt;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const double v = msg.covariance[3 * r + c];
      if (!std::isfinite(v)) return std::nullopt;
      out.covariance(r, c) = v;
    }
  }
  return out;
}

apscr_msg_OperatorCommand toWire(const core::OperatorCommand& command) {
  apscr_msg_OperatorCommand msg{};
  copyBounded(msg.command_id, command.command_id);
  copyBounded(msg.sender, command.sender);
  msg.seq = command.seq;
  msg.kind = static_cast<apscr_msg_CommandKind>(command.kind);
  msg.sent_ns = command.sent_ns;
  return msg;
}

std::optional<core::OperatorCommand> fromWire(const apscr_msg_OperatorCommand& msg) {
  core::OperatorCommand out;
  if (!boundedToString(msg.command_id, out.command_id) || out.command_id.empty())
    return std::nullopt;
  if (!boundedToString(msg.sender, out.sender) || out.sender.empty()) return std::nullopt;
  const auto kind = static_cast<int>(msg.kind);
  if (kind < 0 || kind >= core::kCommandKindCount) return std::nullopt;
  out.kind = static_cast<core::CommandKind>(kind);
  out.seq = msg.seq;
  out.sent_ns = msg.sent_ns;
  return out;
}

apscr_msg_CommandAck toWire(const core::CommandAck& ack) {
  apscr_msg_CommandAck msg{};
  copyBounded(msg.command_id, ack.command_id);
  copyBounded(msg.sender, ack.sender);
  msg.seq = ack.seq;
  msg.result = static_cast<apscr_msg_AckResult>(ack.result);
  copyBounded(msg.reason, ack.reason);
  msg.robot_ns = ack.robot_ns;
  return msg;
}

std::optional<core::CommandAck> fromWire(const apscr_msg_CommandAck& msg) {
  core::CommandAck out;
  if (!boundedToString(msg.command_id, out.command_id) || out.command_id.empty())
    return std::nullopt;
  if (!boundedToString(msg.sender, out.sender)) return std::nullopt;
  if (!boundedToString(msg.reason, out.reason)) return std::nullopt;
  const auto result = static_cast<int>(msg.result);
  if (result < 0 || result > static_cast<int>(core::AckResult::Done)) return std::nullopt;
  out.result = static_cast<core::AckResult>(result);
  out.seq = msg.seq;
  out.robot_ns = msg.robot_ns;
  return out;
}

}  // namespace apscr::link::detail
