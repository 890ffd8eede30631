#pragma once

#include "apscr/core/status.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/gray_image.hpp"

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace apscr::localization {

/// The calibration targets `apscr calibrate --target` takes.
enum class TargetKind {
  Chessboard,         ///< COLSxROWS inner corners, SPACING the square size
  SymmetricCircles,   ///< COLSxROWS dark circles on a square grid of pitch SPACING
  AsymmetricCircles,  ///< OpenCV's asymmetric grid: COLS per row, rows offset by half a pitch
  IrDots,             ///< the source's infrared dot plate: bright retro-reflective dots
};

/// A target description: "chessboard:9x6:0.025" (9 x 6 inner corners, 25 mm squares),
/// "circles:4x11:0.02", "acircles:4x11:0.02", "irdots:7x5:0.03"; sizes in metres.
struct TargetSpec {
  TargetKind kind = TargetKind::Chessboard;
  int cols = 0;
  int rows = 0;
  double spacing_m = 0.0;
  [[nodiscard]] std::string text() const;
};
/// Parses a target description; InvalidArgument saying what is expected.
[[nodiscard]] core::Expected<TargetSpec> parseTargetSpec(std::string_view text);

/// The target's points in its own frame (z = 0), in the order the detector returns them.
[[nodiscard]] std::vector<Eigen::Vector3d> targetPoints(const TargetSpec& spec);

/// The target found in one image: its points in pixels, in targetPoints() order.
struct TargetDetection {
  bool found = false;
  std::vector<Eigen::Vector2d> points_px;
  std::string why_not;  ///< when not found
};

/// Finds the target in an 8-bit grayscale image (OpenCV's chessboard and circle-grid finders,
/// with sub-pixel corners; the IR dot plate by blob labelling and a Jarvis-march hull).
[[nodiscard]] TargetDetection detectTarget(const GrayImageView& image, const TargetSpec& spec);

/// IR dot plate, step by step (exposed for tests): bright blob centres, then their grid order.
[[nodiscard]] std::vector<Eigen::Vector2d> brightBlobCentres(const GrayImageView& image,
                                                             int max_blobs = 400);
/// Indices of the convex hull of `points`, counter-clockwise in image coordinates (y down),
/// by Jarvis' march (gift wrapping), collinear points on the hull left out.
[[nodiscard]] std::vector<std::size_t> jarvisHull(const std::vector<Eigen::Vector2d>& points);
/// Puts blob centres in grid order (row by row from the hull corner nearest the image origin);
/// nullopt when they do not form a cols x rows grid.
[[nodiscard]] std::optional<std::vector<Eigen::Vector2d>> orderDotGrid(
    const std::vector<Eigen::Vector2d>& centres, int cols, int rows, std::string* why = nullptr);

/// One image offered to the calibration.
struct CalibrationView {
  std::string name;  ///< file name, for the report
  TargetDetection detection;
};

/// What `calibrate` may change: OpenCV's flags by name.
struct CalibrationOptions {
  bool fix_aspect_ratio = false;         ///< CALIB_FIX_ASPECT_RATIO (fx / fy kept as guessed, 1)
  bool zero_tangent_distortion = false;  ///< CALIB_ZERO_TANGENT_DIST
  bool fix_principal_point = false;      ///< CALIB_FIX_PRINCIPAL_POINT
  /// A view whose RMS error exceeds both this factor times the median and the floor below is
  /// dropped and the calibration rerun.
  double outlier_factor = 3.0;
  double outlier_floor_px = 0.5;
  int min_views = 3;
  [[nodiscard]] int cvFlags() const;
};

/// Why a view was left out.
struct RejectedView {
  std::string name;
  std::string reason;
};

/// The result of a calibration, with everything the report and the camera file need.
struct CalibrationResult {
  CameraModel camera;
  double rms_px = 0.0;            ///< over every point of every used view
  std::vector<std::string> used;  ///< view names, in order
  std::vector<double> per_view_rms_px;
  std::vector<std::array<double, 6>> extrinsics;  ///< per used view: rvec, tvec
  std::vector<double> tilt_deg;                   ///< per used view: board normal to optical axis
  std::array<double, 9> std_dev{};                ///< fx, fy, cx, cy, k1, k2, p1, p2, k3
  std::vector<RejectedView> rejected;
  std::vector<std::string> warnings;  ///< coverage and tilt range
  double coverage = 0.0;              ///< fraction of the image's 8 x 6 cells with a target point
  int flags = 0;
  TargetSpec target;
};

/// Zhang's calibration through cv::calibrateCamera, with the views that have no target left
/// out (with the reason), outliers dropped and the calibration rerun, and the coverage of the
/// image and the tilt range checked. Refused (with the reason) when too few views remain.
[[nodiscard]] core::Expected<CalibrationResult> calibrate(const std::vector<CalibrationView>& views,
                                                          const TargetSpec& target, int width_px,
                                                          int height_px,
                                                          const CalibrationOptions& options = {});

/// Writes the camera file of the localization contract with the calibration's record, as
/// OpenCV's calibration sample writes it (nframes, image size, board, flags, camera_matrix,
/// distortion_coefficients, avg_reprojection_error, per_view_reprojection_errors,
/// extrinsic_parameters).
void writeCalibrationFile(const std::filesystem::path& path, const CalibrationResult& result);

}  // namespace apscr::localization
