// `apscr dry-run`: a rehearsal of a strip before the real cut, and the project's end-to-end
// check. It starts the simulated robot (apscr-onboard --sim --dry-run) and a scripted operator
// (apscr operator) as two processes on a private partition of the loopback link, waits for the
// run to end, and prints the robot's JSON summary. With --hardware io-sim the plant is the I/O
// board's simulator instead (apscr-io-sim over Modbus TCP on loopback, in lockstep with the
// robot's ticks) and the robot runs as on a real robot (apscr-onboard --hardware
// modbus-tcp:127.0.0.1:PORT --board-is-simulated): the same summary, with the plant's kerfs
// and the strip's thickness from the board simulator's own summary.
#include "apscr/behaviors/cut_plan.hpp"
#include "apscr/sim/simulated_robot.hpp"
#include "commands.hpp"

#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace apscr::cli {
namespace {

struct DryRunOptions {
  std::string strip = "1.5x60x0.1";
  double crane_capacity_t = 20.0;
  double time_scale = 100.0;
  double operator_delay_s = 5.0;
  std::vector<std::string> faults;
  int domain = 0;
  std::string dds_config;
  double max_plant_s = 4.0 * 3600.0;
  bool quiet = false;
  std::string hardware;  ///< empty: the built-in plant; "io-sim": apscr-io-sim over Modbus TCP
  /// The ceiling camera and the localization in the loop (else the wheels alone position it).
  bool localize = false;
  double encoder_scale_error = 0.0;
  std::uint64_t encoder_seed = 17;
};

/// The robot's control tick, which the board's simulator advances the plant by per watchdog
/// toggle (apscr-onboard's --control-tick-ms default).
constexpr int kLockstepMs = 20;

/// A loopback TCP port that was free a moment ago (the kernel's choice).
int freeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  ::close(fd);
  return port;
}

/// True once something accepts connections on 127.0.0.1:`port`.
bool acceptsConnections(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return ok;
}

std::filesystem::path selfDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : exe.parent_path();
}

/// Starts a program; its stdout goes to `stdout_fd` when >= 0 (/dev/null when -2), its stdin
/// comes from `stdin_fd` when >= 0, stderr goes to /dev/null if quiet.
pid_t spawn(const std::filesystem::path& program, const std::vector<std::string>& args,
            int stdout_fd, bool quiet, int stdin_fd = -1) {
  std::vector<std::string> all = {program.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdout_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stdout_fd, STDOUT_FILENO);
  if (stdout_fd == -2) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  }
  if (stdin_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stdin_fd, STDIN_FILENO);
  if (quiet) posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    std::fprintf(stderr, "apscr dry-run: cannot start %s: %s\n", program.c_str(),
                 std::strerror(rc));
    return -1;
  }
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::atomic<bool> g_stop{false};
void onStopSignal(int) { g_stop.store(true); }

