// The event log's filter: by kind and by text, in any case.
#include "apscr/widgets/model/event_filter.hpp"

#include <gtest/gtest.h>

namespace apscr::widgets::model {
namespace {

TEST(EventFilter, ByKindAndByTextInAnyCase) {
  using K = core::RobotEventKind;
  EventFilter all;
  EXPECT_TRUE(eventMatches(all, K::Fault, "fault: backfire (detector tripped)"));
  EventFilter faults{K::Fault, ""};
  EXPECT_TRUE(eventMatches(faults, K::Fault, "fault: backfire"));
  EXPECT_FALSE(eventMatches(faults, K::Command, "command: reset from station-a: accepted"));
  EventFilter text{std::nullopt, "STATION-A"};
  EXPECT_TRUE(eventMatches(text, K::Command, "command: reset from station-a: accepted"));
  EXPECT_FALSE(eventMatches(text, K::Command, "command: reset from station-b: accepted"));
  EventFilter both{K::Command, "rejected"};
  EXPECT_TRUE(eventMatches(both, K::Command, "command: moving-forward from s: Rejected (busy)"));
  EXPECT_FALSE(eventMatches(both, K::Fault, "fault: rejected"));
}

}  // namespace
}  // namespace apscr::widgets::model
