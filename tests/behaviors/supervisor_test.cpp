// The safety supervisor's rules, one by one, on hand-made sensor frames.
#include "apscr/behaviors/safety_supervisor.hpp"
#include "apscr/behaviors/sensor_health.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace apscr::behaviors {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

core::SteadyTime at(double s) {
  return core::SteadyTime{} +
         std::chrono::duration_cast<core::Duration>(std::chrono::duration<double>(s));
}

/// Every sensor valid, fresh and nominal: torch cold, robot aligned on the fence.
SensorFrame healthy(core::SteadyTime now) {
  SensorFrame f;
  const auto b = [&](bool v) { return core::Stamped<bool>{v, now, true}; };
  const auto d = [&](double v) { return core::Stamped<double>{v, now, true}; };
  f.emergency_stop = b(false);
  f.flame = b(false);
  f.backfire = b(false);
  f.ultrasonic_front_m = d(5.0);
  f.ultrasonic_rear_m = d(5.0);
  f.fence_front_m = d(0.10);
  f.fence_rear_m = d(0.10);
  f.roller_switch = b(false);
  f.strip_thickness_m = d(0.1);
  f.inclinometer_roll_rad = d(0.0);
  f.inclinometer_pitch_rad = d(0.0);
  f.oxygen_pressure_bar = d(4.0);
  f.lpg_pressure_bar = d(0.3);
  f.drive_position_m = d(10.0);
  f.drive_speed_mps = d(0.0);
  f.boom_extension_m = d(0.0);
  f.derrick_height_m = d(0.4);
  f.torch_gap_m = d(0.4);
  f.torch_tip_angle_rad = d(0.0);
  f.igniter_arm_out = b(false);
  f.igniter_arm_home = b(true);
  f.lpg_valve_open = b(false);
  f.preheat_oxygen_valve_open = b(false);
  f.cutting_oxygen_valve_open = b(false);
  f.master_shutoff_open = b(false);
  return f;
}

SupervisorContext cutting(double oxygen_bar = 4.0) {
  SupervisorContext c;
  c.link_required = true;
  CuttingParameters p;
  p.insertion.oxygen_bar = oxygen_bar;
  p.insertion.lpg_min_bar = 0.2;
  p.insertion.lpg_max_bar = 0.4;
  c.parameters = p;
  c.measured_thickness_m = 0.1;
  return c;
}

ActuatorCommand burning() {
  ActuatorCommand c;
  c.drive_enable = true;
  c.master_shutoff = true;
  c.lpg_valve = true;
  c.preheat_oxygen_valve = true;
  return c;
}

bool safeState(const ActuatorCommand& c) {
  return !c.anyGasValve() && !c.master_shutoff && !c.spark && !c.anyMotion() && !c.igniter_arm_out;
}

/// Brings a supervisor to a lit torch: gas open with the flame seen.
SafetySupervisor litSupervisor(core::SteadyTime now) {
  SafetySupervisor s;
  SensorFrame f = healthy(now);
  f.flame.value = true;
  f.master_shutoff_open.value = f.lpg_valve_open.value = f.preheat_oxygen_valve_open.value = true;
  ActuatorCommand c = burning();
  c.spark = true;  // igniting with pressures in range: allowed
  (void)s.filter(f, c, cutting(), now);
  EXPECT_FALSE(s.faulted()) << s.faults().front().detail;
  EXPECT_TRUE(s.torchLit());
  return s;
}

TEST(Supervisor, PassesARequestWhenNothingIsWrong) {
  SafetySupervisor s;
  ActuatorCommand c;
  c.drive_enable = true;
  c.drive_speed_mps = 0.25;
  const ActuatorCommand out = s.filter(healthy(at(1)), c, {}, at(1));
  EXPECT_FALSE(s.faulted());
  EXPECT_DOUBLE_EQ(out.drive_speed_mps, 0.25);
}

