// apscr dry-run end to end: the simulated robot and the scripted operator as two real
// processes on a loopback link, the JSON summary read back.
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace apscr {
namespace {

struct DryRunResult {
  int status = -1;
  nlohmann::json summary;
  std::string stdout_text;
  std::string stderr_text;
};

DryRunResult dryRun(const std::string& args) {
  const link::LinkConfig config = test::isolatedLinkConfig("dry-run");
  const std::filesystem::path err = std::filesystem::temp_directory_path() /
                                    ("apscr-dry-run-" + std::to_string(getpid()) + ".txt");
  const std::string command = std::string(APSCR_CLI_EXE) + " dry-run --domain " +
                              std::to_string(config.domain_id) + " " + args + " 2>" + err.string();
  DryRunResult run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), pipe) != nullptr) run.stdout_text += buf;
  const int raw = pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.summary = nlohmann::json::parse(run.stdout_text, nullptr, false);
  std::ifstream e(err);
  run.stderr_text.assign(std::istreambuf_iterator<char>(e), {});
  std::filesystem::remove(err);
  return run;
}

TEST(DryRun, ACleanRunCutsTheWholeStripWithinTheHour) {
  const DryRunResult run = dryRun("--time-scale 500 --operator-delay 5");
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const nlohmann::json& s = run.summary;
  ASSERT_FALSE(s.is_discarded()) << run.stdout_text;
  EXPECT_TRUE(s["completed"].get<bool>()) << s.dump(2);
  EXPECT_LT(s["total_s"].get<double>(), 3600.0);
  EXPECT_EQ(s["plan"]["pieces"], 4);
  ASSERT_EQ(s["cuts"].size(), 3u);
  for (const auto& cut : s["cuts"]) {
    EXPECT_LE(cut["duration_s"].get<double>(), 15 * 60.0) << cut.dump();
    EXPECT_TRUE(cut["kerf"]["through"].get<bool>()) << cut.dump();
    ASSERT_FALSE(cut["phases"].empty());
    double previous_end = 0.0;
    for (const auto& phase : cut["phases"]) {
      EXPECT_LE(phase["start_s"].get<double>(), phase["end_s"].get<double>());
      EXPECT_GE(phase["start_s"].get<double>(), previous_end - 1e-9);
      previous_end = phase["end_s"].get<double>();
    }
  }
  EXPECT_TRUE(s["faults"].empty()) << s["faults"].dump(2);
  EXPECT_TRUE(s["violations"].empty());
}

TEST(DryRun, AFlameLossClosesTheValvesWithinATickAndStopsTheRun) {
  const DryRunResult run = dryRun("--time-scale 500 --fault flame-loss@2:Preheating4Cutting");
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const nlohmann::json& s = run.summary;
  ASSERT_FALSE(s.is_discarded()) << run.stdout_text;
  EXPECT_FALSE(s["completed"].get<bool>());
  ASSERT_EQ(s["status"], "halted") << run.stderr_text;
  ASSERT_FALSE(s["faults"].empty());
  const auto& f = s["faults"][0];
  EXPECT_EQ(f["cause"], "flame-lost");
  EXPECT_EQ(f["cut"], 2);
  EXPECT_EQ(f["phase"], "Preheating4Cutting");
  EXPECT_EQ(f["injected"], "flame-loss");
  EXPECT_LE(f["valves_closed_after_ms"].get<double>(), 20.0);
  EXPECT_TRUE(f["motion_stopped_after_ms"].is_number());
  ASSERT_EQ(s["cuts"].size(), 2u);
  EXPECT_TRUE(s["cuts"][0]["kerf"]["through"].get<bool>());
  EXPECT_TRUE(s["violations"].empty());
}

TEST(DryRun, AStripThickerThan150mmIsRefusedBeforeIgnition) {
  const DryRunResult run = dryRun("--time-scale 200 --strip 1.5x60x0.16");
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const nlohmann::json& s = run.summary;
  ASSERT_FALSE(s.is_discarded()) << run.stdout_text;
  EXPECT_EQ(s["status"], "refused");
  ASSERT_FALSE(s["faults"].empty());
  EXPECT_EQ(s["faults"][0]["cause"], "thickness-refused");
  EXPECT_NE(s["faults"][0]["detail"].get<std::string>().find("150 mm"), std::string::npos);
}

