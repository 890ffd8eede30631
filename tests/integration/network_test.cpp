// apscr network and the wireless template (resources/dds/wireless.xml): what Cyclone DDS makes
// of a configuration, read from its own trace, and a robot and a station joined through the
// template. The template is filled in with loopback (interface lo, peer 127.0.0.1): nothing here
// leaves this machine.
#include "apscr/link/station_link.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace apscr {
namespace {

const std::filesystem::path kWireless =
    std::filesystem::path(APSCR_SOURCE_DIR) / "resources/dds/wireless.xml";

// The template's receive buffer, asked for at most what this kernel allows (net.core.rmem_max):
// a stock kernel allows less than the 4 MB a robot's link is given.
std::uint64_t allowedReceiveBuffer() {
  std::ifstream in("/proc/sys/net/core/rmem_max");
  std::uint64_t max = 0;
  in >> max;
  return std::min<std::uint64_t>(4U << 20, max > 0 ? max : 212992);
}
const std::string kBuffer =
    "APSCR_DDS_RECEIVE_BUFFER=" + std::to_string(allowedReceiveBuffer()) + "B";

test::CommandRun network(const std::string& env, const std::string& args) {
  return test::runCommand(env + " " + APSCR_CLI_EXE + " network " + args);
}

nlohmann::json onlyLine(const test::CommandRun& run) {
  EXPECT_EQ(run.lines.size(), 1U) << run.stderr_text;
  return run.lines.empty() ? nlohmann::json() : nlohmann::json::parse(run.lines.front());
}

TEST(Network, TheDefaultConfigurationIsLoopbackWithoutMulticast) {
  const auto run = network("env -u CYCLONEDDS_URI", "--json --domain 201");
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const auto j = onlyLine(run);
  EXPECT_EQ(j["config_source"], "default");
  EXPECT_EQ(j["interfaces"], nlohmann::json::array({"lo"})) << j.dump();
  EXPECT_EQ(j["own_address"], "127.0.0.1");
  EXPECT_EQ(j["peers"], nlohmann::json::array({"127.0.0.1"}));
  EXPECT_EQ(j["multicast"], false);
  EXPECT_TRUE(j["warnings"].empty()) << j.dump();
}

TEST(Network, TheWirelessTemplateTakesItsInterfaceAndPeerFromTheEnvironment) {
  const auto run = network(kBuffer + " APSCR_DDS_INTERFACE=lo APSCR_DDS_PEER=127.0.0.1",
                           "--json --domain 202 --dds-config " + kWireless.string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const auto j = onlyLine(run);
  EXPECT_EQ(j["config_source"], "--dds-config");
  EXPECT_EQ(j["interfaces"], nlohmann::json::array({"lo"})) << j.dump();
  EXPECT_EQ(j["peers"], nlohmann::json::array({"127.0.0.1"}));
  EXPECT_EQ(j["multicast"], false);
  ASSERT_TRUE(j["receive_buffer_bytes"].is_number()) << j.dump();
  EXPECT_GE(j["receive_buffer_bytes"].get<std::uint64_t>(), allowedReceiveBuffer()) << j.dump();
  EXPECT_EQ(j["interfaces_found"][0], "lo 127.0.0.1") << j.dump();
  EXPECT_NE(j["max_message_size"].get<std::string>().find("65500"), std::string::npos) << j.dump();
  // The text form says the same for a person.
  const auto text = network(kBuffer + " APSCR_DDS_INTERFACE=lo APSCR_DDS_PEER=127.0.0.1",
                            "--domain 202 --dds-config " + kWireless.string());
  ASSERT_EQ(text.status, 0) << text.stderr_text;
  ASSERT_GE(text.lines.size(), 4U);
  EXPECT_EQ(text.lines[1], "interface:     lo (address 127.0.0.1)");
  EXPECT_EQ(text.lines[3], "peers:         127.0.0.1");
}

TEST(Network, AnInterfaceThatIsNotThereIsRefusedSayingWhich) {
  const auto run = network(kBuffer + " APSCR_DDS_INTERFACE=apscr-none0 APSCR_DDS_PEER=127.0.0.1",
                           "--json --domain 203 --dds-config " + kWireless.string());
  EXPECT_EQ(run.status, 1) << run.stderr_text;
  EXPECT_TRUE(run.lines.empty());
  EXPECT_NE(run.stderr_text.find("Cyclone DDS refused the configuration"), std::string::npos)
      << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("apscr-none0"), std::string::npos) << run.stderr_text;
}

TEST(Network, AMissingConfigurationFileIsBadInput) {
  const auto run = network("", "--dds-config /nonexistent-apscr.xml");
  EXPECT_EQ(run.status, 2) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("/nonexistent-apscr.xml: no such file"), std::string::npos)
      << run.stderr_text;
}

// The robot and a station, each on the template filled in for loopback: the station sees the
// robot's state (discovery by the unicast peer alone, multicast off).
TEST(Network, ARobotAndAStationOnTheWirelessTemplateTalk) {
  ASSERT_EQ(setenv("APSCR_DDS_INTERFACE", "lo", 1), 0);
  ASSERT_EQ(setenv("APSCR_DDS_PEER", "127.0.0.1", 1), 0);
  ASSERT_EQ(setenv("APSCR_DDS_RECEIVE_BUFFER", kBuffer.substr(kBuffer.find('=') + 1).c_str(), 1),
            0);
  link::LinkConfig config = test::isolatedLinkConfig("wireless-station");
  config.dds_config = kWireless;
  auto args = test::linkArgs(config);
  for (const char* a : {"--sim", "--insecure", "--dds-config", kWireless.c_str(), "--camera-every",
                        "0", "--forward-camera-every", "0"}) {
    args.emplace_back(a);
  }
  test::ChildProcess robot(APSCR_ONBOARD_EXE, args);
  link::StationLink station(config);
  EXPECT_TRUE(
      test::waitFor([&] { return station.latestState().has_value(); }, std::chrono::seconds(15)))
      << "no robot state arrived over the wireless template";
  EXPECT_EQ(robot.stop(), 0);
}

}  // namespace
}  // namespace apscr
