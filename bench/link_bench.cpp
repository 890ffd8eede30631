// The robot link's round trips between two processes, against ddsperf's ping-pong measured in
// the same run on the same machine and the same loopback configuration:
//   1. ddsperf pong + ddsperf ping (back to back, reliable, listener): the peer's median.
//   2. StationLink::ping to a real apscr-onboard --sim (its link layer answers on DDS's thread),
//      back to back, without and with the camera stream (10 Hz frames of 75 kB).
//   3. Operator command to acknowledgement through the onboard loop, without and with video.
//   4. Emergency stop from the station's call to the supervisor's latch (1000 trials).
// JSON lines, then a summary line with the ratios. Usage: link_bench [--quick]
#include "apscr/link/station_link.hpp"
#include "bench_child.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

using apscr::bench::Child;

struct Stats {
  std::size_t count = 0;
  std::size_t lost = 0;
  double median_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

Stats stats(std::vector<double> us, std::size_t lost) {
  Stats s;
  s.count = us.size() + lost;
  s.lost = lost;
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  s.median_us = us[us.size() / 2];
  s.p99_us = us[std::min(us.size() - 1, static_cast<std::size_t>(0.99 * (us.size() - 1) + 0.5))];
  s.max_us = us.back();
  return s;
}

void print(const std::string& name, const Stats& s) {
  std::cout << nlohmann::json{{"bench", name},      {"count", s.count},
                              {"lost", s.lost},     {"median_us", s.median_us},
                              {"p99_us", s.p99_us}, {"max_us", s.max_us}}
                   .dump()
            << std::endl;
}

// ddsperf ping-pong: the median and p99 of every per-second report after the first.
std::optional<Stats> ddsperfPingPong(const std::string& config, int domain, int seconds) {
  setenv("CYCLONEDDS_URI", ("file://" + config).c_str(), 1);
  Child pong({"ddsperf", "-i", std::to_string(domain), "pong"});
  std::this_thread::sleep_for(milliseconds(500));
  const std::string cmd =
      "ddsperf -i " + std::to_string(domain) + " -D " + std::to_string(seconds + 1) + " ping 2>&1";
  FILE* out = popen(cmd.c_str(), "r");
  unsetenv("CYCLONEDDS_URI");
  if (out == nullptr) return std::nullopt;
  const std::regex line(
      R"(50% ([0-9.]+)us 90% [0-9.]+us 99% ([0-9.]+)us max ([0-9.]+)us cnt (\d+))");
  std::vector<double> medians;
  std::vector<double> p99s;
  double max_us = 0.0;
  std::size_t count = 0;
  char buf[1024];
  int reports = 0;
  while (std::fgets(buf, sizeof buf, out) != nullptr) {
    std::cmatch m;
    if (!std::regex_search(buf, m, line)) continue;
    if (++reports == 1) continue;  // the first second includes discovery
    medians.push_back(std::stod(m[1]));
    p99s.push_back(std::stod(m[2]));
    max_us = std::max(max_us, std::stod(m[3]));
    count += std::stoul(m[4]);
  }
  pclose(out);
  if (medians.empty()) return std::nullopt;
  std::sort(medians.begin(), medians.end());
  std::sort(p99s.begin(), p99s.end());
  Stats s;
  s.count = count;
  s.median_us = medians[medians.size() / 2];
  s.p99_us = p99s[p99s.size() / 2];
  s.max_us = max_us;
  return s;
}

struct Robot {
  apscr::link::LinkConfig config;
  std::unique_ptr<Child> process;
  std::unique_ptr<apscr::link::StationLink> station;
};

Robot startRobot(const std::string& onboard, int domain, bool video) {
  Robot r;
  r.config.domain_id = domain;
  r.config.partition = "link-bench-" + std::to_string(getpid()) + (video ? "-video" : "");
  r.config.identity = "link-bench-station";
  std::vector<std::string> args{onboard,
                                "--sim",
                                "--domain",
                                std::to_string(domain),
                                "--partition",
                                r.config.partition,
                                "--forward-camera-every",
                                "0"};
  if (!video) {
    args.emplace_back("--camera-every");
    args.emplace_back("0");
  }
  r.process = std::make_unique<Child>(args);
  r.station = std::make_unique<apscr::link::StationLink>(r.config);
  const auto deadline = Clock::now() + milliseconds(15000);
  while (Clock::now() < deadline &&
         !(r.station->pingMatched() && r.station->commandsMatched() && r.station->latestState() &&
           (!video || r.station->latestFrame()))) {
    std::this_thread::sleep_for(milliseconds(10));
  }
  std::this_thread::sleep_for(milliseconds(300));
  return r;
}

Stats pings(apscr::link::StationLink& station, int n) {
  for (int i = 0; i < 200; ++i) (void)station.ping(milliseconds(200));  // warm-up
  std::vector<double> us;
  std::size_t lost = 0;
  for (int i = 0; i < n; ++i) {
    if (const auto rtt = station.ping(milliseconds(1000))) {
      us.push_back(std::chrono::duration<double, std::micro>(*rtt).count());
    } else {
      ++lost;
    }
  }
  return stats(std::move(us), lost);
}

Stats commands(apscr::link::StationLink& station, int n) {
  std::vector<double> us;
  std::size_t lost = 0;
  for (int i = 0; i < n; ++i) {
    (void)station.takeAcks();
    const auto sent_at = Clock::now();
    const auto command = station.sendCommand(apscr::core::CommandKind::Pause);  // rejected: idle
    bool answered = false;
    while (!answered && Clock::now() - sent_at < milliseconds(1000)) {
      for (const auto& ack : station.takeAcks()) answered |= ack.command_id == command.command_id;
      if (!answered) (void)station.waitForUpdate(station.updateCount(), milliseconds(1));
    }
    if (answered) {
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - sent_at).count());
    } else {
      ++lost;
    }
    // Spread over the loop's phase: the answer waits for the next loop iteration.
    std::this_thread::sleep_for(milliseconds(7 + i % 13));
  }
  return stats(std::move(us), lost);
}

