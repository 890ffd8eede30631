#include "apscr/recording/retention.hpp"

#include <algorithm>
#include <system_error>

namespace apscr::recording {

namespace fs = std::filesystem;

core::Expected<RetentionReport> pruneRecordings(const fs::path& dir, const RetentionPolicy& policy,
                                                fs::file_time_type now, const fs::path& keep) {
  struct Entry {
    fs::path path;
    std::uint64_t bytes = 0;
    fs::file_time_type written;
  };
  RetentionReport report;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return report;
  std::vector<Entry> entries;
  fs::directory_iterator it(dir, ec);
  if (ec) {
    return core::Status(core::ErrorCode::Unavailable,
                        "cannot read the recordings folder " + dir.string() + ": " + ec.message());
  }
  std::error_code keep_ec;
  const fs::path kept = keep.empty() ? fs::path{} : fs::weakly_canonical(keep, keep_ec);
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const fs::directory_entry& e = *it;
    std::error_code entry_ec;
    // The folder's owner's own recordings only: by default the station's, cut-*.mcap and
    // session-*.mcap.
    const std::string name = e.path().filename().string();
    const bool ours = std::any_of(policy.prefixes.begin(), policy.prefixes.end(),
                                  [&](const std::string& p) { return name.rfind(p, 0) == 0; });
    if (!ours || !e.is_regular_file(entry_ec) || e.is_symlink(entry_ec) ||
        e.path().extension() != ".mcap") {
      continue;
    }
    Entry entry{e.path(), e.file_size(entry_ec), e.last_write_time(entry_ec)};
    if (entry_ec) continue;  // gone meanwhile
    entries.push_back(std::move(entry));
  }
  if (ec) {
    return core::Status(core::ErrorCode::Unavailable,
                        "cannot read the recordings folder " + dir.string() + ": " + ec.message());
  }
  // Oldest first; the same time in name order, so the outcome does not depend on the folder's.
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.written != b.written ? a.written < b.written : a.path < b.path;
  });
  std::uint64_t total = 0;
  for (const Entry& e : entries) total += e.bytes;
  const auto isKept = [&](const Entry& e) {
    if (kept.empty()) return false;
    std::error_code c;
    return fs::weakly_canonical(e.path, c) == kept;
  };
  const auto remove = [&](const Entry& e) {
    std::error_code c;
    if (!fs::remove(e.path, c) && c) {
      report.failures.push_back(e.path.string() + ": " + c.message());
      return false;
    }
    report.removed.push_back(e.path);
    report.removed_bytes += e.bytes;
    total -= e.bytes;
    return true;
  };
  std::vector<bool> gone(entries.size(), false);
  if (policy.max_age.count() > 0) {
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (now - entries[i].written > policy.max_age && !isKept(entries[i]))
        gone[i] = remove(entries[i]);
    }
  }
  if (policy.max_bytes > 0) {
    for (std::size_t i = 0; i < entries.size() && total > policy.max_bytes; ++i) {
      if (!gone[i] && !isKept(entries[i])) gone[i] = remove(entries[i]);
    }
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (!gone[i]) {
      ++report.kept_files;
      report.kept_bytes += entries[i].bytes;
    }
  }
  return report;
}

}  // namespace apscr::recording
