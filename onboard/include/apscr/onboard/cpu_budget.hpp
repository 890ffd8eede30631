#pragma once

#include "apscr/core/cpu_use.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>

namespace apscr::onboard {

/// The onboard program's CPU time by subsystem. Each thread adds the CPU its own clock counted
/// for the work it did (ScopedCpu), so time a thread spends waiting (for a frame, the next tick)
/// is no one's. Thread-safe; lock-free.
class CpuBudget {
 public:
  /// A moment's running totals, for the use between two of them.
  struct Totals {
    std::array<std::int64_t, core::kCpuSubsystemCount> ns{};  ///< by core::CpuSubsystem
    std::int64_t process_ns = 0;                              ///< the whole process
    std::int64_t wall_ns = 0;                                 ///< the caller's wall clock
  };

  void add(core::CpuSubsystem subsystem, std::chrono::nanoseconds cpu) {
    ns_[static_cast<std::size_t>(subsystem)].fetch_add(cpu.count(), std::memory_order_relaxed);
  }
  [[nodiscard]] std::chrono::nanoseconds spent(core::CpuSubsystem subsystem) const {
    return std::chrono::nanoseconds(
        ns_[static_cast<std::size_t>(subsystem)].load(std::memory_order_relaxed));
  }
  /// The totals now; `wall_ns` from the caller's (injected) wall clock.
  [[nodiscard]] Totals totals(std::int64_t wall_ns) const;

  /// The CPU between `from` and `to` in percent of one core over the wall time between them;
  /// `Other` is the process's CPU that no subsystem claimed (DDS's threads among it). Not
  /// measured (all zero) when no wall time passed.
  [[nodiscard]] static core::CpuUse use(const Totals& from, const Totals& to);

  /// The calling thread's CPU time, and the process's.
  [[nodiscard]] static std::chrono::nanoseconds threadCpu();
  [[nodiscard]] static std::chrono::nanoseconds processCpu();

 private:
  std::array<std::atomic<std::int64_t>, core::kCpuSubsystemCount> ns_{};
};

/// Adds the calling thread's CPU from construction to destruction to one subsystem (nothing
/// when the budget is null).
class ScopedCpu {
 public:
  ScopedCpu(CpuBudget* budget, core::CpuSubsystem subsystem)
      : budget_(budget),
        subsystem_(subsystem),
        start_(budget != nullptr ? CpuBudget::threadCpu() : std::chrono::nanoseconds{}) {}
  ~ScopedCpu() {
    if (budget_ != nullptr) budget_->add(subsystem_, CpuBudget::threadCpu() - start_);
  }
  ScopedCpu(const ScopedCpu&) = delete;
  ScopedCpu& operator=(const ScopedCpu&) = delete;

 private:
  CpuBudget* budget_;
  core::CpuSubsystem subsystem_;
  std::chrono::nanoseconds start_;
};

}  // namespace apscr::onboard