TEST(Supervisor, ANumberThatIsNotFiniteOrAStampInTheFutureStopsInsteadOfPassingEveryRule) {
  // A NaN ultrasonic range marked valid: every "closer than" comparison is false for it.
  {
    SafetySupervisor s;
    SensorFrame f = healthy(at(1));
    f.ultrasonic_front_m.value = std::nan("");
    ActuatorCommand c;
    c.drive_enable = true;
    c.drive_speed_mps = 0.25;
    const ActuatorCommand out = s.filter(f, c, {}, at(1));
    ASSERT_TRUE(s.faulted());
    EXPECT_EQ(s.faults()[0].cause, FaultCause::SensorInvalid);
    EXPECT_NE(s.faults()[0].detail.find("ultrasonic_front_m reads nan"), std::string::npos);
    EXPECT_DOUBLE_EQ(out.drive_speed_mps, 0.0);
  }
  // An infinite pressure: ignition refused by the latch, not allowed by a false comparison.
  {
    SafetySupervisor s;
    SensorFrame f = healthy(at(1));
    f.lpg_pressure_bar.value = std::numeric_limits<double>::infinity();
    ActuatorCommand c;
    c.master_shutoff = c.lpg_valve = c.spark = true;
    const ActuatorCommand out = s.filter(f, c, cutting(), at(1));
    EXPECT_TRUE(s.faulted());
    EXPECT_FALSE(out.lpg_valve || out.spark || out.master_shutoff);
  }
  // A stamp 100 ms ahead of the robot's clock never goes stale: a fault now.
  {
    SafetySupervisor s;
    SensorFrame f = healthy(at(1));
    f.flame.stamp = at(1.1);
    (void)s.filter(f, ActuatorCommand{}, {}, at(1));
    ASSERT_TRUE(s.faulted());
    EXPECT_NE(s.faults()[0].detail.find("flame is stamped 100 ms in the future"), std::string::npos)
        << s.faults()[0].detail;
  }
  // Within the bound (a sensor's own clock a little ahead) it passes.
  {
    SafetySupervisor s;
    SensorFrame f = healthy(at(1));
    f.flame.stamp = at(1.003);
    (void)s.filter(f, ActuatorCommand{}, {}, at(1));
    EXPECT_FALSE(s.faulted());
  }
  // An output that is not a number never reaches the hardware.
  {
    SafetySupervisor s;
    ActuatorCommand c;
    c.drive_enable = true;
    c.boom_speed_mps = std::nan("");
    const ActuatorCommand out = s.filter(healthy(at(1)), c, {}, at(1));
    ASSERT_TRUE(s.faulted());
    EXPECT_NE(s.faults()[0].detail.find("output boom_speed_mps is nan"), std::string::npos);
    EXPECT_DOUBLE_EQ(out.boom_speed_mps, 0.0);
  }
}

TEST(Supervisor, FlameLostWhileGasFlowsClosesEveryValveAndStopsInTheSameTick) {
  SafetySupervisor s = litSupervisor(at(10));
  SensorFrame f = healthy(at(10.01));
  f.master_shutoff_open.value = f.lpg_valve_open.value = f.preheat_oxygen_valve_open.value = true;
  f.flame.value = false;  // the flame is gone
  ActuatorCommand request = burning();
  request.boom_speed_mps = 0.004;  // cutting on
  const ActuatorCommand out = s.filter(f, request, cutting(), at(10.01));
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults().front().cause, FaultCause::FlameLost);
  EXPECT_TRUE(safeState(out));
  EXPECT_TRUE(out.drive_enable);  // a controlled stop keeps drive power to stop with
}

TEST(Supervisor, BackfireAndEmergencyStop) {
  {
    SafetySupervisor s = litSupervisor(at(1));
    SensorFrame f = healthy(at(1.01));
    f.flame.value = true;
    f.backfire.value = true;
    EXPECT_TRUE(safeState(s.filter(f, burning(), cutting(), at(1.01))));
    EXPECT_EQ(s.faults().front().cause, FaultCause::Backfire);
  }
  {
    SafetySupervisor s;
    SensorFrame f = healthy(at(1));
    f.emergency_stop.value = true;
    ActuatorCommand c;
    c.drive_enable = true;
    c.drive_speed_mps = 0.25;
    const ActuatorCommand out = s.filter(f, c, {}, at(1));
    EXPECT_EQ(s.faults().front().cause, FaultCause::EmergencyStop);
    EXPECT_EQ(s.faults().front().stop, StopCategory::Category0);
    EXPECT_FALSE(out.drive_enable);  // category 0: drive power off
    EXPECT_TRUE(safeState(out));
  }
}

