#pragma once

#include "apscr/core/localization_fix.hpp"

#include <map>
#include <set>
#include <string>
#include <vector>

namespace apscr::presenter {

/// A landmark plate of the map, as the station shows it.
struct LandmarkPlate {
  int id = 0;
  std::string family;  ///< "ir3x3", "circle4x4"
  double x_m = 0.0, y_m = 0.0, height_m = 0.0;
  double yaw_rad = 0.0;
  double side_m = 0.0;  ///< the plate's side
};

/// What the map's landmark inspector says of a landmark the operator points at: where the map
/// has it, and what the fix on the panels (live, or the reviewed one) made of it. Qt-free.
class LandmarkInspector {
 public:
  void setLandmarks(const std::vector<LandmarkPlate>& plates);
  /// The map's IDs (the camera panel colours a seen landmark by whether it is one).
  [[nodiscard]] const std::set<int>& ids() const { return ids_; }
  /// "Landmark 7 (ir3x3): x 1.000 m  y 2.000 m  height 4.100 m  yaw 90.0°  plate 0.25 m; in the
  /// newest fix"; an ID not in the map is named as such. `fix` may be null.
  [[nodiscard]] std::string describe(int id, const core::LocalizationFix* fix) const;

 private:
  std::set<int> ids_;
  std::map<int, std::string> lines_;
};

}  // namespace apscr::presenter
