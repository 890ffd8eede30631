// What positions the robot along the fence: the fused pose while fresh and certain, the travel
// encoder carried on from it otherwise, and a disagreement between the two named.
#include "apscr/behaviors/positioning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace apscr::behaviors {
namespace {

using std::chrono::milliseconds;

core::SteadyTime at(double s) {
  return core::SteadyTime{} +
         std::chrono::duration_cast<core::Duration>(std::chrono::duration<double>(s));
}
core::Stamped<double> encoder(double x, double s) { return {x, at(s), true}; }

TEST(Positioning, TheFusedPosePositionsWhileFreshAndCertainElseTheEncoderCarriesOnFromIt) {
  Positioning p;
  p.update(encoder(10.0, 0.0), at(0.0));
  EXPECT_EQ(p.source(), PositionSource::TravelEncoder);
  EXPECT_EQ(p.fallbackReason(), "no fused pose");
  EXPECT_DOUBLE_EQ(p.x(), 10.0);
  // The encoder's zero is not the plant's: the fused pose says 12.0.
  p.setFused(FusedPosition{12.0, 0.01, at(1.0), true});
  p.update(encoder(10.0, 1.0), at(1.0));
  EXPECT_EQ(p.source(), PositionSource::FusedPose);
  EXPECT_TRUE(p.fallbackReason().empty());
  EXPECT_DOUBLE_EQ(p.x(), 12.0);
  EXPECT_DOUBLE_EQ(p.encoderOffset(), 2.0);
  // Stale: the encoder from where the fused pose last put the robot.
  p.update(encoder(10.5, 1.4), at(1.4));
  EXPECT_EQ(p.source(), PositionSource::TravelEncoder);
  EXPECT_EQ(p.fallbackReason(), "the fused pose is 0.4 s old");
  EXPECT_DOUBLE_EQ(p.x(), 12.5);
  // Uncertain, from the future, not a number: each refused with its reason.
  p.setFused(FusedPosition{12.6, 0.2, at(1.5), true});
  p.update(encoder(10.6, 1.5), at(1.5));
  EXPECT_EQ(p.fallbackReason(), "the fused pose is uncertain (sigma 200 mm)");
  p.setFused(FusedPosition{12.6, 0.01, at(2.0), true});
  p.update(encoder(10.6, 1.5), at(1.5));
  EXPECT_EQ(p.fallbackReason(), "the fused pose is stamped in the future");
  p.setFused(FusedPosition{std::numeric_limits<double>::quiet_NaN(), 0.01, at(1.6), true});
  p.update(encoder(10.7, 1.6), at(1.6));
  EXPECT_EQ(p.fallbackReason(), "the fused pose is not a number");
  EXPECT_DOUBLE_EQ(p.x(), 12.7);
  // An invalid encoder reading leaves the last position.
  p.update({99.0, at(1.7), false}, at(1.7));
  EXPECT_DOUBLE_EQ(p.x(), 12.7);
  EXPECT_FALSE(p.disagreement().has_value());
}

TEST(Positioning, AOnePercentScaleErrorOverSixtyMetresNeverTripsTheComparison) {
  Positioning p;
  for (int i = 0; i <= 6000; ++i) {
    const double truth = 0.01 * i;
    const double t = 0.1 * i;
    p.setFused(FusedPosition{truth, 0.005, at(t), true});
    p.update(encoder(truth * 1.01, t), at(t));
  }
  EXPECT_FALSE(p.disagreement().has_value()) << *p.disagreement();
  EXPECT_NEAR(p.x(), 60.0, 1e-9);
}

TEST(Positioning, ADisagreementNamesTheEncoderWithLandmarksBehindThePoseElseThePose) {
  for (const bool landmarks : {true, false}) {
    Positioning p;
    double enc = 0.0;
    for (int i = 0; i < 100; ++i) {
      const double truth = 0.01 * i;
      enc = truth + (i >= 50 ? 0.2 : 0.0);  // the wheel slips 20 cm halfway
      p.setFused(FusedPosition{truth, 0.005, at(0.1 * i), landmarks});
      p.update(encoder(enc, 0.1 * i), at(0.1 * i));
    }
    ASSERT_TRUE(p.disagreement().has_value());
    EXPECT_NE(p.disagreement()->find(landmarks ? "distrusting the travel encoder"
                                               : "distrusting the fused pose"),
              std::string::npos)
        << *p.disagreement();
    EXPECT_NE(p.disagreement()->find("-200 mm"), std::string::npos) << *p.disagreement();
    // After a reset the two are compared afresh: agreeing again, nothing is found. A fused
    // pose found wrong positions nothing until a landmark fix backs it.
    p.rebase();
    for (int i = 100; i < 200; ++i) {
      const double truth = 0.01 * i;
      p.setFused(FusedPosition{truth, 0.005, at(0.1 * i), landmarks});
      p.update(encoder(truth + 0.2, 0.1 * i), at(0.1 * i));
    }
    EXPECT_FALSE(p.disagreement().has_value());
    EXPECT_EQ(p.source(), landmarks ? PositionSource::FusedPose : PositionSource::TravelEncoder);
    if (!landmarks) {
      EXPECT_EQ(p.fallbackReason(), "the fused pose was distrusted: waiting for a landmark fix");
      p.setFused(FusedPosition{2.0, 0.005, at(20.0), true});
      p.update(encoder(2.2, 20.0), at(20.0));
      EXPECT_EQ(p.source(), PositionSource::FusedPose);
    }
  }
}

TEST(Positioning, AJumpWhileTheEncoderPositionedTheRobotIsCaughtWhenTheFusedPoseReturns) {
  Positioning p;
  p.setFused(FusedPosition{5.0, 0.005, at(0.0), true});
  p.update(encoder(5.0, 0.0), at(0.0));
  // Six seconds without a usable fused pose (too uncertain), the robot creeping on.
  for (int i = 1; i <= 60; ++i) {
    p.setFused(FusedPosition{5.0 + 0.01 * i, 0.2, at(0.1 * i), false});
    p.update(encoder(5.0 + 0.01 * i, 0.1 * i), at(0.1 * i));
  }
  ASSERT_EQ(p.source(), PositionSource::TravelEncoder);
  // It comes back certain, 30 cm away from where the encoder has the robot.
  p.setFused(FusedPosition{5.9, 0.005, at(6.1), true});
  p.update(encoder(5.61, 6.1), at(6.1));
  ASSERT_TRUE(p.disagreement().has_value());
  EXPECT_NE(p.disagreement()->find("differs by 290 mm"), std::string::npos) << *p.disagreement();
}

TEST(Positioning, ASlowDriftThatEachWindowWouldPassIsCaughtOverTheWhole) {
  Positioning p;
  // The fused pose gains 9 cm per 2 m window on the encoder: within each window's allowance
  // (5 cm + 3 % of 2 m), beyond the whole's (5 cm + 3 % of the travel) after about 3.3 m.
  for (int i = 0; i <= 3000; ++i) {
    const double enc = 0.01 * i;
    p.setFused(FusedPosition{enc * 1.045, 0.005, at(0.1 * i), true});
    p.update(encoder(enc, 0.1 * i), at(0.1 * i));
    if (p.disagreement()) break;
  }
  ASSERT_TRUE(p.disagreement().has_value()) << "a 4.5 % drift passed unseen";
  EXPECT_NE(p.disagreement()->find("over the whole"), std::string::npos) << *p.disagreement();
}

}  // namespace
}  // namespace apscr::behaviors
