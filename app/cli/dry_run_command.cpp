// `apscr dry-run`: a rehearsal of a strip before the real cut, and the project's end-to-end
// check. It starts the simulated robot (apscr-onboard --sim --dry-run) and a scripted operator
// (apscr operator) as two processes on a private partition of the loopback link, waits for the
// run to end, and prints the robot's JSON summary.
#include "apscr/behaviors/cut_plan.hpp"
#include "apscr/sim/simulated_robot.hpp"
#include "commands.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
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
};

std::filesystem::path selfDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : exe.parent_path();
}

/// Starts a program; its stdout goes to `stdout_fd` when >= 0, stderr to /dev/null if quiet.
pid_t spawn(const std::filesystem::path& program, const std::vector<std::string>& args,
            int stdout_fd, bool quiet) {
  std::vector<std::string> all = {program.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdout_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stdout_fd, STDOUT_FILENO);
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

int runDryRun(const DryRunOptions& o) {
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
  std::vector<std::string> robot_args = {
      "--sim",        "--dry-run", "--camera-every",   "0",
      "--strip",      o.strip,     "--crane-capacity", crane,
      "--time-scale", time_scale,  "--max-plant-s",    max_plant};
  for (const auto& f : o.faults) {
    robot_args.push_back("--fault");
    robot_args.push_back(f);
  }
  robot_args.insert(robot_args.end(), link.begin(), link.end());
  std::array<int, 2> pipe_fds{};
  if (pipe(pipe_fds.data()) != 0) {
    std::perror("apscr dry-run: pipe");
    return 1;
  }
  const pid_t robot = spawn(onboard, robot_args, pipe_fds[1], o.quiet);
  close(pipe_fds[1]);
  if (robot < 0) return 1;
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
    // The operator must outlive the run; without it the robot would wait for ever.
    int status = 0;
    if (op > 0 && operator_exit < 0 && waitpid(op, &status, WNOHANG) == op) {
      operator_exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      kill(robot, SIGTERM);
    }
  }
  close(pipe_fds[0]);
  const int robot_exit = waitExit(robot);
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
  std::cout << summary << std::flush;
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
      "  apscr dry-run --operator-delay 20 | jq .total_s\n");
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
  cmd->add_flag("--quiet", o->quiet, "no progress from the two processes on standard error");
  cmd->callback([o, &exit_code] { exit_code = runDryRun(*o); });
}

}  // namespace apscr::cli
