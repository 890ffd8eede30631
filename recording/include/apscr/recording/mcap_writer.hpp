#pragma once

#include "apscr/core/status.hpp"
#include "apscr/recording/mcap_types.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace apscr::recording {

struct WriterOptions {
  std::string profile;  ///< the Header's profile; empty: none
  std::string library = "apscr";
  /// A chunk is written when its records reach this many bytes (uncompressed) ...
  std::uint64_t chunk_size_bytes = 4u << 20;
  /// ... or when its first message is this much older (log time) than the newest, or than the
  /// time passed to closeChunkIfOlder(): what a recorder killed at any moment can lose.
  std::chrono::nanoseconds chunk_duration = std::chrono::milliseconds(500);
  /// zstd level; 0 writes chunks uncompressed.
  int zstd_level = 3;
  /// Chunks in the LZ4 frame format instead (MCAP's "lz4"), for tools that want it; zstd_level
  /// is then not used.
  bool lz4 = false;
  /// fdatasync after every chunk, so a power loss (not only a killed process) keeps it too.
  bool sync_chunks = false;
  /// Create the file only if there is none (O_EXCL, no symbolic link followed): an existing
  /// file is an error, never truncated.
  bool exclusive = false;
};

/// Writes one MCAP file: magic and header at once, schemas, channels and metadata in the data
/// section as they are added (so a truncated file still has them), messages in zstd chunks
/// each followed by its message indexes, and on close() the summary (schemas, channels,
/// statistics, chunk and metadata indexes), the summary offsets and the footer, with the
/// data-section and summary CRCs. Single-threaded.
class McapWriter {
 public:
  /// Creates (truncates) `path` and writes the magic and the header.
  [[nodiscard]] static core::Expected<std::unique_ptr<McapWriter>> create(
      const std::string& path, WriterOptions options = {});
  /// Closes the file if close() was not called (errors are lost then).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  [[nodiscard]] core::Expected<std::uint16_t> addSchema(const std::string& name,
                                                        const std::string& encoding,
                                                        const std::string& data);
  /// `schema_id` 0 means no schema; otherwise one addSchema returned.
  [[nodiscard]] core::Expected<std::uint16_t> addChannel(std::uint16_t schema_id,
                                                         const std::string& topic,
                                                         const std::string& message_encoding,
                                                         const MetadataMap& metadata = {});
  [[nodiscard]] core::Status addMetadata(const std::string& name, const MetadataMap& values);
  [[nodiscard]] core::Status write(std::uint16_t channel_id, std::uint32_t sequence,
                                   TimeNs log_time, TimeNs publish_time,
                                   std::span<const std::uint8_t> data);
  /// Writes the open chunk when its first message is `chunk_duration` older than `now`;
  /// a recorder calls it while no message arrives.
  [[nodiscard]] core::Status closeChunkIfOlder(TimeNs now);
  /// Writes the open chunk, if any.
  [[nodiscard]] core::Status flushChunk();
  /// Writes the summary and the footer and closes the file; nothing can be written after.
  [[nodiscard]] core::Status close();

  [[nodiscard]] std::uint64_t bytesWritten() const;
  [[nodiscard]] std::uint64_t messageCount() const;
  /// Log time of the first message, 0 before one.
  [[nodiscard]] TimeNs firstMessageTime() const;
  [[nodiscard]] const std::string& path() const;

 private:
  struct Impl;
  explicit McapWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::recording
