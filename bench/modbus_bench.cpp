// One control tick's I/O over Modbus against the I/O board's simulator (apscr-io-sim, a real
// process): ModbusHardware (read every input, write every output: four transactions) against
// a plain libmodbus loop making the same four transactions, in the same run, interleaved.
// Target: our tick's p99 at most 2 ms over TCP on loopback. Then RTU over a pseudo-terminal at
// 115200 and 460800 baud: the bus time the map needs per tick, computed, beside the time
// measured (a pty does not pace the bytes at the baud rate: the measured time is the software's
// and the kernel's share, the computed one what a real line adds).
// Usage: modbus_bench [--quick]   prints JSON lines; the last is {"bench":"modbus_summary",...}
#include "apscr/core/resources.hpp"
#include "apscr/hardware/modbus_hardware.hpp"
#include "apscr/hardware/register_map.hpp"
#include "bench_child.hpp"

#include <modbus/modbus.h>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using apscr::hardware::Table;

struct Stats {
  double p50_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
  std::size_t n = 0;
  std::size_t failed = 0;
};

Stats stats(std::vector<double> ms, std::size_t failed) {
  Stats s;
  s.failed = failed;
  s.n = ms.size();
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  s.p50_ms = ms[ms.size() / 2];
  s.p99_ms = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  s.max_ms = ms.back();
  return s;
}

nlohmann::json toJson(const Stats& s) {
  return {{"ticks", s.n},
          {"failed", s.failed},
          {"p50_ms", s.p50_ms},
          {"p99_ms", s.p99_ms},
          {"max_ms", s.max_ms}};
}

int freeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  ::close(fd);
  return port;
}

