#pragma once

#include "apscr/core/status.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace apscr::recording {

/// How much a folder of recordings may keep: a total size and an age, the oldest removed first.
/// Zero leaves that limit off.
struct RetentionPolicy {
  std::uint64_t max_bytes = 0;
  std::chrono::seconds max_age{0};
  /// The names of the recordings that count and may go (before ".mcap"): the station's by
  /// default; the robot's own frame recordings are "frames-".
  std::vector<std::string> prefixes{"cut-", "session-"};
};

/// What a folder holds and what pruning removed from it.
struct RetentionReport {
  std::vector<std::filesystem::path> removed;  ///< oldest first
  std::uint64_t removed_bytes = 0;
  std::size_t kept_files = 0;
  std::uint64_t kept_bytes = 0;
  /// Files that should have gone but could not be removed (permissions), each with why.
  std::vector<std::string> failures;
};

/// Removes recordings from `dir` until it is within `policy`: first every one older than the
/// age limit, then the oldest until the total fits. Only the folder's own regular files named
/// as the policy's prefixes say (by default the station's, `cut-*.mcap` and `session-*.mcap`),
/// count and are ever
/// removed (not subfolders, links, other recordings, or other files); `keep` (the file being
/// recorded, or the one just finished) is counted but never removed. Age is the file's modification
/// time against `now` (a file stamped in the future is the newest). A folder that does not exist
/// holds nothing; one that cannot be read is an error naming it.
[[nodiscard]] core::Expected<RetentionReport> pruneRecordings(
    const std::filesystem::path& dir, const RetentionPolicy& policy,
    std::filesystem::file_time_type now, const std::filesystem::path& keep = {});

}  // namespace apscr::recording
