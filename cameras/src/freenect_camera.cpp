#include "apscr/cameras/freenect_camera.hpp"

#include <libfreenect.h>
#include <opencv2/imgproc.hpp>

#include <sys/time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <limits>
#include <mutex>
#include <thread>

namespace apscr::cameras {

namespace {
constexpr int kWidth = 640;  ///< the medium resolution, the one both streams share
constexpr int kHeight = 480;
constexpr unsigned kNoReading = 2047;     ///< FREENECT_DEPTH_RAW_NO_VALUE
constexpr double kMetresPerUnit = 0.001;  ///< the registered depth we hand out: millimetres
}  // namespace

double kinectDisparityToMetres(unsigned raw) {
  if (raw >= kNoReading) return 0.0;
  const double z = 0.1236 * std::tan(static_cast<double>(raw) / 2842.5 + 1.1863);
  return z > 0.3 && z < 12.0 ? z : 0.0;  // beyond the tangent's pole or the sensor's range
}

unsigned kinectMetresToDisparity(double metres) {
  if (!(metres > 0.3 && metres < 12.0)) return kNoReading;
  const double raw = 2842.5 * (std::atan(metres / 0.1236) - 1.1863);
  if (raw < 0.0 || raw >= kNoReading) return kNoReading;
  return static_cast<unsigned>(std::lround(raw));
}

struct FreenectRgbdCamera::Impl {
  FreenectOptions options;
  freenect_context* ctx = nullptr;
  freenect_device* dev = nullptr;
  std::string description;
  std::thread events;
  std::atomic<bool> stopping{false};

  mutable std::mutex mutex;
  std::condition_variable arrived;
  /// The last few depth frames with their device stamps: each colour frame is paired with the
  /// one nearest its own stamp (the two streams come separately, in either order).
  struct Depth {
    std::uint32_t stamp = 0;
    std::vector<std::uint16_t> raw;
  };
  std::deque<Depth> depths;
  std::vector<std::uint8_t> rgb;           ///< the colour frame of the newest pair
  std::vector<std::uint16_t> depth;        ///< its depth frame
  bool pair_new = false;                   ///< a pair not yet handed out
  std::optional<std::int64_t> pending_ns;  ///< the trigger not yet served
  bool ended = false;
  std::string ended_why;
  localization::CameraSourceStats stats;
  std::string error;

  static Impl* of(freenect_device* d) { return static_cast<Impl*>(freenect_get_user(d)); }

  static void onVideo(freenect_device* d, void* data, std::uint32_t stamp) {
    Impl& m = *of(d);
    const auto* p = static_cast<const std::uint8_t*>(data);
    {
      std::lock_guard lock(m.mutex);
      if (m.depths.empty()) return;  // no depth to pair it with yet
      // The depth frame nearest in the device's (wrapping) clock.
      const auto distance = [stamp](const Depth& x) {
        return std::abs(static_cast<std::int64_t>(static_cast<std::int32_t>(x.stamp - stamp)));
      };
      const Depth& nearest = *std::min_element(
          m.depths.begin(), m.depths.end(),
          [&](const Depth& a, const Depth& b) { return distance(a) < distance(b); });
      m.rgb.assign(p, p + static_cast<std::size_t>(kWidth) * kHeight * 3);
      m.depth = nearest.raw;
      m.pair_new = true;
    }
    m.arrived.notify_all();
  }

  static void onDepth(freenect_device* d, void* data, std::uint32_t stamp) {
    Impl& m = *of(d);
    const auto* p = static_cast<const std::uint16_t*>(data);
    std::lock_guard lock(m.mutex);
    m.depths.push_back(
        {stamp, std::vector<std::uint16_t>(p, p + static_cast<std::size_t>(kWidth) * kHeight)});
    while (m.depths.size() > 3) m.depths.pop_front();
  }

  void run() {
    while (!stopping.load()) {
      timeval tv{0, 100000};
      if (freenect_process_events_timeout(ctx, &tv) < 0) {
        std::lock_guard lock(mutex);
        ended = true;
        ended_why =
            "libfreenect stopped delivering (the device went away, or its playback "
            "reached the end of the recording)";
        arrived.notify_all();
        return;
      }
    }
  }

