// `apscr ping` and `apscr send`: the link seen from a tool, like ping(8) and a one-shot client.
#include "apscr/link/link_monitor.hpp"
#include "apscr/link/station_link.hpp"
#include "commands.hpp"
#include "link_options.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include <unistd.h>

namespace apscr::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Waits until `matched()` holds; false (with a message) when the wait runs out or on Ctrl-C.
template <typename F>
bool waitForRobot(const char* tool, double wait_s, F&& matched) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(wait_s));
  while (!matched()) {
    if (g_stop.load()) return false;
    if (Clock::now() >= deadline) {
      std::fprintf(stderr,
                   "%s: no robot on the link after %.1f s (is apscr-onboard running with the same "
                   "--domain and --partition?)\n",
                   tool, wait_s);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

double percentile(std::vector<double> sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto i = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1) + 0.5);
  return sorted[std::min(i, sorted.size() - 1)];
}

struct PingOptions {
  LinkToolOptions common;
  int count = 10;
  double interval_s = 0.1;
  double timeout_s = 1.0;
  bool json = false;
  bool quiet = false;
};

int runPing(PingOptions o) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (o.common.link.identity.empty()) o.common.link.identity = link::defaultIdentity("ping");
  try {
    link::StationLink station(o.common.link);
    // Matched on this side is not yet matched on the robot's (its answer to a ping sent before
    // it has discovered this tool's reader is lost, under load for up to a second or more): one
    // answered ping, not counted, proves the link both ways before the first counted one.
    if (!waitForRobot("apscr ping", o.common.wait_s, [&] {
          return station.pingMatched() && station.ping(std::chrono::milliseconds(100)).has_value();
        })) {
      return 1;
    }
    const auto timeout = std::chrono::milliseconds(static_cast<int>(o.timeout_s * 1000.0));
    const auto interval =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.interval_s));
    if (!o.json && !o.quiet) {
      std::printf("PING the robot's link (domain %d, partition '%s')\n", o.common.link.domain_id,
                  o.common.link.partition.c_str());
    }
    std::vector<double> rtt_us;
    int sent = 0;
    auto next = Clock::now();
    while (!g_stop.load() && (o.count == 0 || sent < o.count)) {
      const auto rtt = station.ping(timeout);
      ++sent;
      if (rtt) {
        const double us = std::chrono::duration<double, std::micro>(*rtt).count();
        rtt_us.push_back(us);
        if (o.json) {
          std::cout << nlohmann::json{{"seq", sent}, {"rtt_us", us}}.dump() << "\n";
        } else if (!o.quiet) {
          std::printf("reply from the robot: seq=%d time=%.1f us\n", sent, us);
        }
      } else if (o.json) {
        std::cout << nlohmann::json{{"seq", sent}, {"lost", true}}.dump() << "\n";
      } else if (!o.quiet) {
        std::printf("no reply: seq=%d (timeout %.0f ms)\n", sent, o.timeout_s * 1000.0);
      }
      std::fflush(stdout);
      next += interval;
      std::this_thread::sleep_until(next);
    }
    std::vector<double> sorted = rtt_us;
    std::sort(sorted.begin(), sorted.end());
    const int lost = sent - static_cast<int>(rtt_us.size());
    nlohmann::json summary{{"count", sent},
                           {"lost", lost},
                           {"median_us", percentile(sorted, 0.5)},
                           {"p99_us", percentile(sorted, 0.99)},
                           {"max_us", sorted.empty() ? 0.0 : sorted.back()},
                           {"min_us", sorted.empty() ? 0.0 : sorted.front()}};
    if (!o.json && !o.quiet) {
      std::printf("--- %d pings, %d lost; round trip median %.1f us, p99 %.1f us, max %.1f us\n",
                  sent, lost, percentile(sorted, 0.5), percentile(sorted, 0.99),
                  sorted.empty() ? 0.0 : sorted.back());
    }
    std::cout << summary.dump() << std::endl;
    return rtt_us.empty() ? 1 : kExitOk;
  } catch (const link::LinkError& e) {
    std::fprintf(stderr, "apscr ping: %s\n", e.what());
    return kExitBadInput;
  }
}

struct SendOptions {
  LinkToolOptions common;
  std::string kind;
  double timeout_s = 5.0;
  bool preheat_judged = false;  ///< moving-forward only: the sender has judged the preheat
};

