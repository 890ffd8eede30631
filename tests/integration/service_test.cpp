// apscr-onboard under systemd's protocol, without systemd: this test is the service manager. It
// binds the notification socket (NOTIFY_SOCKET, a datagram socket as systemd's), asks for a
// watchdog (WATCHDOG_USEC) and reads what the real process sends through libsystemd.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace apscr {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

class NotifySocket {
 public:
  NotifySocket()
      : path_(std::filesystem::temp_directory_path() /
              ("apscr-notify-" + std::to_string(::getpid()) + ".sock")) {
    std::filesystem::remove(path_);
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path_.c_str(), sizeof(addr.sun_path) - 1);
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~NotifySocket() {
    if (fd_ >= 0) ::close(fd_);
    std::filesystem::remove(path_);
  }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  [[nodiscard]] bool bound() const { return bound_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  /// The messages that arrive within `window` (each datagram one message).
  std::vector<std::string> receive(milliseconds window) {
    std::vector<std::string> out;
    const auto until = Clock::now() + window;
    while (Clock::now() < until) {
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(until - Clock::now());
      timeval tv{static_cast<time_t>(left.count() / 1'000'000),
                 static_cast<suseconds_t>(left.count() % 1'000'000)};
      (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n > 0) out.emplace_back(buf, static_cast<std::size_t>(n));
    }
    return out;
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool bound_ = false;
};

std::size_t count(const std::vector<std::string>& messages, const std::string& what) {
  std::size_t n = 0;
  for (const auto& m : messages) n += m.find(what) != std::string::npos ? 1 : 0;
  return n;
}

TEST(OnboardService, NotifiesReadinessPetsTheWatchdogFromItsLoopAndSaysWhenItStops) {
  NotifySocket manager;
  ASSERT_TRUE(manager.bound()) << manager.path();
  ::setenv("NOTIFY_SOCKET", manager.path().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "400000", 1);  // 400 ms: pets at most every 100 ms
  auto args = test::linkArgs(test::isolatedLinkConfig("service"));
  args.insert(args.begin(), {"--sim", "--camera-every", "0", "--forward-camera-every", "0"});
  test::ChildProcess onboard(APSCR_ONBOARD_EXE, args);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");

  // Ready once, then petted while the loop runs.
  std::vector<std::string> got;
  const auto until = Clock::now() + milliseconds(15000);
  while (count(got, "READY=1") == 0 && Clock::now() < until) {
    const auto more = manager.receive(milliseconds(200));
    got.insert(got.end(), more.begin(), more.end());
  }
  ASSERT_EQ(count(got, "READY=1"), 1U);
  const auto running = manager.receive(milliseconds(1000));
  EXPECT_GE(count(running, "WATCHDOG=1"), 5U);   // every 100 ms: about 10 in a second
  EXPECT_LE(count(running, "WATCHDOG=1"), 12U);  // rate-limited, not one per 20 ms tick
  EXPECT_EQ(count(running, "READY=1"), 0U);

  // A stopped loop pets nothing (systemd would end the process after WatchdogSec).
  ASSERT_EQ(::kill(onboard.pid(), SIGSTOP), 0);
  (void)manager.receive(milliseconds(50));  // what was in flight
  EXPECT_EQ(count(manager.receive(milliseconds(600)), "WATCHDOG=1"), 0U);
  ASSERT_EQ(::kill(onboard.pid(), SIGCONT), 0);
  EXPECT_GE(count(manager.receive(milliseconds(600)), "WATCHDOG=1"), 2U);

  // SIGTERM: the safe state is written, and systemd is told it stops.
  EXPECT_EQ(onboard.stop(), 0);
  EXPECT_EQ(count(manager.receive(milliseconds(300)), "STOPPING=1"), 1U);
}

}  // namespace
}  // namespace apscr
