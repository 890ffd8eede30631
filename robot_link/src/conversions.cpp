#include "conversions.hpp"

#include "apscr/core/commands.hpp"
#include "dds_participant.hpp"

#include <algorithm>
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

apscr_msg_LandmarkFix toWire(const core::LocalizationFix& fix) {
  apscr_msg_LandmarkFix msg{};
  msg.stamp_ns = fix.robot_ns;
  msg.ok = fix.ok;
  msg.x_m = fix.pose.pose.x_m;
  msg.y_m = fix.pose.pose.y_m;
  msg.yaw_rad = fix.pose.pose.yaw_rad;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) msg.covariance[3 * r + c] = fix.pose.covariance(r, c);
  }
  msg.rms_px = fix.rms_px;
  const std::size_t n = std::min(fix.landmarks.size(), core::LocalizationFix::kMaxLandmarks);
  msg.landmark_count = static_cast<std::uint8_t>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const core::SeenLandmark& l = fix.landmarks[k];
    msg.landmarks[k].id = static_cast<std::uint16_t>(l.id);
    msg.landmarks[k].circle_family = l.circle_family;
    msg.landmarks[k].used = l.used;
    for (std::size_t m = 0; m < 3; ++m) {
      msg.landmarks[k].marks_px[2 * m] = static_cast<float>(l.marks_px[m].x());
      msg.landmarks[k].marks_px[2 * m + 1] = static_cast<float>(l.marks_px[m].y());
    }
  }
  msg.circle_family = fix.circle_family;
  for (std::size_t k = 0; k < 6; ++k) msg.stage_us[k] = fix.stage_us[k];
  msg.threshold = static_cast<std::int16_t>(fix.threshold);
  copyBounded(msg.error, fix.error);
  return msg;
}

std::optional<core::LocalizationFix> fromWire(const apscr_msg_LandmarkFix& msg) {
  core::LocalizationFix fix;
  fix.robot_ns = msg.stamp_ns;
  fix.ok = msg.ok;
  fix.pose.pose = {msg.x_m, msg.y_m, msg.yaw_rad};
  if (!fix.pose.pose.isFinite() || !std::isfinite(msg.rms_px)) return std::nullopt;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(msg.covariance[3 * r + c])) return std::nullopt;
      fix.pose.covariance(r, c) = msg.covariance[3 * r + c];
    }
  }
  fix.rms_px = msg.rms_px;
  if (msg.landmark_count > core::LocalizationFix::kMaxLandmarks) return std::nullopt;
  for (std::size_t k = 0; k < msg.landmark_count; ++k) {
    core::SeenLandmark l;
    l.id = msg.landmarks[k].id;
    l.circle_family = msg.landmarks[k].circle_family;
    l.used = msg.landmarks[k].used;
    for (std::size_t m = 0; m < 3; ++m) {
      const float u = msg.landmarks[k].marks_px[2 * m];
      const float v = msg.landmarks[k].marks_px[2 * m + 1];
      if (!std::isfinite(u) || !std::isfinite(v)) return std::nullopt;
      l.marks_px[m] = {u, v};
    }
    fix.landmarks.push_back(l);
  }
  for (std::size_t k = 0; k < 6; ++k) {
    if (!std::isfinite(msg.stage_us[k])) return std::nullopt;
    fix.stage_us[k] = msg.stage_us[k];
  }
  fix.threshold = msg.threshold;
  fix.circle_family = msg.circle_family;
  if (!boundedToString(msg.error, fix.error)) return std::nullopt;
  return fix;
}

}  // namespace apscr::link::detail