// Waits for the answer to `command_id` and prints it as one JSON line (`fields` first); exit
// 0 accepted or done, 1 rejected, 3 no answer within the timeout.
int printAnswer(const char* tool, link::StationLink& station, const std::string& command_id,
                Clock::time_point sent_at, double timeout_s, nlohmann::json fields) {
  const auto deadline = sent_at + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(timeout_s));
  while (!g_stop.load() && Clock::now() < deadline) {
    for (const core::CommandAck& ack : station.takeAcks()) {
      if (ack.command_id != command_id) continue;
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - sent_at).count();
      nlohmann::json out{{"command_id", ack.command_id}};
      out.update(fields);
      out["result"] = std::string(core::ackResultName(ack.result));
      out["reason"] = ack.reason;
      out["round_trip_ms"] = ms;
      std::cout << out.dump() << std::endl;
      return ack.result == core::AckResult::Rejected ? 1 : kExitOk;
    }
    (void)station.waitForUpdate(station.updateCount(), std::chrono::milliseconds(5));
  }
  std::fprintf(stderr,
               "%s: no answer to %s within %.1f s; it may or may not have been executed "
               "(the robot's state says)\n",
               tool, command_id.c_str(), timeout_s);
  return 3;
}

int runSend(SendOptions o) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const std::optional<core::CommandKind> kind = core::parseCommandKind(o.kind);
  if (!kind) {
    std::string names;
    for (int k = 0; k < core::kCommandKindCount; ++k) {
      names +=
          (k ? ", " : "") + std::string(core::commandKindName(static_cast<core::CommandKind>(k)));
    }
    // The old name of the go after preheat: say what it is called now, send nothing.
    const bool renamed = o.kind == core::legacyCommandKindName(core::CommandKind::MovingForward);
    std::fprintf(stderr, "apscr send: unknown command '%s'%s (one of: %s)\n", o.kind.c_str(),
                 renamed ? ": the go after preheat is now moving-forward" : "", names.c_str());
    return kExitBadInput;
  }
  if (*kind == core::CommandKind::MovingForward && !o.preheat_judged) {
    // It opens the cutting oxygen: the one who sends it says they judged the preheat.
    std::fprintf(stderr,
                 "apscr send: moving-forward opens the cutting oxygen and sends the torch across "
                 "the strip; give --preheat-judged to say you have judged the preheat right "
                 "(nothing was sent)\n");
    return kExitBadInput;
  }
  if (o.common.link.identity.empty()) o.common.link.identity = link::defaultIdentity("send");
  try {
    link::StationLink station(o.common.link);
    // The robot refuses commands from a station it has not heard: wait for the match both
    // ways, then for the robot's state (it has our heartbeat by then, sent at 20 Hz).
    if (!waitForRobot("apscr send", o.common.wait_s, [&] {
          return station.commandsMatched() && station.latestState().has_value();
        })) {
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    const auto sent_at = Clock::now();
    core::Status written;
    const core::OperatorCommand command = station.sendCommand(*kind, &written);
    if (!written.ok()) {
      std::fprintf(stderr, "apscr send: %s was not sent: %s\n", o.kind.c_str(),
                   written.message().c_str());
      return 1;
    }
    return printAnswer("apscr send", station, command.command_id, sent_at, o.timeout_s,
                       {{"command", o.kind}});
  } catch (const link::LinkError& e) {
    std::fprintf(stderr, "apscr send: %s\n", e.what());
    return kExitBadInput;
  }
}

struct InjectOptions {
  LinkToolOptions common;
  std::string fault;
  double duration_s = 10.0;
  double timeout_s = 5.0;
};

int runInject(InjectOptions o) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (o.common.link.identity.empty()) o.common.link.identity = link::defaultIdentity("inject");
  try {
    link::StationLink station(o.common.link);
    // The simulator says which faults it has in its static configuration; a real robot has
    // none (and no reader of the requests).
    if (!waitForRobot("apscr inject", o.common.wait_s, [&] {
          return station.staticConfig().has_value() && station.latestState().has_value();
        })) {
      return 1;
    }
    const std::vector<std::string> faults = station.staticConfig()->sim_faults;
    if (faults.empty()) {
      std::fprintf(stderr, "apscr inject: the robot %s is not a simulator; nothing injected\n",
                   station.staticConfig()->robot.c_str());
      return 1;
    }
    if (std::find(faults.begin(), faults.end(), o.fault) == faults.end()) {
      std::string names;
      for (const std::string& f : faults) names += (names.empty() ? "" : ", ") + f;
      std::fprintf(stderr, "apscr inject: unknown fault '%s' (the simulator has: %s)\n",
                   o.fault.c_str(), names.c_str());
      return kExitBadInput;
    }
    if (!waitForRobot("apscr inject", o.common.wait_s,
                      [&] { return station.simFaultsMatched(); })) {
      return 1;
    }
    const auto sent_at = Clock::now();
    core::Status written;
    const core::SimFaultRequest request = station.injectSimFault(o.fault, o.duration_s, &written);
    if (!written.ok()) {
      std::fprintf(stderr, "apscr inject: the request was not sent: %s\n",
                   written.message().c_str());
      return 1;
    }
    return printAnswer("apscr inject", station, request.command_id, sent_at, o.timeout_s,
                       {{"fault", o.fault}, {"duration_s", o.duration_s}});
  } catch (const link::LinkError& e) {
    std::fprintf(stderr, "apscr inject: %s\n", e.what());
    return kExitBadInput;
  }
}