TEST(Supervisor, AFaultHoldsTheTipTurretWhereItIsAndTakesNoNewSetpoint) {
  SafetySupervisor s;
  SensorFrame f = healthy(at(1));
  f.torch_tip_angle_rad.value = 0.4;  // turning toward 1.0
  ActuatorCommand c;
  c.drive_enable = true;
  c.torch_tip_angle_rad = 1.0;
  EXPECT_DOUBLE_EQ(s.filter(f, c, {}, at(1)).torch_tip_angle_rad, 1.0);  // no fault: passes
  f = healthy(at(1.01));
  f.torch_tip_angle_rad.value = 0.41;
  f.emergency_stop.value = true;
  c.torch_tip_angle_rad = 2.0;  // a behavior asking for another tip
  const ActuatorCommand out = s.filter(f, c, {}, at(1.01));
  ASSERT_TRUE(s.faulted());
  EXPECT_DOUBLE_EQ(out.torch_tip_angle_rad, 0.41);  // where it is, not 1.0 or 2.0
  EXPECT_FALSE(out.igniter_arm_out);
  // Without a reading of the tip, the last setpoint written holds.
  f = healthy(at(1.02));
  f.emergency_stop.value = true;
  f.torch_tip_angle_rad.valid = false;
  EXPECT_DOUBLE_EQ(s.filter(f, c, {}, at(1.02)).torch_tip_angle_rad, 0.41);
  // Held, not followed: a turret that sags (or a reading that lags) is set back to where it
  // stopped.
  f.torch_tip_angle_rad = {0.5, at(1.03), true};
  EXPECT_DOUBLE_EQ(s.filter(f, c, {}, at(1.03)).torch_tip_angle_rad, 0.41);
}

TEST(Supervisor, ACategory1StopRemovesTheMotorsPowerOnceStoppedOrAfterItsBound) {
  ActuatorCommand c;
  c.drive_enable = true;
  c.drive_speed_mps = 0.3;
  {
    // An obstacle ahead: a controlled stop, the drive keeps its power while it slows down.
    SafetySupervisor s;
    SensorFrame f = healthy(at(1));
    f.drive_speed_mps.value = 0.3;
    f.ultrasonic_front_m.value = 0.3;
    ActuatorCommand out = s.filter(f, c, {}, at(1));
    ASSERT_TRUE(s.faulted());
    EXPECT_EQ(s.faults().front().stop, StopCategory::Category1);
    EXPECT_TRUE(out.drive_enable);
    EXPECT_DOUBLE_EQ(out.drive_speed_mps, 0.0);
    f = healthy(at(1.2));
    f.drive_speed_mps.value = 0.1;
    f.igniter_arm_home.value = false;
    EXPECT_TRUE(s.filter(f, c, {}, at(1.2)).drive_enable);
    // Standing but the axes' settling time not yet over: still powered.
    f = healthy(at(1.25));
    EXPECT_TRUE(s.filter(f, c, {}, at(1.25)).drive_enable);
    // Standing but the igniter arm not yet home: still powered, it is on its way.
    f = healthy(at(1.4));
    f.igniter_arm_home.value = false;
    EXPECT_TRUE(s.filter(f, c, {}, at(1.4)).drive_enable);
    // Standing with the arm home: power off, and it stays off while the fault is latched.
    f = healthy(at(1.5));
    EXPECT_FALSE(s.filter(f, c, {}, at(1.5)).drive_enable);
    f = healthy(at(1.6));
    f.drive_speed_mps.value = 0.02;  // a push, a reading's noise: the power stays off
    EXPECT_FALSE(s.filter(f, c, {}, at(1.6)).drive_enable);
    // After the reset the request's power passes again (the procedure asks for it).
    ASSERT_TRUE(s.reset(healthy(at(1.7)), {}, at(1.7)).ok());
    EXPECT_TRUE(s.filter(healthy(at(1.71)), c, {}, at(1.71)).drive_enable);
  }
  {
    // The speed cannot be read: the power goes after the bound, not before.
    SafetySupervisor s;
    SensorFrame f = healthy(at(1));
    f.ultrasonic_front_m.value = 0.3;
    (void)s.filter(f, c, {}, at(1));
    ASSERT_TRUE(s.faulted());
    f = healthy(at(2.9));
    f.drive_speed_mps.valid = false;
    EXPECT_TRUE(s.filter(f, c, {}, at(2.9)).drive_enable);
    f = healthy(at(3.0));
    f.drive_speed_mps.valid = false;
    EXPECT_FALSE(s.filter(f, c, {}, at(3.0)).drive_enable);
  }
}

