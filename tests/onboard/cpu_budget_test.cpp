// The onboard program's CPU by subsystem: percent of one core over the wall time between two
// totals, what no subsystem claimed counted as the other threads', and a thread's own CPU
// clock that counts work and not waiting.
#include "apscr/onboard/cpu_budget.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace apscr::onboard {
namespace {

using core::CpuSubsystem;

TEST(CpuBudget, UseIsPercentOfOneCoreBetweenTwoTotalsWithTheRestAsOtherThreads) {
  CpuBudget::Totals from;
  from.wall_ns = 1'000'000'000;
  from.process_ns = 5'000'000'000;
  from.ns[static_cast<std::size_t>(CpuSubsystem::Controller)] = 100;
  CpuBudget::Totals to = from;
  to.wall_ns += 2'000'000'000;                                                     // two seconds
  to.process_ns += 600'000'000;                                                    // 30 % of a core
  to.ns[static_cast<std::size_t>(CpuSubsystem::Controller)] += 100'000'000;        // 5 %
  to.ns[static_cast<std::size_t>(CpuSubsystem::CeilingDetection)] += 300'000'000;  // 15 %
  const core::CpuUse u = CpuBudget::use(from, to);
  ASSERT_TRUE(u.measured());
  EXPECT_FLOAT_EQ(u.total_percent, 30.0F);
  EXPECT_FLOAT_EQ(u.of(CpuSubsystem::Controller), 5.0F);
  EXPECT_FLOAT_EQ(u.of(CpuSubsystem::CeilingDetection), 15.0F);
  EXPECT_FLOAT_EQ(u.of(CpuSubsystem::Other), 10.0F);
  EXPECT_FLOAT_EQ(u.of(CpuSubsystem::Odometry), 0.0F);
  // No wall time between them: nothing measured, never a division by zero.
  EXPECT_FALSE(CpuBudget::use(to, to).measured());
  // A process clock a little behind the threads' sum never makes the rest negative.
  CpuBudget::Totals behind = to;
  behind.process_ns = from.process_ns + 300'000'000;
  EXPECT_FLOAT_EQ(CpuBudget::use(from, behind).of(CpuSubsystem::Other), 0.0F);
}

TEST(CpuBudget, AScopeAddsItsThreadsWorkAndNotItsWaiting) {
  CpuBudget budget;
  {
    const ScopedCpu cpu(&budget, CpuSubsystem::Odometry);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // waiting: not CPU
  }
  const auto slept = budget.spent(CpuSubsystem::Odometry);
  EXPECT_LT(slept, std::chrono::milliseconds(20)) << slept.count();
  {
    const ScopedCpu cpu(&budget, CpuSubsystem::Odometry);
    const auto t0 = CpuBudget::threadCpu();
    volatile double x = 0.0;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (CpuBudget::threadCpu() - t0 < std::chrono::milliseconds(30) &&
           std::chrono::steady_clock::now() < give_up) {
      x = x + 1.0;  // work
    }
  }
  EXPECT_GE(budget.spent(CpuSubsystem::Odometry) - slept, std::chrono::milliseconds(30));
  EXPECT_EQ(budget.spent(CpuSubsystem::Controller), std::chrono::nanoseconds{0});
  // A worker without a budget (a null one) is allowed: its scopes add to nothing and never
  // dereference it (a crash here would say otherwise).
  { const ScopedCpu cpu(nullptr, CpuSubsystem::Controller); }
  EXPECT_EQ(budget.spent(CpuSubsystem::Controller), std::chrono::nanoseconds{0});
}

}  // namespace
}  // namespace apscr::onboard
