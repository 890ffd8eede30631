#include "apscr/core/cpu_use.hpp"

#include <cstdio>

namespace apscr::core {

std::string_view cpuSubsystemName(CpuSubsystem subsystem) {
  switch (subsystem) {
    case CpuSubsystem::Controller: return "controller";
    case CpuSubsystem::LinkAndLoop: return "link and loop";
    case CpuSubsystem::Fusion: return "fusion";
    case CpuSubsystem::CeilingCapture: return "ceiling capture";
    case CpuSubsystem::CeilingDetection: return "ceiling detection and solve";
    case CpuSubsystem::ForwardCapture: return "forward capture";
    case CpuSubsystem::Odometry: return "odometry";
    case CpuSubsystem::Other: return "other threads";
  }
  return "unknown";
}

std::string CpuUse::summary() const {
  if (!measured()) return "not measured";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "total %.1f %%", static_cast<double>(total_percent));
  std::string s = buf;
  const char* sep = ": ";
  for (std::size_t i = 0; i < kCpuSubsystemCount; ++i) {
    std::snprintf(buf, sizeof(buf), "%s%.*s %.1f %%", sep,
                  static_cast<int>(cpuSubsystemName(static_cast<CpuSubsystem>(i)).size()),
                  cpuSubsystemName(static_cast<CpuSubsystem>(i)).data(),
                  static_cast<double>(percent[i]));
    s += buf;
    sep = ", ";
  }
  return s;
}

}  // namespace apscr::core
