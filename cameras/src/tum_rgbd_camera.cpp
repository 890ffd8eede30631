#include "apscr/cameras/tum_rgbd_camera.hpp"

#include "apscr/localization/tum_dataset.hpp"
#include "robot_clock.hpp"

#include <cmath>
#include <condition_variable>
#include <mutex>

namespace apscr::cameras {

struct TumRgbdCamera::Impl {
  PlaybackOptions options;
  localization::TumSequence sequence;
  localization::CameraModel camera;
  Eigen::Isometry3d robot_from_camera = Eigen::Isometry3d::Identity();
  std::string description;

  mutable std::mutex mutex;
  std::condition_variable triggered;
  std::optional<std::int64_t> pending_ns;       ///< the trigger not yet served
  std::optional<std::int64_t> first_steady_ns;  ///< the replay's start (the first trigger)
  std::size_t next = 0;                         ///< the first frame not yet passed over
  localization::CameraSourceStats stats;
  std::string error;
};

TumRgbdCamera::TumRgbdCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TumRgbdCamera::~TumRgbdCamera() = default;

core::Expected<std::unique_ptr<TumRgbdCamera>> TumRgbdCamera::open(
    const std::filesystem::path& directory, const localization::CameraModel& camera,
    const Eigen::Isometry3d& robot_from_camera, const PlaybackOptions& options) {
  auto impl = std::make_unique<Impl>();
  try {
    impl->sequence = localization::readTumSequence(directory);
  } catch (const std::exception& e) {
    return core::Status(core::ErrorCode::InvalidArgument,
                        "TUM sequence " + directory.string() + ": " + e.what());
  }
  if (impl->sequence.frames.empty()) {
    return core::Status(
        core::ErrorCode::NotFound,
        "TUM sequence " + directory.string() + ": no RGB frame has a depth frame within 20 ms");
  }
  // The first frame read through: its size must be the camera file's.
  try {
    const localization::RgbdImages first = localization::loadTumFrame(impl->sequence.frames[0]);
    if (first.width != camera.width_px || first.height != camera.height_px) {
      return core::Status(
          core::ErrorCode::InvalidArgument,
          "TUM sequence " + directory.string() + ": frames of " + std::to_string(first.width) +
              " x " + std::to_string(first.height) + ", but the forward camera file is for " +
              std::to_string(camera.width_px) + " x " + std::to_string(camera.height_px));
    }
  } catch (const std::exception& e) {
    return core::Status(core::ErrorCode::InvalidArgument,
                        "TUM sequence " + directory.string() + ": " + e.what());
  }
  impl->options = options;
  impl->camera = camera;
  impl->robot_from_camera = robot_from_camera;
  const auto& f = impl->sequence.frames;
  impl->description =
      "TUM sequence " + directory.string() + " (" + std::to_string(f.size()) +
      " RGB-D frames over " +
      std::to_string(static_cast<int>(f.back().rgb_stamp_s - f.front().rgb_stamp_s)) + " s" +
      (options.loop ? ", looped)" : ")");
  return std::unique_ptr<TumRgbdCamera>(new TumRgbdCamera(std::move(impl)));
}

void TumRgbdCamera::trigger(std::int64_t stamp_ns) {
  {
    std::lock_guard lock(impl_->mutex);
    ++impl_->stats.triggers;
    if (impl_->pending_ns) ++impl_->stats.dropped;  // asked again before the last was taken
    impl_->pending_ns = stamp_ns;
    if (!impl_->first_steady_ns) impl_->first_steady_ns = RobotClockMap::steadyNowNs();
  }
  impl_->triggered.notify_one();
}

std::optional<localization::RgbdFrame> TumRgbdCamera::grab(std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  std::unique_lock lock(m.mutex);
  if (!m.triggered.wait_for(lock, timeout, [&] { return m.pending_ns.has_value(); })) {
    m.error = "no frame asked for";
    return std::nullopt;
  }
  const std::int64_t stamp = *std::exchange(m.pending_ns, std::nullopt);
  const auto& frames = m.sequence.frames;
  // The sequence's time now: the first frame at the first trigger.
  const double elapsed_s = static_cast<double>(RobotClockMap::steadyNowNs() - *m.first_steady_ns) *
                           1e-9 * m.options.time_scale;
  double at_s = frames.front().rgb_stamp_s + elapsed_s;
  const double length_s = frames.back().rgb_stamp_s - frames.front().rgb_stamp_s;
  bool begun_again = false;
  if (m.options.loop && length_s > 0.0 && elapsed_s > length_s) {
    at_s = frames.front().rgb_stamp_s + std::fmod(elapsed_s, length_s);
    if (m.next > 0 && at_s < frames[m.next - 1].rgb_stamp_s) {
      m.next = 0;
      begun_again = true;
    }
  }
  if (m.next >= frames.size()) {
    m.error = m.options.loop ? "the sequence starts again soon"
                             : "end of the TUM sequence " + m.sequence.directory.string() +
                                   " after " + std::to_string(frames.size()) + " frames";
    return std::nullopt;
  }
  if (frames[m.next].rgb_stamp_s > at_s) {  // asked for faster than the sequence's rate
    m.error = "the sequence's next frame is not due yet";
    return std::nullopt;
  }
  // The newest frame due by now (none passed over twice).
  std::size_t pick = m.next;
  while (pick + 1 < frames.size() && frames[pick + 1].rgb_stamp_s <= at_s) ++pick;
  m.next = pick + 1;
  const localization::TumFrame frame = frames[pick];
  lock.unlock();
  localization::RgbdFrame out;
  out.stamp_ns = stamp;
  out.discontinuity = begun_again;
  try {
    out.images = localization::loadTumFrame(frame);
  } catch (const std::exception& e) {
    lock.lock();
    ++m.stats.dropped;
    m.error = e.what();
    return std::nullopt;
  }
  lock.lock();
  ++m.stats.frames;
  m.error.clear();
  return out;
}

std::string TumRgbdCamera::describe() const { return impl_->description; }

localization::CameraSourceStats TumRgbdCamera::stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

std::string TumRgbdCamera::lastError() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->error;
}

const localization::CameraModel& TumRgbdCamera::camera() const { return impl_->camera; }

Eigen::Isometry3d TumRgbdCamera::robotFromCamera() const { return impl_->robot_from_camera; }

Eigen::Vector3d TumRgbdCamera::upInCamera() const {
  return impl_->robot_from_camera.rotation().transpose() * Eigen::Vector3d::UnitZ();
}

}  // namespace apscr::cameras
