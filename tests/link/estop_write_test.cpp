// The emergency stop's write policy: a failed write is tried again at once, alternating between
// the stop's own topic and the commands topic, and a stop that never went out says so.
#include "estop_write.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {
using apscr::core::ErrorCode;
using apscr::core::Status;
using apscr::link::detail::kEmergencyStopAttempts;
using apscr::link::detail::kEmergencyStopAttemptsOnePath;
using apscr::link::detail::writeEmergencyStop;

// A writer that fails its first `failures` attempts and records which topic each one used.
struct FlakyWriter {
  explicit FlakyWriter(int fail_first = 0) : failures(fail_first) {}
  int failures;
  std::vector<bool> topics;  // true: the stop's own topic
  Status operator()(bool on_own_topic) {
    topics.push_back(on_own_topic);
    if (static_cast<int>(topics.size()) <= failures) {
      return {ErrorCode::Timeout, "writing the command: DDS_RETCODE_TIMEOUT"};
    }
    return {};
  }
};
}  // namespace

TEST(EmergencyStopWrite, AWrittenStopIsWrittenOnce) {
  FlakyWriter w;
  EXPECT_TRUE(writeEmergencyStop(true, [&](bool own) { return w(own); }).ok());
  EXPECT_EQ(w.topics, (std::vector<bool>{true}));
}

TEST(EmergencyStopWrite, AFailedWriteIsTriedAgainAtOnceOnTheCommandsTopic) {
  FlakyWriter w(1);
  EXPECT_TRUE(writeEmergencyStop(true, [&](bool own) { return w(own); }).ok());
  EXPECT_EQ(w.topics, (std::vector<bool>{true, false}));
}

TEST(EmergencyStopWrite, AStopThatNeverWentOutSaysHowOftenAndWhereItWasTried) {
  FlakyWriter w(100);
  const Status s = writeEmergencyStop(true, [&](bool own) { return w(own); });
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), ErrorCode::Timeout);
  EXPECT_EQ(static_cast<int>(w.topics.size()), kEmergencyStopAttempts);
  EXPECT_EQ(w.topics, (std::vector<bool>{true, false, true}));
  EXPECT_EQ(s.message(),
            "writing the command: DDS_RETCODE_TIMEOUT (tried 3 times, on the stop's topic and "
            "the commands')");
}

TEST(EmergencyStopWrite, ARobotWithoutTheStopsTopicGetsTwoAttemptsOnTheCommandsTopic) {
  FlakyWriter w(1);
  EXPECT_TRUE(writeEmergencyStop(false, [&](bool own) { return w(own); }).ok());
  EXPECT_EQ(w.topics, (std::vector<bool>{false, false}));
  FlakyWriter never(100);
  EXPECT_EQ(writeEmergencyStop(false, [&](bool own) { return never(own); }).message(),
            "writing the command: DDS_RETCODE_TIMEOUT (tried 2 times)");
  EXPECT_EQ(static_cast<int>(never.topics.size()), kEmergencyStopAttemptsOnePath);
}

TEST(EmergencyStopWrite, TheFirstAndTheLastReasonAreBothSaidWhenTheyDiffer) {
  const std::vector<std::string> reasons = {"writing the command: DDS_RETCODE_ERROR",
                                            "writing the command: DDS_RETCODE_TIMEOUT",
                                            "writing the command: DDS_RETCODE_OUT_OF_RESOURCES"};
  std::size_t calls = 0;
  const Status s = writeEmergencyStop(true, [&](bool) -> Status {
    return {ErrorCode::Internal, reasons.at(calls++)};
  });
  EXPECT_EQ(calls, 3U);
  EXPECT_EQ(s.message(),
            "writing the command: DDS_RETCODE_ERROR; then writing the command: "
            "DDS_RETCODE_OUT_OF_RESOURCES (tried 3 times, on the stop's topic and the commands')");
}