struct TopicsOptions {
  LinkToolOptions common;
  double duration_s = 2.0;
  bool json = false;
};

// Listens for `duration_s`, printing a progress line on a terminal.
void listen(link::LinkMonitor& monitor, double duration_s, std::vector<std::string>* json) {
  const bool tty = isatty(STDERR_FILENO) == 1;
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(duration_s));
  auto next_progress = start;
  while (!g_stop.load() && Clock::now() < end) {
    (void)monitor.wait(50);
    monitor.poll(json);
    if (tty && Clock::now() >= next_progress) {
      const double t = std::chrono::duration<double>(Clock::now() - start).count();
      std::fprintf(stderr, "\rlistening %.1f / %.1f s", t, duration_s);
      next_progress += std::chrono::milliseconds(200);
    }
  }
  if (tty) std::fprintf(stderr, "\r%40s\r", "");
}

int runTopics(TopicsOptions o) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    link::LinkMonitor monitor(o.common.link);
    const auto start = Clock::now();
    listen(monitor, o.duration_s, nullptr);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    for (const link::TopicInfo& t : monitor.topics()) {
      const double rate = elapsed > 0.0 ? static_cast<double>(t.samples) / elapsed : 0.0;
      if (o.json) {
        std::cout << nlohmann::json{{"topic", t.name},
                                    {"type", t.type},
                                    {"publishers", t.publishers},
                                    {"samples", t.samples},
                                    {"rate_hz", rate},
                                    {"dropped_bad", t.dropped_bad}}
                         .dump()
                  << "\n";
      } else {
        std::printf("%-24s %-28s %2u publisher%s %8.1f Hz%s\n", t.name.c_str(), t.type.c_str(),
                    t.publishers, t.publishers == 1 ? " " : "s", rate,
                    t.dropped_bad ? ("  (" + std::to_string(t.dropped_bad) + " bad)").c_str() : "");
      }
    }
    std::cout.flush();
    return kExitOk;
  } catch (const link::LinkError& e) {
    std::fprintf(stderr, "apscr topics: %s\n", e.what());
    return kExitBadInput;
  }
}

struct EchoOptions {
  LinkToolOptions common;
  std::string topic;
  int count = 0;
  double duration_s = 0.0;
};

int runEcho(EchoOptions o) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    link::LinkMonitor monitor(o.common.link, {o.topic});
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(o.duration_s));
    int printed = 0;
    std::vector<std::string> lines;
    while (!g_stop.load() && (o.count == 0 || printed < o.count) &&
           (o.duration_s <= 0.0 || Clock::now() < end)) {
      (void)monitor.wait(100);
      lines.clear();
      monitor.poll(&lines);
      for (const std::string& line : lines) {
        std::cout << line << "\n";
        if (++printed == o.count) break;
      }
      std::cout.flush();
    }
    return printed > 0 || o.count == 0 ? kExitOk : 1;
  } catch (const link::LinkError& e) {
    std::fprintf(stderr, "apscr echo: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace

void addTopicsCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<TopicsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "topics",
      "Lists the link's topics with their types, the publishers discovery matched and the rate\n"
      "seen while listening (like `ros2 topic list -v`). Sends nothing.\n\n"
      "Examples:\n"
      "  apscr topics\n"
      "  apscr topics --duration 5 --json\n");
  cmd->add_option("--duration", options->duration_s, "seconds to listen")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "one JSON line per topic");
  addLinkOptions(cmd, options->common);
  cmd->callback([options, &exit_code] { exit_code = runTopics(*options); });
}

void addEchoCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<EchoOptions>();
  std::string names;
  for (const std::string& n : link::LinkMonitor::topicNames()) names += "  " + n + "\n";
  CLI::App* cmd = app.add_subcommand(
      "echo",
      "Prints a topic's samples as JSON lines as they arrive (like `ros2 topic echo`); camera\n"
      "frames are summarised (size and mean level), not dumped. Sends nothing.\n\nTopics:\n" +
          names +
          "\nExamples:\n"
          "  apscr echo apscr_robot_state --count 1 | jq .faults\n"
          "  apscr echo apscr_pose --duration 10 > poses.jsonl\n"
          "  apscr echo apscr_command_ack\n");
  cmd->add_option("topic", options->topic, "the topic")->required();
  cmd->add_option("-n,--count", options->count, "stop after this many samples (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration", options->duration_s, "stop after this many seconds (0: Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  addLinkOptions(cmd, options->common);
  cmd->callback([options, &exit_code] { exit_code = runEcho(*options); });
}

void addPingCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<PingOptions>();
  CLI::App* cmd = app.add_subcommand(
      "ping",
      "Round trips to the robot's link layer, which answers each ping the moment it arrives.\n"
      "Ends with a JSON line: count, lost, median_us, p99_us, max_us, min_us. Exit 1 when no\n"
      "ping was answered.\n\n"
      "Examples:\n"
      "  apscr ping\n"
      "  apscr ping --count 1000 --interval 0.001 --quiet\n"
      "  apscr ping --count 0 --domain 7 --partition rehearsal    (until Ctrl-C)\n"
      "  apscr ping --json | jq .rtt_us\n");
  cmd->add_option("-c,--count", options->count, "pings to send (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("-i,--interval", options->interval_s, "seconds between pings")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  cmd->add_option("--timeout", options->timeout_s, "seconds to wait for each answer")
      ->check(CLI::Range(0.001, 60.0))
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "one JSON line per ping");
  cmd->add_flag("-q,--quiet", options->quiet, "only the summary line");
  addLinkOptions(cmd, options->common);
  cmd->callback([options, &exit_code] { exit_code = runPing(*options); });
}

void addSendCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<SendOptions>();
  CLI::App* cmd = app.add_subcommand(
      "send",
      "Sends one operator command to the robot and prints its acknowledgement as a JSON line\n"
      "(command_id, command, result, reason, round_trip_ms). Exit 0 accepted or done, 1\n"
      "rejected or no robot, 2 bad input, 3 no answer.\n\n"
      "Commands: moving-forward (the go after preheat: the torch moves across the strip),\n"
      "release-move (with the robot's confirm each move on: drive to the next cut), pause,\n"
      "resume, abort, reset, autonomous-mode, manual-mode, take-control, release-control.\n\n"
      "Examples:\n"
      "  apscr send moving-forward --preheat-judged\n"
      "  apscr send pause\n"
      "  apscr send reset --domain 7 --partition rehearsal\n"
      "  apscr send autonomous-mode --timeout 2\n");
  cmd->add_option("command", options->kind, "the command")->required();
  cmd->add_flag("--preheat-judged", options->preheat_judged,
                "moving-forward only: you have judged the preheat right (it opens the cutting "
                "oxygen)");
  cmd->add_option("--timeout", options->timeout_s, "seconds to wait for the answer")
      ->check(CLI::Range(0.01, 600.0))
      ->capture_default_str();
  addLinkOptions(cmd, options->common);
  cmd->callback([options, &exit_code] { exit_code = runSend(*options); });
}

void addInjectCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<InjectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "inject",
      "Asks the plant simulator (apscr-onboard --sim) to start one of its faults now, for a\n"
      "while of plant time, and prints its answer as a JSON line (command_id, fault,\n"
      "duration_s, result, reason, round_trip_ms). The hazard clears by itself; the fault the\n"
      "robot latched stays until an operator resets it. Exit 0 injected, 1 rejected, no robot\n"
      "or not a simulator, 2 bad input, 3 no answer.\n\n"
      "Faults: flame-loss, flame-sensor-clogged, backfire, obstacle, ultrasonic-failure,\n"
      "pressure-drop, stuck-valve, tilt, link-loss, estop.\n\n"
      "Examples:\n"
      "  apscr inject flame-loss\n"
      "  apscr inject obstacle --duration 30\n"
      "  apscr inject link-loss --duration 2 --domain 7 --partition rehearsal\n");
  cmd->add_option("fault", options->fault, "the fault")->required();
  cmd->add_option("--duration", options->duration_s, "seconds of plant time the hazard lasts")
      ->check(CLI::Range(0.01, core::SimFaultRequest::kMaxDurationS))
      ->capture_default_str();
  cmd->add_option("--timeout", options->timeout_s, "seconds to wait for the answer")
      ->check(CLI::Range(0.01, 600.0))
      ->capture_default_str();
  addLinkOptions(cmd, options->common);
  cmd->callback([options, &exit_code] { exit_code = runInject(*options); });
}

}  // namespace apscr::cli