  // Made once at open, used for every frame: each depth pixel's undistorted ray, and each raw
  // disparity value in metres.
  std::vector<Eigen::Vector2d> rays;
  std::array<double, kNoReading + 1> metres{};

  // The raw disparity in metres, seen from the colour camera: each depth pixel's point moved
  // by the baseline and projected into the colour image, the nearest kept where two meet.
  [[nodiscard]] std::vector<std::uint16_t> registered(const std::vector<std::uint16_t>& raw) const {
    std::vector<std::uint16_t> out(static_cast<std::size_t>(kWidth) * kHeight, 0);
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * kWidth + static_cast<std::size_t>(u);
        const double z = metres[std::min<std::size_t>(raw[i], kNoReading)];
        if (z <= 0.0) continue;
        const Eigen::Vector2d& n = rays[i];
        const Eigen::Vector3d p =
            Eigen::Vector3d(n.x() * z, n.y() * z, z) + options.depth_in_color_m;
        const auto px = options.color_lens.project(p);
        if (!px) continue;
        const long cu = std::lround(px->x());
        const long cv = std::lround(px->y());
        if (cu < 0 || cv < 0 || cu >= kWidth || cv >= kHeight) continue;
        const double mm = std::round(p.z() / kMetresPerUnit);
        if (mm < 1.0 || mm > 65535.0) continue;
        std::uint16_t& at =
            out[static_cast<std::size_t>(cv) * kWidth + static_cast<std::size_t>(cu)];
        const auto value = static_cast<std::uint16_t>(mm);
        if (at == 0 || value < at) at = value;
      }
    }
    return out;
  }
};

FreenectRgbdCamera::FreenectRgbdCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

FreenectRgbdCamera::~FreenectRgbdCamera() {
  impl_->stopping.store(true);
  if (impl_->events.joinable()) impl_->events.join();
  if (impl_->dev != nullptr) {
    (void)freenect_stop_depth(impl_->dev);
    (void)freenect_stop_video(impl_->dev);
    (void)freenect_close_device(impl_->dev);
  }
  if (impl_->ctx != nullptr) (void)freenect_shutdown(impl_->ctx);
}

core::Expected<std::unique_ptr<FreenectRgbdCamera>> FreenectRgbdCamera::open(
    const FreenectOptions& options) {
  using core::ErrorCode;
  using core::Status;
  if (options.color_lens.width_px != kWidth || options.color_lens.height_px != kHeight) {
    return Status(ErrorCode::InvalidArgument,
                  "a Kinect's colour camera is 640 x 480, but the forward camera file is for " +
                      std::to_string(options.color_lens.width_px) + " x " +
                      std::to_string(options.color_lens.height_px));
  }
  if (!options.depth_in_color_m.allFinite() || !std::isfinite(options.time_scale)) {
    return Status(ErrorCode::InvalidArgument, "the depth camera's offset is not a number");
  }
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  // Owned by the camera from here: its destructor shuts down what was opened.
  std::unique_ptr<FreenectRgbdCamera> camera(new FreenectRgbdCamera(std::move(impl)));
  Impl& m = *camera->impl_;
  if (freenect_init(&m.ctx, nullptr) < 0 || m.ctx == nullptr) {
    m.ctx = nullptr;
    return Status(ErrorCode::Unavailable, "libfreenect could not start (libusb)");
  }
  freenect_set_log_level(m.ctx, FREENECT_LOG_ERROR);
  freenect_select_subdevices(m.ctx, FREENECT_DEVICE_CAMERA);
  const int devices = freenect_num_devices(m.ctx);
  if (devices <= options.device_index) {
    return Status(ErrorCode::NotFound, "no Kinect " + std::to_string(options.device_index) +
                                           ": libfreenect sees " +
                                           std::to_string(std::max(devices, 0)) + " device(s)");
  }
  if (freenect_open_device(m.ctx, &m.dev, options.device_index) < 0 || m.dev == nullptr) {
    m.dev = nullptr;
    return Status(ErrorCode::Unavailable,
                  "Kinect " + std::to_string(options.device_index) + " could not be opened");
  }
  freenect_set_user(m.dev, &m);
  if (freenect_set_video_mode(
          m.dev, freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB)) < 0 ||
      freenect_set_depth_mode(
          m.dev, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT)) < 0) {
    return Status(ErrorCode::Unavailable, "the Kinect refused 640 x 480 RGB and 11-bit depth");
  }
  freenect_set_video_callback(m.dev, &Impl::onVideo);
  freenect_set_depth_callback(m.dev, &Impl::onDepth);
  if (freenect_start_video(m.dev) < 0 || freenect_start_depth(m.dev) < 0) {
    return Status(ErrorCode::Unavailable, "the Kinect's streams could not be started");
  }
  const localization::CameraModel& depth_lens =
      options.depth_lens.width_px > 0 ? options.depth_lens : options.color_lens;
  m.rays.resize(static_cast<std::size_t>(kWidth) * kHeight);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      m.rays[static_cast<std::size_t>(v) * kWidth + static_cast<std::size_t>(u)] =
          depth_lens.undistortToNormalized(Eigen::Vector2d(u, v));
    }
  }
  for (unsigned raw = 0; raw <= kNoReading; ++raw) m.metres[raw] = kinectDisparityToMetres(raw);
  m.description = "Kinect " + std::to_string(options.device_index) +
                  " through libfreenect (640 x 480 colour, 11-bit depth registered to it)";
  m.events = std::thread([&m] { m.run(); });
  return camera;
}

