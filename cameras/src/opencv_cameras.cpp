#include "apscr/cameras/opencv_cameras.hpp"

#include "robot_clock.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

namespace apscr::cameras {

namespace {

// Any image OpenCV read as 8-bit grey; empty when it has a layout we do not take.
cv::Mat toGray8(const cv::Mat& image) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else if (image.channels() == 1) {
    gray = image;
  } else {
    return {};
  }
  if (gray.depth() == CV_16U) {
    cv::Mat eight;
    gray.convertTo(eight, CV_8U, 1.0 / 256.0);
    return eight;
  }
  return gray.depth() == CV_8U ? gray : cv::Mat();
}

localization::CameraFrame frameOf(const cv::Mat& gray, std::int64_t stamp_ns) {
  localization::CameraFrame f;
  f.stamp_ns = stamp_ns;
  f.width = gray.cols;
  f.height = gray.rows;
  f.pixels.resize(static_cast<std::size_t>(gray.cols) * gray.rows);
  for (int y = 0; y < gray.rows; ++y) {
    const std::uint8_t* row = gray.ptr<std::uint8_t>(y);
    std::copy(row, row + gray.cols, f.pixels.begin() + static_cast<std::ptrdiff_t>(y) * gray.cols);
  }
  return f;
}

std::string rateText(double hz) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", hz);
  return text;
}

// Frames paced at a rate: waits for the next frame's moment, at most `timeout`; false when it
// did not come within it.
class Pacer {
 public:
  explicit Pacer(double hz) : period_ns_(hz > 0.0 ? static_cast<std::int64_t>(1e9 / hz) : 0) {}
  bool wait(std::chrono::milliseconds timeout) {
    if (period_ns_ == 0) return true;
    const std::int64_t now = RobotClockMap::steadyNowNs();
    if (next_ns_ == 0) next_ns_ = now;
    const std::int64_t wait_ns = next_ns_ - now;
    if (wait_ns > std::chrono::nanoseconds(timeout).count()) {
      std::this_thread::sleep_for(timeout);
      return false;
    }
    if (wait_ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
    // A consumer that fell behind does not get a burst: the next frame is a period from now.
    next_ns_ = std::max(next_ns_ + period_ns_, RobotClockMap::steadyNowNs());
    return true;
  }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0;
};

// A free-running source before the robot's clock is known: no frame can be stamped, so none is
// spent. Waits a little (the worker polls) and says why; false when the clock is known.
bool beforeFirstTrigger(std::mutex& mutex, const RobotClockMap& clock, std::string& error,
                        std::chrono::milliseconds timeout) {
  {
    std::lock_guard lock(mutex);
    if (clock.started()) return false;
  }
  std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(20)));
  std::lock_guard lock(mutex);
  error = "waiting for the first trigger (the robot's clock)";
  return true;
}

}  // namespace

// --- VideoCaptureCamera ------------------------------------------------------------------------

struct VideoCaptureCamera::Impl {
  Impl(const PlaybackOptions& o, double hz) : options(o), clock(o.time_scale), pacer(hz) {}
  PlaybackOptions options;
  cv::VideoCapture capture;
  bool file = false;
  std::string what;
  std::string description;
  mutable std::mutex mutex;  ///< the clock map, the counts and the error
  RobotClockMap clock;
  Pacer pacer;  ///< the grabbing thread's only
  localization::CameraSourceStats stats;
  std::string error;
};

VideoCaptureCamera::VideoCaptureCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VideoCaptureCamera::~VideoCaptureCamera() = default;

