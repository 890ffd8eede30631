#include "apscr/presenter/landmark_inspector.hpp"

#include "apscr/core/pose2.hpp"

#include <cstdio>

namespace apscr::presenter {

void LandmarkInspector::setLandmarks(const std::vector<LandmarkPlate>& plates) {
  ids_.clear();
  lines_.clear();
  for (const LandmarkPlate& p : plates) {
    ids_.insert(p.id);
    char text[192];
    std::snprintf(text, sizeof text,
                  "Landmark %d (%s): x %.3f m  y %.3f m  height %.3f m  yaw %.1f°  plate %.2f m",
                  p.id, p.family.c_str(), p.x_m, p.y_m, p.height_m, core::radToDeg(p.yaw_rad),
                  p.side_m);
    lines_[p.id] = text;
  }
}

std::string LandmarkInspector::describe(int id, const core::LocalizationFix* fix) const {
  const auto it = lines_.find(id);
  std::string text =
      it != lines_.end() ? it->second : "Landmark " + std::to_string(id) + ": not in the map";
  if (fix != nullptr) {
    for (const core::SeenLandmark& l : fix->landmarks) {
      if (l.id == id)
        text += l.used ? "; in the newest fix" : "; seen, not used, in the newest fix";
    }
  }
  return text;
}

}  // namespace apscr::presenter
