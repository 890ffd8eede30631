#include "apscr/hardware/modbus_hardware.hpp"

#include <modbus/modbus.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <vector>

namespace apscr::hardware {

namespace {

modbus_t* asCtx(void* p) { return static_cast<modbus_t*>(p); }

core::Status bad(std::string_view spec, const std::string& why) {
  return {core::ErrorCode::InvalidArgument,
          "--hardware '" + std::string(spec) + "': " + why +
              " (expected modbus-tcp:HOST:PORT[,unit=N][,timeout_ms=N] or "
              "modbus-rtu:DEVICE[,BAUD][,8N1][,unit=N][,timeout_ms=N])"};
}

bool parseInt(std::string_view text, int& out) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc{} && end == text.data() + text.size();
}

bool parseDouble(std::string_view text, double& out) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc{} && end == text.data() + text.size();
}

std::vector<std::string_view> split(std::string_view text, char by) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(by, start);
    parts.push_back(text.substr(start, at == std::string_view::npos ? at : at - start));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return parts;
}

}  // namespace

std::string ModbusEndpoint::describe() const {
  if (kind == Kind::Tcp) {
    return "Modbus TCP " + host + ":" + std::to_string(port) + " unit " + std::to_string(unit);
  }
  return "Modbus RTU " + device + " " + std::to_string(line.baud) + " " +
         std::to_string(line.data_bits) + line.parity + std::to_string(line.stop_bits) + " unit " +
         std::to_string(unit);
}

core::Expected<ModbusEndpoint> parseModbusEndpoint(std::string_view spec) {
  ModbusEndpoint e;
  std::string_view rest;
  if (spec.starts_with("modbus-tcp:")) {
    e.kind = ModbusEndpoint::Kind::Tcp;
    rest = spec.substr(11);
  } else if (spec.starts_with("modbus-rtu:")) {
    e.kind = ModbusEndpoint::Kind::Rtu;
    rest = spec.substr(11);
  } else {
    return bad(spec, "unknown kind");
  }
  const std::vector<std::string_view> parts = split(rest, ',');
  if (parts.empty() || parts[0].empty()) return bad(spec, "no address");
  if (e.kind == ModbusEndpoint::Kind::Tcp) {
    const std::size_t colon = parts[0].rfind(':');
    if (colon == std::string_view::npos || colon == 0) return bad(spec, "HOST:PORT expected");
    e.host = std::string(parts[0].substr(0, colon));
    if (!parseInt(parts[0].substr(colon + 1), e.port) || e.port < 1 || e.port > 65535) {
      return bad(spec, "port '" + std::string(parts[0].substr(colon + 1)) + "' is not 1 to 65535");
    }
  } else {
    e.device = std::string(parts[0]);
  }
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const std::string_view p = parts[k];
    const std::size_t eq = p.find('=');
    if (eq == std::string_view::npos) {
      int baud = 0;
      if (e.kind == ModbusEndpoint::Kind::Rtu && parseInt(p, baud)) {
        if (baud < 1200 || baud > 4'000'000) return bad(spec, "baud rate " + std::string(p));
        e.line.baud = baud;
      } else if (e.kind == ModbusEndpoint::Kind::Rtu && p.size() == 3 &&
                 (p[0] == '7' || p[0] == '8') && (p[1] == 'N' || p[1] == 'E' || p[1] == 'O') &&
                 (p[2] == '1' || p[2] == '2')) {
        e.line.data_bits = p[0] - '0';
        e.line.parity = p[1];
        e.line.stop_bits = p[2] - '0';
      } else {
        return bad(spec, "'" + std::string(p) + "' is neither a baud rate nor a framing like 8N1");
      }
      continue;
    }
    const std::string_view key = p.substr(0, eq);
    const std::string_view value = p.substr(eq + 1);
    int n = 0;
    double x = 0.0;
    if (key == "unit") {
      // 0 is the RTU broadcast address: a board never answers it.
      if (!parseInt(value, n) || n < 1 || n > 247) return bad(spec, "unit must be 1 to 247");
      e.unit = n;
    } else if (key == "timeout_ms") {
      if (!parseInt(value, n) || n < 1 || n > 5000)
        return bad(spec, "timeout_ms must be 1 to 5000");
      e.timeout = std::chrono::milliseconds(n);
    } else if (key == "silence_ms" && e.kind == ModbusEndpoint::Kind::Rtu) {
      if (!parseDouble(value, x) || !(x >= 0.0 && x <= 100.0)) return bad(spec, "silence_ms");
      e.line.min_silence_s = x * 1e-3;
    } else if (key == "turnaround_ms" && e.kind == ModbusEndpoint::Kind::Rtu) {
      if (!parseDouble(value, x) || !(x >= 0.0 && x <= 100.0)) return bad(spec, "turnaround_ms");
      e.turnaround = std::chrono::microseconds(static_cast<std::int64_t>(x * 1000.0));
    } else {
      return bad(spec, "unknown option '" + std::string(key) + "'");
    }
  }
  return e;
}

