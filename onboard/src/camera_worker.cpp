#include "apscr/onboard/camera_worker.hpp"

#include "apscr/localization/pose_solver.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace apscr::onboard {

CameraWorker::CameraWorker(const CameraWorkerOptions& options,
                           localization::CeilingCameraSource* ceiling,
                           localization::RgbdCameraSource* forward)
    : options_(options),
      ceiling_source_(ceiling),
      forward_source_(forward),
      free_running_(ceiling != nullptr && ceiling->freeRunning()) {
  ir_detector_ = std::make_unique<localization::IrLandmarkDetector>(options_.camera);
  circle_detector_ = std::make_unique<localization::CircleMarkerDetector>(options_.camera);
  for (const localization::MapLandmark& l : options_.landmarks.landmarks()) {
    ceiling_above_camera_m_ =
        std::max(ceiling_above_camera_m_, l.centre_w.z() - options_.camera_z_m);
  }
  if (forward_source_) {
    localization::RgbdOdometryOptions vo;
    vo.max_features = 600;
    vo.icp_stride_px = 2;
    vo.vertical_axis_camera = forward_source_->upInCamera();
    odometry_ = std::make_unique<localization::RgbdOdometry>(forward_source_->camera(), vo);
  }
  thread_ = std::thread([this] { run(); });
  if (free_running_) ceiling_thread_ = std::thread([this] { runFreeCeiling(); });
}

CameraWorker::~CameraWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  if (ceiling_thread_.joinable()) ceiling_thread_.join();
}

void CameraWorker::requestCeiling(std::int64_t stamp_ns) {
  if (!ceiling_source_) return;
  latest_trigger_ns_.store(stamp_ns);
  ceiling_source_->trigger(stamp_ns);
  if (free_running_) return;  // its own thread takes every frame
  {
    std::lock_guard lock(mutex_);
    ceiling_request_ = Request{stamp_ns, false};
  }
  wake_.notify_one();
}

void CameraWorker::requestForward(std::int64_t stamp_ns, bool restart) {
  if (!forward_source_) return;
  forward_source_->trigger(stamp_ns);
  {
    std::lock_guard lock(mutex_);
    // A replaced request that asked for a restart keeps asking.
    const bool keep_restart = forward_request_ && forward_request_->restart;
    forward_request_ = Request{stamp_ns, restart || keep_restart};
  }
  wake_.notify_one();
}

std::vector<CeilingResult> CameraWorker::takeCeiling() {
  std::lock_guard lock(mutex_);
  return std::exchange(ceiling_done_, {});
}

std::vector<ForwardResult> CameraWorker::takeForward() {
  std::lock_guard lock(mutex_);
  return std::exchange(forward_done_, {});
}

void CameraWorker::setCamera(const localization::CameraModel& camera) {
  std::lock_guard lock(mutex_);
  new_camera_ = camera;  // taken with the next request
}

void CameraWorker::drain() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return !busy_ && !ceiling_request_ && !forward_request_; });
}

void CameraWorker::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || ceiling_request_ || forward_request_; });
    if (stop_) return;
    // A free-running ceiling camera's thread takes the new camera file itself.
    const std::optional<localization::CameraModel> camera =
        free_running_ ? std::nullopt : std::exchange(new_camera_, std::nullopt);
    const std::optional<Request> ceiling_request = std::exchange(ceiling_request_, std::nullopt);
    const std::optional<Request> forward_request = std::exchange(forward_request_, std::nullopt);
    busy_ = true;
    lock.unlock();
    if (camera) useCamera(*camera);  // the worker's own state: rebuilt outside the lock
    std::optional<CeilingResult> c;
    std::optional<ForwardResult> f;
    // A frame that throws is a frame without a result, never the end of the process.
    if (ceiling_request) {
      try {
        c = ceiling(*ceiling_request);
      } catch (const std::exception& e) {
        c = CeilingResult{};
        c->fix.robot_ns = ceiling_request->stamp_ns;
        c->fix.error = std::string("ceiling camera: ") + e.what();
      }
    }
    if (forward_request) {
      try {
        f = forward(*forward_request);
      } catch (const std::exception&) {
        f = ForwardResult{};
        f->stamp_ns = forward_request->stamp_ns;
        last_forward_.reset();
      }
    }
    if (c && options_.on_fix) options_.on_fix(c->fix);
    lock.lock();
    if (c) ceiling_done_.push_back(std::move(*c));
    if (f) forward_done_.push_back(*f);
    busy_ = false;
    if (!ceiling_request_ && !forward_request_) idle_.notify_all();
  }
}

void CameraWorker::useCamera(const localization::CameraModel& camera) {
  options_.camera = camera;
  ir_detector_ = std::make_unique<localization::IrLandmarkDetector>(options_.camera);
  circle_detector_ = std::make_unique<localization::CircleMarkerDetector>(options_.camera);
}

