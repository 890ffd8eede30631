#pragma once

#include "apscr/core/status.hpp"
#include "apscr/recording/mcap_types.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace apscr::recording {

/// What a reader knows of a file once it is open.
struct FileSummary {
  std::string profile;
  std::string library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  Statistics statistics;
  std::vector<ChunkInfo> chunks;  ///< in file order
  std::vector<Metadata> metadata;
  /// Where the file is damaged, first to last; empty for an intact file.
  std::vector<Damage> damage;
  /// True when the summary came from the footer (seeking needs no scan); false when the file
  /// was scanned from the start, because it has no summary, its summary is damaged, or a scan
  /// was asked for.
  bool indexed = false;
  /// A scan found the Data End record and its CRC matched: the data section is whole.
  bool data_section_verified = false;
  std::uint64_t file_size = 0;
  /// Bytes from the start that were read as well-formed records (the whole file when intact).
  std::uint64_t intact_bytes = 0;
};

enum class OpenMode {
  Auto,  ///< the summary through the footer when it is there and whole; a scan otherwise
  Scan,  ///< always read every record from the start: checks every CRC (`apscr info --verify`)
};

/// Reads MCAP files (https://mcap.dev/spec) written by us or by any other writer, chunked or
/// not, zstd- or lz4-compressed or uncompressed. Bad input never crashes it: a file that is not
/// MCAP is refused with the reason; a truncated or partly corrupt one is read up to the damage (and
/// past damaged chunks whose framing is intact), the damage listed in the summary.
/// Const member functions may be called from several threads at once.
class McapReader {
 public:
  /// Progress of a scan: bytes read so far and the file's size.
  using Progress = std::function<void(std::uint64_t done, std::uint64_t total)>;
  /// Receives messages; return false to stop.
  using MessageFn = std::function<bool(const Channel&, const MessageView&)>;

  [[nodiscard]] static core::Expected<McapReader> open(const std::string& path,
                                                       OpenMode mode = OpenMode::Auto,
                                                       const Progress& progress = {});
  /// Reads a file held in memory (the fuzzer, tests); `name` is used in messages.
  [[nodiscard]] static core::Expected<McapReader> fromBytes(std::vector<std::uint8_t> bytes,
                                                            OpenMode mode = OpenMode::Auto,
                                                            const std::string& name = "<memory>");
  McapReader(McapReader&&) noexcept;
  McapReader& operator=(McapReader&&) noexcept;
  ~McapReader();

  [[nodiscard]] const FileSummary& summary() const;

  /// Hands out the messages whose log time is in [start, end], in log-time order, finding
  /// their chunks through the chunk index (no scan). A chunk that turns out damaged is skipped
  /// and reported in `damage` (when given); the Status is an error only when the file cannot
  /// be read at all.
  [[nodiscard]] core::Status readMessages(TimeNs start, TimeNs end, const MessageFn& fn,
                                          std::vector<Damage>* damage = nullptr) const;
  /// Every message, in log-time order.
  [[nodiscard]] core::Status readAll(const MessageFn& fn,
                                     std::vector<Damage>* damage = nullptr) const {
    return readMessages(0, std::numeric_limits<TimeNs>::max(), fn, damage);
  }

 private:
  struct Impl;
  explicit McapReader(std::unique_ptr<Impl> impl);
  static core::Expected<McapReader> finishOpen(std::unique_ptr<Impl> impl, OpenMode mode,
                                               const Progress& progress);
  std::unique_ptr<Impl> impl_;
};

/// What recover() wrote.
struct RecoverReport {
  std::uint64_t messages = 0;
  std::uint64_t channels = 0;
  std::vector<Damage> damage;  ///< what was found damaged in the input and left out
};

/// Writes to `output` a valid, indexed MCAP file of everything intact in `input`: its schemas,
/// channels, metadata and every message of every undamaged chunk. Refuses to overwrite the
/// input.
[[nodiscard]] core::Status recover(const std::string& input, const std::string& output,
                                   RecoverReport* report = nullptr,
                                   const McapReader::Progress& progress = {});

/// Writes to `output` a valid, indexed MCAP file of the messages of `input` whose log times are
/// in [from, to] (nanoseconds since the Unix epoch), with all its schemas, channels and
/// metadata: a time slice of a session that any MCAP tool opens. Damaged chunks in the range
/// are left out and listed in the report; the rest is written. `progress` gets the fraction
/// of the range written. Refuses to overwrite the input.
[[nodiscard]] core::Status copySlice(const std::string& input, const std::string& output,
                                     TimeNs from, TimeNs to, RecoverReport* report = nullptr,
                                     const std::function<void(double)>& progress = {});

}  // namespace apscr::recording
