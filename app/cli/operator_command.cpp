// `apscr operator`: a scripted operator on the link. It starts the autonomous procedure, then
// gives Moving Forward after each preheat (and, with confirm each move on, releases each move)
// whenever the robot asks, after a delay in the robot's plant time. The robot never confirms
// anything itself; this is the dry-run's operator.
#include "apscr/link/station_link.hpp"
#include "commands.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <thread>

namespace apscr::cli {
namespace {

std::atomic<bool> g_operator_stop{false};
void onOperatorSignal(int) { g_operator_stop.store(true); }

struct OperatorOptions {
  link::LinkConfig link;
  double delay_s = 5.0;
  bool start = true;
  double timeout_s = 0.0;
};

int runOperator(OperatorOptions options) {
  std::signal(SIGINT, onOperatorSignal);
  std::signal(SIGTERM, onOperatorSignal);
  if (options.link.identity.empty()) options.link.identity = link::defaultIdentity("operator");
  try {
    link::StationLink station(options.link);
    bool started = !options.start;
    std::string start_id;  // the autonomous-mode command in flight
    auto retry_start_at = std::chrono::steady_clock::now();
    auto start_sent_at = retry_start_at;
    std::string answered_key;      // the request last answered
    std::string asked_key;         // the request being timed
    std::int64_t asked_at_ns = 0;  // plant time it was first seen
    const auto begin = std::chrono::steady_clock::now();
    while (!g_operator_stop.load()) {
      if (options.timeout_s > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count() >
              options.timeout_s) {
        std::fprintf(stderr, "apscr operator: timed out\n");
        return 1;
      }
      for (const core::CommandAck& ack : station.takeAcks()) {
        if (ack.command_id == start_id) {
          start_id.clear();
          if (ack.result == core::AckResult::Accepted) {
            started = true;
          } else {
            retry_start_at = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
          }
        }
        std::fprintf(stderr, "apscr operator: %s %s%s%s\n", ack.command_id.c_str(),
                     std::string(core::ackResultName(ack.result)).c_str(),
                     ack.reason.empty() ? "" : ": ", ack.reason.c_str());
      }
      // A start sent before the link had matched both ways is lost with its answer: after a second
      // without one, the start goes again (a new command; the state shows whether one took).
      if (!start_id.empty() &&
          std::chrono::steady_clock::now() - start_sent_at > std::chrono::seconds(1)) {
        std::fprintf(stderr, "apscr operator: no answer to %s; starting again\n", start_id.c_str());
        start_id.clear();
      }
      // Only against a simulator: the heartbeat says what the robot runs on, and nothing is
      // sent before one has arrived.
      const auto heartbeat = station.lastRobotHeartbeat();
      if (!heartbeat) {
        (void)station.waitForUpdate(station.updateCount(), std::chrono::milliseconds(20));
        continue;
      }
      if (heartbeat->replay) {
        std::fprintf(stderr,
                     "apscr operator: %s is a recording played back (its heartbeat says so), "
                     "not a robot: nothing was sent\n",
                     heartbeat->sender.c_str());
        return kExitBadInput;
      }
      if (!heartbeat->simulated || station.realRobotSeen()) {
        std::fprintf(stderr,
                     "apscr operator: the robot %s is not a simulator, or a robot on real "
                     "hardware is on this partition (its heartbeat says so): the scripted "
                     "operator judges the preheat by itself and "
                     "runs only against apscr-onboard --sim or --board-is-simulated; nothing "
                     "was sent\n",
                     heartbeat->sender.c_str());
        return kExitBadInput;
      }
      const auto state = station.latestState();
      if (state) {
        const core::RobotStatus& st = state->value;
        if (!started && start_id.empty() && st.status == core::ProcedureStatus::NotStarted &&
            st.mode == core::Mode::Idle && std::chrono::steady_clock::now() >= retry_start_at) {
          start_id = station.sendCommand(core::CommandKind::AutonomousMode).command_id;
          start_sent_at = std::chrono::steady_clock::now();
          std::fprintf(stderr, "apscr operator: starting the autonomous procedure\n");
        }
        if (st.awaiting != core::Awaiting::Nothing) {
          const std::string key = std::to_string(st.cut) + "/" +
                                  std::string(st.behavior ? core::behaviorName(*st.behavior) : "") +
                                  "/" + std::string(core::awaitingName(st.awaiting));
          if (key != asked_key) {
            asked_key = key;
            asked_at_ns = st.stamp_ns;
          }
          const double waited_s = static_cast<double>(st.stamp_ns - asked_at_ns) * 1e-9;
          if (key != answered_key && waited_s >= options.delay_s) {
            const core::CommandKind kind = st.awaiting == core::Awaiting::MovingForward
                                               ? core::CommandKind::MovingForward
                                               : core::CommandKind::ReleaseMove;
            core::Status written;
            (void)station.sendCommand(kind, &written);
            if (!written.ok()) {
              // Not marked answered: the next pass sends it again.
              std::fprintf(stderr, "apscr operator: cut %d: %s not sent: %s\n", st.cut,
                           std::string(core::commandKindName(kind)).c_str(),
                           written.message().c_str());
              (void)station.waitForUpdate(station.updateCount(), std::chrono::milliseconds(20));
              continue;
            }
            std::fprintf(stderr, "apscr operator: cut %d: %s after %.1f s\n", st.cut,
                         std::string(core::commandKindName(kind)).c_str(), waited_s);
            answered_key = key;
          }
        }
      }
      (void)station.waitForUpdate(station.updateCount(), std::chrono::milliseconds(20));
    }
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apscr operator: %s\n", e.what());
    return 1;
  }
}

}  // namespace

void addOperatorCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<OperatorOptions>();
  CLI::App* cmd = app.add_subcommand(
      "operator",
      "A scripted operator on the link: starts the procedure, gives Moving Forward after each "
      "preheat (and release-move before each move when the robot's confirm each move is on) "
      "whenever the robot asks, after a delay of plant time. It runs only against "
      "a simulated robot (apscr-onboard --sim or --board-is-simulated, as its heartbeat says) and "
      "exits 2 naming a real one.\n\n"
      "Examples:\n"
      "  apscr operator --delay 5\n"
      "  apscr operator --domain 7 --partition rehearsal --no-start\n");
  cmd->add_option("--delay", options->delay_s,
                  "plant seconds between the robot asking and the answer")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--domain", options->link.domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  cmd->add_option("--partition", options->link.partition, "DDS partition")->capture_default_str();
  cmd->add_option("--dds-config", options->link.dds_config, "Cyclone DDS configuration file");
  cmd->add_flag("!--no-start", options->start, "do not send autonomous-mode at the start");
  cmd->add_option("--timeout", options->timeout_s, "give up after this many real seconds")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([options, &exit_code] { exit_code = runOperator(*options); });
}

}  // namespace apscr::cli
