#include "apscr/recording/mcap_writer.hpp"

#include "byte_io.hpp"

#include <fcntl.h>
#include <lz4frame.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

namespace apscr::recording {

using core::ErrorCode;
using core::Expected;
using core::Status;

struct McapWriter::Impl {
  struct IndexEntry {
    TimeNs log_time;
    std::uint64_t offset;
  };

  std::string path;
  WriterOptions options;
  int fd = -1;
  std::uint64_t offset = 0;    // bytes written to the file
  std::uint32_t data_crc = 0;  // over everything written before the Data End record
  bool closed = false;
  Status failed;  // the first write error: nothing is written after it

  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<ChunkInfo> chunk_indexes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> metadata_records;  // offset, length
  std::vector<std::string> metadata_names;
  Statistics stats;

  // The open chunk.
  std::vector<std::uint8_t> chunk;
  TimeNs chunk_start = 0;
  TimeNs chunk_end = 0;
  std::map<std::uint16_t, std::vector<IndexEntry>> chunk_index;
  std::vector<std::uint8_t> compressed;
  ZSTD_CCtx* zstd = nullptr;

  ~Impl() {
    if (zstd != nullptr) ZSTD_freeCCtx(zstd);
    if (fd >= 0) ::close(fd);
  }

  Status writeBytes(const std::uint8_t* p, std::size_t n, bool in_data_section) {
    if (!failed.ok()) return failed;
    if (in_data_section) data_crc = detail::crc32Update(data_crc, p, n);
    std::size_t done = 0;
    while (done < n) {
      const ssize_t w = ::write(fd, p + done, n - done);
      if (w < 0) {
        if (errno == EINTR) continue;
        failed = Status(ErrorCode::Internal, "writing " + path + " at byte " +
                                                 std::to_string(offset + done) + ": " +
                                                 std::strerror(errno));
        return failed;
      }
      done += static_cast<std::size_t>(w);
    }
    offset += n;
    return {};
  }
  Status writeData(const std::vector<std::uint8_t>& b) {
    return writeBytes(b.data(), b.size(), true);
  }

  Status usable() const {
    if (closed) return Status(ErrorCode::InvalidArgument, path + ": the writer is closed");
    return failed;
  }

  Status flushChunk() {
    if (chunk.empty()) return {};
    std::string compression;
    const std::uint8_t* payload = chunk.data();
    std::size_t payload_size = chunk.size();
    if (options.lz4) {
      compressed.resize(LZ4F_compressFrameBound(chunk.size(), nullptr));
      const std::size_t n = LZ4F_compressFrame(compressed.data(), compressed.size(), chunk.data(),
                                               chunk.size(), nullptr);
      if (LZ4F_isError(n) != 0u) {
        return Status(ErrorCode::Internal,
                      path + ": lz4 could not compress a chunk: " + LZ4F_getErrorName(n));
      }
      compression = "lz4";
      payload = compressed.data();
      payload_size = n;
    } else if (options.zstd_level > 0) {
      compressed.resize(ZSTD_compressBound(chunk.size()));
      const std::size_t n = ZSTD_compressCCtx(zstd, compressed.data(), compressed.size(),
                                              chunk.data(), chunk.size(), options.zstd_level);
      if (ZSTD_isError(n) != 0u) {
        return Status(ErrorCode::Internal,
                      path + ": zstd could not compress a chunk: " + ZSTD_getErrorName(n));
      }
      compression = "zstd";
      payload = compressed.data();
      payload_size = n;
    }
    ChunkInfo info;
    info.message_start_time = chunk_start;
    info.message_end_time = chunk_end;
    info.offset = offset;
    info.compression = compression;
    info.compressed_size = payload_size;
    info.uncompressed_size = chunk.size();

    std::vector<std::uint8_t> head;
    detail::Out out(head);
    const std::size_t rec = out.beginRecord(detail::kChunk);
    out.put(chunk_start);
    out.put(chunk_end);
    out.put(std::uint64_t{chunk.size()});
    out.put(detail::crc32Update(0, chunk.data(), chunk.size()));
    out.str(compression);
    out.put(std::uint64_t{payload_size});
    // The record's length covers the payload that follows the head.
    const std::uint64_t content = head.size() - rec + payload_size;
    for (std::size_t i = 0; i < 8; ++i)
      head[rec - 8 + i] = static_cast<std::uint8_t>(content >> (8 * i));
    if (Status s = writeData(head); !s.ok()) return s;
    if (Status s = writeBytes(payload, payload_size, true); !s.ok()) return s;
    info.length = offset - info.offset;

    // One Message Index record per channel in the chunk, in channel order.
    const std::uint64_t index_start = offset;
    std::vector<std::uint8_t> index;
    detail::Out iout(index);
    for (auto& [channel, entries] : chunk_index) {
      std::stable_sort(
          entries.begin(), entries.end(),
          [](const IndexEntry& a, const IndexEntry& b) { return a.log_time < b.log_time; });
      info.message_index_offsets[channel] = index_start + index.size();
      const std::size_t r = iout.beginRecord(detail::kMessageIndex);
      iout.put(channel);
      const std::size_t arr = iout.beginLength32();
      for (const IndexEntry& e : entries) {
        iout.put(e.log_time);
        iout.put(e.offset);
      }
      iout.endLength32(arr);
      iout.endRecord(r);
    }
    if (Status s = writeData(index); !s.ok()) return s;
    info.message_index_length = index.size();
    chunk_indexes.push_back(std::move(info));
    ++stats.chunk_count;
    chunk.clear();
    chunk_index.clear();
    if (options.sync_chunks && ::fdatasync(fd) != 0) {
      return Status(ErrorCode::Internal, "syncing " + path + ": " + std::strerror(errno));
    }
    return {};
  }

