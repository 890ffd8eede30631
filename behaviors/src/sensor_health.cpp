#include "apscr/behaviors/sensor_health.hpp"

namespace apscr::behaviors {
namespace {
constexpr std::array<const char*, SensorHealthMonitor::kCameraCount> kCameraNames = {
    "ceiling_camera", "forward_camera"};
constexpr core::Duration kRateWindow = std::chrono::seconds(2);
}  // namespace

SensorHealthMonitor::SensorHealthMonitor(SensorHealthOptions options) : options_(options) {
  static_assert(kFieldCount + kCameraCount <= core::kMaxSensors);
  health_.sensors.resize(kFieldCount);
  const std::array<SensorField, kFieldCount> fields = sensorFields(SensorFrame{});
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    health_.sensors[i].name = std::string(fields[i].name);
    health_.sensors[i].limit_s = core::toSeconds(options_.max_sensor_age);
  }
  const std::array<bool, kCameraCount> has = {options_.ceiling_camera, options_.forward_camera};
  for (std::size_t c = 0; c < kCameraCount; ++c) {
    if (!has[c]) continue;
    cameras_[c].index = health_.sensors.size();
    core::SensorStatus& s = health_.sensors.emplace_back();
    s.name = kCameraNames[c];
    s.limit_s = core::toSeconds(options_.max_camera_age);
  }
}

void SensorHealthMonitor::cameraFrame(Camera camera, core::SteadyTime stamp) {
  CameraTrack& t = cameras_[static_cast<std::size_t>(camera)];
  if (t.last && stamp <= *t.last) return;  // late or repeated: the rate counts each frame once
  t.last = stamp;
  t.frames.push_back(stamp);
}

bool SensorHealthMonitor::update(const SensorFrame& frame, core::SteadyTime now) {
  bool changed = false;
  const auto set = [&](core::SensorStatus& s, core::SensorState state) {
    if (state != s.state) {
      changed = true;
      if (s.state == core::SensorState::Ok &&
          (state == core::SensorState::Invalid || state == core::SensorState::Stale)) {
        ++s.faults;
      }
      s.state = state;
    }
  };
  const std::array<SensorField, kFieldCount> fields = sensorFields(frame);
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const SensorField& f = fields[i];
    core::SensorStatus& s = health_.sensors[i];
    if (!f.valid && f.stamp == core::SteadyTime{}) {
      s.age_s = -1.0;
      set(s, core::SensorState::NoData);
      continue;
    }
    s.value = f.value;
    s.age_s = core::toSeconds(now - f.stamp);
    // The supervisor's rule: a number that is not finite, or a stamp from the future, is as
    // invalid as a sample the device marked so.
    switch (sampleState(f, now, options_.max_sensor_age, options_.max_future_stamp)) {
      case SampleState::Ok: set(s, core::SensorState::Ok); break;
      case SampleState::Stale: set(s, core::SensorState::Stale); break;
      default: set(s, core::SensorState::Invalid); break;
    }
  }
  for (CameraTrack& t : cameras_) {
    if (t.index == 0) continue;
    core::SensorStatus& s = health_.sensors[t.index];
    while (!t.frames.empty() && now - t.frames.front() > kRateWindow) t.frames.pop_front();
    if (!t.last) {
      s.age_s = -1.0;
      set(s, core::SensorState::NoData);
      continue;
    }
    // Frames per second over the last two seconds' frames (0 with fewer than two).
    s.value = t.frames.size() < 2 ? 0.0
                                  : static_cast<double>(t.frames.size() - 1) /
                                        core::toSeconds(t.frames.back() - t.frames.front());
    s.age_s = core::toSeconds(now - *t.last);
    set(s,
        now - *t.last > options_.max_camera_age ? core::SensorState::Stale : core::SensorState::Ok);
  }
  health_.stamp_ns = core::toNanoseconds(now);
  return changed;
}

}  // namespace apscr::behaviors
