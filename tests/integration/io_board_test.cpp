// The robot's I/O board over Modbus, end to end: apscr-io-sim (the board's simulator on the
// real protocol) as a real process, the robot's ModbusHardware against it in this process, and
// apscr-onboard --hardware with a scripted operator running a cut through it, its process
// killed and stopped mid-preheat and mid-cut.
#include "apscr/core/resources.hpp"
#include "apscr/hardware/modbus_hardware.hpp"
#include "apscr/link/station_link.hpp"
#include "apscr/localization/tum_dataset.hpp"
#include "fakenect_writer.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace apscr {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

int freeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  (void)::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t len = sizeof(addr);
  (void)::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

/// One JSON line of apscr-io-sim, with when it arrived here.
struct BoardLine {
  nlohmann::json json;
  Clock::time_point at;
  [[nodiscard]] bool output(const char* name) const { return json["outputs"][name].get<bool>(); }
  [[nodiscard]] bool allSafe() const {
    for (const auto& [k, v] : json["outputs"].items()) {
      if (v.get<bool>()) return false;
    }
    return true;
  }
  [[nodiscard]] bool tripped() const { return json["watchdog_tripped"].get<bool>(); }
};

/// apscr-io-sim as a child process: its standard input for commands, its JSON lines read on a
/// thread of their own.
class IoSim {
 public:
  explicit IoSim(const std::vector<std::string>& args) {
    int in[2];
    int out[2];
    if (::pipe(in) != 0 || ::pipe(out) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(in[0], STDIN_FILENO);
      ::dup2(out[1], STDOUT_FILENO);
      ::close(in[1]);
      ::close(out[0]);
      std::vector<std::string> all{APSCR_IO_SIM_EXE};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (std::string& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      std::_Exit(127);
    }
    ::close(in[0]);
    ::close(out[1]);
    stdin_ = in[1];
    stdout_ = out[0];
    reader_ = std::thread([this] { readLines(); });
  }
  ~IoSim() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
    ::close(stdin_);
    reader_.join();
    ::close(stdout_);
  }
  void send(const std::string& line) {
    const std::string l = line + "\n";
    ASSERT_EQ(::write(stdin_, l.data(), l.size()), static_cast<ssize_t>(l.size()));
  }
  /// Waits for a line after index `from` that satisfies `pred`; its index, or nullopt.
  std::optional<std::size_t> waitFor(const std::function<bool(const BoardLine&)>& pred,
                                     std::size_t from, milliseconds timeout) {
    std::unique_lock lock(mutex_);
    std::optional<std::size_t> found;
    cv_.wait_for(lock, timeout, [&] {
      for (std::size_t k = from; k < lines_.size(); ++k) {
        if (pred(lines_[k])) {
          found = k;
          return true;
        }
      }
      return false;
    });
    return found;
  }
  BoardLine line(std::size_t k) {
    std::lock_guard lock(mutex_);
    return lines_.at(k);
  }
  std::size_t count() {
    std::lock_guard lock(mutex_);
    return lines_.size();
  }

 private:
  void readLines() {
    std::string buffer;
    char chunk[4096];
    while (true) {
      const ssize_t n = ::read(stdout_, chunk, sizeof(chunk));
      if (n <= 0) return;
      const auto now = Clock::now();
      buffer.append(chunk, static_cast<std::size_t>(n));
      for (std::size_t nl; (nl = buffer.find('\n')) != std::string::npos;) {
        const std::string text = buffer.substr(0, nl);
        buffer.erase(0, nl + 1);
        auto json = nlohmann::json::parse(text, nullptr, false);
        if (json.is_discarded()) continue;
        std::lock_guard lock(mutex_);
        lines_.push_back({std::move(json), now});
        cv_.notify_all();
      }
    }
  }
  pid_t pid_ = -1;
  int stdin_ = -1;
  int stdout_ = -1;
  std::thread reader_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<BoardLine> lines_;
};

