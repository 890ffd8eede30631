// The register map, the register images both sides build from it, and the RTU bus budget.
#include "apscr/hardware/register_map.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/hardware/io_board.hpp"
#include "apscr/hardware/modbus_hardware.hpp"
#include "apscr/hardware/register_image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace apscr::hardware {
namespace {

using behaviors::ActuatorCommand;
using behaviors::SensorFrame;

std::string defaultMapText() {
  std::ifstream in(core::findResource("hardware/io_board_v1.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RegisterMap defaultMap() {
  return readRegisterMap(core::findResource("hardware/io_board_v1.yaml"));
}

/// The map's text with one line replaced (the first containing `find`).
std::string edited(const std::string& find, const std::string& replace) {
  std::string text = defaultMapText();
  const std::size_t at = text.find(find);
  EXPECT_NE(at, std::string::npos) << find;
  const std::size_t end = text.find('\n', at);
  const std::size_t begin = text.rfind('\n', at) + 1;
  text.replace(begin, end - begin, replace);
  return text;
}

std::string refusal(const std::string& text) {
  try {
    (void)parseRegisterMap(text, "board.yaml");
  } catch (const RegisterMapError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(RegisterMap, TheShippedMapHoldsEveryFieldOnceInOneBlockPerTable) {
  const RegisterMap map = defaultMap();
  EXPECT_EQ(map.inputs.size(), 25u);   // every SensorFrame field
  EXPECT_EQ(map.outputs.size(), 15u);  // every ActuatorCommand field
  EXPECT_EQ(map.block(Table::DiscreteInput).count, 10);
  EXPECT_EQ(map.block(Table::InputRegister).count, 16);  // drive_position_m takes two
  EXPECT_EQ(map.block(Table::Coil).count, 7);
  EXPECT_EQ(map.block(Table::HoldingRegister).count, 9);  // the watchdog and 8 outputs
  EXPECT_EQ(map.watchdog_timeout, std::chrono::milliseconds(100));
  // Held in the field table's order (the file lists the bits first), each number with its
  // fault value.
  for (std::size_t k = 0; k < behaviors::kSensorFieldCount; ++k) {
    const behaviors::SensorFieldRef& r = behaviors::sensorFieldRefs()[k];
    EXPECT_EQ(map.inputs[k].field, r.name);
    EXPECT_EQ(map.input(r.name), &map.inputs[k]) << r.name;
    if (r.number) {
      EXPECT_TRUE(map.inputs[k].fault_raw.has_value()) << r.name;
    }
  }
  for (std::size_t k = 0; k < behaviors::kCommandFieldCount; ++k) {
    EXPECT_EQ(map.outputs[k].field, behaviors::commandFieldRefs()[k].name);
  }
  // A name both measured and commanded has a channel on each side.
  ASSERT_NE(map.output("drive_speed_mps"), nullptr);
  EXPECT_EQ(map.output("drive_speed_mps")->table, Table::HoldingRegister);
  EXPECT_EQ(map.input("drive_speed_mps")->table, Table::InputRegister);
}

TEST(RegisterMap, RefusesAMapThatDoesNotDescribeTheRobotNamingLineAndKey) {
  // A field mapped twice: both lines named.
  std::string text = defaultMapText();
  text.replace(text.find("  backfire:"), 0, "  flame: {discrete_input: 40}\n");
  const std::string twice = refusal(text);
  EXPECT_EQ(twice.rfind("board.yaml:", 0), 0u) << twice;
  EXPECT_NE(twice.find(": 'flame' is mapped twice (first at line "), std::string::npos) << twice;
  // A field missing.
  EXPECT_NE(refusal(edited("  roller_switch:", "")).find("'inputs' misses 'roller_switch'"),
            std::string::npos);
  EXPECT_NE(refusal(edited("  spark:", "")).find("'outputs' misses 'spark'"), std::string::npos);
  // An impossible scale: 0, and one whose range the encoding cannot hold.
  EXPECT_NE(refusal(edited("  fence_front_m:",
                           "  fence_front_m: {input_register: 2, type: uint16, "
                           "scale: 0, unit: m, range: [0, 1.5], fault: 65535}"))
                .find("a scale of 0"),
            std::string::npos);
  const std::string tiny = refusal(edited("  drive_speed_mps:     {holding_register",
                                          "  drive_speed_mps:     {holding_register: 1, type: "
                                          "int16, scale: 0.000001, range: [-0.6, 0.6]}"));
  EXPECT_NE(tiny.find("impossible scale"), std::string::npos) << tiny;
  EXPECT_NE(tiny.find("drive_speed_mps"), std::string::npos) << tiny;
  // A bit in a register table, an unknown key, a field the robot does not have.
  EXPECT_NE(refusal(edited("  flame:", "  flame: {input_register: 30}"))
                .find("belongs in a discrete_input"),
            std::string::npos);
  const std::string unknown =
      refusal(edited("  flame:", "  flame: {discrete_input: 1, invert: true}"));
  EXPECT_EQ(unknown.rfind("board.yaml:", 0), 0u) << unknown;
  EXPECT_NE(unknown.find(": unknown key 'invert' in 'flame'"), std::string::npos) << unknown;
  EXPECT_NE(
      refusal(edited("  flame:", "  flame: {discrete_input: 1}\n  horn: {discrete_input: 33}"))
          .find("'horn' is not a field of the robot's sensors"),
      std::string::npos);
  // A fault value that reads as a valid value; two fields on one address; another version.
  EXPECT_NE(refusal(edited("  torch_gap_m:",
                           "  torch_gap_m: {input_register: 14, type: int16, "
                           "scale: 0.00005, unit: m, range: [-0.3, 1.5], fault: 0}"))
                .find("reads as a valid"),
            std::string::npos);
  EXPECT_NE(refusal(edited("  backfire:", "  backfire: {discrete_input: 1}"))
                .find("share discrete_input 1"),
            std::string::npos);
  EXPECT_NE(refusal(edited("  lateral_speed_mps:",
                           "  lateral_speed_mps: {holding_register: 0, type: int16, "
                           "scale: 0.00001, range: [-0.1, 0.1]}"))
                .find("share holding_register 0"),
            std::string::npos);
  // A map whose safe state (every output 0) the robot could not write.
  EXPECT_NE(refusal(edited("  oxygen_setpoint_bar:",
                           "  oxygen_setpoint_bar: {holding_register: 7, "
                           "type: int16, scale: 0.001, range: [1, 20]}"))
                .find("'oxygen_setpoint_bar': its range excludes 0"),
            std::string::npos);
  EXPECT_NE(refusal(edited("version: 1", "version: 2")).find("version 2 (this build reads 1)"),
            std::string::npos);
  EXPECT_NE(refusal("format: apscr-register-map\nversion: 1\nwatchdog: [").find("board.yaml:"),
            std::string::npos);
}

SensorFrame sampleFrame() {
  SensorFrame f;
  const core::SteadyTime t{std::chrono::seconds(3)};
  double v = 0.01;
  bool b = true;
  for (const behaviors::SensorFieldRef& field : behaviors::sensorFieldRefs()) {
    if (field.number) {
      f.*field.number = {v, t, true};
      v += 0.0371;
    } else {
      f.*field.bit = {b, t, true};
      b = !b;
    }
  }
  f.drive_position_m = {-12.3456, t, true};
  f.inclinometer_roll_rad = {-0.0123, t, true};
  return f;
}

TEST(RegisterImage, InputsSurviveTheBoardAndTheBusToTheirResolution) {
  const RegisterMap map = defaultMap();
  SensorFrame sent = sampleFrame();
  sent.fence_rear_m.valid = false;             // the board reports it failed
  sent.lpg_pressure_bar.value = std::nan("");  // not a number: a failed sensor
  sent.ultrasonic_rear_m.value = 9.0;          // beyond the channel's range of 6 m
  const InputImage image = encodeInputs(map, sent);
  SensorFrame got;
  DecodeCounts counts;
  const core::SteadyTime now{std::chrono::seconds(7)};
  decodeInputs(map, &image.discrete_inputs, &image.input_registers, now, got, counts);
  EXPECT_EQ(counts.fault_values, 2);  // fence_rear_m and lpg_pressure_bar
  EXPECT_EQ(counts.out_of_range, 1);  // ultrasonic_rear_m
  for (const behaviors::SensorFieldRef& field : behaviors::sensorFieldRefs()) {
    if (field.bit) {
      EXPECT_EQ((got.*field.bit).value, (sent.*field.bit).value) << field.name;
      EXPECT_TRUE((got.*field.bit).valid) << field.name;
      continue;
    }
    const auto& s = sent.*field.number;
    const auto& g = got.*field.number;
    EXPECT_EQ(g.stamp, now) << field.name;
    if (field.name == "fence_rear_m" || field.name == "lpg_pressure_bar" ||
        field.name == "ultrasonic_rear_m") {
      EXPECT_FALSE(g.valid) << field.name;
      continue;
    }
    const Channel* c = map.input(field.name);
    EXPECT_TRUE(g.valid) << field.name;
    EXPECT_NEAR(g.value, s.value, 0.5 * std::abs(c->scale) + 1e-12) << field.name;
  }
}

TEST(RegisterImage, OutputsThatAreNotFiniteOrOutOfRangeAreRefusedNamingTheOutput) {
  const RegisterMap map = defaultMap();
  ActuatorCommand c;
  c.drive_enable = true;
  c.lpg_valve = true;
  c.drive_speed_mps = 0.2468;
  c.boom_speed_mps = -0.00561;
  c.torch_tip_angle_rad = 2.3562;
  c.oxygen_setpoint_bar = 7.5;
  const auto image = encodeOutputs(map, c, 42);
  ASSERT_TRUE(image.ok()) << image.status().message();
  EXPECT_EQ(watchdogValue(map, image->holding_registers), 42);
  const ActuatorCommand back = decodeOutputs(map, image->coils, image->holding_registers);
  EXPECT_TRUE(back.drive_enable);
  EXPECT_TRUE(back.lpg_valve);
  EXPECT_FALSE(back.spark);
  EXPECT_NEAR(back.drive_speed_mps, 0.2468, 1e-5);
  EXPECT_NEAR(back.boom_speed_mps, -0.00561, 5e-6);
  EXPECT_NEAR(back.torch_tip_angle_rad, 2.3562, 1e-4);
  EXPECT_NEAR(back.oxygen_setpoint_bar, 7.5, 1e-3);

  ActuatorCommand nan = c;
  nan.derrick_speed_mps = std::nan("");
  const auto refused = encodeOutputs(map, nan, 1);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("derrick_speed_mps"), std::string::npos);
  ActuatorCommand fast = c;
  fast.drive_speed_mps = 0.9;
  const auto too_fast = encodeOutputs(map, fast, 1);
  ASSERT_FALSE(too_fast.ok());
  EXPECT_NE(too_fast.status().message().find("drive_speed_mps: 0.9 m/s outside [-0.6, 0.6]"),
            std::string::npos)
      << too_fast.status().message();
}

TEST(BusBudget, TheDefaultMapsTickCostsItsFramesAndSilencesOnTheLine) {
  const RegisterMap map = defaultMap();
  const SerialLine slow{115200};
  const BusBudget b = rtuTickBudget(map, slow, std::chrono::microseconds(500));
  EXPECT_EQ(b.transactions, 4);
  // FC2 8 + 7, FC4 8 + 37, FC15 10 + 8, FC16 27 + 8 bytes.
  EXPECT_EQ(b.bytes, 113);
  const double char_s = 10.0 / 115200;
  EXPECT_NEAR(b.bus_s, 113 * char_s + 8 * 3.5 * char_s, 1e-9);
  EXPECT_NEAR(b.total_s, b.bus_s + 4 * 0.5e-3, 1e-9);
  // Four times the baud rate: four times less line time; the silences of the standard's
  // fixed 1.75 ms dominate when a board needs them.
  const BusBudget fast = rtuTickBudget(map, SerialLine{460800}, std::chrono::microseconds(500));
  EXPECT_NEAR(fast.bus_s * 4, b.bus_s, 1e-9);
  SerialLine standard{460800};
  standard.min_silence_s = 1.75e-3;
  EXPECT_GT(rtuTickBudget(map, standard, std::chrono::microseconds(500)).bus_s, 8 * 1.75e-3);
}

TEST(ModbusEndpoint, ParsesTheHardwareOptionAndNamesWhatIsWrong) {
  const auto tcp = parseModbusEndpoint("modbus-tcp:127.0.0.1:1502,unit=3,timeout_ms=20");
  ASSERT_TRUE(tcp.ok()) << tcp.status().message();
  EXPECT_EQ(tcp->kind, ModbusEndpoint::Kind::Tcp);
  EXPECT_EQ(tcp->port, 1502);
  EXPECT_EQ(tcp->unit, 3);
  EXPECT_EQ(tcp->timeout, std::chrono::milliseconds(20));
  const auto rtu = parseModbusEndpoint("modbus-rtu:/dev/ttyUSB0,460800,8E1,silence_ms=1.75");
  ASSERT_TRUE(rtu.ok()) << rtu.status().message();
  EXPECT_EQ(rtu->line.baud, 460800);
  EXPECT_EQ(rtu->line.parity, 'E');
  EXPECT_EQ(rtu->line.bitsPerCharacter(), 11);
  EXPECT_DOUBLE_EQ(rtu->line.min_silence_s, 1.75e-3);
  const auto why = [](const char* spec) {
    const auto e = parseModbusEndpoint(spec);
    return e.ok() ? std::string("(accepted)") : e.status().message();
  };
  // Unit 0 is the RTU broadcast: no board answers it.
  EXPECT_NE(why("modbus-rtu:/dev/ttyS0,unit=0").find("unit must be 1 to 247"), std::string::npos);
  EXPECT_NE(why("modbus-tcp:127.0.0.1:70000").find("port '70000'"), std::string::npos);
  EXPECT_NE(why("modbus-tcp:127.0.0.1:502,speed=9").find("unknown option 'speed'"),
            std::string::npos);
  EXPECT_NE(why("modbus-rtu:/dev/ttyS0,silence_ms=nan").find("silence_ms"), std::string::npos);
  EXPECT_NE(why("modbus-udp:x").find("unknown kind"), std::string::npos);
}

TEST(IoBoard, TheWatchdogDropsEveryOutputAndOnlyASafeCommandReArmsIt) {
  const RegisterMap map = defaultMap();
  core::SteadyTime t{std::chrono::seconds(1)};
  IoBoard board(map, t);
  ActuatorCommand open;
  open.master_shutoff = open.lpg_valve = open.spark = open.drive_enable = true;
  open.drive_speed_mps = 0.1;
  open.torch_tip_angle_rad = 0.7854;
  std::uint16_t wd = 1;
  const auto write = [&](const ActuatorCommand& c) {
    const auto image = encodeOutputs(map, c, wd++);
    return board.onWrite(image->coils, image->holding_registers, t);
  };
  // Power-up: nothing is driven until the robot toggles with every output safe.
  EXPECT_FALSE(write(open));    // the first contents are no toggle
  EXPECT_TRUE(write(open));     // a toggle...
  EXPECT_FALSE(board.armed());  // ...but not with a safe command
  EXPECT_FALSE(board.applied(0.0).lpg_valve);
  EXPECT_TRUE(write(ActuatorCommand{}));
  EXPECT_TRUE(board.armed());
  (void)write(open);
  EXPECT_TRUE(board.applied(0.0).lpg_valve);
  // The robot goes silent: within the timeout nothing happens, past it everything is safe.
  t += std::chrono::milliseconds(100);
  board.poll(t);
  EXPECT_FALSE(board.tripped());
  t += std::chrono::milliseconds(1);
  board.poll(t);
  EXPECT_TRUE(board.tripped());
  EXPECT_EQ(board.trips(), 1u);
  const ActuatorCommand safe = board.applied(0.7854);
  EXPECT_TRUE(isSafe(safe));
  EXPECT_FALSE(safe.drive_enable);
  EXPECT_DOUBLE_EQ(safe.torch_tip_angle_rad, 0.7854);  // the turret holds, it does not turn
  // The robot comes back still commanding gas: the board stays safe until it commands safe.
  EXPECT_TRUE(write(open));
  EXPECT_TRUE(board.tripped());
  EXPECT_FALSE(board.applied(0.0).lpg_valve);
  EXPECT_TRUE(write(ActuatorCommand{}));
  EXPECT_FALSE(board.tripped());
  EXPECT_TRUE(board.armed());
  // Re-armed with the regulators still set (the controller holds them after a fault): no gas
  // flows with every valve closed, so that is at rest.
  t += std::chrono::milliseconds(150);
  board.poll(t);
  ASSERT_TRUE(board.tripped());
  ActuatorCommand set = ActuatorCommand{};
  set.oxygen_setpoint_bar = 7.5;
  set.lpg_setpoint_bar = 0.3;
  set.drive_enable = true;
  EXPECT_TRUE(write(set));
  EXPECT_TRUE(board.armed()) << "a held regulator setpoint kept the board dark for good";
  // Outputs take effect only with a toggle: the coils of a tick whose holding registers never
  // came (the same watchdog value) change nothing.
  {
    const auto last = encodeOutputs(map, set, wd - 1);  // the watchdog value already seen
    const auto valve = encodeOutputs(map, open, wd - 1);
    EXPECT_FALSE(board.onWrite(valve->coils, last->holding_registers, t));
    EXPECT_FALSE(board.applied(0.0).lpg_valve) << "a coils-only write opened a valve";
  }
  EXPECT_TRUE(write(open));
  EXPECT_TRUE(board.applied(0.0).lpg_valve);
  // Writes that do not change the watchdog keep nothing alive.
  const auto same = encodeOutputs(map, open, wd);
  EXPECT_TRUE(board.onWrite(same->coils, same->holding_registers, t));
  for (int k = 0; k < 3; ++k) {
    t += std::chrono::milliseconds(60);
    EXPECT_FALSE(board.onWrite(same->coils, same->holding_registers, t));
    board.poll(t);
  }
  EXPECT_TRUE(board.tripped());
  EXPECT_EQ(board.trips(), 3u);
}

}  // namespace
}  // namespace apscr::hardware
