#include "apscr/onboard/log.hpp"

#include <spdlog/logger.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/sinks/systemd_sink.h>

#include <sys/stat.h>

#include <cinttypes>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>

namespace apscr::onboard {

namespace {

spdlog::level::level_enum spdLevel(LogLevel level) {
  switch (level) {
    case LogLevel::Debug: return spdlog::level::debug;
    case LogLevel::Info: return spdlog::level::info;
    case LogLevel::Warning: return spdlog::level::warn;
    case LogLevel::Error: return spdlog::level::err;
  }
  return spdlog::level::info;
}

std::shared_ptr<spdlog::logger> makeStderr(const std::string& program) {
  auto logger =
      std::make_shared<spdlog::logger>(program, std::make_shared<spdlog::sinks::stderr_sink_mt>());
  // The level as the program's own words ("warning", not spdlog's "warn").
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e%z %v");
  return logger;
}

struct State {
  std::mutex mutex;
  std::shared_ptr<spdlog::logger> logger;
  std::string program = "apscr-onboard";
  bool journal = false;
  LogLevel level = LogLevel::Info;
};

State& state() {
  static State s;
  return s;
}

}  // namespace

std::string_view logLevelName(LogLevel level) {
  switch (level) {
    case LogLevel::Debug: return "debug";
    case LogLevel::Info: return "info";
    case LogLevel::Warning: return "warning";
    case LogLevel::Error: return "error";
  }
  return "info";
}

std::optional<LogLevel> parseLogLevel(std::string_view name) {
  for (const LogLevel l : {LogLevel::Debug, LogLevel::Info, LogLevel::Warning, LogLevel::Error}) {
    if (name == logLevelName(l)) return l;
  }
  return std::nullopt;
}

bool isJournalStream(const char* journal_stream, int fd) {
  if (journal_stream == nullptr) return false;
  std::uintmax_t device = 0;
  std::uintmax_t inode = 0;
  char tail = 0;
  if (std::sscanf(journal_stream, "%" SCNuMAX ":%" SCNuMAX "%c", &device, &inode, &tail) != 2) {
    return false;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0) return false;
  return static_cast<std::uintmax_t>(st.st_dev) == device &&
         static_cast<std::uintmax_t>(st.st_ino) == inode;
}

LogDestination configureLog(const std::string& program, LogLevel level) {
  State& s = state();
  std::lock_guard lock(s.mutex);
  s.program = program;
  s.level = level;
  s.journal = isJournalStream(std::getenv("JOURNAL_STREAM"), 2);
  if (s.journal) {
    // The journal stamps each message and keeps its priority; the text is the message alone.
    s.logger = std::make_shared<spdlog::logger>(
        program, std::make_shared<spdlog::sinks::systemd_sink_mt>(program));
  } else {
    s.logger = makeStderr(program);
  }
  s.logger->set_level(spdlog::level::trace);
  s.logger->flush_on(spdlog::level::trace);
  return s.journal ? LogDestination::Journal : LogDestination::StandardError;
}

void setLogLevel(LogLevel level) {
  State& s = state();
  std::lock_guard lock(s.mutex);
  s.level = level;
}

void log(LogLevel level, std::string_view text) {
  State& s = state();
  std::lock_guard lock(s.mutex);
  if (level < s.level) return;
  if (!s.logger) {
    s.logger = makeStderr(s.program);
    s.logger->set_level(spdlog::level::trace);
    s.logger->flush_on(spdlog::level::trace);
  }
  if (s.journal) {
    s.logger->log(spdLevel(level), "{}", text);
  } else {
    s.logger->log(spdLevel(level), "{} {}: {}", logLevelName(level), s.program, text);
  }
}

void logf(LogLevel level, const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string text;
  if (n > 0) {
    text.resize(static_cast<std::size_t>(n) + 1);
    std::vsnprintf(text.data(), text.size(), format, args);
    text.resize(static_cast<std::size_t>(n));
  }
  va_end(args);
  log(level, text);
}

void LogOnce::report(std::string_view text) {
  if (active_ && text == last_) {
    ++repeats_;
    return;
  }
  if (active_ && repeats_ > 0) {
    log(level_, std::string(text) + " (the previous report repeated " + std::to_string(repeats_) +
                    " more time(s))");
  } else {
    log(level_, text);
  }
  active_ = true;
  last_ = std::string(text);
  repeats_ = 0;
}

void LogOnce::clear(std::string_view text) {
  if (!active_) return;
  log(LogLevel::Info,
      std::string(text) +
          (repeats_ > 0 ? " (reported " + std::to_string(repeats_ + 1) + " times)" : ""));
  active_ = false;
  last_.clear();
  repeats_ = 0;
}

}  // namespace apscr::onboard
