// The cutting plant on its own: physics, torch model, sensors and fault injection.
#include "apscr/sim/cutting_plant.hpp"

#include <gtest/gtest.h>

namespace apscr::sim {
namespace {

using std::chrono::milliseconds;

class Plant : public ::testing::Test {
 protected:
  /// Runs the plant under one command for `seconds` in 10 ms steps.
  void hold(const behaviors::ActuatorCommand& c, double seconds) {
    for (double t = 0; t < seconds; t += 0.01) {
      ASSERT_TRUE(plant_.write(c, now_).ok());
      now_ += milliseconds(10);
      plant_.step(now_);
    }
  }
  /// Boom out over the strip's near edge, holder at the cutting gap, torch lit.
  behaviors::ActuatorCommand litOverTheEdge() {
    behaviors::ActuatorCommand c;
    c.drive_enable = true;
    c.derrick_speed_mps = -0.1;
    hold(c, 3.0);  // holder down
    c.derrick_speed_mps = 0.0;
    c.boom_speed_mps = 0.3;
    const double edge = plant_.strip().min_y_m;
    while (plant_.torchY() < edge) hold(c, 0.01);
    c.boom_speed_mps = 0.0;
    c.derrick_speed_mps = 0.1;
    hold(c, 0.08 + options_.strip_thickness_m / 0.1);  // up to about the gap
    c.derrick_speed_mps = 0.0;
    c.master_shutoff = true;
    c.lpg_valve = c.preheat_oxygen_valve = true;
    c.oxygen_setpoint_bar = 4.0;
    c.lpg_setpoint_bar = 0.3;
    c.igniter_arm_out = true;
    hold(c, 2.0);
    c.spark = true;
    hold(c, 1.0);
    c.spark = false;
    c.igniter_arm_out = false;
    EXPECT_TRUE(plant_.truth().flame_lit);
    return c;
  }
  CuttingPlantOptions options_ = [] {
    CuttingPlantOptions o;
    o.strip_thickness_m = 0.10;
    o.start_x_m = 5.0;
    return o;
  }();
  core::SteadyTime now_{};
  CuttingPlant plant_{options_, now_};
};

TEST_F(Plant, TheDriveAcceleratesWithinItsLimitAndBrakesWithoutPower) {
  behaviors::ActuatorCommand c;
  c.drive_enable = true;
  c.drive_speed_mps = 0.5;
  hold(c, 0.5);
  EXPECT_NEAR(plant_.truth().drive_speed_mps, 0.25, 0.01);  // 0.5 m/s^2 for 0.5 s
  hold(c, 2.0);
  EXPECT_NEAR(plant_.truth().drive_speed_mps, 0.5, 1e-9);
  c.drive_enable = false;  // stop category 0: the brake, 1.5 m/s^2
  hold(c, 0.2);
  EXPECT_NEAR(plant_.truth().drive_speed_mps, 0.2, 0.01);
}

TEST_F(Plant, APreheatedStartAtTheTablesSpeedCutsThroughTooEarlyOrTooFastDoesNot) {
  for (const auto& [preheat_s, speed_mm_min, through] :
       std::vector<std::tuple<double, double, bool>>{
           {60.0, 280.0, true}, {10.0, 280.0, false}, {60.0, 600.0, false}}) {
    now_ = {};
    plant_ = CuttingPlant(options_, now_);
    behaviors::ActuatorCommand c = litOverTheEdge();
    hold(c, preheat_s);
    c.cutting_oxygen_valve = true;
    hold(c, 0.2);
    c.boom_speed_mps = speed_mm_min / 60000.0;
    while (plant_.torchY() < plant_.strip().max_y_m + 0.01) hold(c, 1.0);
    ASSERT_EQ(plant_.kerfs().size(), 1u);
    EXPECT_EQ(plant_.kerfs()[0].through(plant_.strip()), through)
        << preheat_s << " s preheat, " << speed_mm_min << " mm/min: pierced "
        << plant_.kerfs()[0].pierced << " lost " << plant_.kerfs()[0].lost;
  }
  EXPECT_NEAR(plant_.preheatNeededS(), 0.6 * 100 * (1 - 0.3 * 330 / 500), 1e-9);
}

TEST_F(Plant, InjectedFaultsShowInTheSensorsAndClearAfterTheirDuration) {
  plant_.inject(PlantFault::UltrasonicFailure, milliseconds(500), now_);
  plant_.inject(PlantFault::EmergencyStop, milliseconds(500), now_);
  plant_.inject(PlantFault::Tilt, milliseconds(500), now_);
  behaviors::SensorFrame f = plant_.read(now_);
  EXPECT_FALSE(f.ultrasonic_front_m.valid);
  EXPECT_TRUE(f.emergency_stop.value);
  EXPECT_GT(f.inclinometer_roll_rad.value, 0.1);
  hold({}, 0.6);
  f = plant_.read(now_);
  EXPECT_TRUE(f.ultrasonic_front_m.valid);
  EXPECT_FALSE(f.emergency_stop.value);
  EXPECT_LT(std::abs(f.inclinometer_roll_rad.value), 0.01);
  // A stuck LPG valve stays shut when commanded open.
  plant_.inject(PlantFault::StuckValve, std::chrono::seconds(5), now_);
  behaviors::ActuatorCommand c;
  c.master_shutoff = c.lpg_valve = true;
  hold(c, 1.0);
  f = plant_.read(now_);
  EXPECT_TRUE(f.master_shutoff_open.value);
  EXPECT_FALSE(f.lpg_valve_open.value);
}

TEST_F(Plant, ABlownOutFlameLeavesTheGasFlowingUntilTheValvesClose) {
  behaviors::ActuatorCommand c = litOverTheEdge();
  plant_.inject(PlantFault::FlameLoss, std::chrono::seconds(1), now_);
  const behaviors::SensorFrame f = plant_.read(now_);
  EXPECT_FALSE(f.flame.value);
  EXPECT_TRUE(plant_.truth().gas_flowing);
  c.extinguish();
  hold(c, 0.1);
  EXPECT_FALSE(plant_.truth().gas_flowing);
}

}  // namespace
}  // namespace apscr::sim