TEST(Supervisor, NoIgnitionWithoutBothPressuresInRangeOrAboveTheThicknessLimit) {
  for (const auto& [oxygen, lpg, thickness] : std::vector<std::tuple<double, double, double>>{
           {2.0, 0.3, 0.1}, {4.0, 0.05, 0.1}, {4.0, 0.3, 0.16}}) {
    SafetySupervisor s;
    SensorFrame f = healthy(at(1));
    f.oxygen_pressure_bar.value = oxygen;
    f.lpg_pressure_bar.value = lpg;
    SupervisorContext context = cutting(4.0);
    context.measured_thickness_m = thickness;
    ActuatorCommand c = burning();
    c.spark = true;
    const ActuatorCommand out = s.filter(f, c, context, at(1));
    ASSERT_TRUE(s.faulted()) << oxygen << " " << lpg << " " << thickness;
    EXPECT_TRUE(safeState(out));
    EXPECT_EQ(s.faults().front().cause,
              thickness > 0.15 ? FaultCause::ThicknessRefused : FaultCause::IgnitionRefused);
  }
  SafetySupervisor s;
  ActuatorCommand c = burning();
  c.spark = true;
  (void)s.filter(healthy(at(1)), c, SupervisorContext{}, at(1));  // no parameters
  ASSERT_TRUE(s.faulted());
  EXPECT_NE(s.faults().front().detail.find("no cutting parameters"), std::string::npos);
}

TEST(Supervisor, GasWithoutFlameBeyondTheIgnitionWindowStops) {
  SafetySupervisor s;
  ActuatorCommand c = burning();
  c.spark = true;
  for (double t = 1.0; t < 3.99; t += 0.01) {
    SensorFrame f = healthy(at(t));
    f.master_shutoff_open.value = f.lpg_valve_open.value = f.preheat_oxygen_valve_open.value =
        t > 1.05;
    (void)s.filter(f, c, cutting(), at(t));
    ASSERT_FALSE(s.faulted()) << "at " << t << ": " << s.faults().front().detail;
  }
  SensorFrame f = healthy(at(4.02));
  f.master_shutoff_open.value = f.lpg_valve_open.value = f.preheat_oxygen_valve_open.value = true;
  EXPECT_TRUE(safeState(s.filter(f, c, cutting(), at(4.02))));
  EXPECT_EQ(s.faults().front().cause, FaultCause::IgnitionFailed);
}

TEST(Supervisor, TheBaseNeverDrivesWhileTheTorchIsLit) {
  SafetySupervisor s = litSupervisor(at(1));
  SensorFrame f = healthy(at(1.01));
  f.flame.value = true;
  f.master_shutoff_open.value = f.lpg_valve_open.value = f.preheat_oxygen_valve_open.value = true;
  ActuatorCommand c = burning();
  c.drive_speed_mps = 0.1;
  const ActuatorCommand out = s.filter(f, c, cutting(), at(1.01));
  EXPECT_EQ(out.drive_speed_mps, 0.0);
  EXPECT_EQ(s.faults().front().cause, FaultCause::DriveWhileLit);
}

