#include "apscr/presenter/landmark_inspector.hpp"

#include "apscr/core/pose2.hpp"
#include "apscr/core/text.hpp"

#include <cstdio>

namespace apscr::presenter {
namespace {
std::string fixed(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}
}  // namespace

void LandmarkInspector::setLandmarks(const std::vector<LandmarkPlate>& plates) {
  ids_.clear();
  lines_.clear();
  for (const LandmarkPlate& p : plates) {
    ids_.insert(p.id);
    lines_[p.id] =
        text::arg(text::translate(
                      "Map", "Landmark %1 (%2): x %3 m  y %4 m  height %5 m  yaw %6°  plate %7 m"),
                  {std::to_string(p.id), p.family, fixed("%.3f", p.x_m), fixed("%.3f", p.y_m),
                   fixed("%.3f", p.height_m), fixed("%.1f", core::radToDeg(p.yaw_rad)),
                   fixed("%.2f", p.side_m)});
  }
}

std::string LandmarkInspector::describe(int id, const core::LocalizationFix* fix) const {
  const auto it = lines_.find(id);
  std::string text =
      it != lines_.end()
          ? it->second
          : text::arg(text::translate("Map", "Landmark %1: not in the map"), {std::to_string(id)});
  if (fix != nullptr) {
    for (const core::SeenLandmark& l : fix->landmarks) {
      if (l.id == id) {
        text = l.used ? text::arg(text::translate("Map", "%1; in the newest fix"), {text})
                      : text::arg(text::translate("Map", "%1; seen, not used, in the newest fix"),
                                  {text});
      }
    }
  }
  return text;
}

}  // namespace apscr::presenter