void CameraWorker::runFreeCeiling() {
  // Every frame the camera delivers, in order; a camera that stops delivering says so about
  // once per grab timeout (the fix's error), and its frame age makes localization unhealthy.
  const auto poll = std::min(options_.grab_timeout, std::chrono::milliseconds(100));
  auto silent_since = std::chrono::steady_clock::now();
  while (true) {
    {
      std::lock_guard lock(mutex_);
      if (stop_) return;
    }
    std::optional<localization::CameraFrame> frame;
    std::optional<CeilingResult> result;
    try {
      {
        const ScopedCpu cpu(options_.cpu, core::CpuSubsystem::CeilingCapture);
        frame = ceiling_source_->grab(poll);
      }
      if (frame) {
        std::optional<localization::CameraModel> camera;
        {
          std::lock_guard lock(mutex_);
          camera = std::exchange(new_camera_, std::nullopt);
        }
        if (camera) useCamera(*camera);
        const ScopedCpu cpu(options_.cpu, core::CpuSubsystem::CeilingDetection);
        result = processCeiling(std::move(*frame));
        silent_since = std::chrono::steady_clock::now();
      } else if (std::chrono::steady_clock::now() - silent_since >= options_.grab_timeout) {
        silent_since = std::chrono::steady_clock::now();
        result = CeilingResult{};
        result->fix.robot_ns = latest_trigger_ns_.load();
        result->fix.error =
            "ceiling camera (" + ceiling_source_->describe() + "): " + ceiling_source_->lastError();
      }
    } catch (const std::exception& e) {
      result = CeilingResult{};
      result->fix.robot_ns = frame ? frame->stamp_ns : latest_trigger_ns_.load();
      result->fix.error = std::string("ceiling camera: ") + e.what();
    }
    if (result) {
      if (options_.on_fix) options_.on_fix(result->fix);
      std::lock_guard lock(mutex_);
      ceiling_done_.push_back(std::move(*result));
    }
  }
}

CeilingResult CameraWorker::ceiling(const Request& r) {
  std::optional<localization::CameraFrame> frame;
  {
    const ScopedCpu cpu(options_.cpu, core::CpuSubsystem::CeilingCapture);
    frame = ceiling_source_->grab(options_.grab_timeout);
  }
  if (!frame) {
    CeilingResult out;
    out.fix.robot_ns = r.stamp_ns;
    out.fix.error =
        "ceiling camera (" + ceiling_source_->describe() + "): " + ceiling_source_->lastError();
    return out;
  }
  const ScopedCpu cpu(options_.cpu, core::CpuSubsystem::CeilingDetection);
  return processCeiling(std::move(*frame));
}

CeilingResult CameraWorker::processCeiling(localization::CameraFrame&& frame) {
  CeilingResult out = solveCeiling(frame);
  out.frame_index = ceiling_frames_++;
  if (out.frame && options_.keep_full_frames) {
    out.full_width = frame.width;
    out.full_height = frame.height;
    out.full = std::make_shared<const std::vector<std::uint8_t>>(std::move(frame.pixels));
  }
  return out;
}

CeilingResult CameraWorker::solveCeiling(const localization::CameraFrame& captured) {
  const localization::CameraFrame* frame = &captured;
  CeilingResult out;
  // A frame the camera file does not describe (another resolution, a binned or cropped camera,
  // a broken source) would be solved with the wrong lens: refused, never a plausible wrong fix.
  if (frame->width != options_.camera.width_px || frame->height != options_.camera.height_px ||
      frame->pixels.size() != static_cast<std::size_t>(frame->width) * frame->height ||
      frame->width <= 0 || frame->height <= 0) {
    out.fix.robot_ns = frame->stamp_ns;
    out.fix.error = "ceiling camera (" + ceiling_source_->describe() + "): a " +
                    std::to_string(frame->width) + " x " + std::to_string(frame->height) +
                    " frame of " + std::to_string(frame->pixels.size()) + " pixels, but the " +
                    "camera file is for " + std::to_string(options_.camera.width_px) + " x " +
                    std::to_string(options_.camera.height_px);
    return out;
  }
  out.frame = true;
  const localization::GrayImageView view = frame->view();
  {
    // For the station: downscaled to fit the link's 320 x 240.
    const cv::Mat full(frame->height, frame->width, CV_8UC1,
                       const_cast<std::uint8_t*>(frame->pixels.data()));  // NOLINT: read only
    const int down = std::max((full.cols + 319) / 320, (full.rows + 239) / 240);
    cv::Mat small;
    cv::resize(full, small, cv::Size(full.cols / down, full.rows / down), 0, 0, cv::INTER_AREA);
    out.pixels.assign(small.datastart, small.dataend);
    out.width = small.cols;
    out.height = small.rows;
    out.downscale = down;
  }
  localization::Attitude attitude;
  double attitude_sigma = 0.0;  ///< of the attitude used, rad
  if (options_.attitude != nullptr) {
    const auto nearest = options_.attitude->at(
        frame->stamp_ns, std::chrono::nanoseconds(options_.max_attitude_gap).count());
    if (!nearest) {
      out.fix.robot_ns = frame->stamp_ns;
      out.fix.error = "no inclinometer reading within " +
                      std::to_string(options_.max_attitude_gap.count()) +
                      " ms of the frame: not solved (as level it would be off by the tilt)";
      return out;
    }
    attitude = *nearest;
    double sigma_factor = 1.0;
    if (const auto estimate = options_.attitude->estimate(
            frame->stamp_ns, std::chrono::nanoseconds(options_.attitude_window).count(),
            options_.inclinometer_sigma_rad)) {
      attitude = estimate->attitude;
      sigma_factor = estimate->sigma_factor;
    }
    attitude_sigma = options_.inclinometer_sigma_rad * sigma_factor;
    out.attitude = attitude;
  }
  localization::PoseSolverOptions solver;
  solver.camera_z_m = options_.camera_z_m;
  if (options_.circle_markers) {
    circle_detector_->detect(view, circle_detections_);
    const auto result =
        localization::localizeLandmarks(localization::observationsOf(circle_detections_),
                                        options_.landmarks, options_.camera, attitude, solver);
    out.fix = localization::makeFix(circle_detections_, result, frame->stamp_ns);
  } else {
    ir_detector_->detect(view, ir_detections_);
    const auto result = localization::localizeIr(ir_detections_, options_.landmarks,
                                                 options_.camera, attitude, solver);
    out.fix = localization::makeFix(ir_detections_, result, frame->stamp_ns);
  }
  // The attitude's own error moves the fix by the ceiling's height above the camera times it:
  // the solve's covariance (from the pixels alone) grows by that much in x and y.
  if (out.fix.ok && attitude_sigma > 0.0) {
    const double across = ceiling_above_camera_m_ * attitude_sigma;
    out.fix.pose.covariance(0, 0) += across * across;
    out.fix.pose.covariance(1, 1) += across * across;
  }
  return out;
}