TEST(Supervisor, ObstacleFenceTiltStaleSensorAndLinkLossStopTheRobot) {
  struct Case {
    const char* name;
    FaultCause cause;
    void (*spoil)(SensorFrame&, SupervisorContext&);
  };
  const std::vector<Case> cases = {
      {"obstacle", FaultCause::Obstacle,
       [](SensorFrame& f, SupervisorContext&) { f.ultrasonic_front_m.value = 0.4; }},
      {"fence", FaultCause::FenceDistance,
       [](SensorFrame& f, SupervisorContext&) { f.fence_front_m.value = 0.16; }},
      {"tilt", FaultCause::Tilt,
       [](SensorFrame& f, SupervisorContext&) { f.inclinometer_pitch_rad.value = 0.1; }},
      {"invalid", FaultCause::SensorInvalid,
       [](SensorFrame& f, SupervisorContext&) { f.ultrasonic_rear_m.valid = false; }},
      {"stale", FaultCause::SensorStale,
       [](SensorFrame& f, SupervisorContext&) { f.torch_gap_m.stamp -= milliseconds(80); }},
      {"link", FaultCause::LinkLost,
       [](SensorFrame&, SupervisorContext& c) {
         c.link_required = true;
         c.link_ok = false;
       }},
  };
  for (const Case& k : cases) {
    SafetySupervisor s;
    SensorFrame f = healthy(at(5));
    SupervisorContext context;
    k.spoil(f, context);
    ActuatorCommand c;
    c.drive_enable = true;
    c.drive_speed_mps = 0.25;
    const ActuatorCommand out = s.filter(f, c, context, at(5));
    ASSERT_TRUE(s.faulted()) << k.name;
    EXPECT_EQ(s.faults().front().cause, k.cause) << k.name << ": " << s.faults().front().detail;
    EXPECT_TRUE(safeState(out)) << k.name;
  }
}

TEST(Supervisor, AStuckValveIsFoundFromItsFeedback) {
  SafetySupervisor s;
  ActuatorCommand c;
  c.drive_enable = true;
  c.master_shutoff = true;  // the master opens; its feedback never follows
  for (double t = 1.0; t < 1.29; t += 0.01) {
    (void)s.filter(healthy(at(t)), c, {}, at(t));
    ASSERT_FALSE(s.faulted()) << t;
  }
  (void)s.filter(healthy(at(1.35)), c, {}, at(1.35));
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults().front().cause, FaultCause::StuckValve);
  EXPECT_NE(s.faults().front().detail.find("master shutoff"), std::string::npos);
}

TEST(Supervisor, AFaultLatchesUntilResetAndResetIsRefusedWhileTheCauseHolds) {
  SafetySupervisor s;
  SensorFrame pressed = healthy(at(1));
  pressed.emergency_stop.value = true;
  (void)s.filter(pressed, ActuatorCommand{}, {}, at(1));
  ASSERT_TRUE(s.faulted());
  // The button is released: the fault stays latched, the output stays safe.
  ActuatorCommand c;
  c.drive_enable = true;
  c.drive_speed_mps = 0.2;
  for (double t = 1.01; t < 3.0; t += 0.01) {
    EXPECT_TRUE(safeState(s.filter(healthy(at(t)), c, {}, at(t))));
  }
  EXPECT_TRUE(s.faulted());
  // Reset while pressed: refused, naming the cause, and nothing changes.
  const core::Status refused = s.reset(pressed, {}, at(3));
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("emergency stop"), std::string::npos) << refused.message();
  EXPECT_TRUE(s.faulted());
  // Released: reset clears it; the history keeps it.
  EXPECT_TRUE(s.reset(healthy(at(3.1)), {}, at(3.1)).ok());
  EXPECT_FALSE(s.faulted());
  EXPECT_EQ(s.history().size(), 1u);
  EXPECT_DOUBLE_EQ(s.filter(healthy(at(3.2)), c, {}, at(3.2)).drive_speed_mps, 0.2);
}

// --- Sensor health (apscr_sensor_health): what the station lists, from the same frames -------

const core::SensorStatus& sensor(const SensorHealthMonitor& m, std::string_view name) {
  for (const core::SensorStatus& s : m.health().sensors) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no sensor " << name;
  static const core::SensorStatus none;
  return none;
}

