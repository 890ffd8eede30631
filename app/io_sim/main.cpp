// apscr-io-sim: the robot's I/O board, simulated: serves the plant simulator as a Modbus device
// (TCP on loopback, or RTU on a pseudo-terminal) with the board's own watchdog, and prints a
// JSON line whenever an output it drives changes.
#include "apscr/behaviors/cut_plan.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/hardware/io_board.hpp"
#include "apscr/hardware/register_map.hpp"
#include "apscr/sim/cutting_plant.hpp"
#include "finite_numbers.hpp"
#include "version_flag.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

using apscr::core::SteadyTime;
using apscr::hardware::BusFault;

/// The six outputs that matter for the safe state, and whether the watchdog holds them.
struct OutputState {
  bool master_shutoff = false, lpg_valve = false, preheat_oxygen_valve = false,
       cutting_oxygen_valve = false, spark = false, drive_enable = false, tripped = false;
  bool operator==(const OutputState&) const = default;
};

OutputState outputState(const apscr::behaviors::ActuatorCommand& c, bool tripped) {
  return {c.master_shutoff, c.lpg_valve, c.preheat_oxygen_valve, c.cutting_oxygen_valve, c.spark,
          c.drive_enable,   tripped};
}

void printState(const OutputState& s, double t_s, std::chrono::steady_clock::time_point at) {
  const nlohmann::json line = {
      {"t_s", t_s},
      {"monotonic_ns",
       std::chrono::duration_cast<std::chrono::nanoseconds>(at.time_since_epoch()).count()},
      {"outputs",
       {{"master_shutoff", s.master_shutoff},
        {"lpg_valve", s.lpg_valve},
        {"preheat_oxygen_valve", s.preheat_oxygen_valve},
        {"cutting_oxygen_valve", s.cutting_oxygen_valve},
        {"spark", s.spark},
        {"drive_enable", s.drive_enable}}},
      {"watchdog_tripped", s.tripped}};
  std::cout << line.dump() << std::endl;  // a line at a time: a reader acts on it at once
}

bool loopbackHost(const std::string& host) {
  return host == "localhost" || host.starts_with("127.");
}

/// A pseudo-terminal whose other side is linked at `path`; the board serves on the master.
struct Pty {
  int master = -1;
  int slave = -1;
  std::filesystem::path link;
  ~Pty() {
    std::error_code ec;
    if (!link.empty()) std::filesystem::remove(link, ec);
    if (slave >= 0) ::close(slave);
    if (master >= 0) ::close(master);
  }
};

constexpr char kDescription[] =
    "apscr-io-sim: the robot's I/O board, simulated. Serves the plant simulator as a Modbus\n"
    "device with the board's watchdog (every output safe by itself when the robot stops\n"
    "toggling it), and prints a JSON line on standard output whenever an output changes:\n"
    "  {\"t_s\": ..., \"monotonic_ns\": ..., \"outputs\": {\"master_shutoff\": b, ...},\n"
    "   \"watchdog_tripped\": b}\n"
    "(monotonic_ns: this machine's monotonic clock when the outputs were applied; station_bench\n"
    "times the emergency stop to it)\n\n"
    "Commands on standard input, one a line:\n"
    "  fault KIND SECONDS      a plant fault now (flame-loss, backfire, obstacle, ...)\n"
    "  bus drop SECONDS        the board vanishes (connections closed, no answers)\n"
    "  bus corrupt SECONDS     every answer is a damaged frame\n"
    "  bus late MS SECONDS     every answer comes MS late\n"
    "  bus ok                  the bus is healthy again\n"
    "  quit\n\n"
    "Examples:\n"
    "  apscr-io-sim --tcp 127.0.0.1:1502\n"
    "  apscr-onboard --hardware modbus-tcp:127.0.0.1:1502 --insecure\n"
    "  apscr-io-sim --rtu-pty /tmp/apscr-board --lockstep-ms 10\n"
    "  apscr-onboard --hardware modbus-rtu:/tmp/apscr-board,460800,8N1,unit=1 --insecure\n";

