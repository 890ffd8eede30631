#pragma once

#include "apscr/behaviors/hardware.hpp"
#include "apscr/core/status.hpp"
#include "apscr/hardware/register_image.hpp"
#include "apscr/hardware/register_map.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace apscr::hardware {

/// Where the I/O board is: `modbus-tcp:HOST:PORT[,unit=N][,timeout_ms=N]` or
/// `modbus-rtu:DEVICE[,BAUD][,8N1][,unit=N][,timeout_ms=N][,silence_ms=X][,turnaround_ms=X]`.
struct ModbusEndpoint {
  enum class Kind : std::uint8_t { Tcp, Rtu };
  Kind kind = Kind::Tcp;
  std::string host = "127.0.0.1";
  int port = 1502;
  std::string device;
  SerialLine line;
  int unit = 1;
  /// How long one transaction may take before it counts as lost.
  std::chrono::milliseconds timeout{50};
  /// The board's time from a request's end to its response's start (RTU budget).
  std::chrono::microseconds turnaround{500};
  [[nodiscard]] std::string describe() const;
};
/// Parses a --hardware value; InvalidArgument naming the part that is wrong.
[[nodiscard]] core::Expected<ModbusEndpoint> parseModbusEndpoint(std::string_view spec);

/// What the bus has done since the start.
struct BusStats {
  std::uint64_t ticks = 0;
  std::uint64_t transactions = 0;
  std::uint64_t failed = 0;  ///< transactions that failed, of any kind below
  std::uint64_t timeouts = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t exceptions = 0;  ///< the board answered with a Modbus exception
  std::uint64_t disconnects = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t fault_values = 0;    ///< sensors the board reported failed
  std::uint64_t out_of_range = 0;    ///< values outside their channel's range
  std::uint64_t refused_writes = 0;  ///< commands not finite or out of range
  double last_read_ms = 0.0;         ///< the last tick's read transactions
  double last_write_ms = 0.0;        ///< the last tick's write transactions
  bool connected = false;
};

/// The robot's I/O board over Modbus (libmodbus): each read() takes the discrete inputs and the
/// input registers in one transaction each, each write() the coils and then the holding
/// registers, the watchdog register toggled with them. A failed transaction marks the sensors
/// of its table invalid (the supervisor stops on them) and is counted; a lost connection is
/// retried at most once a second, and until it is back every sensor is invalid. Nothing here
/// decides to move again: the controller's latched faults do. Single-threaded.
class ModbusHardware final : public behaviors::Hardware {
 public:
  /// Called with one line when the bus's health changes (an error burst begins, the bus is
  /// back after N failures), never once per tick.
  using Log = std::function<void(const std::string&)>;

  /// Opens the bus and connects; Unavailable naming the endpoint when that fails.
  [[nodiscard]] static core::Expected<std::unique_ptr<ModbusHardware>> open(
      const ModbusEndpoint& endpoint, RegisterMap map, Log log = {});
  ~ModbusHardware() override;
  ModbusHardware(const ModbusHardware&) = delete;
  ModbusHardware& operator=(const ModbusHardware&) = delete;

  [[nodiscard]] behaviors::SensorFrame read(core::SteadyTime now) override;
  [[nodiscard]] core::Status write(const behaviors::ActuatorCommand& command,
                                   core::SteadyTime now) override;
  /// The safe state, with the tip turret held where it was last set.
  [[nodiscard]] core::Status writeSafe(core::SteadyTime now) override;

  [[nodiscard]] const BusStats& stats() const { return stats_; }
  [[nodiscard]] const ModbusEndpoint& endpoint() const { return endpoint_; }
  [[nodiscard]] const RegisterMap& map() const { return map_; }

 private:
  ModbusHardware(const ModbusEndpoint& endpoint, RegisterMap map, Log log);
  [[nodiscard]] core::Status connect();
  void disconnect();
  /// Counts a failed transaction by its errno and logs the start of a burst.
  void failed(std::string_view what, int error);
  void succeeded();
  [[nodiscard]] bool ensureConnected(core::SteadyTime now);

  ModbusEndpoint endpoint_;
  RegisterMap map_;
  Log log_;
  void* ctx_ = nullptr;  ///< modbus_t, kept out of this header
  BusStats stats_;
  std::uint16_t watchdog_ = 0;
  double last_tip_rad_ = 0.0;
  core::SteadyTime next_retry_{};
  std::uint64_t burst_failures_ = 0;  ///< failed transactions since the last success
  std::string burst_first_;
};

}  // namespace apscr::hardware
