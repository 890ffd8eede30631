#include "apscr/widgets/model/torch_view.hpp"

#include "apscr/core/pose2.hpp"
#include "apscr/core/text.hpp"

#include <cmath>
#include <cstdio>

namespace apscr::widgets::model {
namespace {

// Whose the insertion row's pressures and flow are: the source's Table 1 (1-100 mm), or a row
// we extrapolated. The tip, preheat and speed columns are ours in every row.
std::string insertionSource(const TorchTarget& t) {
  return t.from_source ? text::translate("Torch", "Table 1")
                       : text::translate("Torch", "our extrapolated row");
}

std::string fmt(const char* format, double a, double b = 0.0) {
  char s[96];
  std::snprintf(s, sizeof s, format, a, b);
  return s;
}

/// A sensor's reading, or "invalid" when it is not a number (the robot could not read it).
std::string reading(const char* format, double v) {
  return std::isfinite(v) ? fmt(format, v) : text::translate("Torch", "invalid (no reading)");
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
    TorchRow r{text::translate("Torch", "Flame"),
               st.flame ? text::translate("Torch", "lit") : text::translate("Torch", "out"),
               gas ? text::translate("Torch", "lit (gas flows)")
                   : text::translate("Torch", "out (no gas)")};
    if (st.torch_lit && !st.flame) {
      r.level = TorchLevel::Alarm;
      r.value = text::translate("Torch", "OUT (the torch should be lit)");
    } else if (gas && !st.flame) {
      r.level = TorchLevel::Warn;
      r.value = text::translate("Torch", "out, gas flowing (igniting?)");
    } else if (latched(st, core::FaultCause::FlameLost)) {
      r.level = TorchLevel::Alarm;
      r.value = text::arg(text::translate("Torch", "%1 (flame loss latched)"), {r.value});
    }
    rows.push_back(std::move(r));
  }
  {
    const core::SensorStatus* out = find(sensors, "igniter_arm_out");
    const core::SensorStatus* home = find(sensors, "igniter_arm_home");
    TorchRow r{text::translate("Torch", "Ignition"), "-",
               text::translate("Torch", "at the tip to light; home once lit")};
    if (out != nullptr && home != nullptr) {
      r.value = out->value > 0.5    ? text::translate("Torch", "igniter at the tip")
                : home->value > 0.5 ? text::translate("Torch", "igniter home")
                                    : text::translate("Torch", "igniter moving");
      if (st.flame && out->value > 0.5) r.level = TorchLevel::Warn;  // left in the flame
    }
    if (latched(st, core::FaultCause::IgnitionFailed)) {
      r.value = text::arg(text::translate("Torch", "%1 (ignition failed, latched)"), {r.value});
      r.level = TorchLevel::Alarm;
    }
    rows.push_back(std::move(r));
  }
  {
    const core::SensorStatus* b = find(sensors, "backfire");
    TorchRow r{text::translate("Torch", "Backfire"),
               b == nullptr     ? std::string("-")
               : b->value > 0.5 ? text::translate("Torch", "BACKFIRE")
                                : text::translate("Torch", "none"),
               text::translate("Torch", "none")};
    if ((b != nullptr && b->value > 0.5) || latched(st, core::FaultCause::Backfire)) {
      r.level = TorchLevel::Alarm;
      if (latched(st, core::FaultCause::Backfire))
        r.value = text::arg(text::translate("Torch", "%1 (latched: gas shut)"), {r.value});
    }
    rows.push_back(std::move(r));
  }
  const auto valve = [&](std::string name, bool open) {
    rows.push_back({std::move(name),
                    open ? text::translate("Torch", "open") : text::translate("Torch", "shut"), "-",
                    TorchLevel::Normal});
  };
  valve(text::translate("Torch", "Master shut-off"), st.master_shutoff);
  valve(text::translate("Torch", "LPG valve"), st.lpg_valve);
  valve(text::translate("Torch", "Preheat oxygen valve"), st.preheat_oxygen_valve);
  valve(text::translate("Torch", "Cutting oxygen valve"), st.cutting_oxygen_valve);
  const bool oxygen_open =
      st.master_shutoff && (st.preheat_oxygen_valve || st.cutting_oxygen_valve);
  {
    const std::string set = fmt("%.2f", st.oxygen_setpoint_bar);
    TorchRow r{text::translate("Torch", "Oxygen pressure"), reading("%.2f bar", st.oxygen_bar),
               target ? text::arg(text::translate("Torch", "set %1 bar (%2 %3 bar)"),
                                  {set, insertionSource(*target), fmt("%.2f", target->oxygen_bar)})
                      : text::arg(text::translate("Torch", "set %1 bar"), {set})};
    r.level = pressureLevel(st.oxygen_bar, st.oxygen_setpoint_bar, oxygen_open);
    rows.push_back(std::move(r));
  }
  {
    const std::string set = fmt("%.2f", st.lpg_setpoint_bar);
    TorchRow r{text::translate("Torch", "LPG pressure"), reading("%.2f bar", st.lpg_bar),
               target ? text::arg(text::translate("Torch", "set %1 bar (%2 %3-%4 bar)"),
                                  {set, insertionSource(*target), fmt("%.2f", target->lpg_min_bar),
                                   fmt("%.2f", target->lpg_max_bar)})
                      : text::arg(text::translate("Torch", "set %1 bar"), {set})};
    const bool lpg_open = st.master_shutoff && st.lpg_valve;
    r.level = pressureLevel(st.lpg_bar, st.lpg_setpoint_bar, lpg_open);
    if (target) {
      if (lpg_open &&
          (st.lpg_bar < 0.9 * target->lpg_min_bar || st.lpg_bar > 1.1 * target->lpg_max_bar))
        r.level = TorchLevel::Alarm;
    }
    rows.push_back(std::move(r));
  }
  rows.push_back(
      {text::translate("Torch", "Oxygen flow"),
       text::translate("Torch", "not measured (no flow meter on the robot)"),
       target ? text::arg(text::translate("Torch", "%1 %2 l/h"),
                          {insertionSource(*target), fmt("%.0f", target->oxygen_flow_l_per_h)})
              : "-",
       TorchLevel::Normal});
  {
    const core::SensorStatus* tip = find(sensors, "torch_tip_angle_rad");
    TorchRow r{text::translate("Torch", "Torch tip"),
               tip == nullptr ? "-"
                              : text::arg(text::translate("Torch", "at %1°"),
                                          {fmt("%.0f", core::radToDeg(tip->value))}),
               target
                   ? text::arg(text::translate("Torch", "tip %1 (our column: Table 1 has no tip)"),
                               {fmt("%.0f", target->tip)})
                   : "-"};
    rows.push_back(std::move(r));
  }
  {
    const bool preheating = st.behavior == core::BehaviorId::Preheating4Cutting;
    TorchRow r{text::translate("Torch", "Preheat timer"),
               preheating ? fmt("%.1f s", st.behavior_elapsed_s) : "-",
               target ? text::arg(text::translate("Torch", "our table %1 s"),
                                  {fmt("%.0f", target->preheat_s)})
                      : "-"};
    if (preheating && target && st.behavior_elapsed_s >= target->preheat_s) {
      r.value = text::arg(text::translate("Torch", "%1 (the table's time is reached)"), {r.value});
    }
    rows.push_back(std::move(r));
  }
  {
    TorchRow r{text::translate("Torch", "Cutting speed"), "-",
               target ? text::arg(text::translate("Torch", "our table %1 mm/min"),
                                  {fmt("%.0f", target->cut_speed_mm_per_min)})
                      : "-"};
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
