// apscr dry-run end to end: the simulated robot and the scripted operator as two real
// processes on a loopback link, the JSON summary read back.
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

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
           {"--time-scale 0", "time-scale"}}) {
    const DryRunResult run = dryRun(args);
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_NE(run.stderr_text.find(says), std::string::npos) << args << ": " << run.stderr_text;
    EXPECT_TRUE(run.stdout_text.empty()) << args;
  }
}

}  // namespace
}  // namespace apscr