void FreenectRgbdCamera::trigger(std::int64_t stamp_ns) {
  {
    std::lock_guard lock(impl_->mutex);
    ++impl_->stats.triggers;
    if (impl_->pending_ns) ++impl_->stats.dropped;  // asked again before the last was taken
    impl_->pending_ns = stamp_ns;
  }
  impl_->arrived.notify_all();
}

std::optional<localization::RgbdFrame> FreenectRgbdCamera::grab(std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  std::unique_lock lock(m.mutex);
  if (!m.arrived.wait_for(lock, timeout, [&] { return m.ended || (m.pending_ns && m.pair_new); })) {
    m.error = !m.pending_ns ? "no frame asked for" : "no new colour and depth frame pair yet";
    return std::nullopt;
  }
  if (!(m.pending_ns && m.pair_new)) {
    m.error = m.ended_why;
    return std::nullopt;
  }
  const std::int64_t stamp = *std::exchange(m.pending_ns, std::nullopt);
  // Taken, not copied: the next pair's callback fills them anew.
  const std::vector<std::uint8_t> rgb = std::move(m.rgb);
  const std::vector<std::uint16_t> raw = std::move(m.depth);
  m.pair_new = false;
  lock.unlock();
  localization::RgbdFrame out;
  out.stamp_ns = stamp;
  out.images.width = kWidth;
  out.images.height = kHeight;
  out.images.metres_per_unit = kMetresPerUnit;
  out.images.gray.resize(static_cast<std::size_t>(kWidth) * kHeight);
  const cv::Mat color(kHeight, kWidth, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));  // NOLINT
  cv::Mat gray(kHeight, kWidth, CV_8UC1, out.images.gray.data());
  cv::cvtColor(color, gray, cv::COLOR_RGB2GRAY);
  out.images.depth = m.registered(raw);
  lock.lock();
  ++m.stats.frames;
  m.error.clear();
  return out;
}

std::string FreenectRgbdCamera::describe() const { return impl_->description; }

localization::CameraSourceStats FreenectRgbdCamera::stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

std::string FreenectRgbdCamera::lastError() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->error;
}

const localization::CameraModel& FreenectRgbdCamera::camera() const {
  return impl_->options.color_lens;
}

Eigen::Isometry3d FreenectRgbdCamera::robotFromCamera() const {
  return impl_->options.robot_from_camera;
}

Eigen::Vector3d FreenectRgbdCamera::upInCamera() const {
  return impl_->options.robot_from_camera.rotation().transpose() * Eigen::Vector3d::UnitZ();
}

}  // namespace apscr::cameras
