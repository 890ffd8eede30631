#pragma once
// Helpers shared by the tests: child processes and a link of the test's own.

#include "apscr/link/link_config.hpp"
#include "apscr/link/samples.hpp"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace apscr::test {

/// A program started as a real child process; stopped (SIGTERM, then SIGKILL after a
/// bounded wait) when destroyed.
class ChildProcess {
 public:
  ChildProcess(const std::string& program, const std::vector<std::string>& args);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Sends SIGTERM and waits up to `timeout`; returns the exit status, or -1 when it had to be
  /// killed.
  int stop(std::chrono::milliseconds timeout = std::chrono::milliseconds(3000));
  [[nodiscard]] bool running();
  [[nodiscard]] int pid() const { return pid_; }

 private:
  int pid_ = -1;
  int status_ = -1;
};

/// What a shell command printed and how it ended.
struct CommandRun {
  int status = -1;                 ///< exit status; -1 when it did not exit normally
  std::vector<std::string> lines;  ///< standard output, by line
  std::string stderr_text;
};
/// Runs `command_line` through the shell and waits for it.
[[nodiscard]] CommandRun runCommand(const std::string& command_line);

/// A LinkConfig of this test alone: a DDS domain derived from the running test's name and a
/// partition unique to this process, on the project's loopback configuration.
[[nodiscard]] link::LinkConfig isolatedLinkConfig(const std::string& identity);

/// The arguments that put a child process on the same link.
[[nodiscard]] std::vector<std::string> linkArgs(const link::LinkConfig& config);

/// The test as a station's window thread holding a teleoperation input: sets it on `station`
/// again every 30 ms from a thread of its own (as the window's refresh does), until released
/// or destroyed; then one let-go.
template <typename Station>
class HeldTeleop {
 public:
  HeldTeleop(Station& station, link::TeleopInput input) : station_(station), input_(input) {
    station_.setTeleop(input_);
    thread_ = std::thread([this] {
      while (!stop_.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        std::lock_guard lock(mutex_);
        if (!stop_.load()) station_.setTeleop(input_);
      }
    });
  }
  ~HeldTeleop() { release(); }
  HeldTeleop(const HeldTeleop&) = delete;
  HeldTeleop& operator=(const HeldTeleop&) = delete;
  void set(link::TeleopInput input) {
    std::lock_guard lock(mutex_);
    input_ = input;
    station_.setTeleop(input_);
  }
  /// Stops saying it without letting go: as a frozen window would.
  void freeze() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  void release() {
    freeze();
    if (!released_) station_.setTeleop({});
    released_ = true;
  }
  /// Stops saying it and never touches the station again (before the station goes away).
  void abandon() {
    freeze();
    released_ = true;
  }

 private:
  Station& station_;
  link::TeleopInput input_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  bool released_ = false;
  std::thread thread_;
};

/// A folder of the test's own under the system's temporary folder, made empty and removed with
/// everything in it when it goes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const {
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

/// Polls `condition` every 10 ms until it holds (true) or `timeout` passes (false).
template <typename Condition>
[[nodiscard]] bool waitFor(Condition&& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace apscr::test
