// The review timeline's model: bar positions, event jumps, playback.
#include "apscr/widgets/model/timeline.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace apscr::widgets::model {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

Timeline sample() {
  return Timeline(100 * kS, 160 * kS,
                  {{130 * kS, MarkerKind::Fault, "fault: backfire"},
                   {110 * kS, MarkerKind::Command, "command: autonomous-mode"},
                   {120 * kS, MarkerKind::Behavior, "behavior: AligningOnFence"}});
}

TEST(Timeline, MapsTimesToTheBarAndBackClamped) {
  const Timeline t = sample();
  EXPECT_DOUBLE_EQ(t.fractionOf(100 * kS), 0.0);
  EXPECT_DOUBLE_EQ(t.fractionOf(130 * kS), 0.5);
  EXPECT_DOUBLE_EQ(t.fractionOf(10 * kS), 0.0);
  EXPECT_DOUBLE_EQ(t.fractionOf(999 * kS), 1.0);
  EXPECT_EQ(t.timeAt(0.25), 115 * kS);
  EXPECT_EQ(t.timeAt(-3.0), 100 * kS);
  EXPECT_EQ(t.timeAt(7.0), 160 * kS);
  EXPECT_EQ(t.timeAt(std::nan("")), 100 * kS);
  EXPECT_EQ(t.positionText(115 * kS + kS / 2), "15.5 s / 60.0 s");
  EXPECT_DOUBLE_EQ(Timeline(5, 5).fractionOf(5), 0.0);  // an empty span does not divide by zero
}

TEST(Timeline, JumpsToTheNextAndPreviousEventInTimeOrder) {
  const Timeline t = sample();
  ASSERT_EQ(t.events().front().text, "command: autonomous-mode");  // sorted
  EXPECT_EQ(t.nextEvent(100 * kS)->at_ns, 110 * kS);
  EXPECT_EQ(t.nextEvent(110 * kS)->at_ns, 120 * kS);  // strictly after: repeated presses go on
  EXPECT_EQ(t.nextEvent(125 * kS)->kind, MarkerKind::Fault);
  EXPECT_FALSE(t.nextEvent(130 * kS).has_value());
  EXPECT_EQ(t.previousEvent(130 * kS)->at_ns, 120 * kS);
  EXPECT_FALSE(t.previousEvent(110 * kS).has_value());
}

TEST(Timeline, PlaybackAdvancesAtTheRateAndStopsAtTheEnd) {
  const Timeline t = sample();
  EXPECT_EQ(t.advance(100 * kS, std::chrono::milliseconds(500), 2.0), 101 * kS);
  EXPECT_EQ(t.advance(100 * kS, std::chrono::milliseconds(500), 0.5), 100 * kS + kS / 4);
  EXPECT_EQ(t.advance(159 * kS, std::chrono::seconds(10), 1.0), 160 * kS);
  EXPECT_EQ(t.advance(120 * kS, std::chrono::seconds(1), 0.0), 120 * kS);  // no rate: no motion
}

}  // namespace
}  // namespace apscr::widgets::model
