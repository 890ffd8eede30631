#pragma once

#include "apscr/core/localization_fix.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/camera_source.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/pose_solver.hpp"
#include "apscr/localization/rgbd_odometry.hpp"
#include "apscr/onboard/attitude_history.hpp"
#include "apscr/onboard/cpu_budget.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace apscr::onboard {

/// What the ceiling camera made of one frame: the fix (stamped at the capture) and the frame
/// downscaled for the station.
struct CeilingResult {
  core::LocalizationFix fix;
  std::vector<std::uint8_t> pixels;
  int width = 0;
  int height = 0;
  int downscale = 1;
  bool frame = false;  ///< a frame came (false: the camera gave none, fix.error says why)
  std::uint64_t frame_index = 0;  ///< frames the camera delivered before this one
  /// The inclinometer's reading the frame was solved with (none: solved as level).
  std::optional<localization::Attitude> attitude;
  /// The frame at full resolution (CameraWorkerOptions::keep_full_frames), for the robot's
  /// own recording; moved out of the camera's frame, never copied.
  std::shared_ptr<const std::vector<std::uint8_t>> full;
  int full_width = 0;
  int full_height = 0;
};

/// A forward frame at half size for the station's RGB-D preview (apscr_rgbd_preview).
struct RgbdPreview {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> gray;    ///< the mean of each 2 x 2 block
  std::vector<std::uint16_t> depth;  ///< the block's top-left sample (0: no depth), never a mix
  double metres_per_unit = 0.0;
};

/// What the forward camera's odometry made of one frame.
struct ForwardResult {
  std::int64_t stamp_ns = 0;
  bool ok = false;
  bool restarted = false;  ///< the odometry started over with this frame (no motion measured)
  bool frame = false;      ///< a frame came (false: the camera gave none)
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  int inliers = 0;
  std::optional<RgbdPreview> preview;  ///< on every kRgbdPreviewEvery-th frame
  std::uint64_t frame_index = 0;       ///< frames the camera delivered before this one
  /// The frame at full size (CameraWorkerOptions::keep_full_frames), moved, never copied.
  std::shared_ptr<const std::vector<std::uint8_t>> full_gray;
  std::shared_ptr<const std::vector<std::uint16_t>> full_depth;
  int full_width = 0;
  int full_height = 0;
  double metres_per_unit = 0.0;
};

/// One forward frame in this many goes out as a preview (10 Hz frames: 2 Hz previews).
inline constexpr int kRgbdPreviewEvery = 5;

struct CameraWorkerOptions {
  bool circle_markers = false;  ///< the ceiling has circle4x4 markers, else ir3x3 landmarks
  double camera_z_m = 1.2;
  localization::CameraModel camera;     ///< the robot's camera file
  localization::LandmarkMap landmarks;  ///< the robot's map, for the pose solver
  /// How long the worker waits for a triggered frame before it counts the frame as lost.
  std::chrono::milliseconds grab_timeout{250};
  /// The inclinometer's readings: each frame is solved with the one nearest its capture (the
  /// camera file's mount offset added by the solver). Null: the camera is taken as level (a
  /// bench without an inclinometer).
  const AttitudeHistory* attitude = nullptr;
  /// A frame with no inclinometer reading this close is not solved (level it would be off by
  /// the camera's height times the tilt).
  std::chrono::milliseconds max_attitude_gap{100};
  /// The readings within this of a frame give its solve's attitude (a line fitted through them,
  /// read at the frame's capture, the window shrunk where a line does not explain them:
  /// AttitudeHistory::estimate).
  std::chrono::milliseconds attitude_window{300};
  /// The inclinometer's noise per reading (the robot's belief): the estimate's error, times the
  /// ceiling's height above the camera, is added to each fix's covariance.
  double inclinometer_sigma_rad = 0.0005;
  /// Every result carries its frame at full resolution (the robot records some of them).
  bool keep_full_frames = false;
  /// Called on the worker's thread with each ceiling fix the moment it is made, before the
  /// result waits for the control loop (the robot publishes it then: the loop's period would
  /// add up to 20 ms to every fix the station sees). Must be quick and thread-safe.
  std::function<void(const core::LocalizationFix&)> on_fix;
  /// Where the worker's threads add the CPU of capture, detection and solve, and odometry
  /// (null: not measured). Must outlive the worker.
  CpuBudget* cpu = nullptr;
};

