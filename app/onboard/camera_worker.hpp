#pragma once

#include "apscr/core/localization_fix.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/rgbd_odometry.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"
#include "apscr/sim/rgbd_renderer.hpp"

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace apscr::app {

/// What the ceiling camera made of one frame: the fix (stamped at the capture) and the frame
/// downscaled for the station.
struct CeilingResult {
  core::LocalizationFix fix;
  std::vector<std::uint8_t> pixels;
  int width = 0;
  int height = 0;
  int downscale = 1;
};

/// What the forward camera's odometry made of one frame.
/// A forward frame at half size for the station's RGB-D preview (apscr_rgbd_preview).
struct RgbdPreview {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> gray;    ///< the mean of each 2 x 2 block
  std::vector<std::uint16_t> depth;  ///< the block's top-left sample (0: no depth), never a mix
  double metres_per_unit = 0.0;
};

struct ForwardResult {
  std::int64_t stamp_ns = 0;
  bool ok = false;
  bool restarted = false;  ///< the odometry started over with this frame (no motion measured)
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  int inliers = 0;
  std::optional<RgbdPreview> preview;  ///< on every kRgbdPreviewEvery-th frame
};

/// One forward frame in this many goes out as a preview (10 Hz frames: 2 Hz previews).
inline constexpr int kRgbdPreviewEvery = 5;

struct CameraWorkerOptions {
  bool circle_markers = false;
  double camera_z_m = 1.2;
  localization::CameraModel true_camera;  ///< the simulated lens
  localization::CameraModel camera;       ///< the robot's camera file
  localization::LandmarkMap landmarks;    ///< the robot's map, for the pose solver
  /// What the simulated ceiling really has, when it differs from the map (landmarks missing,
  /// dirty, or moved); nullopt: the map.
  std::optional<localization::LandmarkMap> rendered_landmarks;
  bool forward_camera = true;
};

/// The cameras' work off the control loop's thread: rendering the simulated frames, the
/// landmark detector and pose solver, the forward camera's odometry. The loop posts a request
/// and carries on; results come back stamped with their capture time (the filter applies them
/// there). While a request of a kind is in work, a newer one of that kind replaces a waiting
/// one: the camera rate falls under load, the control loop never waits.
class CameraWorker {
 public:
  explicit CameraWorker(const CameraWorkerOptions& options);
  ~CameraWorker();
  CameraWorker(const CameraWorker&) = delete;
  CameraWorker& operator=(const CameraWorker&) = delete;

  /// Asks for a ceiling frame at the true pose (loop thread).
  void requestCeiling(const core::Pose2& true_pose, std::int64_t stamp_ns, std::uint64_t seed);
  /// Asks for a forward frame at the true pose; `restart` makes the odometry start over (the
  /// robot moved too far since the last frame for matching).
  void requestForward(const core::Pose2& true_pose, std::int64_t stamp_ns, bool restart);
  /// Results finished since the last call, in order (loop thread).
  [[nodiscard]] std::vector<CeilingResult> takeCeiling();
  [[nodiscard]] std::vector<ForwardResult> takeForward();
  /// Uses another camera file from the next frame on (any thread).
  void setCamera(const localization::CameraModel& camera);
  /// Blocks until every request posted so far is done (tests, shutdown).
  void drain();
  [[nodiscard]] const sim::RgbdMount& forwardMount() const { return mount_; }

 private:
  struct Request {
    core::Pose2 pose;
    std::int64_t stamp_ns = 0;
    std::uint64_t seed = 0;
    bool restart = false;
  };
  void run();
  CeilingResult ceiling(const Request& r);
  ForwardResult forward(const Request& r);

  CameraWorkerOptions options_;
  sim::RgbdMount mount_;
  sim::IrCameraRenderer ir_camera_;
  // The worker thread's own: rebuilt when the camera file changes.
  std::unique_ptr<localization::IrLandmarkDetector> ir_detector_;
  std::unique_ptr<localization::CircleMarkerDetector> circle_detector_;
  localization::IrDetectorResult ir_detections_;
  localization::CircleDetectorResult circle_detections_;
  std::unique_ptr<sim::RgbdRenderer> forward_renderer_;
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
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace apscr::app