// Emergency stop from the station's call to the robot's answer that its supervisor latched the
// stop (the answer is sent after the stop reached the plant), then a reset; at random phases
// of the onboard loop.
Stats emergencyStops(apscr::link::StationLink& station, int n) {
  std::vector<double> us;
  std::size_t lost = 0;
  const auto await = [&](const apscr::core::OperatorCommand& command) {
    const auto until = Clock::now() + milliseconds(1000);
    while (Clock::now() < until) {
      for (const auto& ack : station.takeAcks()) {
        if (ack.command_id == command.command_id) return ack.result;
      }
      (void)station.waitForUpdate(station.updateCount(), milliseconds(1));
    }
    return apscr::core::AckResult::Rejected;
  };
  for (int i = 0; i < n; ++i) {
    (void)station.takeAcks();
    const auto sent_at = Clock::now();
    const auto stop = station.sendCommand(apscr::core::CommandKind::EmergencyStop);
    if (await(stop) == apscr::core::AckResult::Accepted) {
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - sent_at).count());
    } else {
      ++lost;
    }
    (void)await(station.sendCommand(apscr::core::CommandKind::Reset));
    std::this_thread::sleep_for(std::chrono::microseconds(300 + (i * 7919) % 5000));
  }
  return stats(std::move(us), lost);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe");
  const std::string onboard = (exe.parent_path() / "apscr-onboard").string();
  const std::string config = APSCR_LOOPBACK_CONFIG;
  const int base_domain = 150 + static_cast<int>(getpid() % 40);
  const int n_pings = quick ? 2000 : 20000;
  const int n_commands = quick ? 60 : 300;

  const std::optional<Stats> peer = ddsperfPingPong(config, base_domain, quick ? 3 : 6);
  if (!peer) {
    std::fprintf(stderr,
                 "link_bench: ddsperf gave no ping-pong figures (is cyclonedds-tools "
                 "installed?)\n");
    return 1;
  }
  print("ddsperf_ping_pong", *peer);

  Stats quiet_ping;
  Stats quiet_cmd;
  Stats estop;
  {
    Robot r = startRobot(onboard, base_domain + 1, false);
    quiet_ping = pings(*r.station, n_pings);
    quiet_cmd = commands(*r.station, n_commands);
    estop = emergencyStops(*r.station, 1000);
  }
  print("link_ping", quiet_ping);
  print("command_ack", quiet_cmd);
  print("emergency_stop", estop);
  Stats video_ping;
  Stats video_cmd;
  std::uint64_t frames = 0;
  {
    Robot r = startRobot(onboard, base_domain + 2, true);
    const auto before = r.station->latestFrame();
    video_ping = pings(*r.station, n_pings);
    video_cmd = commands(*r.station, n_commands);
    const auto after = r.station->latestFrame();
    frames = before && after && after->robot_ns > before->robot_ns ? 1 : 0;
  }
  print("link_ping_with_video", video_ping);
  print("command_ack_with_video", video_cmd);
  const double ratio = quiet_ping.median_us / peer->median_us;
  std::cout << nlohmann::json{{"bench", "link_summary"},
                              {"ping_median_vs_ddsperf", ratio},
                              {"ping_median_target", 2.0},
                              {"ping_p99_with_video_us", video_ping.p99_us},
                              {"ping_p99_target_us", 1000.0},
                              {"command_median_ms", quiet_cmd.median_us / 1000.0},
                              {"command_median_with_video_ms", video_cmd.median_us / 1000.0},
                              {"command_p99_ms", quiet_cmd.p99_us / 1000.0},
                              {"command_p99_with_video_ms", video_cmd.p99_us / 1000.0},
                              {"video_flowing", frames > 0},
                              {"emergency_stop_p99_ms", estop.p99_us / 1000.0},
                              {"emergency_stop_target_ms", 10.0},
                              {"emergency_stops", estop.count},
                              {"lost",
                               quiet_ping.lost + video_ping.lost + quiet_cmd.lost + video_cmd.lost}}
                   .dump()
            << std::endl;
  std::printf(
      "link round trip median %.1f us = %.2fx ddsperf's %.1f us (target <= 2x); p99 with "
      "video %.1f us (target < 1000 us); command to acknowledgement median %.1f ms, "
      "%.1f ms with video\n",
      quiet_ping.median_us, ratio, peer->median_us, video_ping.p99_us, quiet_cmd.median_us / 1000.0,
      video_cmd.median_us / 1000.0);
  return 0;
}
