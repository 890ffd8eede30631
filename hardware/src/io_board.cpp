#include "apscr/hardware/io_board.hpp"

#include <modbus/modbus.h>

#include <netinet/in.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

namespace apscr::hardware {

// --- IoBoard ------------------------------------------------------------------------------------

IoBoard::IoBoard(RegisterMap map, core::SteadyTime now)
    : map_(std::move(map)),
      inputs_(encodeInputs(map_, behaviors::SensorFrame{})),
      last_toggle_(now) {}

void IoBoard::setInputs(const behaviors::SensorFrame& frame) {
  inputs_ = encodeInputs(map_, frame);
}

bool IoBoard::onWrite(const BitBlock& coils, const WordBlock& holding_registers,
                      core::SteadyTime now) {
  // Outputs take effect only with a watchdog toggle: a write of the coils alone (or a tick's
  // holding registers that never came) changes nothing the board drives.
  const behaviors::ActuatorCommand written = decodeOutputs(map_, coils, holding_registers);
  const std::uint16_t value = watchdogValue(map_, holding_registers);
  if (watchdog_ && *watchdog_ == value) return false;
  const bool first = !watchdog_.has_value();
  watchdog_ = value;
  if (first) return false;  // the power-up contents are no toggle
  commanded_ = written;
  last_toggle_ = now;
  ++toggles_;
  // Armed again only by a live watchdog with nothing commanded open or moving.
  if (!armed_ && isAtRest(commanded_)) {
    armed_ = true;
    tripped_ = false;
  }
  return true;
}

void IoBoard::poll(core::SteadyTime now) {
  if (armed_ && now - last_toggle_ > map_.watchdog_timeout) {
    armed_ = false;
    tripped_ = true;
    ++trips_;
  }
}

behaviors::ActuatorCommand IoBoard::applied(double hold_tip_rad) const {
  if (armed_) return commanded_;
  behaviors::ActuatorCommand safe;
  safe.torch_tip_angle_rad = hold_tip_rad;
  return safe;
}

// --- ModbusBoardServer --------------------------------------------------------------------------

namespace {
modbus_t* asCtx(void* p) { return static_cast<modbus_t*>(p); }
modbus_mapping_t* asMapping(void* p) { return static_cast<modbus_mapping_t*>(p); }
}  // namespace

ModbusBoardServer::ModbusBoardServer(IoBoard& board, int unit, Hooks hooks)
    : board_(board), unit_(unit), hooks_(std::move(hooks)) {
  const RegisterMap& map = board_.map();
  const Block co = map.block(Table::Coil);
  const Block di = map.block(Table::DiscreteInput);
  const Block hr = map.block(Table::HoldingRegister);
  const Block ir = map.block(Table::InputRegister);
  mapping_ = modbus_mapping_new_start_address(
      static_cast<unsigned>(co.start), static_cast<unsigned>(co.count),
      static_cast<unsigned>(di.start), static_cast<unsigned>(di.count),
      static_cast<unsigned>(hr.start), static_cast<unsigned>(hr.count),
      static_cast<unsigned>(ir.start), static_cast<unsigned>(ir.count));
}

ModbusBoardServer::~ModbusBoardServer() {
  closeClient();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  if (ctx_) modbus_free(asCtx(ctx_));
  if (mapping_) modbus_mapping_free(asMapping(mapping_));
}

core::Expected<std::unique_ptr<ModbusBoardServer>> ModbusBoardServer::tcp(IoBoard& board,
                                                                          const std::string& host,
                                                                          int port, int unit,
                                                                          Hooks hooks) {
  std::unique_ptr<ModbusBoardServer> s(new ModbusBoardServer(board, unit, std::move(hooks)));
  if (!s->mapping_) return core::Status(core::ErrorCode::Internal, "cannot allocate the registers");
  s->tcp_ = true;
  s->ctx_ = modbus_new_tcp(host.c_str(), port);
  if (!s->ctx_) {
    return core::Status(
        core::ErrorCode::InvalidArgument,
        "Modbus TCP " + host + ":" + std::to_string(port) + ": " + modbus_strerror(errno));
  }
  s->listen_fd_ = modbus_tcp_listen(asCtx(s->ctx_), 1);
  if (s->listen_fd_ < 0) {
    return core::Status(
        core::ErrorCode::Unavailable,
        "cannot listen on " + host + ":" + std::to_string(port) + ": " + modbus_strerror(errno));
  }
  sockaddr_in addr{};
  socklen_t len = sizeof(addr);
  if (getsockname(s->listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    s->port_ = ntohs(addr.sin_port);
  }
  modbus_set_byte_timeout(asCtx(s->ctx_), 0, 20'000);
  return s;
}

core::Expected<std::unique_ptr<ModbusBoardServer>> ModbusBoardServer::rtu(IoBoard& board, int fd,
                                                                          int unit, Hooks hooks) {
  std::unique_ptr<ModbusBoardServer> s(new ModbusBoardServer(board, unit, std::move(hooks)));
  if (!s->mapping_) return core::Status(core::ErrorCode::Internal, "cannot allocate the registers");
  // The device name is not opened: the frames go through the descriptor given.
  s->ctx_ = modbus_new_rtu("/dev/null", 115200, 'N', 8, 1);
  if (!s->ctx_) return core::Status(core::ErrorCode::Internal, modbus_strerror(errno));
  modbus_set_slave(asCtx(s->ctx_), unit);
  modbus_set_socket(asCtx(s->ctx_), fd);
  modbus_set_byte_timeout(asCtx(s->ctx_), 0, 20'000);
  s->rtu_fd_ = fd;
  return s;
}

void ModbusBoardServer::setFault(BusFault fault, std::chrono::milliseconds late) {
  fault_ = fault;
  late_ = late;
  if (fault == BusFault::Drop) closeClient();
}

void ModbusBoardServer::closeClient() {
  if (client_fd_ >= 0) {
    ::close(client_fd_);
    client_fd_ = -1;
  }
}

void ModbusBoardServer::serve(std::chrono::milliseconds wait, core::SteadyTime now) {
  fd_set fds;
  FD_ZERO(&fds);
  int top = -1;
  const auto add = [&](int fd) {
    if (fd < 0) return;
    FD_SET(fd, &fds);
    top = std::max(top, fd);
  };
  add(listen_fd_);
  add(client_fd_);
  add(rtu_fd_);
  timeval tv{static_cast<time_t>(wait.count() / 1000),
             static_cast<suseconds_t>((wait.count() % 1000) * 1000)};
  if (select(top + 1, &fds, nullptr, nullptr, &tv) <= 0) return;
  if (listen_fd_ >= 0 && FD_ISSET(listen_fd_, &fds)) {
    const int fd = ::accept(listen_fd_, nullptr, nullptr);
    if (fd >= 0) {
      if (fault_ == BusFault::Drop) {
        ::close(fd);  // the board is gone: nobody answers
      } else {
        closeClient();  // one master at a time: the newest (a restarted robot) wins
        client_fd_ = fd;
      }
    }
  }
  const int fd = tcp_ ? client_fd_ : rtu_fd_;
  if (fd < 0 || !FD_ISSET(fd, &fds)) return;
  modbus_set_socket(asCtx(ctx_), fd);
  std::uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];
  const int length = modbus_receive(asCtx(ctx_), query);
  if (length < 0) {
    if (tcp_) closeClient();  // the robot closed the connection, or sent garbage
    return;
  }
  if (length == 0) return;  // a frame for another unit
  ++requests_;
  std::copy(query, query + length, query_);
  answer(length, now);
}

void ModbusBoardServer::answer(int length, core::SteadyTime now) {
  if (fault_ == BusFault::Drop) return;  // silence
  const int fd = tcp_ ? client_fd_ : rtu_fd_;
  if (fault_ == BusFault::Corrupt) {
    // A damaged frame where the answer should be.
    const std::uint8_t junk[] = {0x13, 0x37, 0x00, 0x00, 0x00, 0x03, 0xFF, 0x84, 0x99};
    (void)!::write(fd, junk, sizeof(junk));
    return;
  }
  if (fault_ == BusFault::Late) {
    const auto until = std::chrono::steady_clock::now() + late_;
    while (std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (hooks_.while_late) hooks_.while_late();
    }
  }
  const int header = modbus_get_header_length(asCtx(ctx_));
  if (tcp_ && header >= 1 && query_[header - 1] != unit_) return;  // for another unit
  const int function = query_[header];
  const bool read =
      function == MODBUS_FC_READ_DISCRETE_INPUTS || function == MODBUS_FC_READ_INPUT_REGISTERS;
  const bool write = function == MODBUS_FC_WRITE_SINGLE_COIL ||
                     function == MODBUS_FC_WRITE_MULTIPLE_COILS ||
                     function == MODBUS_FC_WRITE_SINGLE_REGISTER ||
                     function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS ||
                     function == MODBUS_FC_WRITE_AND_READ_REGISTERS;
  modbus_mapping_t* m = asMapping(mapping_);
  const RegisterMap& map = board_.map();
  if (read) {
    if (hooks_.before_read) hooks_.before_read();
    const InputImage& in = board_.inputs();
    std::copy(in.discrete_inputs.bits.begin(), in.discrete_inputs.bits.end(), m->tab_input_bits);
    std::copy(in.input_registers.words.begin(), in.input_registers.words.end(),
              m->tab_input_registers);
  }
  modbus_reply(asCtx(ctx_), query_, length, m);
  if (write) {
    BitBlock coils{map.block(Table::Coil), {}};
    coils.bits.assign(m->tab_bits, m->tab_bits + coils.block.count);
    WordBlock holding{map.block(Table::HoldingRegister), {}};
    holding.words.assign(m->tab_registers, m->tab_registers + holding.block.count);
    const bool toggled = board_.onWrite(coils, holding, now);
    if (hooks_.after_write) hooks_.after_write(toggled);
  }
}

}  // namespace apscr::hardware
