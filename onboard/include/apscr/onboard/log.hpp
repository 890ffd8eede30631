#pragma once
// The robot program's log: levels and time stamps, to the journal when the program runs under
// systemd, to standard error otherwise (spdlog behind this header, which stays light).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace apscr::onboard {

enum class LogLevel : std::uint8_t { Debug = 0, Info = 1, Warning = 2, Error = 3 };
[[nodiscard]] std::string_view logLevelName(LogLevel level);  ///< "debug", "info", ...
[[nodiscard]] std::optional<LogLevel> parseLogLevel(std::string_view name);

/// Where the log goes.
enum class LogDestination : std::uint8_t { StandardError = 0, Journal = 1 };

/// Sets up the log (once, at start, before any thread logs): to the journal when standard
/// error is the journal's stream (systemd sets JOURNAL_STREAM to its device and inode), each
/// message with its priority and `program` as its identifier; else to standard error, one line
/// each: "2026-12-21T18:04:05.123+00:00 warning apscr-onboard: text". Before it is called,
/// messages go to standard error in that form.
LogDestination configureLog(const std::string& program, LogLevel level);
/// Messages below `level` are dropped.
void setLogLevel(LogLevel level);

void log(LogLevel level, std::string_view text);
/// log() with printf formatting.
void logf(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

/// True when JOURNAL_STREAM's value ("DEVICE:INODE") names file descriptor `fd`.
[[nodiscard]] bool isJournalStream(const char* journal_stream, int fd);

/// One place that reports a condition which may last (a publication failing every tick, a
/// sensor out of range): the first report is logged, repeats of the same text only counted, a
/// different text logged with the count of repeats before it, and the end of the condition
/// logged once by clear().
class LogOnce {
 public:
  explicit LogOnce(LogLevel level) : level_(level) {}
  void report(std::string_view text);
  /// The condition is over: logs `text` (with the repeats counted) if one was reported.
  void clear(std::string_view text);
  [[nodiscard]] std::uint64_t repeats() const { return repeats_; }
  [[nodiscard]] bool active() const { return active_; }

 private:
  LogLevel level_;
  bool active_ = false;
  std::string last_;
  std::uint64_t repeats_ = 0;
};

}  // namespace apscr::onboard