core::Expected<std::unique_ptr<VideoCaptureCamera>> VideoCaptureCamera::openFile(
    const std::filesystem::path& file, const PlaybackOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    return core::Status(core::ErrorCode::NotFound, "video " + file.string() + ": no such file");
  }
  cv::VideoCapture capture(file.string(), cv::CAP_FFMPEG);
  if (!capture.isOpened()) {
    return core::Status(core::ErrorCode::InvalidArgument,
                        "video " + file.string() + ": not a video OpenCV can read");
  }
  double hz = options.frame_rate_hz;
  if (hz <= 0.0) {
    const double own = capture.get(cv::CAP_PROP_FPS);
    hz = std::isfinite(own) && own > 0.0 && own <= 1000.0 ? own : 10.0;
  }
  auto impl = std::make_unique<Impl>(options, hz);
  impl->capture = std::move(capture);
  impl->file = true;
  impl->what = file.string();
  impl->description = "video " + file.string() + " at " + rateText(hz) + " frames/s";
  return std::unique_ptr<VideoCaptureCamera>(new VideoCaptureCamera(std::move(impl)));
}

core::Expected<std::unique_ptr<VideoCaptureCamera>> VideoCaptureCamera::openDevice(
    const std::string& device, const PlaybackOptions& options) {
  cv::VideoCapture capture(device, cv::CAP_V4L2);
  if (!capture.isOpened()) {
    return core::Status(core::ErrorCode::Unavailable,
                        "V4L2 device " + device +
                            ": cannot be opened (missing, busy, or not a "
                            "video capture device)");
  }
  if (options.frame_rate_hz > 0.0) capture.set(cv::CAP_PROP_FPS, options.frame_rate_hz);
  auto impl = std::make_unique<Impl>(options, 0.0);  // the device paces itself
  impl->capture = std::move(capture);
  impl->what = device;
  impl->description =
      "V4L2 device " + device + " " +
      std::to_string(static_cast<int>(impl->capture.get(cv::CAP_PROP_FRAME_WIDTH))) + " x " +
      std::to_string(static_cast<int>(impl->capture.get(cv::CAP_PROP_FRAME_HEIGHT)));
  return std::unique_ptr<VideoCaptureCamera>(new VideoCaptureCamera(std::move(impl)));
}

void VideoCaptureCamera::trigger(std::int64_t stamp_ns) {
  std::lock_guard lock(impl_->mutex);
  ++impl_->stats.triggers;
  impl_->clock.trigger(stamp_ns);
}

std::optional<localization::CameraFrame> VideoCaptureCamera::grab(
    std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  const auto fail = [&](std::string why) {
    std::lock_guard lock(m.mutex);
    m.error = std::move(why);
    return std::nullopt;
  };
  if (beforeFirstTrigger(m.mutex, m.clock, m.error, timeout)) return std::nullopt;
  if (!m.pacer.wait(timeout)) return fail("the next frame is not due yet");
  cv::Mat image;
  if (!m.capture.read(image) || image.empty()) {
    if (m.file && m.options.loop && m.capture.set(cv::CAP_PROP_POS_FRAMES, 0) &&
        m.capture.read(image) && !image.empty()) {
      // started over
    } else {
      std::lock_guard lock(m.mutex);
      m.error = m.file ? "end of the video " + m.what + " after " + std::to_string(m.stats.frames) +
                             " frames"
                       : "the device " + m.what + " gave no frame";
      if (!m.file) ++m.stats.dropped;
      return std::nullopt;
    }
  }
  const std::int64_t taken = RobotClockMap::steadyNowNs();
  const cv::Mat gray = toGray8(image);
  std::lock_guard lock(m.mutex);
  if (gray.empty()) {
    ++m.stats.dropped;
    m.error = m.what + ": a frame with " + std::to_string(image.channels()) +
              " channels of depth " + std::to_string(image.depth()) + " is not a grey image";
    return std::nullopt;
  }
  const std::optional<std::int64_t> stamp = m.clock.robotNs(taken);
  if (!stamp) {
    m.error = "a frame before the first trigger: no robot time for it yet";
    return std::nullopt;
  }
  ++m.stats.frames;
  m.error.clear();
  return frameOf(gray, *stamp);
}

std::string VideoCaptureCamera::describe() const { return impl_->description; }
localization::CameraSourceStats VideoCaptureCamera::stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}
std::string VideoCaptureCamera::lastError() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->error;
}