hardware::RegisterMap defaultMap() {
  return hardware::readRegisterMap(core::findResource("hardware/io_board_v1.yaml"));
}

std::unique_ptr<hardware::ModbusHardware> connect(const std::string& spec) {
  auto endpoint = hardware::parseModbusEndpoint(spec);
  EXPECT_TRUE(endpoint.ok()) << endpoint.status().message();
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto hw = hardware::ModbusHardware::open(*endpoint, defaultMap());
    if (hw) return std::move(*hw);
    std::this_thread::sleep_for(milliseconds(50));
  }
  return nullptr;
}

TEST(IoSim, TheRobotsSideReadsTheSensorsAndTheBoardsWatchdogTripsWhenItStops) {
  const int port = freeLoopbackPort();
  IoSim board({"--tcp", "127.0.0.1:" + std::to_string(port)});
  auto hw = connect("modbus-tcp:127.0.0.1:" + std::to_string(port));
  ASSERT_TRUE(hw);
  core::SteadyTime t{};
  behaviors::SensorFrame s = hw->read(t);
  EXPECT_TRUE(s.igniter_arm_home.valid && s.igniter_arm_home.value);
  EXPECT_TRUE(s.drive_position_m.valid);
  EXPECT_NEAR(s.drive_position_m.value, 0.5, 0.01);  // the simulator's start position
  EXPECT_TRUE(s.fence_front_m.valid);
  EXPECT_FALSE(s.flame.value);
  // Armed by a safe write, then drive power on: the board drives it while the robot toggles.
  behaviors::ActuatorCommand power;
  power.drive_enable = true;
  Clock::time_point last_write{};  // when the board had answered the last toggle
  const auto keepWriting = [&](const behaviors::ActuatorCommand& c, milliseconds for_how_long) {
    const auto until = Clock::now() + for_how_long;
    while (Clock::now() < until) {
      t += milliseconds(10);
      (void)hw->read(t);
      ASSERT_TRUE(hw->write(c, t).ok());
      last_write = Clock::now();
      std::this_thread::sleep_for(milliseconds(10));
    }
  };
  keepWriting(behaviors::ActuatorCommand{}, milliseconds(100));
  keepWriting(power, milliseconds(300));
  const auto on = board.waitFor([](const BoardLine& l) { return l.output("drive_enable"); }, 0,
                                milliseconds(2000));
  ASSERT_TRUE(on) << "the board never drove what the robot wrote";
  const auto tripped = board.waitFor([](const BoardLine& l) { return l.tripped() && l.allSafe(); },
                                     *on, milliseconds(2000));
  ASSERT_TRUE(tripped);
  const double after_ms =
      std::chrono::duration<double, std::milli>(board.line(*tripped).at - last_write).count();
  EXPECT_LT(after_ms, 100.0 + 2.0 + 50.0) << "watchdog 100 ms, poll 2 ms, 50 ms for this machine";
  // The board took the toggle before it answered, so it trips no sooner than 100 ms after.
  EXPECT_GT(after_ms, 99.0) << "the board tripped before its watchdog time";
  EXPECT_EQ(hw->stats().failed, 0u);
}