int runDryRun(const DryRunOptions& o) {
  // Interrupted (Ctrl-C, SIGTERM): the robot is stopped, and with it the run and the others.
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  // Bad options are refused here, before any process starts.
  if (const auto strip = behaviors::parseStripSpec(o.strip); !strip) {
    std::fprintf(stderr, "apscr dry-run: %s\n", strip.status().message().c_str());
    return kExitBadInput;
  }
  for (const std::string& f : o.faults) {
    if (const auto spec = sim::parseFaultSpec(f); !spec) {
      std::fprintf(stderr, "apscr dry-run: %s\n", spec.status().message().c_str());
      return kExitBadInput;
    }
  }
  const std::filesystem::path dir = selfDir();
  const std::filesystem::path onboard = dir / "apscr-onboard";
  if (!std::filesystem::exists(onboard)) {
    std::fprintf(stderr, "apscr dry-run: %s not found beside apscr\n", onboard.c_str());
    return 1;
  }
  if (!o.hardware.empty() && !o.faults.empty()) {
    std::fprintf(stderr,
                 "apscr dry-run: --fault needs the built-in plant (a fault due at a phase is "
                 "injected by the robot's own simulator); with --hardware io-sim, inject faults "
                 "on apscr-io-sim's standard input (README, apscr-io-sim)\n");
    return kExitBadInput;
  }
  // The I/O board's simulator, serving Modbus TCP on loopback, in lockstep with the robot.
  pid_t board = -1;
  int board_stdin = -1;
  std::string board_endpoint;
  const std::filesystem::path board_summary =
      std::filesystem::temp_directory_path() /
      ("apscr-dry-run-board-" + std::to_string(getpid()) + ".json");
  const auto stopBoard = [&]() -> int {
    if (board <= 0) return 0;
    if (board_stdin >= 0) {
      (void)!write(board_stdin, "quit\n", 5);
      close(board_stdin);
      board_stdin = -1;
    }
    const int rc = waitExit(board);
    board = -1;
    return rc;
  };
  if (o.hardware == "io-sim") {
    const std::filesystem::path io_sim = dir / "apscr-io-sim";
    if (!std::filesystem::exists(io_sim)) {
      std::fprintf(stderr, "apscr dry-run: %s not found beside apscr\n", io_sim.c_str());
      return 1;
    }
    const int port = freeLoopbackPort();
    if (port <= 0) {
      std::perror("apscr dry-run: no free loopback port");
      return 1;
    }
    std::array<int, 2> in{};
    // Close-on-exec from the start: only the board has the read end (as its stdin), and no
    // child holds the write end, so the board sees EOF the moment this process ends.
    if (pipe2(in.data(), O_CLOEXEC) != 0) {
      std::perror("apscr dry-run: pipe");
      return 1;
    }
    board = spawn(
        io_sim,
        {"--tcp", "127.0.0.1:" + std::to_string(port), "--lockstep-ms", std::to_string(kLockstepMs),
         "--strip", o.strip, "--summary", board_summary.string(), "--exit-with-stdin"},
        -2, o.quiet, in[0]);
    close(in[0]);
    board_stdin = in[1];
    if (board < 0) return 1;
    // Until the board listens (or has died).
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    bool up = false;
    while (!up && std::chrono::steady_clock::now() < until) {
      int status = 0;
      if (waitpid(board, &status, WNOHANG) == board) {
        board = -1;
        std::fprintf(stderr, "apscr dry-run: apscr-io-sim exited before it served\n");
        return 1;
      }
      up = acceptsConnections(port);
      if (!up) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!up) {
      std::fprintf(stderr, "apscr dry-run: apscr-io-sim did not listen on 127.0.0.1:%d in 10 s\n",
                   port);
      kill(board, SIGTERM);
      (void)stopBoard();
      return 1;
    }
    board_endpoint = "modbus-tcp:127.0.0.1:" + std::to_string(port);
  }
  // A private partition: a rehearsal never talks to a real robot or station.
  const std::string partition = "dry-run-" + std::to_string(getpid());
  std::vector<std::string> link = {"--domain", std::to_string(o.domain), "--partition", partition};
  if (!o.dds_config.empty()) {
    link.push_back("--dds-config");
    link.push_back(o.dds_config);
  }
  char time_scale[32], crane[32], delay[32], max_plant[32];
  std::snprintf(time_scale, sizeof time_scale, "%g", o.time_scale);
  std::snprintf(crane, sizeof crane, "%g", o.crane_capacity_t);
  std::snprintf(delay, sizeof delay, "%g", o.operator_delay_s);
  std::snprintf(max_plant, sizeof max_plant, "%g", o.max_plant_s);
  std::vector<std::string> robot_args = {"--dry-run",        "--strip",       o.strip,
                                         "--crane-capacity", crane,           "--time-scale",
                                         time_scale,         "--max-plant-s", max_plant};
  if (board_endpoint.empty()) {
    char scale[32];
    std::snprintf(scale, sizeof scale, "%g", o.encoder_scale_error);
    robot_args.insert(robot_args.begin(),
                      {"--sim", "--sim-encoder-scale-error", scale, "--sim-encoder-seed",
                       std::to_string(o.encoder_seed), "--forward-camera-every", "0"});
    if (!o.localize) robot_args.insert(robot_args.begin() + 1, {"--camera-every", "0"});
  } else {
    robot_args.insert(robot_args.begin(),
                      {"--hardware", board_endpoint, "--board-is-simulated", "--insecure",
                       "--control-tick-ms", std::to_string(kLockstepMs)});
  }
  for (const auto& f : o.faults) {
    robot_args.push_back("--fault");
    robot_args.push_back(f);
  }
  robot_args.insert(robot_args.end(), link.begin(), link.end());
  std::array<int, 2> pipe_fds{};
  if (pipe2(pipe_fds.data(), O_CLOEXEC) != 0) {
    std::perror("apscr dry-run: pipe");
    (void)stopBoard();
    return 1;
  }
  const pid_t robot = spawn(onboard, robot_args, pipe_fds[1], o.quiet);
  close(pipe_fds[1]);
  if (robot < 0) {
    (void)stopBoard();
    return 1;
  }
  std::vector<std::string> operator_args = {"operator", "--delay", delay};
  operator_args.insert(operator_args.end(), link.begin(), link.end());
  const pid_t op = spawn(dir / "apscr", operator_args, -1, o.quiet);

  std::string summary;
  std::array<char, 4096> buffer{};
  int operator_exit = -1;  // set if the operator ends before the robot
  for (;;) {
    pollfd p{pipe_fds[0], POLLIN, 0};
    const int ready = poll(&p, 1, 200);
    if (ready > 0) {
      const ssize_t n = read(pipe_fds[0], buffer.data(), buffer.size());
      if (n > 0) {
        summary.append(buffer.data(), static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0 || errno != EINTR) break;
    }
    if (g_stop.load()) {
      kill(robot, SIGTERM);
      g_stop.store(false);
    }
    // The operator must outlive the run; without it the robot would wait for ever.
    int status = 0;
    if (op > 0 && operator_exit < 0 && waitpid(op, &status, WNOHANG) == op) {
      operator_exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      kill(robot, SIGTERM);
    }
  }
  close(pipe_fds[0]);
  const int robot_exit = waitExit(robot);
  const int board_exit = stopBoard();
  if (operator_exit >= 0) {
    std::fprintf(stderr,
                 "apscr dry-run: the scripted operator exited (status %d) before the run "
                 "ended\n",
                 operator_exit);
    return 1;
  }
  if (op > 0) {
    kill(op, SIGTERM);
    (void)waitExit(op);
  }
  if (robot_exit == 2) return kExitBadInput;  // the robot named the bad option on stderr
  if (robot_exit != 0 || summary.empty()) {
    std::fprintf(stderr, "apscr dry-run: the simulated robot exited with status %d\n", robot_exit);
    return 1;
  }
  if (board_endpoint.empty()) {
    std::cout << summary << std::flush;
    return kExitOk;
  }
  // Through the board's simulator: what only the plant knows comes from its summary.
  nlohmann::json out = nlohmann::json::parse(summary, nullptr, false);
  std::ifstream in(board_summary);
  nlohmann::json plant = nlohmann::json::parse(in, nullptr, false);
  in.close();
  std::error_code ec;
  std::filesystem::remove(board_summary, ec);
  if (out.is_discarded() || !out.is_object()) {
    std::fprintf(stderr, "apscr dry-run: the robot's summary is not JSON\n");
    return 1;
  }
  if (board_exit != 0 || plant.is_discarded() || !plant.is_object()) {
    std::fprintf(stderr, "apscr dry-run: apscr-io-sim exited with status %d and no summary\n",
                 board_exit);
    return 1;
  }
  out["strip"]["thickness_m"] = plant["strip"]["thickness_m"];
  const nlohmann::json& kerfs = plant["kerfs"];
  for (nlohmann::json& cut : out["cuts"]) {
    const int index = cut.value("index", 0);
    if (index >= 1 && static_cast<std::size_t>(index) <= kerfs.size()) {
      cut["kerf"] = kerfs[static_cast<std::size_t>(index - 1)];
    }
  }
  out["hardware"] = {{"board", "apscr-io-sim"},
                     {"endpoint", board_endpoint},
                     {"lockstep_ms", kLockstepMs},
                     {"requests", plant["requests"]},
                     {"watchdog_trips", plant["watchdog_trips"]}};
  std::cout << out.dump() << std::endl;
  return kExitOk;
}

}  // namespace

void addDryRunCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<DryRunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "dry-run",
      "Rehearse a strip on the simulated robot with a scripted operator, faster than real time, "
      "and print a JSON summary (cut plan, per-cut phases in plant seconds, faults with how fast "
      "the torch and motion stopped, invariant violations).\n\n"
      "Examples:\n"
      "  apscr dry-run\n"
      "  apscr dry-run --strip 1.5x60x0.15 --crane-capacity 25 --time-scale 200\n"
      "  apscr dry-run --fault flame-loss@2:Preheating4Cutting --fault "
      "obstacle@3:MovingNextCuttingPosition\n"
      "  apscr dry-run --operator-delay 20 | jq .total_s\n"
      "  apscr dry-run --localize --encoder-scale-error 0.01 --time-scale 20 | jq "
      "'.cuts[].kerf.x_m'\n"
      "  apscr dry-run --hardware io-sim --time-scale 20 | jq '.cuts[].duration_s'\n");
  cmd->add_option("--strip", o->strip, "WIDTHxLENGTHxTHICKNESS in metres")->capture_default_str();
  cmd->add_option("--crane-capacity", o->crane_capacity_t, "tonnes")
      ->check(CLI::Range(0.5, 500.0))
      ->capture_default_str();
  cmd->add_option("--time-scale", o->time_scale, "plant seconds per real second")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--operator-delay", o->operator_delay_s,
                  "plant seconds the scripted operator takes to answer")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--fault", o->faults,
                  "inject KIND@CUT:PHASE (repeatable); kinds: flame-loss, flame-sensor-clogged, "
                  "backfire, obstacle, ultrasonic-failure, pressure-drop, stuck-valve, tilt, "
                  "link-loss, estop; CUT from 1; PHASE a behavior name, e.g. StartFiring");
  cmd->add_option("--domain", o->domain, "DDS domain id (on a private partition)")
      ->check(CLI::Range(0, 230));
  cmd->add_option("--dds-config", o->dds_config, "Cyclone DDS configuration file");
  cmd->add_option("--max-plant-s", o->max_plant_s, "give up after this much plant time")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--hardware", o->hardware,
                  "rehearse through the robot's hardware seam: 'io-sim' runs the plant in "
                  "apscr-io-sim (the I/O board's simulator, Modbus TCP on 127.0.0.1) and the "
                  "robot as on a real robot (apscr-onboard --hardware ... --board-is-simulated)")
      ->check(CLI::IsMember({"io-sim"}));
  cmd->add_flag("--localize", o->localize,
                "the simulated ceiling camera and the localization in the loop: the fused pose "
                "positions the robot (without it, the wheels alone do)");
  cmd->add_option("--encoder-scale-error", o->encoder_scale_error,
                  "the simulated travel encoder reads this much long per metre (0.01: 1 %)")
      ->check(CLI::Range(-0.1, 0.1))
      ->capture_default_str();
  cmd->add_option("--encoder-seed", o->encoder_seed, "the travel encoder's slip seed")
      ->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress from the processes on standard error");
  cmd->callback([o, &exit_code] { exit_code = runDryRun(*o); });
}

}  // namespace apscr::cli