/// Our side: ModbusHardware's read and write, one tick each.
Stats ours(const apscr::hardware::ModbusEndpoint& endpoint, const apscr::hardware::RegisterMap& map,
           int ticks) {
  auto hw = apscr::hardware::ModbusHardware::open(endpoint, map);
  if (!hw) {
    std::fprintf(stderr, "modbus_bench: %s\n", hw.status().message().c_str());
    return {};
  }
  std::vector<double> ms;
  ms.reserve(static_cast<std::size_t>(ticks));
  const apscr::behaviors::ActuatorCommand at_rest{};
  std::size_t failed = 0;
  for (int i = 0; i < ticks; ++i) {
    const auto t0 = Clock::now();
    const apscr::core::SteadyTime now{t0.time_since_epoch()};
    (void)(*hw)->read(now);
    if (!(*hw)->write(at_rest, now).ok()) ++failed;
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  failed += (*hw)->stats().failed;
  return stats(std::move(ms), failed);
}

/// The peer: the same four transactions straight through libmodbus, nothing else.
Stats plain(modbus_t* ctx, const apscr::hardware::RegisterMap& map, int ticks) {
  const auto di = map.block(Table::DiscreteInput);
  const auto ir = map.block(Table::InputRegister);
  const auto co = map.block(Table::Coil);
  const auto hr = map.block(Table::HoldingRegister);
  std::vector<std::uint8_t> bits(static_cast<std::size_t>(std::max(di.count, co.count)) + 1);
  std::vector<std::uint16_t> words(static_cast<std::size_t>(std::max(ir.count, hr.count)) + 1);
  std::vector<double> ms;
  ms.reserve(static_cast<std::size_t>(ticks));
  std::size_t failed = 0;
  std::uint16_t toggle = 0;
  for (int i = 0; i < ticks; ++i) {
    const auto t0 = Clock::now();
    bool ok = true;
    if (di.count > 0) ok &= modbus_read_input_bits(ctx, di.start, di.count, bits.data()) >= 0;
    if (ir.count > 0) ok &= modbus_read_input_registers(ctx, ir.start, ir.count, words.data()) >= 0;
    std::fill(bits.begin(), bits.end(), 0);
    if (co.count > 0) ok &= modbus_write_bits(ctx, co.start, co.count, bits.data()) >= 0;
    std::fill(words.begin(), words.end(), 0);
    words[static_cast<std::size_t>(map.watchdog_register - hr.start)] = ++toggle;
    if (hr.count > 0) ok &= modbus_write_registers(ctx, hr.start, hr.count, words.data()) >= 0;
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!ok) ++failed;
  }
  return stats(std::move(ms), failed);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const int ticks = quick ? 2000 : 20000;
  const std::string io_sim = APSCR_IO_SIM_EXE;
  const apscr::hardware::RegisterMap map =
      apscr::hardware::readRegisterMap(apscr::core::findResource("hardware/io_board_v1.yaml"));

  // TCP on loopback: ours and the peer, interleaved in two rounds each.
  const int port = freeLoopbackPort();
  apscr::bench::Child board({io_sim, "--tcp", "127.0.0.1:" + std::to_string(port)});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto endpoint =
      apscr::hardware::parseModbusEndpoint("modbus-tcp:127.0.0.1:" + std::to_string(port));
  if (!endpoint) return 1;
  Stats ours_tcp;
  Stats plain_tcp;
  for (int round = 0; round < 2; ++round) {
    const Stats o = ours(*endpoint, map, ticks / 2);
    // The board serves one client at a time (as a real one may): each side connects for its
    // own run.
    modbus_t* ctx = modbus_new_tcp("127.0.0.1", port);
    if (ctx == nullptr || modbus_set_slave(ctx, 1) != 0 || modbus_connect(ctx) != 0) {
      std::fprintf(stderr, "modbus_bench: cannot connect to apscr-io-sim: %s\n",
                   modbus_strerror(errno));
      return 1;
    }
    (void)modbus_set_response_timeout(ctx, 0, 50'000);
    const Stats p = plain(ctx, map, ticks / 2);
    modbus_close(ctx);
    modbus_free(ctx);
    std::cout << nlohmann::json{{"bench", "modbus_tcp_round"},
                                {"round", round + 1},
                                {"ours", toJson(o)},
                                {"plain_libmodbus", toJson(p)}}
                     .dump()
              << std::endl;
    // The worse round of each counts.
    if (o.p99_ms >= ours_tcp.p99_ms) ours_tcp = o;
    if (p.p99_ms >= plain_tcp.p99_ms) plain_tcp = p;
  }
  // RTU over a pty: computed bus time beside the measured tick.
  nlohmann::json rtu = nlohmann::json::array();
  for (const int baud : {115200, 460800}) {
    const std::string pty =
        (std::filesystem::temp_directory_path() /
         ("apscr-bench-pty-" + std::to_string(getpid()) + "-" + std::to_string(baud)))
            .string();
    apscr::bench::Child rtu_board({io_sim, "--rtu-pty", pty});
    for (int i = 0; i < 200 && !std::filesystem::exists(pty); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    auto e = apscr::hardware::parseModbusEndpoint("modbus-rtu:" + pty + "," + std::to_string(baud) +
                                                  ",8N1,unit=1");
    if (!e) return 1;
    const apscr::hardware::BusBudget budget =
        apscr::hardware::rtuTickBudget(map, e->line, e->turnaround);
    const Stats measured = ours(*e, map, quick ? 300 : 2000);
    rtu.push_back({{"baud", baud},
                   {"transactions", budget.transactions},
                   {"bytes", budget.bytes},
                   {"computed_bus_ms", budget.bus_s * 1e3},
                   {"computed_with_turnaround_ms", budget.total_s * 1e3},
                   {"measured_over_pty", toJson(measured)}});
    std::cout << nlohmann::json{{"bench", "modbus_rtu_pty"}, {"result", rtu.back()}}.dump()
              << std::endl;
  }

  const double ratio = plain_tcp.p99_ms > 0.0 ? ours_tcp.p99_ms / plain_tcp.p99_ms : 0.0;
  std::cout << nlohmann::json{{"bench", "modbus_summary"},
                              {"tcp_ours", toJson(ours_tcp)},
                              {"tcp_plain_libmodbus", toJson(plain_tcp)},
                              {"tcp_p99_ratio_ours_to_plain", ratio},
                              {"target_p99_ms", 2.0},
                              {"meets_target", ours_tcp.p99_ms <= 2.0 && ours_tcp.n > 0 &&
                                                   ours_tcp.failed == 0 && plain_tcp.failed == 0},
                              {"rtu_over_pty", rtu}}
                   .dump()
            << std::endl;
  return 0;
}