TEST(DryRun, BadOptionsExit2NamingTheProblem) {
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--strip 1.5x60", "WIDTHxLENGTHxTHICKNESS"},
           {"--fault smoke@1:StartFiring", "unknown fault kind 'smoke'"},
           {"--fault flame-loss@0:StartFiring", "cut number from 1"},
           {"--fault flame-loss@1:Cutting", "unknown phase 'Cutting'"},
           {"--time-scale 0", "time-scale"},
           {"--hardware modbus-tcp:10.0.0.1:502", "--hardware"},
           {"--hardware io-sim --fault flame-loss@1:StartFiring",
            "--fault needs the built-in plant"}}) {
    const DryRunResult run = dryRun(args);
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_NE(run.stderr_text.find(says), std::string::npos) << args << ": " << run.stderr_text;
    EXPECT_TRUE(run.stdout_text.empty()) << args;
  }
}

// The same rehearsal through the robot's hardware seam: the plant in apscr-io-sim (Modbus TCP
// on loopback, in lockstep with the robot's ticks), the robot as on a real robot. Same strip,
// same plan, same cuts and phases; every phase the robot runs by itself lasts what it lasts on
// the built-in plant (within 1 %, or a second for the short ones: the two plants draw their
// sensor noise at different instants, and the board carries readings quantized by the register
// map, so a settling check may hold some ticks later), every kerf through, nothing latched. The
// phase that waits for the scripted operator (Preheating4Cutting, which ends on the operator's
// Moving Forward) is left out: at this time scale the board's loop runs as fast as the bus lets
// it (about 100 plant seconds a second), behind its scale, and answers commands between bursts
// of ticks, so the operator's reaction costs it more plant time than the built-in plant. The
// move to each cut is the robot's own and is compared.
TEST(DryRun, ThroughTheIoBoardSimulatorTheCutsMatchTheBuiltInPlant) {
  const std::string strip = "--strip 1.5x40x0.08 --time-scale 300 --operator-delay 5";
  const DryRunResult direct = dryRun(strip);
  ASSERT_EQ(direct.status, 0) << direct.stderr_text;
  const DryRunResult board = dryRun(strip + " --hardware io-sim");
  ASSERT_EQ(board.status, 0) << board.stderr_text;
  const nlohmann::json& a = direct.summary;
  const nlohmann::json& b = board.summary;
  ASSERT_FALSE(b.is_discarded()) << board.stdout_text;
  EXPECT_TRUE(b["completed"].get<bool>()) << b.dump(2);
  EXPECT_EQ(b["plan"]["pieces"], a["plan"]["pieces"]);
  EXPECT_EQ(b["plan"]["cut_x_m"], a["plan"]["cut_x_m"]);
  EXPECT_EQ(b["strip"]["thickness_m"], a["strip"]["thickness_m"]);
  ASSERT_EQ(b["cuts"].size(), a["cuts"].size());
  ASSERT_FALSE(b["cuts"].empty());
  for (std::size_t i = 0; i < a["cuts"].size(); ++i) {
    const nlohmann::json& pa = a["cuts"][i]["phases"];
    const nlohmann::json& pb = b["cuts"][i]["phases"];
    ASSERT_EQ(pb.size(), pa.size()) << "cut " << i + 1;
    for (std::size_t k = 0; k < pa.size(); ++k) {
      ASSERT_EQ(pb[k]["name"], pa[k]["name"]) << "cut " << i + 1;
      const std::string name = pa[k]["name"];
      if (name == "Preheating4Cutting") continue;
      const double da = pa[k]["end_s"].get<double>() - pa[k]["start_s"].get<double>();
      const double db = pb[k]["end_s"].get<double>() - pb[k]["start_s"].get<double>();
      EXPECT_NEAR(db, da, std::max(1.0, 0.01 * da)) << "cut " << i + 1 << " " << name;
    }
    EXPECT_TRUE(b["cuts"][i]["kerf"]["through"].get<bool>()) << b["cuts"][i].dump();
  }
  EXPECT_TRUE(b["faults"].empty()) << b["faults"].dump(2);
  EXPECT_TRUE(b["violations"].is_null()) << "the invariant monitor needs the plant in-process";
  EXPECT_EQ(b["hardware"]["board"], "apscr-io-sim");
  EXPECT_EQ(b["hardware"]["endpoint"].get<std::string>().rfind("modbus-tcp:127.0.0.1:", 0), 0U);
  // Four transactions a tick, for every tick of the run.
  const double ticks = b["total_s"].get<double>() / 0.020;
  EXPECT_GE(b["hardware"]["requests"].get<double>(), 4.0 * ticks * 0.99);
}

}  // namespace
}  // namespace apscr