ModbusHardware::ModbusHardware(const ModbusEndpoint& endpoint, RegisterMap map, Log log)
    : endpoint_(endpoint), map_(std::move(map)), log_(std::move(log)) {}

ModbusHardware::~ModbusHardware() {
  if (ctx_) {
    modbus_close(asCtx(ctx_));
    modbus_free(asCtx(ctx_));
  }
}

core::Expected<std::unique_ptr<ModbusHardware>> ModbusHardware::open(const ModbusEndpoint& endpoint,
                                                                     RegisterMap map, Log log) {
  std::unique_ptr<ModbusHardware> hw(new ModbusHardware(endpoint, std::move(map), std::move(log)));
  if (endpoint.kind == ModbusEndpoint::Kind::Tcp) {
    hw->ctx_ = modbus_new_tcp(endpoint.host.c_str(), endpoint.port);
  } else {
    hw->ctx_ = modbus_new_rtu(endpoint.device.c_str(), endpoint.line.baud, endpoint.line.parity,
                              endpoint.line.data_bits, endpoint.line.stop_bits);
  }
  if (!hw->ctx_) {
    return core::Status(core::ErrorCode::InvalidArgument,
                        endpoint.describe() + ": " + modbus_strerror(errno));
  }
  modbus_set_slave(asCtx(hw->ctx_), endpoint.unit);
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(endpoint.timeout).count();
  modbus_set_response_timeout(asCtx(hw->ctx_), static_cast<std::uint32_t>(us / 1'000'000),
                              static_cast<std::uint32_t>(us % 1'000'000));
  if (const core::Status s = hw->connect(); !s.ok()) return s;
  return hw;
}

core::Status ModbusHardware::connect() {
  if (modbus_connect(asCtx(ctx_)) != 0) {
    return {core::ErrorCode::Unavailable,
            endpoint_.describe() + ": cannot connect: " + modbus_strerror(errno)};
  }
  // Whatever a previous connection left half-read is not this tick's.
  modbus_flush(asCtx(ctx_));
  stats_.connected = true;
  return {};
}

void ModbusHardware::disconnect() {
  if (stats_.connected) {
    modbus_close(asCtx(ctx_));
    stats_.connected = false;
    ++stats_.disconnects;
  }
}

void ModbusHardware::failed(std::string_view what, int error) {
  ++stats_.failed;
  if (error == ETIMEDOUT) {
    ++stats_.timeouts;
  } else if (error == EMBBADCRC) {
    ++stats_.crc_errors;
  } else if (error > MODBUS_ENOBASE && error < MODBUS_ENOBASE + 16) {
    ++stats_.exceptions;
  }
  if (burst_failures_++ == 0) {
    burst_first_ = std::string(what) + ": " + modbus_strerror(error);
    if (log_) log_(endpoint_.describe() + ": " + burst_first_ + " (sensors of it invalid)");
  }
  // A connection that broke is closed; it is opened again by ensureConnected().
  if (error == ECONNRESET || error == EPIPE || error == EBADF || error == ENOTCONN ||
      error == ECONNREFUSED) {
    disconnect();
  }
  // A late answer may still come: drop it so it is not taken for the next request's.
  if (error == ETIMEDOUT || error == EMBBADCRC) modbus_flush(asCtx(ctx_));
}

void ModbusHardware::succeeded() {
  if (burst_failures_ > 0 && log_) {
    log_(endpoint_.describe() + ": the bus answers again after " + std::to_string(burst_failures_) +
         " failed transaction(s), the first: " + burst_first_);
  }
  burst_failures_ = 0;
}

bool ModbusHardware::ensureConnected(core::SteadyTime now) {
  if (stats_.connected) return true;
  if (now < next_retry_) return false;
  next_retry_ = now + std::chrono::seconds(1);
  if (connect().ok()) {
    ++stats_.reconnects;
    return true;
  }
  return false;
}