TEST(IoSim, BusFaultsMarkTheSensorsInvalidAreCountedAndTheBusRecovers) {
  const int port = freeLoopbackPort();
  IoSim board({"--tcp", "127.0.0.1:" + std::to_string(port)});
  auto hw = connect("modbus-tcp:127.0.0.1:" + std::to_string(port) + ",timeout_ms=30");
  ASSERT_TRUE(hw);
  core::SteadyTime t{};
  ASSERT_TRUE(hw->read(t).flame.valid);
  const auto validFor = [&](milliseconds span) {
    int valid = 0;
    int invalid = 0;
    const auto until = Clock::now() + span;
    while (Clock::now() < until) {
      t = Clock::now();  // the robot's clock is the real one here: the retry interval is real
      const behaviors::SensorFrame s = hw->read(t);
      (s.oxygen_pressure_bar.valid && s.flame.valid ? valid : invalid)++;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return std::make_pair(valid, invalid);
  };
  board.send("bus corrupt 0.5");
  std::this_thread::sleep_for(milliseconds(50));
  const auto [v1, i1] = validFor(milliseconds(300));
  EXPECT_EQ(v1, 0) << "a damaged answer was taken as a sample";
  EXPECT_GT(i1, 0);
  EXPECT_GT(hw->stats().failed, 0u);
  board.send("bus late 80 0.5");  // later than the 30 ms the robot waits
  std::this_thread::sleep_for(milliseconds(50));
  const std::uint64_t timeouts = hw->stats().timeouts;
  const auto [v2, i2] = validFor(milliseconds(300));
  EXPECT_EQ(v2, 0);
  EXPECT_GT(hw->stats().timeouts, timeouts);
  board.send("bus drop 0.5");
  std::this_thread::sleep_for(milliseconds(50));
  const auto [v3, i3] = validFor(milliseconds(300));
  EXPECT_EQ(v3, 0);
  EXPECT_GE(hw->stats().disconnects, 1u);
  board.send("bus ok");
  // Reconnected within the retry interval, and every sample valid again.
  std::this_thread::sleep_for(milliseconds(1200));
  const auto [v4, i4] = validFor(milliseconds(300));
  EXPECT_GT(v4, 10) << "failed " << hw->stats().failed << " timeouts " << hw->stats().timeouts
                    << " disconnects " << hw->stats().disconnects << " reconnects "
                    << hw->stats().reconnects << " connected " << hw->stats().connected;
  EXPECT_LE(i4, 2);
  EXPECT_GE(hw->stats().reconnects, 1u);
  (void)i2;
  (void)i3;
}

/// apscr-io-sim, apscr-onboard --hardware against it, and a scripted operator, all on a link of
/// this test's own; the rehearsal 20 times faster than real time with the board in lockstep.
class RobotOnBoard : public ::testing::Test {
 protected:
  /// `real_time`: the board's plant and the robot's clock at real time, no lockstep.
  void start(const std::string& transport, std::vector<std::string> board_args = {},
             bool real_time = false) {
    config_ = test::isolatedLinkConfig("io-board-test");
    std::string spec;
    if (transport == "tcp") {
      const int port = freeLoopbackPort();
      board_args.insert(board_args.begin(), {"--tcp", "127.0.0.1:" + std::to_string(port)});
      spec = "modbus-tcp:127.0.0.1:" + std::to_string(port);
    } else {
      pty_ = (std::filesystem::temp_directory_path() /
              ("apscr-board-" + std::to_string(::getpid()) + "-" + transport))
                 .string();
      board_args.insert(board_args.begin(), {"--rtu-pty", pty_});
      spec = "modbus-rtu:" + pty_ + ",460800,8N1,unit=1";
    }
    board_args.insert(board_args.end(), {"--strip", kStrip});
    if (!real_time) board_args.insert(board_args.end(), {"--lockstep-ms", "10"});
    board_ = std::make_unique<IoSim>(board_args);
    ASSERT_TRUE(test::waitFor([&] { return board_->count() > 0; }, milliseconds(5000)));
    if (!pty_.empty()) {
      ASSERT_TRUE(test::waitFor([&] { return std::filesystem::exists(pty_); }, milliseconds(5000)));
    }
    auto args = test::linkArgs(config_);
    args.insert(args.end(),
                {"--hardware", spec, "--insecure", "--strip", kStrip, "--crane-capacity", "1"});
    // The board is apscr-io-sim: the robot says so on its heartbeat (the scripted operator
    // runs only against a simulated robot), unless the test poses it as a real one.
    if (!as_real_robot_) args.push_back("--board-is-simulated");
    if (!real_time) args.insert(args.end(), {"--time-scale", "20"});
    args.insert(args.end(), onboard_extra_.begin(), onboard_extra_.end());
    onboard_ = std::make_unique<test::ChildProcess>(APSCR_ONBOARD_EXE, args);
    station_ = std::make_unique<link::StationLink>(config_);
    if (as_real_robot_) return;  // the test runs the operator itself
    auto op = test::linkArgs(config_);
    op.insert(op.begin(), "operator");
    op.insert(op.end(), {"--delay", "1"});
    operator_ = std::make_unique<test::ChildProcess>(APSCR_CLI_EXE, op);
  }

  std::optional<core::RobotStatus> waitForState(
      const std::function<bool(const core::RobotStatus&)>& pred, milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (const auto s = station_->latestState(); s && pred(s->value)) return s->value;
      (void)station_->waitForUpdate(station_->updateCount(), milliseconds(50));
    }
    return std::nullopt;
  }

  // 1.8 t of steel for a crane of 1 t: one cut, two pieces.
  static constexpr const char* kStrip = "1.5x3x0.05";
  link::LinkConfig config_;
  bool as_real_robot_ = false;  ///< start the robot without --board-is-simulated, no operator
  std::vector<std::string> onboard_extra_;  ///< more options for apscr-onboard
  std::string pty_;
  std::unique_ptr<IoSim> board_;
  std::unique_ptr<test::ChildProcess> onboard_;
  std::unique_ptr<test::ChildProcess> operator_;
  std::unique_ptr<link::StationLink> station_;
};