/// The command line. CLI11 binds its options to these fields: it outlives the parse and the run.
struct IoSimOptions {
  std::string tcp;
  std::string rtu_pty;
  std::string map_file = apscr::core::findResource("hardware/io_board_v1.yaml").string();
  int unit = 1;
  int lockstep_ms = 0;
  double time_scale = 1.0;
  std::string strip = "1.5x60x0.1";
  apscr::sim::CuttingPlantOptions plant_options;
  std::string summary_file;
  bool exit_with_stdin = false;
};

void addIoSimOptions(CLI::App& cli, IoSimOptions& o) {
  auto* where = cli.add_option_group("where", "where the board listens");
  where->add_option("--tcp", o.tcp, "serve Modbus TCP on HOST:PORT (loopback only; port 0: any)");
  where->add_option("--rtu-pty", o.rtu_pty,
                    "create a pseudo-terminal, link it at PATH and serve Modbus RTU on it");
  where->require_option(1);
  cli.add_option("--register-map", o.map_file, "the board's register map (YAML)")
      ->capture_default_str();
  cli.add_option("--unit", o.unit, "the board's Modbus unit id")
      ->check(CLI::Range(1, 247))
      ->capture_default_str();
  cli.add_option("--lockstep-ms", o.lockstep_ms,
                 "advance the plant this many ms per watchdog toggle instead of in real time "
                 "(0: real time); for rehearsals faster than real time")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cli.add_option("--time-scale", o.time_scale, "plant seconds per real second (real-time mode)")
      ->check(CLI::Range(0.1, 100.0))
      ->capture_default_str();
  cli.add_option("--strip", o.strip, "the poor strip: WIDTHxLENGTHxTHICKNESS in metres")
      ->capture_default_str();
  cli.add_option("--start-x-m", o.plant_options.start_x_m, "start position along the fence")
      ->capture_default_str();
  cli.add_option("--seed", o.plant_options.seed, "the plant's noise seed")->capture_default_str();
  cli.add_option("--summary", o.summary_file,
                 "on exit, write what the plant saw to FILE as JSON: the strip's thickness, each "
                 "kerf (x_m, from_y_m, to_y_m, through), requests served and watchdog trips");
  cli.add_flag("--exit-with-stdin", o.exit_with_stdin,
               "stop when standard input closes (when a program that started it through a pipe "
               "ends, the board goes with it); otherwise it keeps serving");
}

/// Lays the --strip in the plant's options: 0, or the exit status with the reason said.
int placeStripSpec(IoSimOptions& o) {
  const auto parsed =
      apscr::behaviors::parseStripSpec(o.strip, o.plant_options.layout.strip.min_x_m);
  if (!parsed) {
    std::fprintf(stderr, "apscr-io-sim: %s\n", parsed.status().message().c_str());
    return 2;
  }
  apscr::sim::placeStrip(o.plant_options, *parsed);
  return 0;
}

/// The board, the plant behind it and the server in front of it. The server's hooks hold
/// references into it: it neither copies nor moves.
struct BoardSim {
  BoardSim(const apscr::sim::CuttingPlantOptions& plant_options, const std::string& map_file,
           int lockstep_ms);
  BoardSim(const BoardSim&) = delete;
  BoardSim& operator=(const BoardSim&) = delete;

  apscr::hardware::RegisterMap map;
  const std::chrono::steady_clock::time_point wall0;
  const SteadyTime plant0{};
  SteadyTime plant_now = plant0;
  apscr::sim::CuttingPlant plant;
  apscr::hardware::IoBoard board;
  double tip_rad = 0.0;
  bool dirty = false;  // a write changed what the board drives
  apscr::hardware::ModbusBoardServer::Hooks hooks;
  std::unique_ptr<apscr::hardware::ModbusBoardServer> server;
  Pty pty;
};

