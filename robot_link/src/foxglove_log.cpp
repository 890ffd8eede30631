// A robot event as Foxglove's log message (see foxglove_channels.hpp).
#include "foxglove_log.h"
#include "cdr.hpp"
#include "foxglove_channels.hpp"

namespace apscr::link::detail {

namespace {

foxglove_LogLevel levelOf(core::RobotEventKind kind) {
  switch (kind) {
    case core::RobotEventKind::Fault: return foxglove_ERROR;
    case core::RobotEventKind::Simulator: return foxglove_WARNING;
    case core::RobotEventKind::Command:
    case core::RobotEventKind::Behavior:
    case core::RobotEventKind::Mode: return foxglove_INFO;
  }
  return foxglove_UNKNOWN;
}

char* text(const std::string& s) { return const_cast<char*>(s.c_str()); }  // read only

}  // namespace

std::vector<std::uint8_t> foxgloveLog(const core::RobotEvent& event, std::uint64_t utc_ns) {
  const std::string name = "apscr-onboard";
  const std::string none;
  foxglove_Log entry{};
  const FoxgloveTime t = foxgloveTime(utc_ns);
  entry.timestamp = {t.sec, t.nsec};
  entry.level = levelOf(event.kind);
  entry.message = text(event.text);
  entry.name = text(name);
  entry.file = text(none);
  entry.line = 0;
  return encodeCdr(foxglove_Log_desc, &entry);
}

}  // namespace apscr::link::detail
