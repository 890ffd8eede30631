#pragma once

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace apscr::localization {

/// Thrown when a camera file cannot be read or is refused; what() names the file and the key.
class CameraFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// OpenCV's pinhole camera with its 5-coefficient distortion (k1, k2, p1, p2, k3), in pixels
/// with OpenCV's convention (the centre of pixel (0, 0) is (0, 0)).
struct CameraModel {
  int width_px = 0;
  int height_px = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  std::array<double, 5> distortion{};  ///< k1, k2, p1, p2, k3
  /// The fixed roll and pitch of the camera against the inclinometer's level, radians: the
  /// pose solver adds them to every inclinometer reading (`apscr align-inclinometer` measures
  /// them; in the file as inclinometer_offset_roll_deg / _pitch_deg, 0 when absent).
  double inclinometer_offset_roll_rad = 0.0;
  double inclinometer_offset_pitch_rad = 0.0;

  /// Image position of a point given in the camera frame (Z forward, metres); nullopt
  /// behind the camera.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
  /// The distortion-free normalised coordinates (X/Z, Y/Z) of a pixel position.
  [[nodiscard]] Eigen::Vector2d undistortToNormalized(const Eigen::Vector2d& pixel) const;
  /// Checks the values are usable: positive size and focal lengths, finite numbers.
  /// Returns an empty string when valid, otherwise what is wrong.
  [[nodiscard]] std::string validate() const;
};

/// Reads the camera file of shared/spec/localization-contract.md (OpenCV FileStorage YAML).
/// Throws CameraFileError naming the file and key for a missing, mistyped or non-finite value.
[[nodiscard]] CameraModel readCameraFile(const std::filesystem::path& path);
/// Reads the same form from a string held in memory (for tests and fuzzing); `origin` names it
/// in error messages.
[[nodiscard]] CameraModel parseCameraYaml(const std::string& text, const std::string& origin);
/// Writes the camera file as cv::FileStorage does.
void writeCameraFile(const std::filesystem::path& path, const CameraModel& camera);

}  // namespace apscr::localization