  Status close() {
    if (Status s = usable(); !s.ok()) return s;
    if (Status s = flushChunk(); !s.ok()) return s;
    std::vector<std::uint8_t> b;
    detail::Out out(b);
    std::size_t r = out.beginRecord(detail::kDataEnd);
    out.put(data_crc);
    out.endRecord(r);
    if (Status s = writeBytes(b.data(), b.size(), false); !s.ok()) return s;

    // The summary: one group per record kind, each listed in the summary offsets.
    const std::uint64_t summary_start = offset;
    std::vector<std::uint8_t> summary;
    detail::Out sout(summary);
    struct Group {
      std::uint8_t opcode;
      std::uint64_t start;
      std::uint64_t length;
    };
    std::vector<Group> groups;
    const auto group = [&](std::uint8_t opcode, const auto& fill) {
      const std::size_t before = summary.size();
      fill();
      if (summary.size() > before) {
        groups.push_back({opcode, summary_start + before, summary.size() - before});
      }
    };
    group(detail::kSchema, [&] {
      for (const Schema& s : schemas) appendSchema(sout, s);
    });
    group(detail::kChannel, [&] {
      for (const Channel& c : channels) appendChannel(sout, c);
    });
    group(detail::kStatistics, [&] {
      const std::size_t rs = sout.beginRecord(detail::kStatistics);
      sout.put(stats.message_count);
      sout.put(static_cast<std::uint16_t>(schemas.size()));
      sout.put(static_cast<std::uint32_t>(channels.size()));
      sout.put(std::uint32_t{0});  // attachments
      sout.put(static_cast<std::uint32_t>(metadata_records.size()));
      sout.put(stats.chunk_count);
      sout.put(stats.message_start_time);
      sout.put(stats.message_end_time);
      const std::size_t m = sout.beginLength32();
      for (const auto& [id, n] : stats.channel_message_counts) {
        sout.put(id);
        sout.put(n);
      }
      sout.endLength32(m);
      sout.endRecord(rs);
    });
    group(detail::kChunkIndex, [&] {
      for (const ChunkInfo& c : chunk_indexes) {
        const std::size_t rc = sout.beginRecord(detail::kChunkIndex);
        sout.put(c.message_start_time);
        sout.put(c.message_end_time);
        sout.put(c.offset);
        sout.put(c.length);
        const std::size_t m = sout.beginLength32();
        for (const auto& [id, at] : c.message_index_offsets) {
          sout.put(id);
          sout.put(at);
        }
        sout.endLength32(m);
        sout.put(c.message_index_length);
        sout.str(c.compression);
        sout.put(c.compressed_size);
        sout.put(c.uncompressed_size);
        sout.endRecord(rc);
      }
    });
    group(detail::kMetadataIndex, [&] {
      for (std::size_t i = 0; i < metadata_records.size(); ++i) {
        const std::size_t rm = sout.beginRecord(detail::kMetadataIndex);
        sout.put(metadata_records[i].first);
        sout.put(metadata_records[i].second);
        sout.str(metadata_names[i]);
        sout.endRecord(rm);
      }
    });
    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const Group& g : groups) {
      const std::size_t ro = sout.beginRecord(detail::kSummaryOffset);
      sout.put(g.opcode);
      sout.put(g.start);
      sout.put(g.length);
      sout.endRecord(ro);
    }
    // Footer: its CRC covers the summary, the summary offsets and the footer's own fields
    // before the CRC.
    sout.put(std::uint8_t{detail::kFooter});
    sout.put(std::uint64_t{20});  // written now, not patched: the CRC covers it
    sout.put(summary_start);
    sout.put(summary_offset_start);
    const std::uint32_t summary_crc = detail::crc32Update(0, summary.data(), summary.size());
    sout.put(summary_crc);
    sout.bytes(detail::kMagic, sizeof detail::kMagic);
    if (Status s = writeBytes(summary.data(), summary.size(), false); !s.ok()) return s;
    closed = true;
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
      fd = -1;
      return Status(ErrorCode::Internal, "closing " + path + ": " + std::strerror(errno));
    }
    fd = -1;
    return {};
  }

  static void appendSchema(detail::Out& out, const Schema& s) {
    const std::size_t r = out.beginRecord(detail::kSchema);
    out.put(s.id);
    out.str(s.name);
    out.str(s.encoding);
    out.str(s.data);
    out.endRecord(r);
  }
  static void appendChannel(detail::Out& out, const Channel& c) {
    const std::size_t r = out.beginRecord(detail::kChannel);
    out.put(c.id);
    out.put(c.schema_id);
    out.str(c.topic);
    out.str(c.message_encoding);
    out.strMap(c.metadata);
    out.endRecord(r);
  }
};

