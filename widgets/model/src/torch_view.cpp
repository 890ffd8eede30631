#include "apscr/widgets/model/torch_view.hpp"

#include "apscr/core/pose2.hpp"

#include <cmath>
#include <cstdio>

namespace apscr::widgets::model {
namespace {

// Whose the insertion row's pressures and flow are: the source's Table 1 (1-100 mm), or a row
// we extrapolated. The tip, preheat and speed columns are ours in every row.
std::string insertionSource(const TorchTarget& t) {
  return t.from_source ? "Table 1" : "our extrapolated row";
}

std::string fmt(const char* format, double a, double b = 0.0) {
  char s[96];
  std::snprintf(s, sizeof s, format, a, b);
  return s;
}

/// A sensor's reading, or "invalid" when it is not a number (the robot could not read it).
std::string reading(const char* format, double v) {
  return std::isfinite(v) ? fmt(format, v) : std::string("invalid (no reading)");
}

const core::SensorStatus* find(const core::SensorHealth* sensors, const char* name) {
  if (sensors == nullptr) return nullptr;
  for (const core::SensorStatus& s : sensors->sensors) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool latched(const core::RobotStatus& st, core::FaultCause cause) {
  for (const core::FaultReport& f : st.faults) {
    if (f.cause == cause) return true;
  }
  return false;
}

// A pressure against what is asked: off by more than 10 % warns, by more than 25 % alarms,
// but only while the line is open (a shut line reads what is left in the hose).
TorchLevel pressureLevel(double value, double asked, bool open) {
  if (!std::isfinite(value)) return TorchLevel::Alarm;  // the gauge cannot be read
  if (!open || asked <= 0.0) return TorchLevel::Normal;
  const double off = std::abs(value - asked) / asked;
  return off > 0.25 ? TorchLevel::Alarm : off > 0.10 ? TorchLevel::Warn : TorchLevel::Normal;
}

}  // namespace

std::vector<TorchRow> torchRows(const core::RobotStatus& st, const core::SensorHealth* sensors,
                                const std::optional<TorchTarget>& target) {
  std::vector<TorchRow> rows;
  const bool gas = st.master_shutoff && (st.lpg_valve || st.preheat_oxygen_valve);
  // Flame: the detector against what the controller believes and what the gas says.
  {
    TorchRow r{"Flame", st.flame ? "lit" : "out", gas ? "lit (gas flows)" : "out (no gas)"};
    if (st.torch_lit && !st.flame) {
      r.level = TorchLevel::Alarm;
      r.value = "OUT (the torch should be lit)";
    } else if (gas && !st.flame) {
      r.level = TorchLevel::Warn;
      r.value = "out, gas flowing (igniting?)";
    } else if (latched(st, core::FaultCause::FlameLost)) {
      r.level = TorchLevel::Alarm;
      r.value += " (flame loss latched)";
    }
    rows.push_back(std::move(r));
  }
  {
    const core::SensorStatus* out = find(sensors, "igniter_arm_out");
    const core::SensorStatus* home = find(sensors, "igniter_arm_home");
    TorchRow r{"Ignition", "-", "at the tip to light; home once lit"};
    if (out != nullptr && home != nullptr) {
      r.value = out->value > 0.5    ? "igniter at the tip"
                : home->value > 0.5 ? "igniter home"
                                    : "igniter moving";
      if (st.flame && out->value > 0.5) r.level = TorchLevel::Warn;  // left in the flame
    }
    if (latched(st, core::FaultCause::IgnitionFailed)) {
      r.value += " (ignition failed, latched)";
      r.level = TorchLevel::Alarm;
    }
    rows.push_back(std::move(r));
  }
  {
    const core::SensorStatus* b = find(sensors, "backfire");
    TorchRow r{"Backfire", b == nullptr ? "-" : b->value > 0.5 ? "BACKFIRE" : "none", "none"};
    if ((b != nullptr && b->value > 0.5) || latched(st, core::FaultCause::Backfire)) {
      r.level = TorchLevel::Alarm;
      if (latched(st, core::FaultCause::Backfire)) r.value += " (latched: gas shut)";
    }
    rows.push_back(std::move(r));
  }
  const auto valve = [&](const char* name, bool open) {
    rows.push_back({name, open ? "open" : "shut", "-", TorchLevel::Normal});
  };
  valve("Master shut-off", st.master_shutoff);
  valve("LPG valve", st.lpg_valve);
  valve("Preheat oxygen valve", st.preheat_oxygen_valve);
  valve("Cutting oxygen valve", st.cutting_oxygen_valve);
  const bool oxygen_open =
      st.master_shutoff && (st.preheat_oxygen_valve || st.cutting_oxygen_valve);
  {
    TorchRow r{"Oxygen pressure", reading("%.2f bar", st.oxygen_bar),
               fmt("set %.2f bar", st.oxygen_setpoint_bar)};
    if (target) {
      r.target +=
          std::string(" (") + insertionSource(*target) + fmt(" %.2f bar)", target->oxygen_bar);
    }
    r.level = pressureLevel(st.oxygen_bar, st.oxygen_setpoint_bar, oxygen_open);
    rows.push_back(std::move(r));
  }
  {
    TorchRow r{"LPG pressure", reading("%.2f bar", st.lpg_bar),
               fmt("set %.2f bar", st.lpg_setpoint_bar)};
    const bool lpg_open = st.master_shutoff && st.lpg_valve;
    r.level = pressureLevel(st.lpg_bar, st.lpg_setpoint_bar, lpg_open);
    if (target) {
      r.target += std::string(" (") + insertionSource(*target) +
                  fmt(" %.2f-%.2f bar)", target->lpg_min_bar, target->lpg_max_bar);
      if (lpg_open &&
          (st.lpg_bar < 0.9 * target->lpg_min_bar || st.lpg_bar > 1.1 * target->lpg_max_bar))
        r.level = TorchLevel::Alarm;
    }
    rows.push_back(std::move(r));
  }
  rows.push_back(
      {"Oxygen flow", "not measured (no flow meter on the robot)",
       target ? insertionSource(*target) + fmt(" %.0f l/h", target->oxygen_flow_l_per_h) : "-",
       TorchLevel::Normal});
  {
    const core::SensorStatus* tip = find(sensors, "torch_tip_angle_rad");
    TorchRow r{"Torch tip", tip == nullptr ? "-" : fmt("at %.0f°", core::radToDeg(tip->value)),
               target ? fmt("tip %.0f (our column: Table 1 has no tip)", target->tip) : "-"};
    rows.push_back(std::move(r));
  }
  {
    const bool preheating = st.behavior == core::BehaviorId::Preheating4Cutting;
    TorchRow r{"Preheat timer", preheating ? fmt("%.1f s", st.behavior_elapsed_s) : "-",
               target ? fmt("our table %.0f s", target->preheat_s) : "-"};
    if (preheating && target && st.behavior_elapsed_s >= target->preheat_s) {
      r.value += " (the table's time is reached)";
    }
    rows.push_back(std::move(r));
  }
  {
    TorchRow r{"Cutting speed", "-",
               target ? fmt("our table %.0f mm/min", target->cut_speed_mm_per_min) : "-"};
    rows.push_back(std::move(r));
  }
  return rows;
}

TorchLevel worstLevel(const std::vector<TorchRow>& rows) {
  TorchLevel worst = TorchLevel::Normal;
  for (const TorchRow& r : rows) {
    if (static_cast<int>(r.level) > static_cast<int>(worst)) worst = r.level;
  }
  return worst;
}

}  // namespace apscr::widgets::model