BoardSim::BoardSim(const apscr::sim::CuttingPlantOptions& plant_options,
                   const std::string& map_file, int lockstep_ms)
    : map(apscr::hardware::readRegisterMap(map_file)),
      wall0(std::chrono::steady_clock::now()),
      plant(plant_options, plant_now),
      board(map, wall0) {
  hooks.before_read = [this] {
    const apscr::behaviors::SensorFrame frame = plant.read(plant_now);
    tip_rad = frame.torch_tip_angle_rad.value;
    board.setInputs(frame);
  };
  hooks.after_write = [this, lockstep_ms](bool toggled) {
    (void)plant.write(board.applied(tip_rad), plant_now);
    if (lockstep_ms > 0 && toggled) plant_now += std::chrono::milliseconds(lockstep_ms);
    dirty = true;
  };

  hooks.while_late = [this] { board.poll(std::chrono::steady_clock::now()); };
}

/// Serves Modbus TCP on --tcp: 0, or the exit status with the reason said.
int serveTcp(BoardSim& sim, const IoSimOptions& o) {
  const std::size_t colon = o.tcp.rfind(':');
  int port = -1;
  if (colon != std::string::npos) {
    try {
      port = std::stoi(o.tcp.substr(colon + 1));
    } catch (const std::exception&) {
      port = -1;
    }
  }
  if (colon == std::string::npos || port < 0 || port > 65535) {
    std::fprintf(stderr, "apscr-io-sim: --tcp '%s': HOST:PORT expected\n", o.tcp.c_str());
    return 2;
  }
  const std::string host = o.tcp.substr(0, colon);
  if (!loopbackHost(host)) {
    std::fprintf(stderr,
                 "apscr-io-sim: --tcp '%s': the simulated board serves on loopback only "
                 "(127.0.0.1)\n",
                 o.tcp.c_str());
    return 2;
  }
  auto made = apscr::hardware::ModbusBoardServer::tcp(sim.board, host, port, o.unit, sim.hooks);
  if (!made) {
    std::fprintf(stderr, "apscr-io-sim: %s\n", made.status().message().c_str());
    return 1;
  }
  sim.server = std::move(*made);
  std::fprintf(stderr, "apscr-io-sim: serving Modbus TCP on %s:%d, unit %d, map %s\n", host.c_str(),
               sim.server->port(), o.unit, o.map_file.c_str());
  return 0;
}

/// Serves Modbus RTU on a pseudo-terminal linked at --rtu-pty: 0, or the exit status with the
/// reason said.
int serveRtu(BoardSim& sim, const IoSimOptions& o) {
  Pty& pty = sim.pty;
  if (openpty(&pty.master, &pty.slave, nullptr, nullptr, nullptr) != 0) {
    std::perror("apscr-io-sim: openpty");
    return 1;
  }
  termios t{};
  tcgetattr(pty.slave, &t);
  cfmakeraw(&t);
  tcsetattr(pty.slave, TCSANOW, &t);
  const std::string name = ttyname(pty.slave);
  std::error_code ec;
  if (std::filesystem::is_symlink(o.rtu_pty, ec)) std::filesystem::remove(o.rtu_pty, ec);
  std::filesystem::create_symlink(name, o.rtu_pty, ec);
  if (ec) {
    std::fprintf(stderr, "apscr-io-sim: --rtu-pty %s: %s\n", o.rtu_pty.c_str(),
                 ec.message().c_str());
    return 2;
  }
  pty.link = o.rtu_pty;
  auto made = apscr::hardware::ModbusBoardServer::rtu(sim.board, pty.master, o.unit, sim.hooks);
  if (!made) {
    std::fprintf(stderr, "apscr-io-sim: %s\n", made.status().message().c_str());
    return 1;
  }
  sim.server = std::move(*made);
  std::fprintf(stderr, "apscr-io-sim: serving Modbus RTU on %s (%s), unit %d, map %s\n",
               o.rtu_pty.c_str(), name.c_str(), o.unit, o.map_file.c_str());
  return 0;
}

/// What the serving loop keeps from one turn to the next.
struct LoopState {
  std::optional<OutputState> printed;
  // When a timed bus fault ends (max: none running).
  std::chrono::steady_clock::time_point bus_fault_until =
      std::chrono::steady_clock::time_point::max();
  std::string input;
  bool stdin_open = true;
};