void expectAWholeStrip(
    RobotOnBoard& t, IoSim& board,
    const std::function<std::optional<core::RobotStatus>(
        const std::function<bool(const core::RobotStatus&)>&, milliseconds)>& wait) {
  const auto done = wait(
      [](const core::RobotStatus& s) {
        return s.status == core::ProcedureStatus::Finished ||
               s.status == core::ProcedureStatus::Halted || !s.faults.empty();
      },
      milliseconds(150'000));
  ASSERT_TRUE(done) << "the procedure neither finished nor stopped";
  EXPECT_EQ(done->status, core::ProcedureStatus::Finished)
      << (done->faults.empty() ? done->note : done->faults[0].detail);
  EXPECT_GE(done->cuts_done, 1);
  EXPECT_EQ(done->cuts_done, done->cuts);
  // The board really burnt gas and cut: its outputs say so.
  EXPECT_TRUE(board.waitFor([](const BoardLine& l) { return l.output("cutting_oxygen_valve"); }, 0,
                            milliseconds(0)));
  EXPECT_FALSE(board.waitFor([](const BoardLine& l) { return l.tripped(); }, 0, milliseconds(0)))
      << "the watchdog tripped during a healthy run";
  (void)t;
}

// The scripted operator gives Moving Forward by itself: it refuses a robot whose heartbeat says it
// is real (here apscr-onboard on the board's simulator without --board-is-simulated) and sends
// it nothing.
TEST_F(RobotOnBoard, TheScriptedOperatorRefusesARobotThatIsNotASimulator) {
  as_real_robot_ = true;
  start("tcp", {}, /*real_time=*/true);
  ASSERT_TRUE(test::waitFor([&] { return station_->lastRobotHeartbeat().has_value(); },
                            milliseconds(15000)));
  EXPECT_FALSE(station_->lastRobotHeartbeat()->simulated);
  auto op = test::linkArgs(config_);
  std::string command = std::string(APSCR_CLI_EXE) + " operator --delay 0 --timeout 20";
  for (const auto& a : op) command += " " + a;
  const auto run = test::runCommand(command);
  EXPECT_EQ(run.status, 2) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("is not a simulator"), std::string::npos) << run.stderr_text;
  // Nothing was started.
  ASSERT_TRUE(station_->latestState().has_value());
  EXPECT_EQ(station_->latestState()->value.status, core::ProcedureStatus::NotStarted);
  EXPECT_EQ(station_->latestState()->value.mode, core::Mode::Idle);
}

TEST_F(RobotOnBoard, AWholeStripIsCutThroughModbusTcp) {
  start("tcp");
  expectAWholeStrip(*this, *board_,
                    [this](auto pred, milliseconds to) { return waitForState(pred, to); });
}

TEST_F(RobotOnBoard, AWholeStripIsCutThroughModbusRtuOnAPseudoTerminal) {
  start("rtu");
  expectAWholeStrip(*this, *board_,
                    [this](auto pred, milliseconds to) { return waitForState(pred, to); });
}

TEST_F(RobotOnBoard, TheBoardVanishingMidCutLatchesAStopAndNothingReopensWhenItReturns) {
  start("tcp");
  const auto cutting =
      board_->waitFor([](const BoardLine& l) { return l.output("cutting_oxygen_valve"); }, 0,
                      milliseconds(120'000));
  ASSERT_TRUE(cutting);
  board_->send("bus drop 1");
  const auto halted = waitForState([](const core::RobotStatus& s) { return !s.faults.empty(); },
                                   milliseconds(10'000));
  ASSERT_TRUE(halted);
  EXPECT_EQ(halted->status, core::ProcedureStatus::Halted);
  const auto safe =
      board_->waitFor([](const BoardLine& l) { return l.allSafe(); }, *cutting, milliseconds(5000));
  ASSERT_TRUE(safe);
  // The bus is back after a second and the board live again (its watchdog re-armed by the
  // robot's writes, at rest), but no gas and no spark without the operator.
  const auto gas = [](const BoardLine& l) {
    return l.output("master_shutoff") || l.output("lpg_valve") ||
           l.output("preheat_oxygen_valve") || l.output("cutting_oxygen_valve") ||
           l.output("spark");
  };
  const auto tripped =
      board_->waitFor([](const BoardLine& l) { return l.tripped(); }, *safe, milliseconds(5000));
  ASSERT_TRUE(tripped) << "the robot's writes stopped, yet the board's watchdog never tripped";
  EXPECT_TRUE(board_->waitFor([](const BoardLine& l) { return !l.tripped(); }, *tripped + 1,
                              milliseconds(5000)))
      << "the board never took the robot's writes again after the bus returned";
  std::this_thread::sleep_for(milliseconds(2000));
  EXPECT_FALSE(board_->waitFor(gas, *safe + 1, milliseconds(0)))
      << "gas or spark came on again after the bus returned, without a reset";
  const auto still = station_->latestState();
  ASSERT_TRUE(still);
  EXPECT_EQ(still->value.status, core::ProcedureStatus::Halted);
  // Only the operator's reset and resume bring the cut back, and the board burns gas again.
  const std::size_t before = board_->count();
  (void)station_->sendCommand(core::CommandKind::Reset);
  ASSERT_TRUE(waitForState([](const core::RobotStatus& s) { return s.faults.empty(); },
                           milliseconds(5000)));
  (void)station_->sendCommand(core::CommandKind::Resume);
  EXPECT_TRUE(board_->waitFor(gas, before, milliseconds(60'000)))
      << "after reset and resume the board never opened the gas again";
}

/// Kills (or stops) the robot's process when the board shows `moment`, and measures how long
/// until the board has every output safe by its own watchdog.
double killAt(RobotOnBoard& fixture, IoSim& board, test::ChildProcess& onboard,
              const std::function<bool(const BoardLine&)>& moment, int signal) {
  const auto at = board.waitFor(moment, 0, milliseconds(120'000));
  EXPECT_TRUE(at) << "the run never reached the moment";
  if (!at) return -1.0;
  const auto killed_at = Clock::now();
  ::kill(onboard.pid(), signal);
  const auto safe = board.waitFor([](const BoardLine& l) { return l.allSafe() && l.tripped(); },
                                  *at, milliseconds(3000));
  EXPECT_TRUE(safe) << "the board never went safe after signal " << signal;
  if (!safe) return -1.0;
  if (signal == SIGSTOP) ::kill(onboard.pid(), SIGCONT);  // let the fixture stop it
  (void)fixture;
  return std::chrono::duration<double, std::milli>(board.line(*safe).at - killed_at).count();
}

bool preheating(const BoardLine& l) {
  return l.output("master_shutoff") && l.output("lpg_valve") && l.output("preheat_oxygen_valve") &&
         !l.output("cutting_oxygen_valve");
}
bool cutting(const BoardLine& l) { return l.output("cutting_oxygen_valve"); }

// The hardware requirement's test: within the watchdog time plus one poll (100 + 2 ms), with
// 50 ms for the JSON line to reach this process on a loaded 2-core machine.
constexpr double kSafeWithinMs = 100.0 + 2.0 + 50.0;

TEST_F(RobotOnBoard, KilledMidPreheatTheBoardShutsTheGasByItself) {
  start("tcp");
  const double ms = killAt(*this, *board_, *onboard_, preheating, SIGKILL);
  EXPECT_GE(ms, 0.0);
  EXPECT_LT(ms, kSafeWithinMs);
  std::fprintf(stderr, "kill -9 mid-preheat: every output safe after %.1f ms\n", ms);
}

TEST_F(RobotOnBoard, StoppedMidCutTheBoardShutsTheGasByItself) {
  start("tcp");
  const double ms = killAt(*this, *board_, *onboard_, cutting, SIGSTOP);
  EXPECT_GE(ms, 0.0);
  EXPECT_LT(ms, kSafeWithinMs);
  std::fprintf(stderr, "kill -STOP mid-cut: every output safe after %.1f ms\n", ms);
}

TEST_F(RobotOnBoard, TerminatedMidPreheatTheRobotWritesTheSafeStateItselfBeforeTheWatchdog) {
  start("tcp");
  const auto at = board_->waitFor(preheating, 0, milliseconds(120'000));
  ASSERT_TRUE(at);
  const auto sent_at = Clock::now();
  ::kill(onboard_->pid(), SIGTERM);
  const auto safe =
      board_->waitFor([](const BoardLine& l) { return l.allSafe(); }, *at, milliseconds(3000));
  ASSERT_TRUE(safe);
  // The robot's own write, not the board's watchdog: not tripped, and sooner than 100 ms.
  EXPECT_FALSE(board_->line(*safe).tripped()) << "the outputs went safe only by the watchdog";
  const double ms =
      std::chrono::duration<double, std::milli>(board_->line(*safe).at - sent_at).count();
  EXPECT_LT(ms, 100.0);
  std::fprintf(stderr, "SIGTERM mid-preheat: the robot wrote the safe state after %.1f ms\n", ms);
}

TEST_F(RobotOnBoard, AStalledLoopAtRealTimeLatchesAFaultWhenItRunsAgain) {
  start("tcp", {}, /*real_time=*/true);
  ASSERT_TRUE(waitForState([](const core::RobotStatus&) { return true; }, milliseconds(15'000)));
  ASSERT_TRUE(waitForState([](const core::RobotStatus& s) { return s.faults.empty(); },
                           milliseconds(5000)));
  ::kill(onboard_->pid(), SIGSTOP);
  // Past the board's 100 ms watchdog and the robot's 80 ms stall bound, as short as the board
  // needs to notice: the robot must notice too.
  std::this_thread::sleep_for(milliseconds(150));
  ::kill(onboard_->pid(), SIGCONT);
  const auto stalled = waitForState(
      [](const core::RobotStatus& s) {
        for (const auto& f : s.faults) {
          if (f.detail.find("the control loop stalled for") != std::string::npos) return true;
        }
        return false;
      },
      milliseconds(5000));
  ASSERT_TRUE(stalled) << "no stall fault after the process stood still for 150 ms";
  // The board's watchdog went first; after the loop ran on, no gas and no spark.
  const auto trip =
      board_->waitFor([](const BoardLine& l) { return l.tripped(); }, 0, milliseconds(0));
  ASSERT_TRUE(trip);
  std::this_thread::sleep_for(milliseconds(1000));
  EXPECT_FALSE(board_->waitFor(
      [](const BoardLine& l) {
        return l.output("master_shutoff") || l.output("lpg_valve") || l.output("spark");
      },
      *trip, milliseconds(0)));
}

// The forward camera as a Kinect through libfreenect, on a robot that drives its I/O board:
// libfreenect's own playback (fakenect, in place of libfreenect for the robot this test
// starts) plays the real TUM excerpt as the device, and the robot's visual odometry tracks it.
TEST_F(RobotOnBoard, AKinectThroughLibfreenectFeedsTheRobotsVisualOdometry) {
  test::ScratchDir dir("fakenect-robot");
  const localization::TumSequence sequence = localization::readTumSequence(
      std::filesystem::path(APSCR_SOURCE_DIR) / "tests/data/tum_rgbd_fr1_rpy_excerpt");
  cameras::FakenectWriter writer(dir.path());
  std::vector<cameras::FakenectWriter::Pair> pairs;
  for (const localization::TumFrame& f : sequence.frames) {
    const localization::RgbdImages images = localization::loadTumFrame(f);
    std::vector<double> z(images.depth.size());
    for (std::size_t k = 0; k < z.size(); ++k) z[k] = images.depth[k] * images.metres_per_unit;
    cv::Mat rgb;
    cv::cvtColor(cv::imread(f.rgb_path.string(), cv::IMREAD_COLOR), rgb, cv::COLOR_BGR2RGB);
    pairs.push_back(writer.add(f.rgb_stamp_s - sequence.frames[0].rgb_stamp_s, z, rgb));
  }
  // Played back and forth for 40 s (the excerpt is 1.3 s): the camera turns back smoothly at
  // each end, and a slow robot (a sanitizer build on a busy machine) still sees many frames.
  double t = sequence.frames.back().rgb_stamp_s - sequence.frames[0].rgb_stamp_s;
  for (int leg = 1; t < 40.0; ++leg) {
    for (std::size_t k = 1; k < pairs.size(); ++k) {
      t += 1.0 / 30.0;
      writer.again(t, pairs[leg % 2 == 1 ? pairs.size() - 1 - k : k]);
    }
  }
  writer.close();
  ::setenv("FAKENECT_PATH", dir.path().c_str(), 1);
  ::setenv("LD_LIBRARY_PATH", APSCR_FAKENECT_DIR, 1);  // the robot's libfreenect: its playback
  as_real_robot_ = true;  // a live camera: no --board-is-simulated needed
  onboard_extra_ = {"--forward-camera", "freenect:0", "--forward-camera-baseline", "0,0,0"};
  start("tcp", {}, /*real_time=*/true);
  ::unsetenv("LD_LIBRARY_PATH");
  ::unsetenv("FAKENECT_PATH");
  std::optional<link::PoseSample> pose;
  const bool tracked = test::waitFor(
      [&] {
        pose = station_->latestPose();
        return pose && pose->health.vo_frames >= 6;
      },
      milliseconds(30000));
  // The robot stops before the recording's folder goes (fakenect ends its process when a file
  // of the recording disappears under it).
  (void)onboard_->stop();
  ASSERT_TRUE(tracked) << "visual odometry frames: " << (pose ? pose->health.vo_frames : 0);
  EXPECT_LT(pose->health.vo_failures, pose->health.vo_frames / 2);
}

TEST(OnboardHardware, RefusesARegisterMapOrALineThatCannotWork) {
  // A map with a field missing: refused at start naming it.
  const auto dir =
      std::filesystem::temp_directory_path() / ("apscr-map-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ifstream in(core::findResource("hardware/io_board_v1.yaml"));
    std::ofstream out(dir / "bad.yaml");
    for (std::string line; std::getline(in, line);) {
      if (line.find("  spark:") == 0) continue;
      out << line << "\n";
    }
  }
  const auto run =
      test::runCommand(std::string(APSCR_ONBOARD_EXE) +
                       " --hardware modbus-tcp:127.0.0.1:1 --insecure --register-map " +
                       (dir / "bad.yaml").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.stderr_text.find("'outputs' misses 'spark'"), std::string::npos) << run.stderr_text;
  // 115200 baud cannot carry the default map in a 10 ms tick: both numbers named.
  const auto slow = test::runCommand(std::string(APSCR_ONBOARD_EXE) +
                                     " --hardware modbus-rtu:/dev/null,115200,8N1 --insecure");
  EXPECT_EQ(slow.status, 2);
  EXPECT_NE(slow.stderr_text.find("refusing to start"), std::string::npos) << slow.stderr_text;
  EXPECT_NE(slow.stderr_text.find("115200 baud"), std::string::npos);
  EXPECT_NE(slow.stderr_text.find("80 % of the 10 ms tick"), std::string::npos);
  // Timing that cannot keep the board's 100 ms watchdog, or a clock that would stretch every
  // safety timer on a real board: refused before anything is opened.
  // Without DDS Security a robot runs only when told so: refused, naming both ways out.
  const auto unauthenticated =
      test::runCommand(std::string(APSCR_ONBOARD_EXE) + " --hardware modbus-tcp:127.0.0.1:1");
  EXPECT_EQ(unauthenticated.status, 2);
  EXPECT_NE(unauthenticated.stderr_text.find("refusing to run on an unauthenticated link"),
            std::string::npos)
      << unauthenticated.stderr_text;
  EXPECT_NE(unauthenticated.stderr_text.find("--insecure"), std::string::npos);
  // The simulator is implied insecure on the project's loopback configuration only.
  const auto elsewhere = test::runCommand(std::string(APSCR_ONBOARD_EXE) + " --sim --dds-config " +
                                          core::findResource("dds/loopback.xml").string());
  EXPECT_EQ(elsewhere.status, 2);
  EXPECT_NE(elsewhere.stderr_text.find("unauthenticated link"), std::string::npos)
      << elsewhere.stderr_text;
  const std::string onboard =
      std::string(APSCR_ONBOARD_EXE) + " --hardware modbus-tcp:127.0.0.1:1 --insecure";
  const auto long_tick = test::runCommand(onboard + " --control-tick-ms 60");
  EXPECT_EQ(long_tick.status, 2);
  EXPECT_NE(long_tick.stderr_text.find("less than twice in the board's 100 ms"), std::string::npos)
      << long_tick.stderr_text;
  const auto late_stall = test::runCommand(onboard + " --max-stall-ms 150");
  EXPECT_EQ(late_stall.status, 2);
  EXPECT_NE(late_stall.stderr_text.find("must be 10 to 90 ms"), std::string::npos)
      << late_stall.stderr_text;
  const auto scaled = test::runCommand(onboard + " --time-scale 20");
  EXPECT_EQ(scaled.status, 2);
  EXPECT_NE(scaled.stderr_text.find("--board-is-simulated"), std::string::npos)
      << scaled.stderr_text;
  // A rehearsal (--dry-run) never drives a real board; --fault is the built-in plant's.
  const auto rehearsal = test::runCommand(onboard + " --dry-run");
  EXPECT_EQ(rehearsal.status, 2);
  EXPECT_NE(rehearsal.stderr_text.find("--dry-run with --hardware needs --board-is-simulated"),
            std::string::npos)
      << rehearsal.stderr_text;
  const auto fault = test::runCommand(onboard + " --fault flame-loss@1:StartFiring");
  EXPECT_EQ(fault.status, 2);
  EXPECT_NE(fault.stderr_text.find("--fault needs --sim"), std::string::npos) << fault.stderr_text;
  // Neither --sim nor --hardware: told what to pass.
  const auto none = test::runCommand(std::string(APSCR_ONBOARD_EXE));
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.stderr_text.find("--hardware"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace apscr
