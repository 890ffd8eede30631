#pragma once
// Helpers shared by the tests: child processes and a link of the test's own.

#include "apscr/link/link_config.hpp"

#include <chrono>
#include <string>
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

/// A LinkConfig of this test alone: a DDS domain derived from the running test's name and a
/// partition unique to this process, on the project's loopback configuration.
[[nodiscard]] link::LinkConfig isolatedLinkConfig(const std::string& identity);

/// The arguments that put a child process on the same link.
[[nodiscard]] std::vector<std::string> linkArgs(const link::LinkConfig& config);

}  // namespace apscr::test
