#include "test_support.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace apscr::test {

ChildProcess::ChildProcess(const std::string& program, const std::vector<std::string>& args) {
  std::vector<std::string> all{program};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Killed with this process, even when it dies by a signal or a timeout's SIGKILL (ctest),
  // so a test that does not come back leaves no simulator loading the machine. (Tied to the
  // creating thread: tests make their children on the thread that keeps them.)
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("cannot start " + program);
  if (pid_ == 0) {
    // Only async-signal-safe calls between fork and exec.
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
    execve(program.c_str(), argv.data(), environ);
    _exit(127);
  }
}

ChildProcess::~ChildProcess() { (void)stop(); }

bool ChildProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
    return false;
  }
  return true;
}

int ChildProcess::stop(std::chrono::milliseconds timeout) {
  if (!running()) return status_;
  kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!running()) return status_;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
  pid_ = -1;
  status_ = -1;
  return -1;
}

link::LinkConfig isolatedLinkConfig(const std::string& identity) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info != nullptr
                               ? std::string(info->test_suite_name()) + "." + info->name()
                               : std::string("none");
  link::LinkConfig config;
  config.domain_id = 10 + static_cast<int>(std::hash<std::string>{}(name) % 200);
  config.partition = "test-" + std::to_string(getpid());
  config.identity = identity;
  return config;
}

std::vector<std::string> linkArgs(const link::LinkConfig& config) {
  return {"--domain", std::to_string(config.domain_id), "--partition", config.partition};
}

CommandRun runCommand(const std::string& command_line) {
  static int counter = 0;
  const std::filesystem::path err =
      std::filesystem::temp_directory_path() /
      ("apscr-test-stderr-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".txt");
  const std::string command = command_line + " 2>" + err.string();
  CommandRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::string text;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), pipe) != nullptr) text += buf;
  const int raw = pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) run.lines.push_back(line);
  std::ifstream e(err);
  run.stderr_text.assign(std::istreambuf_iterator<char>(e), {});
  std::filesystem::remove(err);
  return run;
}

ScratchDir::ScratchDir(const std::string& name) {
  static std::atomic<int> made{0};
  path_ = std::filesystem::temp_directory_path() /
          ("apscr-" + name + "-" + std::to_string(getpid()) + "-" + std::to_string(made++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace apscr::test