McapWriter::McapWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

McapWriter::~McapWriter() {
  if (impl_ && !impl_->closed) (void)impl_->close();
}

Expected<std::unique_ptr<McapWriter>> McapWriter::create(const std::string& path,
                                                         WriterOptions options) {
  if (options.chunk_size_bytes == 0) {
    return Status(ErrorCode::InvalidArgument, "MCAP writer: chunk_size_bytes must be positive");
  }
  if (options.zstd_level < 0 || options.zstd_level > ZSTD_maxCLevel()) {
    return Status(ErrorCode::InvalidArgument,
                  "MCAP writer: zstd level " + std::to_string(options.zstd_level) +
                      " is not in 0.." + std::to_string(ZSTD_maxCLevel()));
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options = std::move(options);
  const int how = impl->options.exclusive ? O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC
                                          : O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC;
  impl->fd = ::open(path.c_str(), how, 0644);
  if (impl->fd < 0) {
    if (errno == EEXIST) {
      return Status(ErrorCode::InvalidArgument,
                    path + " exists already: a new recording never replaces a file");
    }
    return Status(ErrorCode::NotFound, "cannot create " + path + ": " + std::strerror(errno));
  }
  if (impl->options.zstd_level > 0) impl->zstd = ZSTD_createCCtx();
  std::vector<std::uint8_t> b;
  detail::Out out(b);
  out.bytes(detail::kMagic, sizeof detail::kMagic);
  const std::size_t r = out.beginRecord(detail::kHeader);
  out.str(impl->options.profile);
  out.str(impl->options.library);
  out.endRecord(r);
  if (Status s = impl->writeData(b); !s.ok()) return s;
  return std::unique_ptr<McapWriter>(new McapWriter(std::move(impl)));
}

Expected<std::uint16_t> McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                              const std::string& data) {
  if (Status s = impl_->usable(); !s.ok()) return s;
  if (impl_->schemas.size() >= 0xFFFE) {
    return Status(ErrorCode::InvalidArgument, impl_->path + ": too many schemas");
  }
  Schema s{static_cast<std::uint16_t>(impl_->schemas.size() + 1), name, encoding, data};
  std::vector<std::uint8_t> b;
  detail::Out out(b);
  Impl::appendSchema(out, s);
  if (Status st = impl_->writeData(b); !st.ok()) return st;
  impl_->schemas.push_back(std::move(s));
  return impl_->schemas.back().id;
}

