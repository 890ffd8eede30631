// apscr-onboard --config: the robot's one configuration file, read by the real program.
#include "apscr/core/resources.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace apscr {
namespace {

namespace fs = std::filesystem;

std::string onboard(const std::string& args) { return std::string(APSCR_ONBOARD_EXE) + " " + args; }

/// key path ("procedure.time_scale") -> (value, comment) of a --print-config output.
std::map<std::string, std::pair<std::string, std::string>> parsePrinted(
    const std::vector<std::string>& lines) {
  std::map<std::string, std::pair<std::string, std::string>> out;
  std::string section;
  for (const std::string& line : lines) {
    if (line.empty() || line[0] == '#') continue;
    const bool nested = line.rfind("  ", 0) == 0;
    const std::string body = nested ? line.substr(2) : line;
    const auto colon = body.find(": ");
    if (colon == std::string::npos) {
      section = body.substr(0, body.size() - 1);  // "hardware:"
      continue;
    }
    const std::string key = (nested ? section + "." : "") + body.substr(0, colon);
    std::string rest = body.substr(colon + 2);
    const auto hash = rest.find("  # ");
    const std::string comment = hash == std::string::npos ? "" : rest.substr(hash + 4);
    out[key] = {rest.substr(0, hash), comment};
  }
  return out;
}

class RobotConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("apscr-config-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(RobotConfig, TheShippedFilesReadAndPrintBackTheSame) {
  for (const char* name : {"robot/sim.yaml", "robot/example_robot.yaml"}) {
    const fs::path file = core::findResource(name);
    ASSERT_FALSE(file.empty()) << name;
    const auto first = test::runCommand(onboard("--config " + file.string() + " --print-config"));
    ASSERT_EQ(first.status, 0) << name << ": " << first.stderr_text;
    const auto printed = parsePrinted(first.lines);
    // Read back, the printed configuration is the same configuration.
    std::string text;
    for (const auto& l : first.lines) text += l + "\n";
    const fs::path again = write("again.yaml", text);
    const auto second = test::runCommand(onboard("--config " + again.string() + " --print-config"));
    ASSERT_EQ(second.status, 0) << second.stderr_text;
    const auto reprinted = parsePrinted(second.lines);
    ASSERT_EQ(reprinted.size(), printed.size());
    for (const auto& [key, value] : printed) {
      EXPECT_EQ(reprinted.at(key).first, value.first) << name << ": " << key;
    }
  }
  const auto robot = parsePrinted(
      test::runCommand(onboard("--config " +
                               core::findResource("robot/example_robot.yaml").string() +
                               " --print-config"))
          .lines);
  EXPECT_EQ(robot.at("hardware.endpoint").first, "modbus-rtu:/dev/ttyS1,460800,8N1,unit=1");
  EXPECT_EQ(robot.at("link.insecure").first, "false");
  EXPECT_EQ(robot.at("sim").first, "false");
  // Relative paths are from the file's folder.
  EXPECT_EQ(
      robot.at("hardware.register_map").first,
      fs::absolute(core::findResource("hardware/io_board_v1.yaml")).lexically_normal().string());
  EXPECT_NE(robot.at("hardware.endpoint").second.find("example_robot.yaml:"), std::string::npos);
}

TEST_F(RobotConfig, TheCommandLineOverridesTheFileAndSaysSo) {
  const fs::path file = write(
      "r.yaml", "version: 1\nsim: true\nprocedure:\n  time_scale: 4\n  crane_capacity_t: 12\n");
  const auto run =
      test::runCommand(onboard("--config " + file.string() + " --time-scale 7 --print-config"));
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const auto printed = parsePrinted(run.lines);
  EXPECT_EQ(printed.at("procedure.time_scale").first, "7");
  EXPECT_EQ(printed.at("procedure.time_scale").second.rfind("command line", 0), 0U);
  EXPECT_EQ(printed.at("procedure.crane_capacity_t").first, "12");
  EXPECT_EQ(printed.at("procedure.crane_capacity_t").second.rfind(file.string() + ":5", 0), 0U)
      << printed.at("procedure.crane_capacity_t").second;
  EXPECT_EQ(printed.at("procedure.travel_speed_mps").second.rfind("default", 0), 0U);
  // The file says --sim, the command line says --hardware: the command line wins, no clash.
  const auto hw = test::runCommand(
      onboard("--config " + file.string() + " --hardware modbus-tcp:127.0.0.1:1 --print-config"));
  ASSERT_EQ(hw.status, 0) << hw.stderr_text;
  EXPECT_EQ(parsePrinted(hw.lines).at("sim").first, "false");
  EXPECT_EQ(parsePrinted(hw.lines).at("hardware.endpoint").first, "modbus-tcp:127.0.0.1:1");
  // A rehearsal's file names a simulated board and an open link: a command line naming the
  // hardware takes neither with it.
  const fs::path rehearsal = write("rehearsal.yaml",
                                   "version: 1\nhardware:\n  endpoint: modbus-tcp:127.0.0.1:2\n"
                                   "  board_is_simulated: true\nlink:\n  insecure: true\n");
  const auto real = test::runCommand(onboard("--config " + rehearsal.string() +
                                             " --hardware modbus-rtu:/dev/ttyS1,460800 "
                                             "--print-config"));
  ASSERT_EQ(real.status, 0) << real.stderr_text;
  EXPECT_EQ(parsePrinted(real.lines).at("hardware.board_is_simulated").first, "false");
  EXPECT_EQ(parsePrinted(real.lines).at("link.insecure").first, "false");
  EXPECT_EQ(
      parsePrinted(
          test::runCommand(onboard("--config " + rehearsal.string() + " --print-config")).lines)
          .at("hardware.board_is_simulated")
          .first,
      "true");
}

TEST_F(RobotConfig, TheRobotRunsWithWhatTheFileSays) {
  const std::string partition = "config-test-" + std::to_string(::getpid());
  const fs::path file =
      write("run.yaml", "version: 1\nsim: true\nlink:\n  partition: " + partition +
                            "\nlocalization:\n  camera_every: 0\n");
  const auto run = test::runCommand(onboard("--config " + file.string() + " --duration 0.5"));
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("partition '" + partition + "'"), std::string::npos)
      << run.stderr_text;
}

