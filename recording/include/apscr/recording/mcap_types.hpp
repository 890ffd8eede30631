#pragma once
// The records of an MCAP file (https://mcap.dev/spec) as our reader and writer see them.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace apscr::recording {

/// Nanoseconds since the Unix epoch: MCAP's log and publish times.
using TimeNs = std::uint64_t;
using MetadataMap = std::map<std::string, std::string>;

struct Schema {
  std::uint16_t id = 0;
  std::string name;      ///< "apscr::msg::RobotState"
  std::string encoding;  ///< "omgidl"
  std::string data;      ///< the IDL text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;             ///< "apscr_state"
  std::string message_encoding;  ///< "cdr"
  MetadataMap metadata;
};

/// One message as a reader hands it out; `data` points into the reader's buffer and is valid
/// only during the callback that received it.
struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  TimeNs log_time = 0;
  TimeNs publish_time = 0;
  std::span<const std::uint8_t> data;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  TimeNs message_start_time = 0;
  TimeNs message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

/// A chunk's place in the file (the summary's Chunk Index record, or found by scanning).
struct ChunkInfo {
  TimeNs message_start_time = 0;
  TimeNs message_end_time = 0;
  std::uint64_t offset = 0;  ///< of the chunk record's opcode
  std::uint64_t length = 0;  ///< of the whole chunk record
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct Metadata {
  std::string name;
  MetadataMap values;
};

/// Where a file stops being readable, or a part of it that is not, and why.
struct Damage {
  std::uint64_t offset = 0;
  std::string what;
};

}  // namespace apscr::recording