// --- FolderCamera ------------------------------------------------------------------------------

struct FolderCamera::Impl {
  Impl(const PlaybackOptions& o, double hz) : options(o), clock(o.time_scale), pacer(hz) {}
  PlaybackOptions options;
  std::filesystem::path folder;
  std::vector<std::filesystem::path> files;
  std::size_t next = 0;  ///< the grabbing thread's only
  std::string description;
  mutable std::mutex mutex;
  RobotClockMap clock;
  Pacer pacer;
  localization::CameraSourceStats stats;
  std::string error;
};

FolderCamera::FolderCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FolderCamera::~FolderCamera() = default;

core::Expected<std::unique_ptr<FolderCamera>> FolderCamera::open(
    const std::filesystem::path& folder, const PlaybackOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    return core::Status(core::ErrorCode::NotFound,
                        "folder " + folder.string() + ": no such folder");
  }
  const double hz = options.frame_rate_hz > 0.0 ? options.frame_rate_hz : 10.0;
  auto impl = std::make_unique<Impl>(options, hz);
  impl->folder = folder;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (entry.is_regular_file() &&
        (ext == ".png" || ext == ".pgm" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" ||
         ext == ".tiff" || ext == ".bmp")) {
      impl->files.push_back(entry.path());
    }
  }
  if (ec) {
    return core::Status(core::ErrorCode::Unavailable,
                        "folder " + folder.string() + ": " + ec.message());
  }
  if (impl->files.empty()) {
    return core::Status(
        core::ErrorCode::NotFound,
        "folder " + folder.string() + ": no image in it (PNG, PGM, JPEG, TIFF or BMP)");
  }
  std::sort(impl->files.begin(), impl->files.end());
  impl->description = "folder " + folder.string() + " (" + std::to_string(impl->files.size()) +
                      " images) at " + rateText(hz) + " frames/s";
  return std::unique_ptr<FolderCamera>(new FolderCamera(std::move(impl)));
}

void FolderCamera::trigger(std::int64_t stamp_ns) {
  std::lock_guard lock(impl_->mutex);
  ++impl_->stats.triggers;
  impl_->clock.trigger(stamp_ns);
}

std::optional<localization::CameraFrame> FolderCamera::grab(std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  if (beforeFirstTrigger(m.mutex, m.clock, m.error, timeout)) return std::nullopt;
  if (m.next >= m.files.size()) {
    if (!m.options.loop) {
      std::this_thread::sleep_for(timeout);
      std::lock_guard lock(m.mutex);
      m.error = "end of the folder " + m.folder.string() + " after " +
                std::to_string(m.files.size()) + " images";
      return std::nullopt;
    }
    m.next = 0;
  }
  if (!m.pacer.wait(timeout)) {
    std::lock_guard lock(m.mutex);
    m.error = "the next image is not due yet";
    return std::nullopt;
  }
  const std::filesystem::path& file = m.files[m.next++];
  const cv::Mat image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  const std::int64_t taken = RobotClockMap::steadyNowNs();
  const cv::Mat gray = image.empty() ? cv::Mat() : toGray8(image);
  std::lock_guard lock(m.mutex);
  if (gray.empty()) {
    ++m.stats.dropped;
    m.error = file.string() +
              (image.empty() ? ": not an image OpenCV can read" : ": not a grey or colour image");
    return std::nullopt;
  }
  const std::optional<std::int64_t> stamp = m.clock.robotNs(taken);
  if (!stamp) {
    m.error = "an image before the first trigger: no robot time for it yet";
    return std::nullopt;
  }
  ++m.stats.frames;
  m.error.clear();
  return frameOf(gray, *stamp);
}

std::string FolderCamera::describe() const { return impl_->description; }
localization::CameraSourceStats FolderCamera::stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}
std::string FolderCamera::lastError() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->error;
}
std::size_t FolderCamera::size() const { return impl_->files.size(); }

}  // namespace apscr::cameras
