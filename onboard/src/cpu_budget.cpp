#include "apscr/onboard/cpu_budget.hpp"

#include <algorithm>
#include <ctime>

namespace apscr::onboard {
namespace {

std::chrono::nanoseconds clockNs(clockid_t clock) {
  timespec ts{};
  if (clock_gettime(clock, &ts) != 0) return std::chrono::nanoseconds{0};
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

}  // namespace

std::chrono::nanoseconds CpuBudget::threadCpu() { return clockNs(CLOCK_THREAD_CPUTIME_ID); }
std::chrono::nanoseconds CpuBudget::processCpu() { return clockNs(CLOCK_PROCESS_CPUTIME_ID); }

CpuBudget::Totals CpuBudget::totals(std::int64_t wall_ns) const {
  Totals t;
  for (std::size_t i = 0; i < core::kCpuSubsystemCount; ++i) {
    t.ns[i] = ns_[i].load(std::memory_order_relaxed);
  }
  t.process_ns = processCpu().count();
  t.wall_ns = wall_ns;
  return t;
}

core::CpuUse CpuBudget::use(const Totals& from, const Totals& to) {
  core::CpuUse u;
  const std::int64_t wall = to.wall_ns - from.wall_ns;
  if (wall <= 0) return u;
  const auto percent = [wall](std::int64_t ns) {
    return static_cast<float>(100.0 * static_cast<double>(std::max<std::int64_t>(ns, 0)) /
                              static_cast<double>(wall));
  };
  std::int64_t claimed = 0;
  for (std::size_t i = 0; i < core::kCpuSubsystemCount; ++i) {
    if (i == static_cast<std::size_t>(core::CpuSubsystem::Other)) continue;
    const std::int64_t ns = to.ns[i] - from.ns[i];
    claimed += ns;
    u.percent[i] = percent(ns);
  }
  const std::int64_t process = to.process_ns - from.process_ns;
  u.percent[static_cast<std::size_t>(core::CpuSubsystem::Other)] = percent(process - claimed);
  u.total_percent = percent(process);
  return u;
}

}  // namespace apscr::onboard
