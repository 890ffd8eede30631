#include "apscr/hardware/register_image.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace apscr::hardware {

using behaviors::ActuatorCommand;
using behaviors::SensorFrame;

namespace {

BitBlock bitBlock(const RegisterMap& map, Table table) {
  BitBlock b;
  b.block = map.block(table);
  b.bits.assign(static_cast<std::size_t>(b.block.count), 0);
  return b;
}

WordBlock wordBlock(const RegisterMap& map, Table table) {
  WordBlock w;
  w.block = map.block(table);
  w.words.assign(static_cast<std::size_t>(w.block.count), 0);
  return w;
}

void putWord(WordBlock& w, const Channel& c, std::int64_t raw) {
  const auto at = static_cast<std::size_t>(c.address - w.block.start);
  if (c.encoding == Encoding::Int32) {
    const auto u = static_cast<std::uint32_t>(static_cast<std::int32_t>(raw));
    w.words[at] = static_cast<std::uint16_t>(u >> 16);
    w.words[at + 1] = static_cast<std::uint16_t>(u & 0xFFFFu);
  } else if (c.encoding == Encoding::Int16) {
    w.words[at] = static_cast<std::uint16_t>(static_cast<std::int16_t>(raw));
  } else {
    w.words[at] = static_cast<std::uint16_t>(raw);
  }
}

std::int64_t getWord(const WordBlock& w, const Channel& c) {
  const auto at = static_cast<std::size_t>(c.address - w.block.start);
  if (c.encoding == Encoding::Int32) {
    const std::uint32_t u = (static_cast<std::uint32_t>(w.words[at]) << 16) | w.words[at + 1];
    return static_cast<std::int32_t>(u);
  }
  if (c.encoding == Encoding::Int16) return static_cast<std::int16_t>(w.words[at]);
  return w.words[at];
}

std::uint8_t& bitAt(BitBlock& b, const Channel& c) {
  return b.bits[static_cast<std::size_t>(c.address - b.block.start)];
}
std::uint8_t bitAt(const BitBlock& b, const Channel& c) {
  return b.bits[static_cast<std::size_t>(c.address - b.block.start)];
}

std::string describe(const Channel& c, double value) {
  std::ostringstream os;
  os << c.field << ": " << value << (c.unit.empty() ? "" : " ") << c.unit << " outside [" << c.min
     << ", " << c.max << "]";
  return os.str();
}

}  // namespace

InputImage encodeInputs(const RegisterMap& map, const SensorFrame& frame) {
  InputImage image{bitBlock(map, Table::DiscreteInput), wordBlock(map, Table::InputRegister)};
  const auto& refs = behaviors::sensorFieldRefs();
  for (std::size_t k = 0; k < refs.size(); ++k) {
    const Channel& c = map.inputs[k];
    if (refs[k].bit) {
      bitAt(image.discrete_inputs, c) = (frame.*refs[k].bit).value ? 1 : 0;
      continue;
    }
    const core::Stamped<double>& s = frame.*refs[k].number;
    const std::int64_t raw = s.valid && std::isfinite(s.value) ? c.encode(s.value) : *c.fault_raw;
    putWord(image.input_registers, c, raw);
  }
  return image;
}

void decodeInputs(const RegisterMap& map, const BitBlock* bits, const WordBlock* words,
                  core::SteadyTime now, SensorFrame& frame, DecodeCounts& counts) {
  const auto& refs = behaviors::sensorFieldRefs();
  for (std::size_t k = 0; k < refs.size(); ++k) {
    const Channel& c = map.inputs[k];
    if (refs[k].bit) {
      if (bits) frame.*refs[k].bit = {bitAt(*bits, c) != 0, now, true};
      continue;
    }
    if (!words) continue;
    const std::int64_t raw = getWord(*words, c);
    core::Stamped<double>& s = frame.*refs[k].number;
    s.stamp = now;
    if (c.fault_raw && raw == *c.fault_raw) {
      s.valid = false;
      ++counts.fault_values;
      if (counts.first_problem.empty()) {
        counts.first_problem = c.field + ": the board reports a sensor fault";
      }
      continue;
    }
    s.value = c.decode(raw);
    s.valid = s.value >= c.min && s.value <= c.max;
    if (!s.valid) {
      ++counts.out_of_range;
      if (counts.first_problem.empty()) counts.first_problem = describe(c, s.value);
    }
  }
}

core::Expected<OutputImage> encodeOutputs(const RegisterMap& map, const ActuatorCommand& command,
                                          std::uint16_t watchdog) {
  OutputImage image{bitBlock(map, Table::Coil), wordBlock(map, Table::HoldingRegister)};
  const auto& refs = behaviors::commandFieldRefs();
  for (std::size_t k = 0; k < refs.size(); ++k) {
    const Channel& c = map.outputs[k];
    if (refs[k].bit) {
      bitAt(image.coils, c) = command.*refs[k].bit ? 1 : 0;
      continue;
    }
    const double v = command.*refs[k].number;
    if (!std::isfinite(v) || v < c.min || v > c.max) {
      return core::Status(core::ErrorCode::InvalidArgument,
                          "output " + describe(c, v) + " (" + map.source + ":" +
                              std::to_string(c.line) + "): not written, the safe state instead");
    }
    putWord(image.holding_registers, c, c.encode(v));
  }
  image.holding_registers.words[static_cast<std::size_t>(
      map.watchdog_register - image.holding_registers.block.start)] = watchdog;
  return image;
}

ActuatorCommand decodeOutputs(const RegisterMap& map, const BitBlock& coils,
                              const WordBlock& holding_registers) {
  ActuatorCommand command;
  const auto& refs = behaviors::commandFieldRefs();
  for (std::size_t k = 0; k < refs.size(); ++k) {
    const Channel& c = map.outputs[k];
    if (refs[k].bit) {
      command.*refs[k].bit = bitAt(coils, c) != 0;
    } else {
      // The board clamps what it drives to the channel's range.
      command.*refs[k].number = std::clamp(c.decode(getWord(holding_registers, c)), c.min, c.max);
    }
  }
  return command;
}

std::uint16_t watchdogValue(const RegisterMap& map, const WordBlock& holding_registers) {
  return holding_registers
      .words[static_cast<std::size_t>(map.watchdog_register - holding_registers.block.start)];
}

bool isAtRest(const ActuatorCommand& c) {
  // Setpoints that move nothing stay as they are: the tip turret's position and the regulators'
  // pressures (with every valve closed no gas flows whatever they hold).
  return !c.anyGasValve() && !c.master_shutoff && !c.spark && !c.igniter_arm_out && !c.anyMotion();
}

bool isSafe(const ActuatorCommand& c) { return isAtRest(c) && !c.drive_enable; }

}  // namespace apscr::hardware