TEST_F(RobotConfig, AWrongKeyTypeOrRangeIsRefusedNamingTheFileLineAndKey) {
  for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
           {"version: 1\nsim: true\nlocalization:\n  camera_zz: 3\n",
            ":4: unknown key 'localization.camera_zz'"},
           {"version: 1\nsim: true\nlocalisation:\n  camera_z_m: 3\n",
            ":3: unknown key 'localisation'"},
           {"version: 1\nsim: true\nlocalization:\n  camera_z_m: 7\n",
            ":4: localization.camera_z_m: --camera-z: Value 7 not in range"},
           {"version: 1\nsim: true\nprocedure:\n  travel_speed_mps: fast\n",
            ":4: procedure.travel_speed_mps: --speed-mps"},
           {"version: 1\nsim: true\nlocalization:\n  camera_every: [1, 2]\n",
            ":4: localization.camera_every: a single value expected, not a list"},
           {"version: 1\nsim: maybe\n", ":2: sim: true or false expected"},
           {"version: 2\nsim: true\n", ":1: version: this program reads version 1"},
           {"sim: true\n", "'version' is missing"},
           {"version: 1\nsim: true\nprocedure: [1\n", "not YAML"},
           // A relative path is the file's folder's: a missing one is refused, never taken
           // from the bundled resources under the same name.
           {"version: 1\nsim: true\nlocalization:\n  camera: cameras/ir_upward.yml\n",
            ":4: localization.camera: no such file or folder"}}) {
    const fs::path file = write("bad.yaml", text);
    const auto run = test::runCommand(onboard("--config " + file.string() + " --print-config"));
    EXPECT_EQ(run.status, 2) << text;
    EXPECT_NE(run.stderr_text.find(file.string()), std::string::npos)
        << text << ": " << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(says), std::string::npos) << text << ": " << run.stderr_text;
    EXPECT_TRUE(run.lines.empty()) << "printed a configuration it refused";
  }
}