ForwardResult CameraWorker::forward(const Request& r) {
  ForwardResult out;
  out.stamp_ns = r.stamp_ns;
  if (r.restart || !last_forward_) {
    odometry_->reset();
    last_forward_.reset();
  }
  std::optional<localization::RgbdFrame> frame;
  {
    const ScopedCpu cpu(options_.cpu, core::CpuSubsystem::ForwardCapture);
    frame = forward_source_->grab(options_.grab_timeout);
  }
  if (!frame) {
    last_forward_.reset();  // a frame lost: the next one starts over
    return out;
  }
  const ScopedCpu cpu(options_.cpu, core::CpuSubsystem::Odometry);
  out.frame = true;
  out.stamp_ns = frame->stamp_ns;
  if (frame->discontinuity) {  // nothing to match across: start over with this frame
    odometry_->reset();
    last_forward_.reset();
  }
  const localization::RgbdImages& images = frame->images;
  const localization::OdometryStep step = odometry_->track(images.grayView(), images.depthView());
  out.inliers = step.inliers;
  if (forward_frames_++ % kRgbdPreviewEvery == 0 && images.width >= 2 && images.height >= 2) {
    RgbdPreview p;
    p.width = images.width / 2;
    p.height = images.height / 2;
    p.metres_per_unit = images.metres_per_unit;
    p.gray.resize(static_cast<std::size_t>(p.width) * p.height);
    p.depth.resize(p.gray.size());
    for (int y = 0; y < p.height; ++y) {
      for (int x = 0; x < p.width; ++x) {
        const auto at = [&](int dx, int dy) {
          return static_cast<std::size_t>(2 * y + dy) * images.width +
                 static_cast<std::size_t>(2 * x + dx);
        };
        const unsigned sum = images.gray[at(0, 0)] + images.gray[at(1, 0)] + images.gray[at(0, 1)] +
                             images.gray[at(1, 1)];
        const std::size_t i = static_cast<std::size_t>(y) * p.width + x;
        p.gray[i] = static_cast<std::uint8_t>((sum + 2) / 4);
        p.depth[i] = images.depth[at(0, 0)];
      }
    }
    out.preview = std::move(p);
  }
  out.frame_index = forward_frames_ - 1;
  if (options_.keep_full_frames && !images.gray.empty() &&
      images.depth.size() == images.gray.size()) {
    // The odometry and the preview have done with the frame: its images move into the result.
    localization::RgbdImages& owned = frame->images;
    out.full_width = images.width;
    out.full_height = images.height;
    out.metres_per_unit = images.metres_per_unit;
    out.full_gray = std::make_shared<const std::vector<std::uint8_t>>(std::move(owned.gray));
    out.full_depth = std::make_shared<const std::vector<std::uint16_t>>(std::move(owned.depth));
  }
  out.restarted = !last_forward_.has_value();
  out.ok = step.ok;
  out.world_from_camera = step.world_from_camera;
  if (step.ok) {
    last_forward_ = step.world_from_camera;
  } else {
    last_forward_.reset();  // the next frame starts over
  }
  return out;
}

}  // namespace apscr::onboard