behaviors::SensorFrame ModbusHardware::read(core::SteadyTime now) {
  ++stats_.ticks;
  behaviors::SensorFrame frame;  // every field invalid until a transaction says otherwise
  for (const behaviors::SensorFieldRef& r : behaviors::sensorFieldRefs()) {
    if (r.bit) (frame.*r.bit).stamp = now;
    if (r.number) (frame.*r.number).stamp = now;
  }
  if (!ensureConnected(now)) {
    stats_.last_read_ms = 0.0;
    return frame;
  }
  const auto t0 = std::chrono::steady_clock::now();
  BitBlock bits{map_.block(Table::DiscreteInput), {}};
  WordBlock words{map_.block(Table::InputRegister), {}};
  bool bits_ok = false;
  bool words_ok = false;
  if (bits.block.count > 0) {
    bits.bits.resize(static_cast<std::size_t>(bits.block.count));
    ++stats_.transactions;
    const int n =
        modbus_read_input_bits(asCtx(ctx_), bits.block.start, bits.block.count, bits.bits.data());
    if (n == bits.block.count) {
      bits_ok = true;
      succeeded();
    } else {
      failed("reading the discrete inputs", n < 0 ? errno : EMBBADDATA);
    }
  }
  if (words.block.count > 0 && stats_.connected) {
    words.words.resize(static_cast<std::size_t>(words.block.count));
    ++stats_.transactions;
    const int n = modbus_read_input_registers(asCtx(ctx_), words.block.start, words.block.count,
                                              words.words.data());
    if (n == words.block.count) {
      words_ok = true;
      succeeded();
    } else {
      failed("reading the input registers", n < 0 ? errno : EMBBADDATA);
    }
  }
  DecodeCounts counts;
  decodeInputs(map_, bits_ok ? &bits : nullptr, words_ok ? &words : nullptr, now, frame, counts);
  stats_.fault_values += static_cast<std::uint64_t>(counts.fault_values);
  stats_.out_of_range += static_cast<std::uint64_t>(counts.out_of_range);
  stats_.last_read_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return frame;
}

core::Status ModbusHardware::write(const behaviors::ActuatorCommand& command,
                                   core::SteadyTime now) {
  core::Expected<OutputImage> image = encodeOutputs(map_, command, watchdog_ + 1);
  core::Status refused;
  if (!image) {
    ++stats_.refused_writes;
    refused = image.status();
    behaviors::ActuatorCommand safe;
    safe.torch_tip_angle_rad = last_tip_rad_;
    image = encodeOutputs(map_, safe, watchdog_ + 1);
    if (!image) return image.status();  // not reached: a map is refused unless it holds it
  } else {
    last_tip_rad_ = command.torch_tip_angle_rad;
  }
  if (!ensureConnected(now)) {
    return {core::ErrorCode::Unavailable, endpoint_.describe() + ": not connected"};
  }
  const auto t0 = std::chrono::steady_clock::now();
  core::Status result = refused;
  const OutputImage& out = *image;
  // Coils first: the watchdog goes with the holding registers, so a toggle always follows a
  // complete write of this tick's outputs.
  if (out.coils.block.count > 0) {
    ++stats_.transactions;
    const int n = modbus_write_bits(asCtx(ctx_), out.coils.block.start, out.coils.block.count,
                                    out.coils.bits.data());
    if (n != out.coils.block.count) {
      const int error = n < 0 ? errno : EMBBADDATA;
      failed("writing the coils", error);
      result = {core::ErrorCode::Unavailable,
                endpoint_.describe() + ": writing the coils: " + modbus_strerror(error)};
    } else {
      succeeded();
    }
  }
  // Only after the coils went out: a watchdog toggle must never vouch for outputs not written.
  if (result.code() != core::ErrorCode::Unavailable && stats_.connected &&
      out.holding_registers.block.count > 0) {
    ++stats_.transactions;
    const int n = modbus_write_registers(asCtx(ctx_), out.holding_registers.block.start,
                                         out.holding_registers.block.count,
                                         out.holding_registers.words.data());
    if (n != out.holding_registers.block.count) {
      const int error = n < 0 ? errno : EMBBADDATA;
      failed("writing the holding registers", error);
      result = {
          core::ErrorCode::Unavailable,
          endpoint_.describe() + ": writing the holding registers: " + modbus_strerror(error)};
    } else {
      succeeded();
      ++watchdog_;
    }
  }
  stats_.last_write_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

core::Status ModbusHardware::writeSafe(core::SteadyTime now) {
  behaviors::ActuatorCommand safe;
  safe.torch_tip_angle_rad = last_tip_rad_;
  return write(safe, now);
}

}  // namespace apscr::hardware