Expected<std::uint16_t> McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                               const std::string& message_encoding,
                                               const MetadataMap& metadata) {
  if (Status s = impl_->usable(); !s.ok()) return s;
  if (schema_id > impl_->schemas.size()) {
    return Status(ErrorCode::InvalidArgument, impl_->path + ": channel '" + topic +
                                                  "' names schema " + std::to_string(schema_id) +
                                                  ", which was not added");
  }
  if (impl_->channels.size() >= 0xFFFF) {
    return Status(ErrorCode::InvalidArgument, impl_->path + ": too many channels");
  }
  Channel c{static_cast<std::uint16_t>(impl_->channels.size()), schema_id, topic, message_encoding,
            metadata};
  std::vector<std::uint8_t> b;
  detail::Out out(b);
  Impl::appendChannel(out, c);
  if (Status st = impl_->writeData(b); !st.ok()) return st;
  impl_->channels.push_back(std::move(c));
  return impl_->channels.back().id;
}

Status McapWriter::addMetadata(const std::string& name, const MetadataMap& values) {
  if (Status s = impl_->usable(); !s.ok()) return s;
  std::vector<std::uint8_t> b;
  detail::Out out(b);
  const std::size_t r = out.beginRecord(detail::kMetadata);
  out.str(name);
  out.strMap(values);
  out.endRecord(r);
  const std::uint64_t at = impl_->offset;
  if (Status s = impl_->writeData(b); !s.ok()) return s;
  impl_->metadata_records.emplace_back(at, b.size());
  impl_->metadata_names.push_back(name);
  return {};
}

Status McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, TimeNs log_time,
                         TimeNs publish_time, std::span<const std::uint8_t> data) {
  Impl& m = *impl_;
  if (Status s = m.usable(); !s.ok()) return s;
  if (channel_id >= m.channels.size()) {
    return Status(
        ErrorCode::InvalidArgument,
        m.path + ": message on channel " + std::to_string(channel_id) + ", which was not added");
  }
  if (!m.chunk.empty() &&
      (log_time > m.chunk_start + static_cast<TimeNs>(m.options.chunk_duration.count()) ||
       m.chunk.size() + data.size() > m.options.chunk_size_bytes)) {
    if (Status s = m.flushChunk(); !s.ok()) return s;
  }
  if (m.chunk.empty()) {
    m.chunk_start = log_time;
    m.chunk_end = log_time;
  }
  m.chunk_start = std::min(m.chunk_start, log_time);
  m.chunk_end = std::max(m.chunk_end, log_time);
  m.chunk_index[channel_id].push_back({log_time, m.chunk.size()});
  detail::Out out(m.chunk);
  const std::size_t r = out.beginRecord(detail::kMessage);
  out.put(channel_id);
  out.put(sequence);
  out.put(log_time);
  out.put(publish_time);
  out.bytes(data.data(), data.size());
  out.endRecord(r);

  Statistics& st = m.stats;
  if (st.message_count == 0) {
    st.message_start_time = log_time;
    st.message_end_time = log_time;
  }
  ++st.message_count;
  st.message_start_time = std::min(st.message_start_time, log_time);
  st.message_end_time = std::max(st.message_end_time, log_time);
  ++st.channel_message_counts[channel_id];
  return {};
}

Status McapWriter::closeChunkIfOlder(TimeNs now) {
  if (Status s = impl_->usable(); !s.ok()) return s;
  if (impl_->chunk.empty()) return {};
  if (now >= impl_->chunk_start + static_cast<TimeNs>(impl_->options.chunk_duration.count())) {
    return impl_->flushChunk();
  }
  return {};
}

Status McapWriter::flushChunk() {
  if (Status s = impl_->usable(); !s.ok()) return s;
  return impl_->flushChunk();
}

Status McapWriter::close() { return impl_->close(); }

std::uint64_t McapWriter::bytesWritten() const { return impl_->offset + impl_->chunk.size(); }
std::uint64_t McapWriter::messageCount() const { return impl_->stats.message_count; }
TimeNs McapWriter::firstMessageTime() const {
  return impl_->stats.message_count == 0 ? 0 : impl_->stats.message_start_time;
}
const std::string& McapWriter::path() const { return impl_->path; }

}  // namespace apscr::recording