TEST(SensorHealth, ListsEveryFieldAndBothCamerasWithNoDataBeforeTheFirstSample) {
  SensorHealthMonitor m;
  EXPECT_FALSE(m.update(SensorFrame{}, at(1)));  // nothing yet: every sensor starts as no data
  ASSERT_EQ(m.health().sensors.size(), 27u);
  EXPECT_EQ(m.health().sensors.front().name, "emergency_stop");
  EXPECT_EQ(m.health().sensors[24].name, "master_shutoff_open");
  EXPECT_EQ(m.health().sensors[25].name, "ceiling_camera");
  EXPECT_EQ(m.health().sensors[26].name, "forward_camera");
  for (const core::SensorStatus& s : m.health().sensors) {
    EXPECT_EQ(s.state, core::SensorState::NoData) << s.name;
    EXPECT_EQ(s.age_s, -1.0) << s.name;
  }
  EXPECT_EQ(m.health().okCount(), 0u);
  // A robot without a forward camera does not list one.
  SensorHealthOptions no_forward;
  no_forward.forward_camera = false;
  SensorHealthMonitor m2(no_forward);
  m2.cameraFrame(Camera::Forward, at(0.9));  // ignored: not listed
  m2.cameraFrame(Camera::Ceiling, at(0.95));
  (void)m2.update(healthy(at(1)), at(1));
  ASSERT_EQ(m2.health().sensors.size(), 26u);
  EXPECT_EQ(m2.health().sensors.back().name, "ceiling_camera");
  EXPECT_EQ(m2.health().summary(), "all 26 sensors ok");
}

TEST(SensorHealth, InvalidAndStaleAreToldApartCountedOnceEachAndSummarised) {
  SensorHealthMonitor m;
  m.cameraFrame(Camera::Ceiling, at(0.95));
  m.cameraFrame(Camera::Forward, at(0.95));
  EXPECT_TRUE(m.update(healthy(at(1)), at(1)));
  EXPECT_EQ(m.health().okCount(), 27u);
  EXPECT_EQ(m.health().summary(), "all 27 sensors ok");
  EXPECT_DOUBLE_EQ(sensor(m, "torch_gap_m").value, 0.4);
  EXPECT_DOUBLE_EQ(sensor(m, "igniter_arm_home").value, 1.0);

  SensorFrame f = healthy(at(1.01));
  f.torch_gap_m.valid = false;
  EXPECT_TRUE(m.update(f, at(1.01)));
  EXPECT_EQ(sensor(m, "torch_gap_m").state, core::SensorState::Invalid);
  EXPECT_EQ(sensor(m, "torch_gap_m").faults, 1u);
  EXPECT_FALSE(m.update(f, at(1.02)));  // still invalid: no change, not counted again
  EXPECT_EQ(sensor(m, "torch_gap_m").faults, 1u);

  // The thickness gauge's last sample is 60 ms old: over the supervisor's 50 ms.
  f = healthy(at(1.03));
  f.strip_thickness_m.stamp = at(0.97);
  EXPECT_TRUE(m.update(f, at(1.03)));
  EXPECT_EQ(sensor(m, "torch_gap_m").state, core::SensorState::Ok);
  EXPECT_EQ(sensor(m, "strip_thickness_m").state, core::SensorState::Stale);
  EXPECT_NEAR(sensor(m, "strip_thickness_m").age_s, 0.06, 1e-6);
  EXPECT_EQ(sensor(m, "strip_thickness_m").faults, 1u);
  EXPECT_EQ(m.health().okCount(), 26u);
  EXPECT_EQ(m.health().summary(), "strip_thickness_m stale 0.1 s");
  // Back to ok, then invalid again: a second fault.
  EXPECT_TRUE(m.update(healthy(at(1.04)), at(1.04)));
  f = healthy(at(1.05));
  f.torch_gap_m.valid = false;
  EXPECT_TRUE(m.update(f, at(1.05)));
  EXPECT_EQ(sensor(m, "torch_gap_m").faults, 2u);
  EXPECT_EQ(m.health().stamp_ns, core::toNanoseconds(at(1.05)));
}

