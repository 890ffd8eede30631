#pragma once

#include "apscr/core/localization_fix.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/landmark_map.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apscr::localization {

/// Roll and pitch of the robot from the two-axis inclinometer, in the contract's convention
/// (R_WR = Rz(yaw) Ry(pitch) Rx(roll)).
struct Attitude {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

struct PoseSolverOptions {
  double camera_z_m = 0.0;  ///< optical centre above the robot origin when level
  double max_tilt_rad = 5.0 * 3.14159265358979323846 / 180.0;  ///< refuse frames beyond (step (b))
  double pixel_sigma = 0.25;  ///< floor of the centroid noise used for the covariance, pixels
  double max_rms_px = 2.0;    ///< a solution with a larger reprojection RMS is refused
  double max_scale_mismatch = 0.25;  ///< |measured/expected leg - 1| above this: not this landmark
  int max_iterations = 15;
};

/// A mark seen in the image and the map point it is.
struct Correspondence {
  Eigen::Vector3d world;
  Eigen::Vector2d normalized;  ///< undistorted image ray (X/Z, Y/Z) in the camera frame
};

/// What became of one landmark seen in the frame.
struct LandmarkReport {
  LandmarkFamily family = LandmarkFamily::Ir3x3;
  int id = 0;
  bool in_map = false;
  bool used = false;
  std::string note;  ///< why it was not used, when it was not
  /// Its ID is one flip from another mapped ID, and that bit was read weakly: the ID is not
  /// certain (apscr localize reports it under "rejected").
  bool id_uncertain = false;
  std::vector<Eigen::Vector2d> marks_px;  ///< its position marks, image pixels
};

struct LocalizationResult {
  bool ok = false;
  std::string error;               ///< why there is no pose, when ok is false
  core::Pose2WithCovariance pose;  ///< least squares over every mark of every used landmark
  core::Pose2 centroid_azimuth;    ///< the source's method, on the first used landmark
  double rms_px = 0.0;
  int marks_used = 0;
  std::vector<LandmarkReport> landmarks;
};

/// The robot pose (x, y, yaw) that best explains the correspondences through the camera
/// model, given the attitude and the camera height; Gauss-Newton from `initial`. The
/// covariance is of (x, y, yaw). nullopt when the problem is degenerate.
struct LeastSquaresPose {
  core::Pose2 pose;
  Eigen::Matrix3d covariance;
  double rms_px;
};
[[nodiscard]] std::optional<LeastSquaresPose> solvePoseLeastSquares(
    const std::vector<Correspondence>& points, const CameraModel& camera, const Attitude& attitude,
    const core::Pose2& initial, const PoseSolverOptions& options);

/// The source's method: the centre of gravity of the three position marks and the azimuth of
/// (B->A + B->C), corrected for the attitude. `marks` are B, C, A.
[[nodiscard]] core::Pose2 centroidAzimuthPose(const std::array<Correspondence, 3>& marks,
                                              const Attitude& attitude, double camera_z_m);

/// One landmark as a detector saw it, in a family-neutral form for the solver.
struct LandmarkObservation {
  LandmarkFamily family = LandmarkFamily::Ir3x3;
  int id = 0;
  struct Point {
    double u = 0.0;  ///< plate coordinates (MapLandmark::platePoint)
    double v = 0.0;
    Eigen::Vector2d normalized;
  };
  std::vector<Point> points;    ///< the first three are plate (0,0), (4,0), (0,4)
  double leg_normalized = 0.0;  ///< image length of 4 plate units, normalised (size check)
  std::vector<Eigen::Vector2d> marks_px;  ///< reported: B, C, A or the three corner discs
  std::uint32_t weak_bits = 0;            ///< ID bits read weakly (the detector's weak_bits)
};
[[nodiscard]] std::vector<LandmarkObservation> observationsOf(const IrDetectorResult& detections);
[[nodiscard]] std::vector<LandmarkObservation> observationsOf(
    const CircleDetectorResult& detections);

/// Localization from every landmark seen, of any family, solved jointly: map look-up, checks,
/// the source's start and the least-squares pose.
[[nodiscard]] LocalizationResult localizeLandmarks(const std::vector<LandmarkObservation>& seen,
                                                   const LandmarkMap& map,
                                                   const CameraModel& camera,
                                                   const Attitude& attitude,
                                                   const PoseSolverOptions& options);

/// The source's pixel-size method for circle4x4 (001_ebc308bbc40e22a7.txt Eqs. 1-3): metres per
/// pixel from the marker's side in the image, the image centre's offset from the marker's
/// centre scaled by it, rotated by the marker's orientation. No distortion or tilt model.
[[nodiscard]] core::Pose2 pixelSizePose(const CircleDetection& marker, const MapLandmark& landmark,
                                        const CameraModel& camera);

/// The full ir3x3 localization of one frame's detections: map look-up, checks, both solvers.
[[nodiscard]] LocalizationResult localizeIr(const IrDetectorResult& detections,
                                            const LandmarkMap& map, const CameraModel& camera,
                                            const Attitude& attitude,
                                            const PoseSolverOptions& options);

/// The summary of one frame that the link carries (the first kMaxLandmarks landmarks).
[[nodiscard]] core::LocalizationFix makeFix(const IrDetectorResult& detections,
                                            const LocalizationResult& result,
                                            std::int64_t robot_ns);
[[nodiscard]] core::LocalizationFix makeFix(const CircleDetectorResult& detections,
                                            const LocalizationResult& result,
                                            std::int64_t robot_ns);

}  // namespace apscr::localization
