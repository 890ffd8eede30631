#pragma once
// A program a benchmark starts beside itself (apscr-onboard, ddsperf): a real child process,
// its output discarded, stopped with SIGTERM (then SIGKILL) when it goes out of scope.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace apscr::bench {

class Child {
 public:
  /// `stdout_path`: where its standard output goes (default: discarded).
  explicit Child(std::vector<std::string> argv, const std::string& stdout_path = "/dev/null") {
    pid_ = fork();
    if (pid_ == 0) {
      (void)std::freopen(stdout_path.c_str(), "w", stdout);
      (void)std::freopen("/dev/null", "w", stderr);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      execvp(args[0], args.data());
      _exit(127);
    }
  }
  ~Child() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    for (int i = 0; i < 300; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  /// Waits for the exit; CPU seconds (user + system) and whether it exited with 0.
  std::pair<double, bool> wait() {
    int status = 0;
    rusage ru{};
    wait4(pid_, &status, 0, &ru);
    pid_ = -1;
    const double cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
    return {cpu, WIFEXITED(status) && WEXITSTATUS(status) == 0};
  }
  void killNow() { kill(pid_, SIGKILL); }
  [[nodiscard]] pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
};

}  // namespace apscr::bench
