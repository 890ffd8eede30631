#pragma once

#include "apscr/behaviors/hardware.hpp"
#include "apscr/core/status.hpp"
#include "apscr/core/time.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace apscr::hardware {

/// The four Modbus data tables.
enum class Table : std::uint8_t {
  DiscreteInput = 0,    ///< read-only bits (FC 2)
  InputRegister = 1,    ///< read-only 16-bit words (FC 4)
  Coil = 2,             ///< read-write bits (FC 15 written)
  HoldingRegister = 3,  ///< read-write 16-bit words (FC 16 written)
};
[[nodiscard]] std::string_view tableName(Table table);  ///< "discrete_input", ...

/// How a value sits in its table.
enum class Encoding : std::uint8_t {
  Bit = 0,
  Int16 = 1,
  Uint16 = 2,
  Int32 = 3,  ///< two registers, high word first
};
[[nodiscard]] std::string_view encodingName(Encoding encoding);
/// Registers the encoding takes (bits: 1 bit).
[[nodiscard]] int encodingWidth(Encoding encoding);

/// One field of SensorFrame or ActuatorCommand and where the board keeps it:
/// value = raw * scale + offset, in `unit`, valid within [min, max].
struct Channel {
  std::string field;  ///< the SensorFrame / ActuatorCommand member's name
  Table table = Table::DiscreteInput;
  int address = 0;
  Encoding encoding = Encoding::Bit;
  double scale = 1.0;
  double offset = 0.0;
  std::string unit;
  double min = 0.0;
  double max = 1.0;
  /// The raw value with which the board says "this sensor has failed" (register inputs).
  std::optional<std::int64_t> fault_raw;
  int line = 0;  ///< in the map file, 1-based

  /// The engineering value of a raw one.
  [[nodiscard]] double decode(std::int64_t raw) const {
    return static_cast<double>(raw) * scale + offset;
  }
  /// The raw value nearest to an engineering value (no range check).
  [[nodiscard]] std::int64_t encode(double value) const;
  /// The raw values the encoding can hold.
  [[nodiscard]] std::int64_t rawMin() const;
  [[nodiscard]] std::int64_t rawMax() const;
};

/// A contiguous run of one table that one transaction reads or writes.
struct Block {
  int start = 0;
  int count = 0;  ///< bits or registers; 0: the table is not used
};

/// The register map of an I/O board: which register, coil or input holds each field of the
/// robot's sensors and commands, and the board's watchdog (resources/hardware/, versioned).
struct RegisterMap {
  int version = 1;
  std::string board;          ///< a description of the board and its firmware
  std::string source;         ///< the file it was read from
  int watchdog_register = 0;  ///< holding register the robot toggles every tick
  /// No toggle for this long and the board drops every output to the safe state by itself.
  core::Duration watchdog_timeout = std::chrono::milliseconds(100);
  /// Every SensorFrame field once, in behaviors::sensorFieldRefs()'s order (whatever the
  /// file's): inputs[k] is the channel of sensorFieldRefs()[k].
  std::vector<Channel> inputs;
  /// Every ActuatorCommand field once, in behaviors::commandFieldRefs()'s order.
  std::vector<Channel> outputs;

  /// What one tick reads (discrete inputs, input registers) and writes (coils, holding
  /// registers, the watchdog included): the smallest runs that hold every channel.
  [[nodiscard]] Block block(Table table) const;
  /// The channel of a sensor / a command field (a name may be both: drive_speed_mps is measured
  /// and commanded).
  [[nodiscard]] const Channel* input(std::string_view field) const;
  [[nodiscard]] const Channel* output(std::string_view field) const;
};

/// A map file that does not read, or does not describe the robot: the message names the file,
/// the line and the key.
class RegisterMapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and checks a map file (YAML): every field exactly once, known keys only, bits in bit
/// tables, scales and ranges the encoding can hold, no two channels on one address.
[[nodiscard]] RegisterMap readRegisterMap(const std::filesystem::path& path);
/// The same from text (`name` stands for the file in messages).
[[nodiscard]] RegisterMap parseRegisterMap(const std::string& text, const std::string& name);

/// The serial line's framing.
struct SerialLine {
  int baud = 115200;
  char parity = 'N';  ///< 'N', 'E' or 'O'
  int data_bits = 8;
  int stop_bits = 1;
  /// The shortest silence between frames the board needs (0: 3.5 characters; the Modbus
  /// standard recommends a fixed 1.75 ms above 19200 baud, and many boards do with less).
  double min_silence_s = 0.0;
  [[nodiscard]] int bitsPerCharacter() const {
    return 1 + data_bits + (parity == 'N' ? 0 : 1) + stop_bits;
  }
};

/// What one tick costs on a Modbus RTU line: the frames of every transaction, each with its
/// 3.5-character silence, and the board's turnaround per transaction.
struct BusBudget {
  int transactions = 0;
  int bytes = 0;         ///< requests and responses
  double bus_s = 0.0;    ///< the line's time for the bytes and silences
  double total_s = 0.0;  ///< with the board's turnaround
};
[[nodiscard]] BusBudget rtuTickBudget(const RegisterMap& map, const SerialLine& line,
                                      core::Duration board_turnaround);

}  // namespace apscr::hardware
