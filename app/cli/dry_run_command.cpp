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

std::atomic<bool> g_dry_run_stop{false};
void onStopSignal(int) { g_dry_run_stop.store(true); }

/// `v` as printf's %g writes it.
std::string formatG(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

/// Whether the strip and every fault parse (the reason said on stderr when not).
bool specsParse(const DryRunOptions& o) {
  if (const auto strip = behaviors::parseStripSpec(o.strip); !strip) {
    std::fprintf(stderr, "apscr dry-run: %s\n", strip.status().message().c_str());
    return false;
  }
  for (const std::string& f : o.faults) {
    if (const auto spec = sim::parseFaultSpec(f); !spec) {
      std::fprintf(stderr, "apscr dry-run: %s\n", spec.status().message().c_str());
      return false;
    }
  }
  return true;
}

/// The I/O board's simulator as a child process (--hardware io-sim); none runs when pid <= 0.
struct BoardProcess {
  pid_t pid = -1;
  int stdin_fd = -1;
  /// "modbus-tcp:127.0.0.1:PORT" once it listens; empty: the robot's built-in plant.
  std::string endpoint;
  std::filesystem::path summary;  ///< where it writes what the plant saw (--summary)

  /// Tells it to quit and waits for it: its exit status (0 when none runs).
  int stop() {
    if (pid <= 0) return 0;
    if (stdin_fd >= 0) {
      (void)!write(stdin_fd, "quit\n", 5);
      close(stdin_fd);
      stdin_fd = -1;
    }
    const int rc = waitExit(pid);
    pid = -1;
    return rc;
  }
};

/// Starts apscr-io-sim serving Modbus TCP on a free loopback port, in lockstep with the robot,
/// and waits until it listens: kExitOk, or 1 with the reason said.
int startBoard(const DryRunOptions& o, const std::filesystem::path& dir, BoardProcess& board) {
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
  board.pid = spawn(
      io_sim,
      {"--tcp", "127.0.0.1:" + std::to_string(port), "--lockstep-ms", std::to_string(kLockstepMs),
       "--strip", o.strip, "--summary", board.summary.string(), "--exit-with-stdin"},
      -2, o.quiet, in[0]);
  close(in[0]);
  board.stdin_fd = in[1];
  if (board.pid < 0) return 1;
  // Until the board listens (or has died).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  bool up = false;
  while (!up && std::chrono::steady_clock::now() < until) {
    int status = 0;
    if (waitpid(board.pid, &status, WNOHANG) == board.pid) {
      board.pid = -1;
      std::fprintf(stderr, "apscr dry-run: apscr-io-sim exited before it served\n");
      return 1;
    }
    up = acceptsConnections(port);
    if (!up) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!up) {
    std::fprintf(stderr, "apscr dry-run: apscr-io-sim did not listen on 127.0.0.1:%d in 10 s\n",
                 port);
    kill(board.pid, SIGTERM);
    (void)board.stop();
    return 1;
  }
  board.endpoint = "modbus-tcp:127.0.0.1:" + std::to_string(port);
  return kExitOk;
}

/// The link's arguments for both processes.
std::vector<std::string> linkArgs(const DryRunOptions& o) {
  // A private partition: a rehearsal never talks to a real robot or station.
  const std::string partition = "dry-run-" + std::to_string(getpid());
  std::vector<std::string> link = {"--domain", std::to_string(o.domain), "--partition", partition};
  if (!o.dds_config.empty()) {
    link.push_back("--dds-config");
    link.push_back(o.dds_config);
  }
  return link;
}

/// apscr-onboard's arguments: the built-in plant, or the board at `board_endpoint` when set.
std::vector<std::string> robotArgs(const DryRunOptions& o, const std::string& board_endpoint,
                                   const std::vector<std::string>& link) {
  std::vector<std::string> robot_args = {"--dry-run",
                                         "--strip",
                                         o.strip,
                                         "--crane-capacity",
                                         formatG(o.crane_capacity_t),
                                         "--time-scale",
                                         formatG(o.time_scale),
                                         "--max-plant-s",
                                         formatG(o.max_plant_s)};
  if (board_endpoint.empty()) {
    robot_args.insert(
        robot_args.begin(),
        {"--sim", "--sim-encoder-scale-error", formatG(o.encoder_scale_error), "--sim-encoder-seed",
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
  return robot_args;
}

/// What the robot printed, and the operator's status if it ended before the robot.
struct RobotOutput {
  std::string summary;
  int operator_exit = -1;  // set if the operator ends before the robot
};

/// Reads the robot's standard output (`robot_out`) until it closes. A signal stops the robot,
/// and so does the operator's end.
RobotOutput readRobotOutput(int robot_out, pid_t robot, pid_t op) {
  RobotOutput output;
  std::array<char, 4096> buffer{};
  for (;;) {
    pollfd p{robot_out, POLLIN, 0};
    const int ready = poll(&p, 1, 200);
    if (ready > 0) {
      const ssize_t n = read(robot_out, buffer.data(), buffer.size());
      if (n > 0) {
        output.summary.append(buffer.data(), static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0 || errno != EINTR) break;
    }
    if (g_dry_run_stop.load()) {
      kill(robot, SIGTERM);
      g_dry_run_stop.store(false);
    }
    // The operator must outlive the run; without it the robot would wait for ever.
    int status = 0;
    if (op > 0 && output.operator_exit < 0 && waitpid(op, &status, WNOHANG) == op) {
      output.operator_exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      kill(robot, SIGTERM);
    }
  }
  return output;
}

/// The robot's summary, with the plant's kerfs and the strip's thickness from the board's
/// simulator's summary, printed: the exit status.
int printWithPlant(const std::string& summary, const BoardProcess& board, int board_exit) {
  nlohmann::json out = nlohmann::json::parse(summary, nullptr, false);
  std::ifstream in(board.summary);
  nlohmann::json plant = nlohmann::json::parse(in, nullptr, false);
  in.close();
  std::error_code ec;
  std::filesystem::remove(board.summary, ec);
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
                     {"endpoint", board.endpoint},
                     {"lockstep_ms", kLockstepMs},
                     {"requests", plant["requests"]},
                     {"watchdog_trips", plant["watchdog_trips"]}};
  std::cout << out.dump() << std::endl;
  return kExitOk;
}

int runDryRun(const DryRunOptions& o) {
  // Interrupted (Ctrl-C, SIGTERM): the robot is stopped, and with it the run and the others.
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  // Bad options are refused here, before any process starts.
  if (!specsParse(o)) return kExitBadInput;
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
  BoardProcess board;
  board.summary = std::filesystem::temp_directory_path() /
                  ("apscr-dry-run-board-" + std::to_string(getpid()) + ".json");
  if (o.hardware == "io-sim") {
    if (const int failed = startBoard(o, dir, board); failed != kExitOk) return failed;
  }
  const std::vector<std::string> link = linkArgs(o);
  const std::vector<std::string> robot_args = robotArgs(o, board.endpoint, link);
  std::array<int, 2> pipe_fds{};
  if (pipe2(pipe_fds.data(), O_CLOEXEC) != 0) {
    std::perror("apscr dry-run: pipe");
    (void)board.stop();
    return 1;
  }
  const pid_t robot = spawn(onboard, robot_args, pipe_fds[1], o.quiet);
  close(pipe_fds[1]);
  if (robot < 0) {
    (void)board.stop();
    return 1;
  }
  std::vector<std::string> operator_args = {"operator", "--delay", formatG(o.operator_delay_s)};
  operator_args.insert(operator_args.end(), link.begin(), link.end());
  const pid_t op = spawn(dir / "apscr", operator_args, -1, o.quiet);

  const RobotOutput output = readRobotOutput(pipe_fds[0], robot, op);
  close(pipe_fds[0]);
  const int robot_exit = waitExit(robot);
  const int board_exit = board.stop();
  if (output.operator_exit >= 0) {
    std::fprintf(stderr,
                 "apscr dry-run: the scripted operator exited (status %d) before the run "
                 "ended\n",
                 output.operator_exit);
    return 1;
  }
  if (op > 0) {
    kill(op, SIGTERM);
    (void)waitExit(op);
  }
  if (robot_exit == 2) return kExitBadInput;  // the robot named the bad option on stderr
  if (robot_exit != 0 || output.summary.empty()) {
    std::fprintf(stderr, "apscr dry-run: the simulated robot exited with status %d\n", robot_exit);
    return 1;
  }
  if (board.endpoint.empty()) {
    std::cout << output.summary << std::flush;
    return kExitOk;
  }
  // Through the board's simulator: what only the plant knows comes from its summary.
  return printWithPlant(output.summary, board, board_exit);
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