TEST(SensorHealth, ANumberThatIsNotFiniteOrAStampFromTheFutureShowsInvalidAsTheSupervisorSeesIt) {
  SensorHealthMonitor m;
  SensorFrame f = healthy(at(1));
  f.oxygen_pressure_bar.value = std::nan("");
  f.fence_front_m.stamp = at(1.1);   // 100 ms ahead
  f.fence_rear_m.stamp = at(1.003);  // within the 5 ms bound
  EXPECT_TRUE(m.update(f, at(1)));
  EXPECT_EQ(sensor(m, "oxygen_pressure_bar").state, core::SensorState::Invalid);
  EXPECT_EQ(sensor(m, "fence_front_m").state, core::SensorState::Invalid);
  EXPECT_EQ(sensor(m, "fence_rear_m").state, core::SensorState::Ok);
  // The supervisor stops on exactly these two.
  SafetySupervisor s;
  (void)s.filter(f, ActuatorCommand{}, {}, at(1));
  ASSERT_TRUE(s.faulted());
  const std::vector<std::string> lines = s.activeConditions(f, {}, at(1));
  std::string all;
  for (const std::string& l : lines) all += l + "\n";
  EXPECT_NE(all.find("oxygen_pressure_bar"), std::string::npos) << all;
  EXPECT_NE(all.find("fence_front_m"), std::string::npos) << all;
  EXPECT_EQ(all.find("fence_rear_m"), std::string::npos) << all;
}

TEST(SensorHealth, CamerasGiveTheirFrameRateAndGoStaleAfterASecondWithoutAFrame) {
  SensorHealthMonitor m;
  for (int k = 0; k <= 20; ++k) m.cameraFrame(Camera::Ceiling, at(1.0 + 0.1 * k));  // 10 Hz
  for (int k = 0; k <= 6; ++k) m.cameraFrame(Camera::Forward, at(2.5 + k / 6.0));   // 6 Hz
  m.cameraFrame(Camera::Ceiling, at(2.5));  // a late frame (older than the newest): not counted
  EXPECT_TRUE(m.update(healthy(at(3.5)), at(3.5)));
  EXPECT_NEAR(sensor(m, "ceiling_camera").value, 10.0, 1e-6);
  EXPECT_NEAR(sensor(m, "forward_camera").value, 6.0, 1e-6);
  EXPECT_EQ(sensor(m, "ceiling_camera").state, core::SensorState::Ok);
  EXPECT_NEAR(sensor(m, "ceiling_camera").age_s, 0.5, 1e-6);
  // No ceiling frame for 1.1 s: stale; the rate counts only the last two seconds' frames.
  EXPECT_TRUE(m.update(healthy(at(4.1)), at(4.1)));
  EXPECT_EQ(sensor(m, "ceiling_camera").state, core::SensorState::Stale);
  EXPECT_EQ(sensor(m, "ceiling_camera").faults, 1u);
  EXPECT_EQ(sensor(m, "forward_camera").state, core::SensorState::Ok);  // last frame at 3.5
  EXPECT_NEAR(sensor(m, "ceiling_camera").value, 10.0, 1e-6);           // frames 2.1 .. 3.0
  EXPECT_TRUE(m.update(healthy(at(6.0)), at(6.0)));
  EXPECT_EQ(sensor(m, "ceiling_camera").value, 0.0);  // no frame in the window
  EXPECT_EQ(sensor(m, "forward_camera").state, core::SensorState::Stale);
  EXPECT_EQ(m.health().summary(), "ceiling_camera stale 3.0 s, forward_camera stale 2.5 s");
}

}  // namespace
}  // namespace apscr::behaviors