/// One turn of the board: the plant's clock, the bus served, the watchdog, what is driven, and
/// a line when an output changed. Returns the time after serving.
std::chrono::steady_clock::time_point serveAndDrive(BoardSim& sim, const IoSimOptions& o,
                                                    LoopState& loop) {
  const auto wall = std::chrono::steady_clock::now();
  if (o.lockstep_ms == 0) {
    sim.plant_now = sim.plant0 + std::chrono::duration_cast<apscr::core::Duration>(
                                     (wall - sim.wall0) * o.time_scale);
  }
  sim.server->serve(std::chrono::milliseconds(2), wall);
  const auto after = std::chrono::steady_clock::now();
  const bool was_armed = sim.board.armed();
  sim.board.poll(after);
  if (was_armed != sim.board.armed() || sim.dirty || o.lockstep_ms == 0) {
    // The watchdog or a write changed what is driven; in real time the plant moves on.
    (void)sim.plant.write(sim.board.applied(sim.tip_rad), sim.plant_now);
    sim.dirty = false;
  }
  const OutputState state = outputState(sim.board.applied(sim.tip_rad), sim.board.tripped());
  if (!loop.printed || *loop.printed != state) {
    printState(state, apscr::core::toSeconds(sim.plant_now - sim.plant0), after);
    loop.printed = state;
  }
  return after;
}

/// `fault KIND SECONDS`: a plant fault now.
void faultCommand(std::istringstream& line, BoardSim& sim) {
  std::string kind;
  double seconds = 0.0;
  line >> kind >> seconds;
  const auto fault = apscr::sim::parsePlantFault(kind);
  if (!fault || !(seconds > 0.0 && seconds <= 3600.0)) {
    std::fprintf(stderr, "apscr-io-sim: 'fault %s %g': unknown fault or duration\n", kind.c_str(),
                 seconds);
    return;
  }
  sim.plant.inject(
      *fault,
      std::chrono::duration_cast<apscr::core::Duration>(std::chrono::duration<double>(seconds)),
      sim.plant_now);
  std::fprintf(stderr, "apscr-io-sim: %s for %g s at plant %.3f s\n", kind.c_str(), seconds,
               apscr::core::toSeconds(sim.plant_now - sim.plant0));
}

/// `bus drop|corrupt|late MS|ok [SECONDS]`: a bus fault from `after`, timed or lasting.
void busCommand(std::istringstream& line, apscr::hardware::ModbusBoardServer& server,
                std::chrono::steady_clock::time_point after, LoopState& loop) {
  std::string what;
  line >> what;
  double ms = 0.0;
  double seconds = 0.0;
  BusFault fault = BusFault::None;
  if (what == "drop") {
    fault = BusFault::Drop;
  } else if (what == "corrupt") {
    fault = BusFault::Corrupt;
  } else if (what == "late") {
    fault = BusFault::Late;
    line >> ms;
  } else if (what != "ok") {
    std::fprintf(stderr, "apscr-io-sim: 'bus %s': drop, corrupt, late MS or ok\n", what.c_str());
    return;
  }
  line >> seconds;
  if (!(ms >= 0.0 && ms <= 10'000.0) || !(seconds >= 0.0 && seconds <= 3600.0)) {
    std::fprintf(stderr, "apscr-io-sim: 'bus %s': MS is 0 to 10000 and SECONDS 0 to 3600\n",
                 what.c_str());
    return;
  }
  server.setFault(fault, std::chrono::milliseconds(static_cast<int>(ms)));
  loop.bus_fault_until = std::chrono::steady_clock::time_point::max();
  if (fault != BusFault::None && seconds > 0.0) {
    loop.bus_fault_until = after + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                       std::chrono::duration<double>(seconds));
  }
  std::fprintf(stderr, "apscr-io-sim: bus %s%s\n", what.c_str(),
               seconds > 0.0 ? (" for " + std::to_string(seconds) + " s").c_str() : "");
}

