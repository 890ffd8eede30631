#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace apscr::localization {

/// Thrown when a map file is refused; what() names the file and the entry.
class MapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class LandmarkFamily { Ir3x3, Circle4x4 };
[[nodiscard]] std::string_view familyName(LandmarkFamily family);
[[nodiscard]] std::optional<LandmarkFamily> parseFamily(std::string_view name);

/// One landmark of the map (shared/spec/localization-contract.md), in the world frame.
struct MapLandmark {
  int id = 0;
  LandmarkFamily family = LandmarkFamily::Ir3x3;
  Eigen::Vector3d centre_w = Eigen::Vector3d::Zero();  ///< ir3x3: lattice (2, 2); metres
  double yaw_rad = 0.0;
  double size_m = 0.0;  ///< ir3x3: lattice pitch; circle4x4: square side

  /// ir3x3 lattice point (i, j), i, j in 0..4, in the world frame.
  [[nodiscard]] Eigen::Vector3d ir3x3Point(int i, int j) const;
  /// The length of one plate unit: ir3x3 the lattice pitch, circle4x4 a cell (side / 4).
  [[nodiscard]] double plateUnit() const {
    return family == LandmarkFamily::Ir3x3 ? size_m : size_m / 4.0;
  }
  /// A point of the plate in plate units from its corner (0, 0) (ir3x3: lattice point B;
  /// circle4x4: the square's corner next to cell (0, 0)); (2, 2) is the centre.
  [[nodiscard]] Eigen::Vector3d platePoint(double u, double v) const;
};

class LandmarkMap {
 public:
  LandmarkMap() = default;
  /// Throws MapFileError on a duplicate (id, family) pair.
  explicit LandmarkMap(std::vector<MapLandmark> landmarks);

  [[nodiscard]] const MapLandmark* find(LandmarkFamily family, int id) const;
  [[nodiscard]] const std::vector<MapLandmark>& landmarks() const { return landmarks_; }

 private:
  std::vector<MapLandmark> landmarks_;
};

/// Reads the map YAML of the contract (yaml-cpp). Throws MapFileError naming the file and the
/// entry for a missing field, a wrong type, a non-finite number, an out-of-range id or a
/// duplicate (id, family).
[[nodiscard]] LandmarkMap readLandmarkMap(const std::filesystem::path& path);
[[nodiscard]] LandmarkMap parseLandmarkMap(const std::string& text, const std::string& origin);
/// Writes a map in the same form.
void writeLandmarkMap(const std::filesystem::path& path, const LandmarkMap& map);

}  // namespace apscr::localization
