#pragma once

#include "apscr/behaviors/hardware.hpp"
#include "apscr/core/time.hpp"
#include "apscr/hardware/register_image.hpp"
#include "apscr/hardware/register_map.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace apscr::hardware {

/// The I/O board's own logic, as its firmware must have it (behaviors/README.md, "What the
/// hardware must do"): the register tables, and the watchdog that drops every output to the
/// safe state by itself when the robot stops toggling the watchdog register. After a trip the
/// board applies outputs again only once the watchdog changes again and the robot commands
/// nothing open and nothing moving (isAtRest). Outputs take effect only with a toggle, so the
/// coils and holding registers of one tick act together, never half of one. A robot process that
/// comes back never finds a valve it had opened still open, nor has one opened by a stale register.
/// Time is given to every call (the board's own timer). Single-threaded.
class IoBoard {
 public:
  explicit IoBoard(RegisterMap map, core::SteadyTime now);

  /// The sensors' sample the next read transaction returns.
  void setInputs(const behaviors::SensorFrame& frame);
  [[nodiscard]] const InputImage& inputs() const { return inputs_; }
  /// A write transaction arrived; the tables as they are now. The outputs take effect when the
  /// watchdog register changed with it (returns true), else nothing changes.
  bool onWrite(const BitBlock& coils, const WordBlock& holding_registers, core::SteadyTime now);
  /// Checks the watchdog; call at least once per poll interval.
  void poll(core::SteadyTime now);

  /// What the board drives now: the commanded outputs, or the safe state while tripped (the tip
  /// turret held at `hold_tip_rad`).
  [[nodiscard]] behaviors::ActuatorCommand applied(double hold_tip_rad) const;
  [[nodiscard]] const behaviors::ActuatorCommand& commanded() const { return commanded_; }
  [[nodiscard]] bool tripped() const { return tripped_; }
  [[nodiscard]] bool armed() const { return armed_; }
  [[nodiscard]] std::uint64_t trips() const { return trips_; }
  [[nodiscard]] std::uint64_t toggles() const { return toggles_; }
  [[nodiscard]] const RegisterMap& map() const { return map_; }

 private:
  RegisterMap map_;
  InputImage inputs_;
  behaviors::ActuatorCommand commanded_;
  std::optional<std::uint16_t> watchdog_;
  core::SteadyTime last_toggle_;
  /// Outputs are applied only while armed: from power-up and after a trip the board holds the
  /// safe state until a toggle comes with the robot's command at rest.
  bool armed_ = false;
  bool tripped_ = false;  ///< the watchdog ran out (not armed since)
  std::uint64_t trips_ = 0;
  std::uint64_t toggles_ = 0;
};

/// A bus fault the board's simulator can play.
enum class BusFault : std::uint8_t {
  None = 0,
  Drop = 1,     ///< the board vanishes: connections closed (TCP) or silence (RTU)
  Corrupt = 2,  ///< every answer is a damaged frame
  Late = 3,     ///< every answer comes late
};

/// A Modbus server for an IoBoard, over TCP (one client at a time; a new one replaces the old)
/// or RTU on a file descriptor (a pseudo-terminal's master side). The caller's hooks fill the
/// inputs before a read is answered and take the outputs after a write. Single-threaded:
/// serve() answers whatever arrives within its wait and returns.
class ModbusBoardServer {
 public:
  struct Hooks {
    std::function<void()> before_read;  ///< refresh the inputs (IoBoard::setInputs)
    std::function<void(bool watchdog_changed)> after_write;
    /// Called every 2 ms while an answer is held back (BusFault::Late): the board's own
    /// watchdog keeps running (IoBoard::poll) while the bus is slow.
    std::function<void()> while_late;
  };
  /// Listens on HOST:PORT (port 0: any free one; port() says which).
  [[nodiscard]] static core::Expected<std::unique_ptr<ModbusBoardServer>> tcp(
      IoBoard& board, const std::string& host, int port, int unit, Hooks hooks);
  /// Serves RTU frames on `fd` (kept open by the caller).
  [[nodiscard]] static core::Expected<std::unique_ptr<ModbusBoardServer>> rtu(IoBoard& board,
                                                                              int fd, int unit,
                                                                              Hooks hooks);
  ~ModbusBoardServer();
  ModbusBoardServer(const ModbusBoardServer&) = delete;
  ModbusBoardServer& operator=(const ModbusBoardServer&) = delete;

  /// Waits up to `wait` for requests and answers them.
  void serve(std::chrono::milliseconds wait, core::SteadyTime now);
  void setFault(BusFault fault, std::chrono::milliseconds late = std::chrono::milliseconds(0));
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] std::uint64_t requests() const { return requests_; }

 private:
  ModbusBoardServer(IoBoard& board, int unit, Hooks hooks);
  void answer(int length, core::SteadyTime now);
  void closeClient();

  IoBoard& board_;
  int unit_;  ///< TCP requests for another unit are not answered (RTU: libmodbus filters)
  Hooks hooks_;
  void* ctx_ = nullptr;      ///< modbus_t
  void* mapping_ = nullptr;  ///< modbus_mapping_t
  bool tcp_ = false;
  int listen_fd_ = -1;
  int client_fd_ = -1;
  int rtu_fd_ = -1;
  int port_ = 0;
  BusFault fault_ = BusFault::None;
  std::chrono::milliseconds late_{0};
  std::uint64_t requests_ = 0;
  std::uint8_t query_[260] = {};  ///< the request being answered (MODBUS_TCP_MAX_ADU_LENGTH)
};

}  // namespace apscr::hardware