// Commands on standard input.
void readCommands(BoardSim& sim, const IoSimOptions& o, std::chrono::steady_clock::time_point after,
                  LoopState& loop) {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (loop.stdin_open && ::poll(&p, 1, 0) > 0) {
    char buffer[512];
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof(buffer));
    if (n <= 0) {
      loop.stdin_open = false;  // no more commands; keep serving, unless told otherwise
      if (o.exit_with_stdin) g_stop.store(true);
      return;
    }
    loop.input.append(buffer, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = loop.input.find('\n')) != std::string::npos;) {
      std::istringstream line(loop.input.substr(0, nl));
      loop.input.erase(0, nl + 1);
      std::string verb;
      line >> verb;
      if (verb.empty()) continue;
      if (verb == "quit") {
        g_stop.store(true);
      } else if (verb == "fault") {
        faultCommand(line, sim);
      } else if (verb == "bus") {
        busCommand(line, *sim.server, after, loop);
      } else {
        std::fprintf(stderr, "apscr-io-sim: unknown command '%s'\n", verb.c_str());
      }
    }
  }
}

/// Serves until a signal, `quit`, or (--exit-with-stdin) the end of standard input.
void runBoard(BoardSim& sim, const IoSimOptions& o) {
  LoopState loop;
  while (!g_stop.load()) {
    const auto after = serveAndDrive(sim, o, loop);
    if (after >= loop.bus_fault_until) {
      sim.server->setFault(BusFault::None);
      loop.bus_fault_until = std::chrono::steady_clock::time_point::max();
      std::fprintf(stderr, "apscr-io-sim: the bus is healthy again\n");
    }
    readCommands(sim, o, after, loop);
  }
}

/// What the plant saw, for --summary.
nlohmann::json summaryJson(const BoardSim& sim, const IoSimOptions& o) {
  nlohmann::json out;
  out["t_s"] = apscr::core::toSeconds(sim.plant_now - sim.plant0);
  out["strip"] = {{"thickness_m", o.plant_options.strip_thickness_m}};
  out["kerfs"] = nlohmann::json::array();
  for (const apscr::sim::Kerf& k : sim.plant.kerfs()) {
    out["kerfs"].push_back({{"x_m", k.x_m},
                            {"from_y_m", k.from_y_m},
                            {"to_y_m", k.to_y_m},
                            {"through", k.through(sim.plant.strip())}});
  }
  out["requests"] = sim.server->requests();
  out["watchdog_trips"] = sim.board.trips();
  return out;
}

/// Says what was served and writes the --summary: the exit status.
int reportStop(const BoardSim& sim, const IoSimOptions& o) {
  std::fprintf(stderr, "apscr-io-sim: stopped after %llu requests, %llu watchdog trips\n",
               static_cast<unsigned long long>(sim.server->requests()),
               static_cast<unsigned long long>(sim.board.trips()));
  if (!o.summary_file.empty()) {
    const nlohmann::json out = summaryJson(sim, o);
    // Written whole or not at all: a reader never sees half a file.
    const std::string tmp = o.summary_file + ".tmp";
    std::ofstream f(tmp, std::ios::trunc);
    f << out.dump() << "\n";
    f.close();
    if (!f || std::rename(tmp.c_str(), o.summary_file.c_str()) != 0) {
      std::fprintf(stderr, "apscr-io-sim: cannot write the summary %s\n", o.summary_file.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{kDescription, "apscr-io-sim"};
  apscr::app::addVersionFlag(cli, "apscr-io-sim");
  IoSimOptions options;
  addIoSimOptions(cli, options);
  apscr::app::refuseNonFiniteNumbers(cli);
  CLI11_PARSE(cli, argc, argv);

  try {
    if (const int refused = placeStripSpec(options); refused != 0) return refused;
    BoardSim sim(options.plant_options, options.map_file, options.lockstep_ms);
    const int served = !options.tcp.empty() ? serveTcp(sim, options) : serveRtu(sim, options);
    if (served != 0) return served;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::signal(SIGPIPE, SIG_IGN);

    runBoard(sim, options);
    return reportStop(sim, options);
  } catch (const apscr::hardware::RegisterMapError& e) {
    std::fprintf(stderr, "apscr-io-sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apscr-io-sim: %s\n", e.what());
    return 1;
  }
}
