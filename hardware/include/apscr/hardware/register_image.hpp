#pragma once

#include "apscr/behaviors/hardware.hpp"
#include "apscr/core/status.hpp"
#include "apscr/hardware/register_map.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace apscr::hardware {

/// The registers of one table's block as a transaction carries them: bits as 0 / 1 bytes
/// (libmodbus's form), words as 16-bit values.
struct BitBlock {
  Block block;
  std::vector<std::uint8_t> bits;
};
struct WordBlock {
  Block block;
  std::vector<std::uint16_t> words;
};

/// What the board sends for one sample of the sensors: a sensor the plant reports invalid (or
/// a value that is not finite) goes out as its channel's fault value.
struct InputImage {
  BitBlock discrete_inputs;
  WordBlock input_registers;
};
[[nodiscard]] InputImage encodeInputs(const RegisterMap& map, const behaviors::SensorFrame& frame);

/// What the robot made of a sample: invalid where the board reported a fault or the value is
/// outside the channel's range (counted), every field stamped `now`.
struct DecodeCounts {
  int fault_values = 0;       ///< the board reported a sensor fault
  int out_of_range = 0;       ///< a value outside the channel's valid range
  std::string first_problem;  ///< "oxygen_pressure_bar: 25.3 bar outside [-1, 20]"
};
/// Decodes the bits (when `bits` is not null) and the registers (when `words` is not null);
/// the fields of a table that was not read keep `frame`'s value, so the caller marks them.
void decodeInputs(const RegisterMap& map, const BitBlock* bits, const WordBlock* words,
                  core::SteadyTime now, behaviors::SensorFrame& frame, DecodeCounts& counts);

/// What the robot writes for one command: refused (InvalidArgument naming the output, its value
/// and its range) when a value is not finite or outside its range.
struct OutputImage {
  BitBlock coils;
  WordBlock holding_registers;  ///< the watchdog register included
};
[[nodiscard]] core::Expected<OutputImage> encodeOutputs(const RegisterMap& map,
                                                        const behaviors::ActuatorCommand& command,
                                                        std::uint16_t watchdog);
/// The board's side: the command its output registers hold.
[[nodiscard]] behaviors::ActuatorCommand decodeOutputs(const RegisterMap& map,
                                                       const BitBlock& coils,
                                                       const WordBlock& holding_registers);
/// The watchdog register's value in a holding-register block.
[[nodiscard]] std::uint16_t watchdogValue(const RegisterMap& map,
                                          const WordBlock& holding_registers);
/// True when the command opens nothing and moves nothing: every valve, the master, the spark
/// and the igniter arm off, every motion rate zero. Drive power may be on (holding still), and
/// setpoints that move nothing may hold (the tip turret's position, the regulators' pressures).
/// What re-arms the board's watchdog.
[[nodiscard]] bool isAtRest(const behaviors::ActuatorCommand& command);
/// At rest with drive power off: the state the board drops to by itself.
[[nodiscard]] bool isSafe(const behaviors::ActuatorCommand& command);

}  // namespace apscr::hardware