// The ceiling camera is chosen by --ceiling-camera (localization.ceiling_camera): one that cannot
// be used here is refused before anything starts, saying why.
TEST_F(RobotConfig, ACeilingCameraThatCannotBeUsedIsRefusedSayingWhy) {
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--sim --ceiling-camera aravis:Basler-1234 --duration 1",
            "a real camera sees the real ceiling"},
           {"--sim --ceiling-camera mcap:session.mcap --duration 1",
            "a real camera sees the real ceiling"},
           {"--hardware modbus-tcp:127.0.0.1:1 --insecure --board-is-simulated --ceiling-camera "
            "mcap:/nonexistent-apscr.mcap",
            "/nonexistent-apscr.mcap"},
           {"--sim --ceiling-camera folder:/tmp --duration 1",
            "a real camera sees the real ceiling"},
           {"--hardware modbus-tcp:127.0.0.1:1 --insecure --board-is-simulated --ceiling-camera "
            "folder:/nonexistent-apscr",
            "folder /nonexistent-apscr: no such folder"},
           {"--hardware modbus-tcp:127.0.0.1:1 --insecure --board-is-simulated --ceiling-camera "
            "video:/nonexistent.avi",
            "video /nonexistent.avi: no such file"},
           // A recorded camera would position a real robot by another time and place.
           {"--hardware modbus-tcp:127.0.0.1:1 --insecure --ceiling-camera folder:/tmp",
            "needs --board-is-simulated"},
           {"--hardware modbus-tcp:127.0.0.1:1 --insecure --forward-camera tum:/tmp",
            "needs --board-is-simulated"},
           {"--sim --ceiling-camera webcam --duration 1", "unknown; one of sim, aravis-fake"},
           {"--sim --forward-camera kinect --duration 1",
            "unknown; one of sim, tum:DIR, freenect:N, none"},
           {"--sim --forward-camera tum:/nonexistent-apscr-tum --duration 1",
            "TUM sequence /nonexistent-apscr-tum"},
           {"--sim --forward-camera freenect:0 --duration 1", "a real camera sees the real hall"},
           {"--hardware modbus-tcp:127.0.0.1:1 --insecure --forward-camera freenect:one",
            "N is the Kinect's index"},
           {"--hardware modbus-tcp:127.0.0.1:1 --insecure --forward-camera sim",
            "--forward-camera sim needs --sim"},
           // Numbers that are not numbers.
           {"--sim --duration 1 --forward-camera-mount 0.75,0,nan,10", "--forward-camera-mount"},
           {"--sim --duration 1 --record-frames /nonexistent-apscr-frames",
            "--record-frames /nonexistent-apscr-frames: no such folder"},
           {"--sim --duration 1 --stop-trace /nonexistent-apscr/stops.txt",
            "--stop-trace /nonexistent-apscr/stops.txt: cannot be written"},
           {"--hardware modbus-tcp:127.0.0.1:1 --insecure --ceiling-camera aravis-fake",
            "--ceiling-camera aravis-fake needs --sim"}}) {
    const auto run = test::runCommand(onboard(args));
    EXPECT_EQ(run.status, 2) << args << ": " << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(says), std::string::npos) << args << ": " << run.stderr_text;
  }
}

