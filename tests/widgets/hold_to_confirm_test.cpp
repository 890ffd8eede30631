// "Preheat OK: Moving Forward"'s hold-to-confirm: fires once after the hold, never on a short
// press, and never while the robot does not ask.
#include "apscr/widgets/model/hold_to_confirm.hpp"

#include <gtest/gtest.h>

namespace apscr::widgets::model {
namespace {

core::SteadyTime at(double s) {
  return core::SteadyTime{} +
         std::chrono::duration_cast<core::Duration>(std::chrono::duration<double>(s));
}

TEST(HoldToConfirm, FiresOnceAfterTwoSecondsHeldAndNotOnAShortPress) {
  HoldToConfirm h;
  h.setOffered(true);
  h.press(at(10.0));
  EXPECT_FALSE(h.update(at(11.0)));
  EXPECT_NEAR(h.progress(at(11.0)), 0.5, 1e-9);
  h.release();  // let go after a second: nothing
  EXPECT_FALSE(h.update(at(13.0)));
  EXPECT_EQ(h.progress(at(13.0)), 0.0);

  h.press(at(20.0));
  EXPECT_FALSE(h.update(at(21.99)));
  EXPECT_TRUE(h.update(at(22.0)));
  EXPECT_FALSE(h.update(at(22.1))) << "once per hold";
  EXPECT_EQ(h.progress(at(23.0)), 1.0);  // full while still held
  h.press(at(24.0));                     // still held (a key's auto-repeat): not a new hold
  EXPECT_FALSE(h.update(at(27.0)));
  h.release();
  h.press(at(30.0));  // a new hold
  EXPECT_TRUE(h.update(at(32.5)));
}

TEST(HoldToConfirm, NothingWhileNotOfferedAndLosingTheOfferCancelsTheHold) {
  HoldToConfirm h(std::chrono::milliseconds(1500));
  h.press(at(1.0));  // the robot does not ask: ignored
  EXPECT_FALSE(h.held());
  EXPECT_FALSE(h.update(at(5.0)));
  h.setOffered(true);
  h.press(at(6.0));
  EXPECT_TRUE(h.held());
  h.setOffered(false);  // the robot stopped asking (a fault): the hold is gone
  EXPECT_FALSE(h.held());
  h.setOffered(true);
  EXPECT_FALSE(h.update(at(9.0))) << "a hold that began before the offer went does not count";
  h.press(at(10.0));
  EXPECT_TRUE(h.update(at(11.5)));
}

}  // namespace
}  // namespace apscr::widgets::model
