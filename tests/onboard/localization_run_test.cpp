// The whole onboard localization over the 60 m of the strip (sixty_metre_run.hpp): on a level
// floor, and on one that tilts the base by up to 3 degrees with the inclinometer in the solve.
#include "sixty_metre_run.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace apscr::onboard {
namespace {

void print(const char* what, const test::SixtyMetreRunResult& r) {
  std::printf(
      "60 m %s: worst position %.1f mm, heading %.3f deg; %d fixes, %d frames without one, %d "
      "gated; %d wrong fixes sent, %u rejected; %u forward frames, %u lost\n",
      what, r.worst_m * 1e3, r.worst_deg, r.fixes_ok, r.frames_without_fix, r.fixes_gated,
      r.wrong_sent, r.health.fixes_rejected, r.health.vo_frames, r.health.vo_failures);
}

void expectGood(const test::SixtyMetreRunResult& r) {
  EXPECT_LE(r.worst_m, 0.020);
  EXPECT_LE(r.worst_deg, 0.5);
  EXPECT_EQ(r.frames_missing, 0);
  EXPECT_EQ(r.stamps_wrong, 0);  // stamped at the trigger, not when it was worked on
  EXPECT_EQ(r.fixes_gated, 0);
  EXPECT_GT(r.frames_without_fix, 10);  // the missing landmarks leave stretches without a fix
  EXPECT_GT(r.wrong_sent, 5);
  EXPECT_EQ(r.wrong_accepted, 0);
  EXPECT_LE(r.health.vo_failures, r.health.vo_frames / 20);
}

TEST(LocalizationRun, SixtyMetresAlongTheFenceWithinTwentyMillimetresAndHalfADegree) {
  const test::SixtyMetreRunResult r = test::runSixtyMetres();
  print("level", r);
  expectGood(r);
}

// Three degrees of roll put the ceiling's landmarks 0.25 m away from where a level solve would
// have them: with the inclinometer in every solve the run is as good as on a level floor.
TEST(LocalizationRun, OnAFloorTiltingThreeDegreesTheInclinometerKeepsItWithinTwentyMillimetres) {
  test::SixtyMetreRunOptions o;
  o.tilt_amplitude_rad = 3.0 * std::numbers::pi / 180.0;
  o.inclinometer = true;
  const test::SixtyMetreRunResult r = test::runSixtyMetres(o);
  print("tilting 3 deg", r);
  expectGood(r);
}

}  // namespace
}  // namespace apscr::onboard