/// The cameras' work off the control loop's thread: taking the frames from the camera sources,
/// the landmark detector and pose solver, the forward camera's odometry. The loop asks for a
/// frame and carries on; results come back stamped with their capture time (the filter applies
/// them there). While a frame of a kind is in work, a newer request of that kind replaces a
/// waiting one: the camera rate falls under load, the control loop never waits.
class CameraWorker {
 public:
  /// Either source may be null (no such camera on this robot).
  CameraWorker(const CameraWorkerOptions& options, localization::CeilingCameraSource* ceiling,
               localization::RgbdCameraSource* forward);
  ~CameraWorker();
  CameraWorker(const CameraWorker&) = delete;
  CameraWorker& operator=(const CameraWorker&) = delete;

  /// Asks the ceiling camera for a frame exposed now (loop thread).
  void requestCeiling(std::int64_t stamp_ns);
  /// Asks the forward camera for a frame exposed now; `restart` makes the odometry start over
  /// (the robot moved too far since the last frame for matching).
  void requestForward(std::int64_t stamp_ns, bool restart);
  /// Results finished since the last call, in order (loop thread).
  [[nodiscard]] std::vector<CeilingResult> takeCeiling();
  [[nodiscard]] std::vector<ForwardResult> takeForward();
  /// Uses another camera file from the next frame on (any thread).
  void setCamera(const localization::CameraModel& camera);
  /// Blocks until every request posted so far is done (tests, shutdown).
  void drain();
  [[nodiscard]] bool hasCeiling() const { return ceiling_source_ != nullptr; }
  [[nodiscard]] bool hasForward() const { return forward_source_ != nullptr; }

 private:
  struct Request {
    std::int64_t stamp_ns = 0;
    bool restart = false;
  };
  void run();
  /// A free-running ceiling camera: every frame it delivers, on its own thread.
  void runFreeCeiling();
  CeilingResult ceiling(const Request& r);
  /// Solves the frame, then moves its pixels into the result when they are kept.
  CeilingResult processCeiling(localization::CameraFrame&& frame);
  CeilingResult solveCeiling(const localization::CameraFrame& frame);
  void useCamera(const localization::CameraModel& camera);
  ForwardResult forward(const Request& r);

  CameraWorkerOptions options_;
  localization::CeilingCameraSource* ceiling_source_;
  localization::RgbdCameraSource* forward_source_;
  const bool free_running_;
  double ceiling_above_camera_m_ = 0.0;  ///< the highest landmark above the camera
  std::uint64_t ceiling_frames_ = 0;     ///< the one thread that takes ceiling frames only
  // The worker thread's own: rebuilt when the camera file changes.
  std::unique_ptr<localization::IrLandmarkDetector> ir_detector_;
  std::unique_ptr<localization::CircleMarkerDetector> circle_detector_;
  localization::IrDetectorResult ir_detections_;
  localization::CircleDetectorResult circle_detections_;
  std::unique_ptr<localization::RgbdOdometry> odometry_;
  std::optional<Eigen::Isometry3d> last_forward_;
  std::uint64_t forward_frames_ = 0;  ///< worker thread only

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::optional<Request> ceiling_request_;
  std::optional<Request> forward_request_;
  std::optional<localization::CameraModel> new_camera_;
  std::vector<CeilingResult> ceiling_done_;
  std::vector<ForwardResult> forward_done_;
  bool busy_ = false;
  bool stop_ = false;
  std::atomic<std::int64_t> latest_trigger_ns_{0};
  std::thread thread_;          // last: started once everything above exists
  std::thread ceiling_thread_;  ///< a free-running ceiling camera's
};

}  // namespace apscr::onboard