// Every number option refuses NaN and infinities by name, before anything starts: a range
// alone lets NaN through (it compares false with both ends), so `--duration nan` ran forever.
TEST_F(RobotConfig, EveryNumberOptionRefusesWhatIsNotAFiniteNumber) {
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--sim --duration nan", "--duration: 'nan' is not a finite number"},
           {"--sim --duration 1 --speed-mps -nan", "--speed-mps: '-nan' is not a finite number"},
           {"--sim --duration 1 --start-x-m inf", "--start-x-m: 'inf' is not a finite number"},
           {"--sim --duration 1 --purge-s NaN", "--purge-s: 'NaN' is not a finite number"},
           {"--sim --duration 1 --record-ceiling-every nan",
            "--record-ceiling-every: 'nan' is not a finite number"}}) {
    const auto run = test::runCommand(onboard(args));
    EXPECT_EQ(run.status, 2) << args << ": " << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(says), std::string::npos) << args << ": " << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find("simulated plant"), std::string::npos)
        << args << " started: " << run.stderr_text;
  }
  // The help text is unchanged by the check (finite numbers pass: the other tests give them).
  const auto help = test::runCommand(onboard("--help"));
  EXPECT_EQ(help.status, 0);
  std::string text;
  for (const std::string& line : help.lines) text += line + "\n";
  EXPECT_NE(text.find("--duration FLOAT:NONNEGATIVE"), std::string::npos) << text;
  EXPECT_EQ(text.find("finite"), std::string::npos) << text;
}

// The exit summary says what the run cost by subsystem, the cameras' work among it.
TEST_F(RobotConfig, TheExitSummarySaysTheCpuBySubsystem) {
  const auto run = test::runCommand(onboard("--sim --duration 3"));
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const std::size_t at = run.stderr_text.find("CPU (percent of one core): total ");
  ASSERT_NE(at, std::string::npos) << run.stderr_text;
  const std::string line = run.stderr_text.substr(at, run.stderr_text.find('\n', at) - at);
  for (const char* part : {"controller ", "link and loop ", "ceiling capture ",
                           "ceiling detection and solve ", "odometry "}) {
    EXPECT_NE(line.find(part), std::string::npos) << part << " not in: " << line;
  }
  // And what the link did, the ping answers it could not write among it.
  EXPECT_NE(run.stderr_text.find("pings answered, 0 answers not written"), std::string::npos)
      << run.stderr_text;
}

// The cutting tables and the safety limits come from the configuration too: a table that does
// not read is refused naming its file and line; a limit out of its range, naming the key.
TEST_F(RobotConfig, TablesAndLimitsAreReadFromTheFileAndABadOneIsRefused) {
  const fs::path table = write("insertion.csv", "thickness_mm,this is not the table\n1,2\n");
  auto run = test::runCommand(onboard("--sim --duration 1 --insertion-table " + table.string()));
  EXPECT_EQ(run.status, 2) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find(table.string()), std::string::npos) << run.stderr_text;

  const fs::path file =
      write("limits.yaml", "version: 1\nsim: true\nsafety:\n  ignition_attempts: 0\n");
  run = test::runCommand(onboard("--config " + file.string() + " --print-config"));
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.stderr_text.find(":4: safety.ignition_attempts: --ignition-attempts"),
            std::string::npos)
      << run.stderr_text;

  const fs::path good =
      write("good.yaml",
            "version: 1\nsim: true\nsafety:\n  purge_s: 25\n"
            "  station_timeout_ms: 500\nprocedure:\n  insertion_table: " +
                core::findResource("cutting/insertion_table.csv").string() + "\n");
  run = test::runCommand(onboard("--config " + good.string() + " --print-config"));
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const auto printed = parsePrinted(run.lines);
  EXPECT_EQ(printed.at("safety.purge_s").first, "25");
  EXPECT_EQ(printed.at("safety.station_timeout_ms").first, "500");
  EXPECT_NE(printed.at("safety.purge_s").second.find("good.yaml:4"), std::string::npos);
}

}  // namespace
}  // namespace apscr