namespace apscr::behaviors {
namespace {

/// One ignition attempt from `t`: the gas opens and sparks with no flame until the supervisor
/// stops it (or 4 s pass); then the valves close and stay closed for `closed_s`. Returns the
/// first fault the attempt latched (nullopt: none) and moves `t` on.
std::optional<Fault> failedAttempt(SafetySupervisor& s, const SupervisorContext& ctx, double& t,
                                   double closed_s) {
  std::optional<Fault> latched;
  const double t0 = t;
  ActuatorCommand c = burning();
  c.spark = true;
  for (; t < t0 + 4.0 && !s.faulted(); t += 0.01) {
    SensorFrame f = healthy(at(t));
    const bool open = t > t0 + 0.05;
    f.master_shutoff_open.value = f.lpg_valve_open.value = f.preheat_oxygen_valve_open.value = open;
    (void)s.filter(f, c, ctx, at(t));
  }
  if (s.faulted()) latched = s.faults().front();
  for (const double end = t + closed_s; t < end; t += 0.01) {
    (void)s.filter(healthy(at(t)), ActuatorCommand{}, ctx, at(t));
  }
  return latched;
}

TEST(Supervisor, IgnitionRetriesWaitForThePurgeAndTheFourthAttemptLocksOutUntilAnAbort) {
  SafetySupervisor s;  // 3 attempts a cut, 10 s purge
  SupervisorContext ctx = cutting();
  ctx.cut = 1;
  double t = 1.0;
  // Attempt 1 fails (no flame in the ignition window).
  auto f = failedAttempt(s, ctx, t, 2.0);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->cause, FaultCause::IgnitionFailed);
  EXPECT_EQ(s.ignitionAttempts(), 1);
  ASSERT_TRUE(s.reset(healthy(at(t)), ctx, at(t)).ok());
  // A retry 2 s after the gas shut: refused, the unburnt gas is still clearing.
  f = failedAttempt(s, ctx, t, 0.5);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->cause, FaultCause::IgnitionRefused);
  EXPECT_NE(f->detail.find("purging"), std::string::npos) << f->detail;
  EXPECT_EQ(s.ignitionAttempts(), 1) << "a refused attempt opens no gas and is not counted";
  ASSERT_TRUE(s.reset(healthy(at(t)), ctx, at(t)).ok());
  // After the purge, attempts 2 and 3 are let through (and fail).
  for (int attempt = 2; attempt <= 3; ++attempt) {
    for (const double end = t + 10.0; t < end; t += 0.01) {
      (void)s.filter(healthy(at(t)), ActuatorCommand{}, ctx, at(t));
    }
    f = failedAttempt(s, ctx, t, 1.0);
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(f->cause, FaultCause::IgnitionFailed) << "attempt " << attempt << ": " << f->detail;
    EXPECT_EQ(s.ignitionAttempts(), attempt);
    ASSERT_TRUE(s.reset(healthy(at(t)), ctx, at(t)).ok());
  }
  // The fourth: locked out in the tick the LPG would open, no gas goes out.
  for (const double end = t + 10.0; t < end; t += 0.01) {
    (void)s.filter(healthy(at(t)), ActuatorCommand{}, ctx, at(t));
  }
  ActuatorCommand c = burning();
  c.spark = true;
  const ActuatorCommand out = s.filter(healthy(at(t)), c, ctx, at(t));
  EXPECT_TRUE(safeState(out));
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults().front().cause, FaultCause::IgnitionLockout);
  EXPECT_TRUE(s.ignitionLockedOut());
  // A reset does not clear it, nor does a new cut.
  t += 1.0;
  const core::Status refused = s.reset(healthy(at(t)), ctx, at(t));
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("locked out"), std::string::npos) << refused.message();
  ctx.cut = 2;
  (void)s.filter(healthy(at(t)), ActuatorCommand{}, ctx, at(t));
  EXPECT_FALSE(s.reset(healthy(at(t)), ctx, at(t)).ok());
  EXPECT_TRUE(s.faulted());
  // Abort (the controller releases it), then a reset clears it; the count starts again.
  s.releaseIgnitionLockout();
  EXPECT_TRUE(s.reset(healthy(at(t)), ctx, at(t)).ok());
  EXPECT_FALSE(s.faulted());
  EXPECT_EQ(s.ignitionAttempts(), 0);
}

}  // namespace
}  // namespace apscr::behaviors
