#include "apscr/core/sensor_health.hpp"

#include "apscr/core/text.hpp"

#include <algorithm>
#include <cstdio>

namespace apscr::core {

std::string_view sensorStateName(SensorState state) {
  switch (state) {
    case SensorState::Ok: return "ok";
    case SensorState::Invalid: return "invalid";
    case SensorState::Stale: return "stale";
    case SensorState::NoData: return "no data";
  }
  return "unknown";
}

std::size_t SensorHealth::okCount() const {
  return static_cast<std::size_t>(std::count_if(
      sensors.begin(), sensors.end(), [](const auto& s) { return s.state == SensorState::Ok; }));
}

std::string SensorHealth::summary() const {
  std::string bad;
  for (const SensorStatus& s : sensors) {
    if (s.state == SensorState::Ok) continue;
    if (!bad.empty()) bad += ", ";
    // In the station's language (text::translate; English without a translator, as onboard).
    bad += s.name + " " +
           (s.state == SensorState::Invalid  ? text::translate("Sensors", "invalid")
            : s.state == SensorState::Stale  ? text::translate("Sensors", "stale")
            : s.state == SensorState::NoData ? text::translate("Sensors", "no data")
                                             : std::string(sensorStateName(s.state)));
    if (s.state == SensorState::Stale) {
      char age[32];
      std::snprintf(age, sizeof age, " %.1f s", s.age_s);
      bad += age;
    }
  }
  if (bad.empty()) {
    return text::arg(text::translate("Sensors", "all %1 sensors ok"),
                     {std::to_string(sensors.size())});
  }
  return bad;
}

}  // namespace apscr::core
