// The torch and gas panel's rows: each reading against the insertion table at the strip's
// thickness, and the alarms an operator must not miss (flame out while lit, backfire).
#include "apscr/widgets/model/torch_view.hpp"
#include "apscr/widgets/model/procedure_view.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace apscr::widgets::model {
namespace {

TorchTarget table100mm() {
  TorchTarget t;
  t.oxygen_bar = 6.0;
  t.lpg_min_bar = 0.4;
  t.lpg_max_bar = 0.6;
  t.oxygen_flow_l_per_h = 19000.0;
  t.tip = 5;
  t.preheat_s = 40.0;
  t.cut_speed_mm_per_min = 340.0;
  return t;
}

core::RobotStatus burning() {
  core::RobotStatus s;
  s.flame = true;
  s.torch_lit = true;
  s.master_shutoff = true;
  s.lpg_valve = true;
  s.preheat_oxygen_valve = true;
  s.oxygen_bar = 6.0;
  s.oxygen_setpoint_bar = 6.0;
  s.lpg_bar = 0.5;
  s.lpg_setpoint_bar = 0.5;
  s.thickness_m = 0.1;
  return s;
}

core::SensorHealth sensors(double backfire, double igniter_out) {
  core::SensorHealth h;
  h.sensors.push_back({"backfire", core::SensorState::Ok, backfire, 0.0, 0.05, 0});
  h.sensors.push_back({"igniter_arm_out", core::SensorState::Ok, igniter_out, 0.0, 0.05, 0});
  h.sensors.push_back({"igniter_arm_home", core::SensorState::Ok, 1.0 - igniter_out, 0.0, 0.05, 0});
  h.sensors.push_back({"torch_tip_angle_rad", core::SensorState::Ok, 1.5707963, 0.0, 0.05, 0});
  return h;
}

const TorchRow& row(const std::vector<TorchRow>& rows, const std::string& name) {
  for (const TorchRow& r : rows) {
    if (r.name == name) return r;
  }
  static const TorchRow none{"missing", "", "", TorchLevel::Normal};
  ADD_FAILURE() << "no row " << name;
  return none;
}

TEST(TorchView, ABurningTorchOnTheTableIsAllNormalWithTheTablesValuesShown) {
  const core::SensorHealth h = sensors(0.0, 0.0);
  const auto rows = torchRows(burning(), &h, table100mm());
  ASSERT_EQ(rows.size(), 13u);
  EXPECT_EQ(worstLevel(rows), TorchLevel::Normal);
  EXPECT_EQ(row(rows, "Flame").value, "lit");
  EXPECT_EQ(row(rows, "Ignition").value, "igniter home");
  EXPECT_EQ(row(rows, "Backfire").value, "none");
  EXPECT_EQ(row(rows, "Oxygen pressure").target, "set 6.00 bar (Table 1 6.00 bar)");
  EXPECT_EQ(row(rows, "LPG pressure").target, "set 0.50 bar (Table 1 0.40-0.60 bar)");
  EXPECT_EQ(row(rows, "Oxygen flow").target, "Table 1 19000 l/h");
  EXPECT_EQ(row(rows, "Torch tip").value, "at 90°");
  EXPECT_EQ(row(rows, "Torch tip").target, "tip 5 (our column: Table 1 has no tip)");
  EXPECT_EQ(row(rows, "Cutting speed").target, "our table 340 mm/min");
  // A row we extrapolated (above 100 mm) is never shown as the source's.
  TorchTarget extrapolated = table100mm();
  extrapolated.from_source = false;
  const auto ours = torchRows(burning(), &h, extrapolated);
  EXPECT_EQ(row(ours, "Oxygen flow").target, "our extrapolated row 19000 l/h");
  EXPECT_EQ(row(ours, "Oxygen pressure").target, "set 6.00 bar (our extrapolated row 6.00 bar)");
}

TEST(TorchView, AlarmsOnFlameOutWhileLitBackfireAndPressureOffTheTable) {
  core::RobotStatus s = burning();
  s.flame = false;  // the detector lost it, the controller still believes it lit
  core::SensorHealth h = sensors(0.0, 0.0);
  auto rows = torchRows(s, &h, table100mm());
  EXPECT_EQ(row(rows, "Flame").level, TorchLevel::Alarm);
  EXPECT_EQ(worstLevel(rows), TorchLevel::Alarm);

  h = sensors(1.0, 0.0);
  rows = torchRows(burning(), &h, table100mm());
  EXPECT_EQ(row(rows, "Backfire").value, "BACKFIRE");
  EXPECT_EQ(row(rows, "Backfire").level, TorchLevel::Alarm);

  s = burning();
  s.oxygen_bar = 5.2;  // 13 % low: a warning
  h = sensors(0.0, 0.0);
  EXPECT_EQ(row(torchRows(s, &h, table100mm()), "Oxygen pressure").level, TorchLevel::Warn);
  s.oxygen_bar = 3.0;  // half: an alarm
  EXPECT_EQ(row(torchRows(s, &h, table100mm()), "Oxygen pressure").level, TorchLevel::Alarm);
  s.lpg_bar = 0.3;  // below the table's range
  s.lpg_setpoint_bar = 0.3;
  EXPECT_EQ(row(torchRows(s, &h, table100mm()), "LPG pressure").level, TorchLevel::Alarm);
  // A shut line reads what is left in the hose: no alarm.
  s = burning();
  s.master_shutoff = false;
  s.lpg_valve = s.preheat_oxygen_valve = false;
  s.flame = s.torch_lit = false;
  s.oxygen_bar = 0.2;
  s.lpg_bar = 0.0;
  EXPECT_EQ(worstLevel(torchRows(s, &h, table100mm())), TorchLevel::Normal);
}

TEST(TorchView, APressureThatCannotBeReadShowsInvalidAsAnAlarmWhateverTheValves) {
  core::RobotStatus s = burning();
  s.oxygen_bar = std::numeric_limits<double>::quiet_NaN();
  const core::SensorHealth h = sensors(0.0, 0.0);
  auto rows = torchRows(s, &h, table100mm());
  EXPECT_EQ(row(rows, "Oxygen pressure").value, "invalid (no reading)");
  EXPECT_EQ(row(rows, "Oxygen pressure").level, TorchLevel::Alarm);
  EXPECT_EQ(row(rows, "LPG pressure").value, "0.50 bar");  // the other row as it was
  s = burning();
  s.master_shutoff = s.lpg_valve = s.preheat_oxygen_valve = false;
  s.lpg_bar = std::numeric_limits<double>::quiet_NaN();
  rows = torchRows(s, &h, table100mm());
  EXPECT_EQ(row(rows, "LPG pressure").value, "invalid (no reading)");
  EXPECT_EQ(row(rows, "LPG pressure").level, TorchLevel::Alarm);
  EXPECT_NE(torchText(s).find("LPG invalid/0.50 bar"), std::string::npos) << torchText(s);
}

TEST(TorchView, IgnitionAndPreheatFollowTheProcedure) {
  core::RobotStatus s = burning();
  s.flame = false;
  s.torch_lit = false;  // gas on, not yet lit: igniting
  core::SensorHealth h = sensors(0.0, 1.0);
  auto rows = torchRows(s, &h, table100mm());
  EXPECT_EQ(row(rows, "Flame").level, TorchLevel::Warn);
  EXPECT_EQ(row(rows, "Ignition").value, "igniter at the tip");
  s = burning();
  s.behavior = core::BehaviorId::Preheating4Cutting;
  s.behavior_elapsed_s = 12.5;
  rows = torchRows(s, &h, table100mm());
  EXPECT_EQ(row(rows, "Preheat timer").value, "12.5 s");
  EXPECT_EQ(row(rows, "Preheat timer").target, "our table 40 s");
  EXPECT_EQ(row(rows, "Ignition").level, TorchLevel::Warn) << "igniter left in the flame";
  s.behavior_elapsed_s = 41.0;
  EXPECT_NE(row(torchRows(s, &h, table100mm()), "Preheat timer").value.find("reached"),
            std::string::npos);
  // Without the sensors or the table: dashes, never made-up values.
  rows = torchRows(s, nullptr, std::nullopt);
  EXPECT_EQ(row(rows, "Backfire").value, "-");
  EXPECT_EQ(row(rows, "Oxygen flow").target, "-");
  EXPECT_EQ(row(rows, "Oxygen pressure").target, "set 6.00 bar");
}

}  // namespace
}  // namespace apscr::widgets::model
