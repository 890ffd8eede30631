#include "apscr/presenter/confirmation_record.hpp"

#include "apscr/core/text.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>
#include <cstdio>
#include <ctime>

#include <cerrno>
#include <fstream>
#include <system_error>

namespace apscr::presenter {
namespace {

std::string utcText(std::int64_t utc_ns, const char* format, bool millis) {
  const auto t = static_cast<std::time_t>(utc_ns / 1000000000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[48];
  const std::size_t n = std::strftime(text, sizeof text, format, &tm);
  std::string s(text, n);
  if (millis) {
    char ms[8];
    std::snprintf(ms, sizeof ms, "%03d", static_cast<int>((utc_ns / 1000000) % 1000));
    s += ms;
  }
  return s;
}

double seconds(std::chrono::nanoseconds d) { return std::chrono::duration<double>(d).count(); }

nlohmann::json torchOf(const core::RobotStatus& st) {
  return {{"flame", st.flame},
          {"lit", st.torch_lit},
          {"lpg_valve", st.lpg_valve},
          {"preheat_oxygen_valve", st.preheat_oxygen_valve},
          {"cutting_oxygen_valve", st.cutting_oxygen_valve},
          {"oxygen_bar", st.oxygen_bar},
          {"oxygen_setpoint_bar", st.oxygen_setpoint_bar},
          {"lpg_bar", st.lpg_bar},
          {"lpg_setpoint_bar", st.lpg_setpoint_bar},
          {"torch_gap_m", st.torch_gap_m},
          {"thickness_m", st.thickness_m},
          {"step", st.step},
          {"step_elapsed_s", st.step_elapsed_s}};
}

}  // namespace

std::filesystem::path confirmationBase(const std::filesystem::path& dir, std::int64_t utc_ns) {
  return dir / ("preheat-" + utcText(utc_ns, "%Y%m%d-%H%M%S-", true));
}

core::Expected<std::filesystem::path> writeConfirmationRecord(const std::filesystem::path& base,
                                                              const PreheatConfirmation& c) {
  nlohmann::json record{{"confirmation", "moving-forward"},
                        {"command_id", c.command_id},
                        {"operator", c.who},
                        {"station", c.station},
                        {"origin", c.origin},
                        {"utc", utcText(c.utc_ns, "%Y-%m-%dT%H:%M:%S.", true) + "Z"},
                        {"held_s", seconds(c.held)}};
  if (c.state) {
    const core::RobotStatus& st = c.state->value;
    record["robot_ns"] = st.stamp_ns;
    record["state_age_s"] = seconds(c.now - c.state->received);
    record["cut"] = st.cut;
    record["torch"] = torchOf(st);
  }
  if (!c.frame.empty()) {
    record["frame"] = c.frame;
    record["frame_robot_ns"] = c.frame_robot_ns;
  }
  // Not-a-number values (a sensor gone bad) are written as null, never as invalid JSON.
  const std::string text = record.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  std::error_code made;
  std::filesystem::create_directories(base.parent_path(), made);
  if (made) {
    return core::Status(core::ErrorCode::Unavailable,
                        text::arg(text::translate("Files", "cannot create %1: %2"),
                                  {base.parent_path().string(), made.message()}));
  }
  std::filesystem::path file = base;
  file += ".json";
  std::filesystem::path tmp = base;
  tmp += ".json.tmp";
  // Written, synced, renamed into place and the folder synced: after a power loss the record
  // is there whole, or not at all.
  const std::string bytes = text + "\n";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return core::Status(core::ErrorCode::Unavailable,
                        text::arg(text::translate("Files", "cannot create %1"), {tmp.string()}));
  }
  bool ok = true;
  for (std::size_t done = 0; ok && done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  ok = ::close(fd) == 0 && ok;
  std::error_code ec;
  if (!ok) {
    std::filesystem::remove(tmp, ec);
    return core::Status(core::ErrorCode::Unavailable,
                        text::arg(text::translate("Files", "cannot write %1"), {tmp.string()}));
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return core::Status(core::ErrorCode::Unavailable,
                        text::arg(text::translate("Files", "cannot rename %1 to %2"),
                                  {tmp.string(), file.string()}));
  }
  if (const int dir = ::open(base.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      dir >= 0) {
    (void)::fsync(dir);  // the rename itself on disk; a folder that cannot be synced still has it
    ::close(dir);
  }
  return file;
}

}  // namespace apscr::presenter
