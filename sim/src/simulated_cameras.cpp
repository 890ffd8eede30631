#include "apscr/sim/simulated_cameras.hpp"

#include <utility>

namespace apscr::sim {

namespace {
// The pending request, waiting up to `timeout` for one; counts a grab that found none.
template <typename Pending>
std::optional<Pending> takePending(std::unique_lock<std::mutex>& lock,
                                   std::condition_variable& ready, std::optional<Pending>& pending,
                                   std::chrono::milliseconds timeout, std::string& error) {
  if (!ready.wait_for(lock, timeout, [&] { return pending.has_value(); })) {
    error = "no frame within " + std::to_string(timeout.count()) + " ms (none was triggered)";
    return std::nullopt;
  }
  return std::exchange(pending, std::nullopt);
}
}  // namespace

SimulatedCeilingCamera::SimulatedCeilingCamera(TruePoseSource pose,
                                               SimulatedCeilingCameraOptions options)
    : pose_(std::move(pose)),
      options_(std::move(options)),
      renderer_(options_.lens, options_.ceiling) {}

void SimulatedCeilingCamera::trigger(std::int64_t stamp_ns) {
  const core::Pose2 pose = pose_();
  const localization::Attitude attitude =
      options_.attitude ? options_.attitude() : localization::Attitude{};
  {
    std::lock_guard lock(mutex_);
    ++stats_.triggers;
    if (pending_) ++stats_.dropped;  // never taken: replaced by this one
    pending_ = Pending{pose, attitude, stamp_ns, stats_.triggers};
  }
  ready_.notify_one();
}

std::optional<localization::CameraFrame> SimulatedCeilingCamera::grab(
    std::chrono::milliseconds timeout) {
  std::optional<Pending> request;
  {
    std::unique_lock lock(mutex_);
    request = takePending(lock, ready_, pending_, timeout, error_);
    if (!request) return std::nullopt;
  }
  IrRenderOptions render =
      options_.circle_markers ? standardCeilingRenderOptions() : standardIrRenderOptions();
  render.seed = request->seed;
  const cv::Mat image =
      renderer_.render(request->pose, request->attitude, options_.camera_z_m, render);
  localization::CameraFrame frame;
  frame.stamp_ns = request->stamp_ns;
  frame.width = image.cols;
  frame.height = image.rows;
  frame.pixels.resize(static_cast<std::size_t>(image.cols) * image.rows);
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y);
    std::copy(row, row + image.cols,
              frame.pixels.begin() + static_cast<std::ptrdiff_t>(y) * image.cols);
  }
  std::lock_guard lock(mutex_);
  ++stats_.frames;
  error_.clear();
  return frame;
}

std::string SimulatedCeilingCamera::describe() const {
  return std::string("simulated ") +
         (options_.circle_markers ? "ceiling camera (circle4x4)" : "IR ceiling camera (ir3x3)") +
         " " + std::to_string(options_.lens.width_px) + " x " +
         std::to_string(options_.lens.height_px);
}

localization::CameraSourceStats SimulatedCeilingCamera::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::string SimulatedCeilingCamera::lastError() const {
  std::lock_guard lock(mutex_);
  return error_;
}

RenderedCeilingFeed::RenderedCeilingFeed(TruePoseSource pose, SimulatedCeilingCameraOptions options)
    : pose_(std::move(pose)),
      options_(std::move(options)),
      renderer_(options_.lens, options_.ceiling) {}

void RenderedCeilingFeed::trigger(std::int64_t stamp_ns) {
  const core::Pose2 pose = pose_();
  const localization::Attitude attitude =
      options_.attitude ? options_.attitude() : localization::Attitude{};
  std::lock_guard lock(mutex_);
  latest_ = Instant{pose, attitude, stamp_ns};
}

std::optional<std::int64_t> RenderedCeilingFeed::draw(std::uint8_t* pixels, int width, int height,
                                                      std::ptrdiff_t stride) {
  std::optional<Instant> at;
  std::uint64_t seed = 0;
  {
    std::lock_guard lock(mutex_);
    // Each instant once: a camera faster than the triggers gets nothing new between them.
    if (latest_ && (!drawn_at_ || latest_->stamp_ns != *drawn_at_)) {
      at = latest_;
      drawn_at_ = latest_->stamp_ns;
      seed = ++drawn_;
    }
  }
  for (int y = 0; y < height; ++y) std::fill(pixels + y * stride, pixels + y * stride + width, 0);
  if (!at) return std::nullopt;
  IrRenderOptions render =
      options_.circle_markers ? standardCeilingRenderOptions() : standardIrRenderOptions();
  render.seed = seed;
  const cv::Mat image = renderer_.render(at->pose, at->attitude, options_.camera_z_m, render);
  // The camera's region from the top left (the same size as the lens when configured so).
  const int w = std::min(width, image.cols);
  const int h = std::min(height, image.rows);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y);
    std::copy(row, row + w, pixels + y * stride);
  }
  return at->stamp_ns;
}

std::uint64_t RenderedCeilingFeed::drawn() const {
  std::lock_guard lock(mutex_);
  return drawn_;
}

SimulatedRgbdCamera::SimulatedRgbdCamera(TruePoseSource pose, const core::PlantLayout& layout,
                                         const RgbdMount& mount)
    : pose_(std::move(pose)), renderer_(RgbdRenderer::defaultCamera(), layout, mount) {}

void SimulatedRgbdCamera::trigger(std::int64_t stamp_ns) {
  const core::Pose2 pose = pose_();
  {
    std::lock_guard lock(mutex_);
    ++stats_.triggers;
    if (pending_) ++stats_.dropped;
    pending_ = Pending{pose, stamp_ns};
  }
  ready_.notify_one();
}

std::optional<localization::RgbdFrame> SimulatedRgbdCamera::grab(
    std::chrono::milliseconds timeout) {
  std::optional<Pending> request;
  {
    std::unique_lock lock(mutex_);
    request = takePending(lock, ready_, pending_, timeout, error_);
    if (!request) return std::nullopt;
  }
  localization::RgbdFrame frame;
  frame.stamp_ns = request->stamp_ns;
  // The stamp varies the sensor noise from frame to frame.
  frame.images = renderer_.render(request->pose, static_cast<std::uint64_t>(request->stamp_ns));
  std::lock_guard lock(mutex_);
  ++stats_.frames;
  error_.clear();
  return frame;
}

std::string SimulatedRgbdCamera::describe() const {
  return "simulated RGB-D camera " + std::to_string(renderer_.camera().width_px) + " x " +
         std::to_string(renderer_.camera().height_px);
}

localization::CameraSourceStats SimulatedRgbdCamera::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::string SimulatedRgbdCamera::lastError() const {
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace apscr::sim
