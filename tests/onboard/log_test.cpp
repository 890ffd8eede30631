// The robot program's log: where it goes (the journal only when standard error is the journal's
// stream), its line form on standard error, levels, and a lasting condition logged once.
#include "apscr/onboard/log.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace apscr::onboard {
namespace {

std::string devIno(int fd) {
  struct stat st {};
  EXPECT_EQ(fstat(fd, &st), 0);
  return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
}

// Standard error sent to a file for the test's length; the lines written to it.
class CapturedStderr {
 public:
  CapturedStderr()
      : path_(std::filesystem::temp_directory_path() /
              ("apscr_log_test_" + std::to_string(getpid()) + ".txt")) {
    std::fflush(stderr);
    saved_ = dup(2);
    file_ = std::fopen(path_.c_str(), "w");
    dup2(fileno(file_), 2);
  }
  ~CapturedStderr() {
    restore();
    std::filesystem::remove(path_);
  }
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    dup2(saved_, 2);
    close(saved_);
    saved_ = -1;
    std::fclose(file_);
  }
  std::vector<std::string> lines() {
    std::fflush(stderr);
    std::ifstream in(path_);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  }

 private:
  std::filesystem::path path_;
  int saved_ = -1;
  std::FILE* file_ = nullptr;
};

TEST(RobotLog, TheJournalOnlyWhenStandardErrorIsTheJournalsStream) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "apscr_log_fd.txt";
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  const int fd = fileno(f);
  EXPECT_TRUE(isJournalStream(devIno(fd).c_str(), fd));
  EXPECT_FALSE(isJournalStream(nullptr, fd));
  EXPECT_FALSE(isJournalStream("", fd));
  EXPECT_FALSE(isJournalStream((devIno(fd) + "1").c_str(), fd));  // another inode
  EXPECT_FALSE(isJournalStream((devIno(fd) + "x").c_str(), fd));  // not only numbers
  EXPECT_FALSE(isJournalStream(devIno(fd).substr(0, devIno(fd).find(':')).c_str(), fd));
  std::fclose(f);
  std::filesystem::remove(file);

  // Standard error is a file that JOURNAL_STREAM names: the journal. The test's own stderr is
  // not the journal: standard error.
  {
    CapturedStderr captured;
    setenv("JOURNAL_STREAM", devIno(2).c_str(), 1);
    EXPECT_EQ(configureLog("apscr-test", LogLevel::Info), LogDestination::Journal);
    unsetenv("JOURNAL_STREAM");
    captured.restore();
  }
  EXPECT_EQ(configureLog("apscr-test", LogLevel::Info), LogDestination::StandardError);
}

TEST(RobotLog, OnStandardErrorEachLineHasItsTimeLevelAndProgram) {
  CapturedStderr captured;
  ASSERT_EQ(configureLog("apscr-test", LogLevel::Info), LogDestination::StandardError);
  log(LogLevel::Debug, "not shown at info");
  log(LogLevel::Warning, "the board answers late");
  logf(LogLevel::Error, "tick %d overran by %.1f ms", 7, 2.5);
  setLogLevel(LogLevel::Error);
  log(LogLevel::Warning, "not shown at error");
  setLogLevel(LogLevel::Info);
  const std::vector<std::string> lines = captured.lines();
  ASSERT_EQ(lines.size(), 2u);
  for (const std::string& line : lines) {
    // 2026-12-21T18:04:05.123+0000 ...
    ASSERT_GE(line.size(), 29u) << line;
    EXPECT_EQ(line[4], '-') << line;
    EXPECT_EQ(line[10], 'T') << line;
    EXPECT_EQ(line[19], '.') << line;
    EXPECT_TRUE(line[23] == '+' || line[23] == '-') << line;
  }
  EXPECT_NE(lines[0].find(" warning apscr-test: the board answers late"), std::string::npos)
      << lines[0];
  EXPECT_NE(lines[1].find(" error apscr-test: tick 7 overran by 2.5 ms"), std::string::npos)
      << lines[1];
}

TEST(RobotLog, ALastingConditionIsLoggedOnceWithItsRepeatsCounted) {
  CapturedStderr captured;
  ASSERT_EQ(configureLog("apscr-test", LogLevel::Info), LogDestination::StandardError);
  LogOnce site(LogLevel::Warning);
  site.clear("nothing was wrong: not logged");
  for (int k = 0; k < 500; ++k) site.report("publishing the state failed");
  EXPECT_EQ(site.repeats(), 499u);
  site.report("publishing the state failed: no reader");
  site.report("publishing the state failed: no reader");
  site.clear("the state is published again");
  EXPECT_FALSE(site.active());
  site.report("publishing the state failed");
  const std::vector<std::string> lines = captured.lines();
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[0].find("warning apscr-test: publishing the state failed"), std::string::npos);
  EXPECT_NE(lines[1].find("no reader (the previous report repeated 499 more time(s))"),
            std::string::npos)
      << lines[1];
  EXPECT_NE(lines[2].find("info apscr-test: the state is published again (reported 2 times)"),
            std::string::npos)
      << lines[2];
  EXPECT_NE(lines[3].find("warning apscr-test: publishing the state failed"), std::string::npos);
}

TEST(RobotLog, LevelsByName) {
  EXPECT_EQ(parseLogLevel("warning"), LogLevel::Warning);
  EXPECT_EQ(parseLogLevel("debug"), LogLevel::Debug);
  EXPECT_FALSE(parseLogLevel("warn"));
  EXPECT_FALSE(parseLogLevel(""));
  EXPECT_EQ(logLevelName(LogLevel::Error), "error");
}

}  // namespace
}  // namespace apscr::onboard
