// Automatic recording of autonomous cuts, on a manual clock.
#include "apscr/widgets/model/auto_record.hpp"

#include <gtest/gtest.h>

namespace apscr::widgets::model {
namespace {

using core::Mode;
using std::chrono::milliseconds;

TEST(AutoRecord, StartsOnEnteringAutonomousAndStopsAfterTheLinger) {
  AutoRecord policy(milliseconds(5000));
  core::SteadyTime t{};
  EXPECT_EQ(policy.update(Mode::Idle, false, false, t), RecordAction::None);  // idle
  EXPECT_EQ(policy.update(Mode::Autonomous, false, false, t += milliseconds(100)),
            RecordAction::StartAutomatic);
  EXPECT_EQ(policy.update(Mode::Autonomous, true, true, t += milliseconds(100)),
            RecordAction::None);
  // Out of autonomous mode (a fault, the end of the strip): kept for the linger, then stopped.
  EXPECT_EQ(policy.update(Mode::Idle, true, true, t += milliseconds(100)), RecordAction::None);
  EXPECT_EQ(policy.update(Mode::Idle, true, true, t += milliseconds(4800)), RecordAction::None);
  EXPECT_EQ(policy.update(Mode::Idle, true, true, t += milliseconds(200)),
            RecordAction::StopAutomatic);
  EXPECT_EQ(policy.update(Mode::Idle, false, false, t += milliseconds(100)), RecordAction::None);
  // The next cut gets a file of its own.
  EXPECT_EQ(policy.update(Mode::Autonomous, false, false, t += milliseconds(100)),
            RecordAction::StartAutomatic);
}

TEST(AutoRecord, BackInAutonomousWithinTheLingerKeepsTheSameFile) {
  AutoRecord policy(milliseconds(5000));
  core::SteadyTime t{};
  EXPECT_EQ(policy.update(Mode::Autonomous, false, false, t), RecordAction::StartAutomatic);
  EXPECT_EQ(policy.update(Mode::Idle, true, true, t += milliseconds(3000)), RecordAction::None);
  EXPECT_EQ(policy.update(Mode::Autonomous, true, true, t += milliseconds(1000)),
            RecordAction::None);
  EXPECT_EQ(policy.update(Mode::Idle, true, true, t += milliseconds(4000)),
            RecordAction::None);  // linger restarts
  EXPECT_EQ(policy.update(Mode::Idle, true, true, t += milliseconds(4900)), RecordAction::None);
  EXPECT_EQ(policy.update(Mode::Idle, true, true, t += milliseconds(100)),
            RecordAction::StopAutomatic);
}

TEST(AutoRecord, NeverStopsARecordingTheOperatorStartedNorStartsBesideIt) {
  AutoRecord policy(milliseconds(1000));
  core::SteadyTime t{};
  EXPECT_EQ(policy.update(Mode::Autonomous, true, false, t),
            RecordAction::None);  // manual recording runs
  EXPECT_EQ(policy.update(Mode::Idle, true, false, t += milliseconds(5000)), RecordAction::None);
  // A lost state says nothing about the mode: no start, no stop.
  EXPECT_EQ(policy.update(std::nullopt, false, false, t += milliseconds(100)), RecordAction::None);
  EXPECT_EQ(policy.update(std::nullopt, true, true, t += milliseconds(5000)), RecordAction::None);
}

}  // namespace
}  // namespace apscr::widgets::model
