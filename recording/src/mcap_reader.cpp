#include "apscr/recording/mcap_reader.hpp"

#include "byte_io.hpp"

#include <fcntl.h>
#include <lz4frame.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <memory>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

namespace apscr::recording {

using core::ErrorCode;
using core::Expected;
using core::Status;

namespace {

/// Larger chunks are refused rather than allocated: ours are a few MiB.
constexpr std::uint64_t kMaxChunkBytes = 256ull << 20;
/// The decompressed chunks one read holds at once (chunks whose times overlap).
constexpr std::uint64_t kMaxHeldBytes = 512ull << 20;
/// Larger non-chunk records (a schema, a summary) are refused likewise.
constexpr std::uint64_t kMaxRecordBytes = 64ull << 20;
constexpr std::uint64_t kRecordHead = 9;  // opcode + u64 length
constexpr std::uint64_t kFooterRecord = kRecordHead + 20;

const char* opcodeName(std::uint8_t op) {
  switch (op) {
    case detail::kHeader: return "Header";
    case detail::kFooter: return "Footer";
    case detail::kSchema: return "Schema";
    case detail::kChannel: return "Channel";
    case detail::kMessage: return "Message";
    case detail::kChunk: return "Chunk";
    case detail::kMessageIndex: return "Message Index";
    case detail::kChunkIndex: return "Chunk Index";
    case detail::kAttachment: return "Attachment";
    case detail::kAttachmentIndex: return "Attachment Index";
    case detail::kStatistics: return "Statistics";
    case detail::kMetadata: return "Metadata";
    case detail::kMetadataIndex: return "Metadata Index";
    case detail::kSummaryOffset: return "Summary Offset";
    case detail::kDataEnd: return "Data End";
    default: return "unknown";
  }
}

std::string recordName(std::uint8_t op) {
  return std::string(opcodeName(op)) + " record (opcode 0x" + "0123456789abcdef"[op >> 4] +
         "0123456789abcdef"[op & 15] + ")";
}

/// The bytes of the file: a descriptor read with pread, or a buffer.
class Source {
 public:
  virtual ~Source() = default;
  [[nodiscard]] virtual std::uint64_t size() const = 0;
  /// Reads [offset, offset + n); false when the range is not all there.
  [[nodiscard]] virtual bool read(std::uint64_t offset, std::uint64_t n,
                                  std::vector<std::uint8_t>& out) const = 0;
};

class FileSource final : public Source {
 public:
  FileSource(int fd, std::uint64_t size) : fd_(fd), size_(size) {}
  ~FileSource() override { ::close(fd_); }
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  [[nodiscard]] std::uint64_t size() const override { return size_; }
  [[nodiscard]] bool read(std::uint64_t offset, std::uint64_t n,
                          std::vector<std::uint8_t>& out) const override {
    if (offset > size_ || n > size_ - offset) return false;
    out.resize(n);
    std::uint64_t done = 0;
    while (done < n) {
      const ssize_t r =
          ::pread(fd_, out.data() + done, n - done, static_cast<off_t>(offset + done));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      done += static_cast<std::uint64_t>(r);
    }
    return true;
  }

 private:
  int fd_;
  std::uint64_t size_;
};

class MemorySource final : public Source {
 public:
  explicit MemorySource(std::vector<std::uint8_t> bytes) : bytes_(std::move(bytes)) {}
  [[nodiscard]] std::uint64_t size() const override { return bytes_.size(); }
  [[nodiscard]] bool read(std::uint64_t offset, std::uint64_t n,
                          std::vector<std::uint8_t>& out) const override {
    if (offset > bytes_.size() || n > bytes_.size() - offset) return false;
    out.assign(bytes_.begin() + static_cast<std::ptrdiff_t>(offset),
               bytes_.begin() + static_cast<std::ptrdiff_t>(offset + n));
    return true;
  }

 private:
  std::vector<std::uint8_t> bytes_;
};

bool parseSchema(detail::Cursor& c, Schema& s) {
  s.id = c.get<std::uint16_t>();
  s.name = c.str();
  s.encoding = c.str();
  s.data = std::string(c.bytes32());
  return c.ok() && s.id != 0;  // schema id 0 is reserved for "no schema"
}

bool parseChannel(detail::Cursor& c, Channel& ch) {
  ch.id = c.get<std::uint16_t>();
  ch.schema_id = c.get<std::uint16_t>();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  ch.metadata = c.strMap();
  return c.ok();
}

bool parseMessageHead(detail::Cursor& c, MessageView& m) {
  m.channel_id = c.get<std::uint16_t>();
  m.sequence = c.get<std::uint32_t>();
  m.log_time = c.get<std::uint64_t>();
  m.publish_time = c.get<std::uint64_t>();
  if (!c.ok()) return false;
  m.data = {c.here(), c.left()};
  return true;
}

/// A chunk record's fields with its records decompressed.
struct ChunkHead {
  TimeNs start = 0;
  TimeNs end = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t crc = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
};

/// An LZ4 frame (MCAP's "lz4" chunks) of `size` bytes into exactly `expected` bytes; the empty
/// string on success, the reason otherwise.
std::string decompressLz4(const std::uint8_t* frame, std::size_t size, std::uint64_t expected,
                          std::vector<std::uint8_t>& out) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION)) != 0u) {
    return "lz4: no decompression context";
  }
  const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(
      raw, &LZ4F_freeDecompressionContext);
  out.resize(expected);
  std::size_t in_at = 0;
  std::size_t out_at = 0;
  std::string why;
  while (true) {
    std::size_t in_n = size - in_at;
    std::size_t out_n = out.size() - out_at;
    const std::size_t hint =
        LZ4F_decompress(ctx.get(), out.data() + out_at, &out_n, frame + in_at, &in_n, nullptr);
    if (LZ4F_isError(hint) != 0u) {
      why = std::string("lz4: ") + LZ4F_getErrorName(hint);
      break;
    }
    in_at += in_n;
    out_at += out_n;
    if (hint == 0) {  // the frame is complete
      if (out_at != expected) {
        why = "lz4 gave " + std::to_string(out_at) + " bytes, the chunk claims " +
              std::to_string(expected);
      } else if (in_at != size) {
        why = "lz4: " + std::to_string(size - in_at) + " bytes after the end of its frame";
      }
      break;
    }
    if (in_n == 0 && out_n == 0) {
      // No progress: the input is used up (a frame cut short), or the output is full.
      why = in_at == size ? "lz4: the frame ends early (truncated)"
                          : "lz4: the frame holds more than the chunk claims (" +
                                std::to_string(expected) + " bytes)";
      break;
    }
  }
  return why;
}

/// Parses a chunk record's content and decompresses its records into `records`; the empty
/// string on success, the reason otherwise.
std::string openChunk(const std::uint8_t* content, std::size_t n, ChunkHead& head,
                      std::vector<std::uint8_t>& records) {
  detail::Cursor c(content, n);
  head.start = c.get<std::uint64_t>();
  head.end = c.get<std::uint64_t>();
  head.uncompressed_size = c.get<std::uint64_t>();
  head.crc = c.get<std::uint32_t>();
  head.compression = c.str();
  head.compressed_size = c.get<std::uint64_t>();
  if (!c.ok()) return "its fields do not fit in the record";
  if (head.compressed_size > c.left()) {
    return "it claims " + std::to_string(head.compressed_size) +
           " bytes of records, the record holds " + std::to_string(c.left());
  }
  if (head.uncompressed_size > kMaxChunkBytes) {
    return "it claims " + std::to_string(head.uncompressed_size) +
           " uncompressed bytes, more than this reader accepts (" + std::to_string(kMaxChunkBytes) +
           ")";
  }
  const std::uint8_t* payload = c.here();
  if (head.compression.empty()) {
    if (head.compressed_size != head.uncompressed_size)
      return "uncompressed, yet its two sizes differ";
    records.assign(payload, payload + head.compressed_size);
  } else if (head.compression == "zstd") {
    const unsigned long long frame = ZSTD_getFrameContentSize(payload, head.compressed_size);
    if (frame != ZSTD_CONTENTSIZE_UNKNOWN && frame != head.uncompressed_size) {
      return "its zstd frame holds " + std::to_string(frame) + " bytes, the chunk claims " +
             std::to_string(head.uncompressed_size);
    }
    records.resize(head.uncompressed_size);
    const std::size_t got =
        ZSTD_decompress(records.data(), records.size(), payload, head.compressed_size);
    if (ZSTD_isError(got) != 0u) return std::string("zstd: ") + ZSTD_getErrorName(got);
    if (got != head.uncompressed_size) {
      return "zstd gave " + std::to_string(got) + " bytes, the chunk claims " +
             std::to_string(head.uncompressed_size);
    }
  } else if (head.compression == "lz4") {
    if (std::string why =
            decompressLz4(payload, head.compressed_size, head.uncompressed_size, records);
        !why.empty()) {
      return why;
    }
  } else {
    return "compression '" + head.compression + "' is not supported (only zstd, lz4 or none)";
  }
  if (head.crc != 0) {
    const std::uint32_t crc = detail::crc32Update(0, records.data(), records.size());
    if (crc != head.crc)
      return "CRC mismatch: the records give " + std::to_string(crc) + ", the chunk says " +
             std::to_string(head.crc);
  }
  return {};
}

/// Walks the records of a decompressed chunk; `fn(opcode, cursor over content, offset)`;
/// returns the reason it stopped early, empty when every record was well-formed.
template <typename Fn>
std::string walkRecords(const std::vector<std::uint8_t>& records, Fn&& fn) {
  std::uint64_t at = 0;
  while (at < records.size()) {
    if (records.size() - at < kRecordHead)
      return "a record header is cut at chunk byte " + std::to_string(at);
    detail::Cursor h(records.data() + at, kRecordHead);
    const auto op = h.get<std::uint8_t>();
    const auto len = h.get<std::uint64_t>();
    if (len > records.size() - at - kRecordHead) {
      return recordName(op) + " at chunk byte " + std::to_string(at) + " claims " +
             std::to_string(len) + " bytes, the chunk holds " +
             std::to_string(records.size() - at - kRecordHead);
    }
    detail::Cursor c(records.data() + at + kRecordHead, len);
    if (std::string why = fn(op, c, at); !why.empty()) return why;
    at += kRecordHead + len;
  }
  return {};
}

bool parseStatistics(detail::Cursor& c, Statistics& st) {
  st.message_count = c.get<std::uint64_t>();
  st.schema_count = c.get<std::uint16_t>();
  st.channel_count = c.get<std::uint32_t>();
  st.attachment_count = c.get<std::uint32_t>();
  st.metadata_count = c.get<std::uint32_t>();
  st.chunk_count = c.get<std::uint32_t>();
  st.message_start_time = c.get<std::uint64_t>();
  st.message_end_time = c.get<std::uint64_t>();
  st.channel_message_counts = c.idMap();
  return c.ok();
}

bool parseChunkIndex(detail::Cursor& c, ChunkInfo& ci) {
  ci.message_start_time = c.get<std::uint64_t>();
  ci.message_end_time = c.get<std::uint64_t>();
  ci.offset = c.get<std::uint64_t>();
  ci.length = c.get<std::uint64_t>();
  ci.message_index_offsets = c.idMap();
  ci.message_index_length = c.get<std::uint64_t>();
  ci.compression = c.str();
  ci.compressed_size = c.get<std::uint64_t>();
  ci.uncompressed_size = c.get<std::uint64_t>();
  return c.ok();
}

/// The Footer record at the end of a file, as read from the file's last bytes.
struct Footer {
  std::uint64_t offset = 0;  ///< of the record in the file
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
  std::vector<std::uint8_t> tail;  ///< the record and the trailing magic
};

/// What the summary section's records give, before the header and the metadata are read.
struct SummaryContent {
  FileSummary s;
  /// Offset and length of each metadata record, from the Metadata Index records.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> metadata_at;
};

/// One record of the summary section (which starts at byte `summary_start`), at byte
/// `record_at` of the file; the reason it is malformed, empty when it is not.
std::string parseSummaryRecord(std::uint8_t rop, detail::Cursor& c, std::uint64_t record_at,
                               std::uint64_t summary_start, SummaryContent& out) {
  const auto where = [&] { return recordName(rop) + " at byte " + std::to_string(record_at); };
  FileSummary& s = out.s;
  switch (rop) {
    case detail::kSchema: {
      Schema sc;
      if (!parseSchema(c, sc)) return "summary: malformed " + where();
      s.schemas.emplace(sc.id, std::move(sc));
      break;
    }
    case detail::kChannel: {
      Channel ch;
      if (!parseChannel(c, ch)) return "summary: malformed " + where();
      s.channels.emplace(ch.id, std::move(ch));
      break;
    }
    case detail::kStatistics:
      if (!parseStatistics(c, s.statistics)) return "summary: malformed " + where();
      break;
    case detail::kChunkIndex: {
      ChunkInfo ci;
      if (!parseChunkIndex(c, ci)) return "summary: malformed " + where();
      if (ci.offset < sizeof detail::kMagic || ci.offset > summary_start ||
          ci.length > summary_start - ci.offset) {
        return "summary: " + where() + " points outside the data section";
      }
      s.chunks.push_back(std::move(ci));
      break;
    }
    case detail::kMetadataIndex: {
      const auto offset = c.get<std::uint64_t>();
      const auto length = c.get<std::uint64_t>();
      (void)c.str();
      if (!c.ok()) return "summary: malformed " + where();
      out.metadata_at.emplace_back(offset, length);
      break;
    }
    default: break;  // summary offsets, attachment indexes, records we do not know: skipped
  }
  return {};
}

/// Where a scan is: the next record, the data section's CRC so far, and the buffers it reuses
/// from record to record.
struct ScanState {
  std::uint64_t size = 0;  ///< of the file
  std::uint64_t at = 0;    ///< the next record's offset
  std::uint32_t crc = 0;
  std::vector<std::uint8_t> buf;      ///< the record's opcode and length
  std::vector<std::uint8_t> records;  ///< a chunk's records, decompressed
  bool first = true;
  std::uint64_t last_report = 0;
};

/// A record's framing, as a scan reads it.
struct ScanRecord {
  std::uint8_t op = 0;
  std::uint64_t len = 0;  ///< of its content
  std::string where;      ///< the record and its offset, for messages
};

}  // namespace

struct McapReader::Impl {
  std::string name;
  std::unique_ptr<Source> source;
  FileSummary summary;
  /// Messages outside chunks (other writers): offset of the record and log time.
  std::vector<std::pair<std::uint64_t, TimeNs>> loose;

  void damage(std::uint64_t offset, std::string what) {
    summary.damage.push_back({offset, name + ": " + std::move(what)});
  }

  void addSchema(const Schema& s) { summary.schemas.emplace(s.id, s); }
  void addChannel(const Channel& c) { summary.channels.emplace(c.id, c); }

  /// A scan's tally per channel id; it becomes the statistics once every channel is known.
  struct Tally {
    std::uint64_t count = 0;
    TimeNs first = 0;
    TimeNs last = 0;
  };
  std::map<std::uint16_t, Tally> tally;

  void countMessage(const MessageView& m) {
    Tally& t = tally[m.channel_id];
    if (t.count == 0) t.first = t.last = m.log_time;
    ++t.count;
    t.first = std::min(t.first, m.log_time);
    t.last = std::max(t.last, m.log_time);
  }

  /// The statistics from the tallies: messages on a channel the file never defines cannot be
  /// read, so they are reported and not counted.
  void finishStatistics() {
    Statistics& st = summary.statistics;
    st.message_count = 0;
    st.channel_message_counts.clear();
    for (const auto& [id, t] : tally) {
      if (summary.channels.count(id) == 0) {
        damage(0, std::to_string(t.count) + " message(s) on channel " + std::to_string(id) +
                      ", which the file never defines (left out)");
        continue;
      }
      if (st.message_count == 0) st.message_start_time = t.first, st.message_end_time = t.last;
      st.message_count += t.count;
      st.message_start_time = std::min(st.message_start_time, t.first);
      st.message_end_time = std::max(st.message_end_time, t.last);
      st.channel_message_counts[id] = t.count;
    }
  }

  // ---- Indexed open: footer, summary, header, metadata. -------------------------------------

  /// True when the summary was read; false (with a damage entry when there was one to read)
  /// when the file has to be scanned.
  bool readSummary() {
    const std::uint64_t size = source->size();
    Footer footer;
    if (!readFooter(size, footer)) return false;
    std::vector<std::uint8_t> sum;
    if (!readSummarySection(footer, sum)) return false;
    const std::uint64_t summary_start = footer.summary_start;
    SummaryContent content;
    std::string bad =
        walkRecords(sum, [&](std::uint8_t rop, detail::Cursor& c, std::uint64_t at) -> std::string {
          return parseSummaryRecord(rop, c, summary_start + at, summary_start, content);
        });
    if (!bad.empty()) {
      damage(summary_start, bad + "; the file is scanned instead");
      return false;
    }
    FileSummary& s = content.s;
    keepEachChunkOnce(s.chunks, summary_start);
    if (!readIndexedHeader(s)) return false;
    readIndexedMetadata(content.metadata_at, s);
    s.damage = std::move(summary.damage);
    s.indexed = true;
    s.file_size = size;
    s.intact_bytes = size;
    summary = std::move(s);
    return true;
  }

  /// The Footer record before the trailing magic of a file of `size` bytes; false when there is
  /// none (reported when the trailing magic is there).
  bool readFooter(std::uint64_t size, Footer& footer) {
    if (size < sizeof detail::kMagic * 2 + kFooterRecord) return false;
    const std::uint64_t footer_at = size - sizeof detail::kMagic - kFooterRecord;
    footer.offset = footer_at;
    std::vector<std::uint8_t>& tail = footer.tail;
    if (!source->read(footer_at, kFooterRecord + sizeof detail::kMagic, tail)) return false;
    if (!std::equal(std::begin(detail::kMagic), std::end(detail::kMagic),
                    tail.begin() + kFooterRecord)) {
      return false;  // no trailing magic: the writer did not finish (a scan reads what is there)
    }
    detail::Cursor f(tail.data(), kFooterRecord);
    const auto op = f.get<std::uint8_t>();
    const auto len = f.get<std::uint64_t>();
    footer.summary_start = f.get<std::uint64_t>();
    footer.summary_offset_start = f.get<std::uint64_t>();
    footer.summary_crc = f.get<std::uint32_t>();
    if (op != detail::kFooter || len != 20) {
      damage(footer_at, "the trailing magic is there but no Footer record precedes it");
      return false;
    }
    return true;
  }

  /// The summary section's bytes, where the footer points, checked against its CRC; false
  /// when the file has no summary or it cannot be used (reported).
  bool readSummarySection(const Footer& footer, std::vector<std::uint8_t>& sum) {
    const std::uint64_t footer_at = footer.offset;
    const std::uint64_t summary_start = footer.summary_start;
    const std::uint64_t summary_offset_start = footer.summary_offset_start;
    const std::uint32_t summary_crc = footer.summary_crc;
    if (summary_start == 0) return false;  // a file without a summary
    if (summary_start < sizeof detail::kMagic || summary_start > footer_at ||
        summary_offset_start > footer_at ||
        (summary_offset_start != 0 && summary_offset_start < summary_start)) {
      damage(footer_at, "the footer points the summary at byte " + std::to_string(summary_start) +
                            ", outside the file's records");
      return false;
    }
    if (footer_at - summary_start > kMaxRecordBytes) {
      damage(summary_start, "the summary claims " + std::to_string(footer_at - summary_start) +
                                " bytes, more than this reader accepts");
      return false;
    }
    if (!source->read(summary_start, footer_at - summary_start, sum)) return false;
    if (summary_crc != 0) {
      std::uint32_t crc = detail::crc32Update(0, sum.data(), sum.size());
      crc = detail::crc32Update(crc, footer.tail.data(), kFooterRecord - 4);
      if (crc != summary_crc) {
        damage(summary_start, "summary CRC mismatch (" + std::to_string(crc) +
                                  ", the footer says " + std::to_string(summary_crc) +
                                  "); the file is scanned instead");
        return false;
      }
    }
    return true;
  }

  /// Sorts the summary's chunks by offset and leaves out (reporting them) those that repeat
  /// or lie inside another.
  void keepEachChunkOnce(std::vector<ChunkInfo>& chunks, std::uint64_t summary_start) {
    // Each chunk once: an index that lists one chunk many times (or chunks that overlap in the
    // file) would make every read decompress it again and again, all at once for chunks of
    // the same time. The repeats are reported and left out; what they point at is read once.
    std::stable_sort(chunks.begin(), chunks.end(),
                     [](const ChunkInfo& a, const ChunkInfo& b) { return a.offset < b.offset; });
    std::vector<ChunkInfo> once;
    for (ChunkInfo& c : chunks) {
      if (!once.empty() && c.offset < once.back().offset + once.back().length) {
        damage(summary_start,
               "the summary's Chunk Index lists the chunk at byte " +
                   std::to_string(once.back().offset) +
                   (c.offset == once.back().offset ? " again" : " and one inside it") +
                   " (at byte " + std::to_string(c.offset) + "): read once");
        continue;
      }
      once.push_back(std::move(c));
    }
    chunks = std::move(once);
  }

  /// The Header record's fields into `s`; false (reported when the record is not a Header or
  /// is too large) when the file has to be scanned.
  bool readIndexedHeader(FileSummary& s) {
    // The header, right after the leading magic.
    std::vector<std::uint8_t> head;
    if (!source->read(sizeof detail::kMagic, kRecordHead, head)) return false;
    detail::Cursor h(head.data(), head.size());
    const auto hop = h.get<std::uint8_t>();
    const auto hlen = h.get<std::uint64_t>();
    if (hop != detail::kHeader || hlen > kMaxRecordBytes ||
        !source->read(sizeof detail::kMagic + kRecordHead, hlen, head)) {
      damage(sizeof detail::kMagic,
             "no Header record after the magic; the file is scanned instead");
      return false;
    }
    detail::Cursor hc(head.data(), head.size());
    s.profile = hc.str();
    s.library = hc.str();
    return true;
  }

  /// The metadata records the summary's Metadata Index points at, into `s`; a missing or
  /// malformed one is reported and left out.
  void readIndexedMetadata(const std::vector<std::pair<std::uint64_t, std::uint64_t>>& metadata_at,
                           FileSummary& s) {
    for (const auto& [offset, length] : metadata_at) {
      std::vector<std::uint8_t> rec;
      if (length < kRecordHead || length > kMaxRecordBytes || !source->read(offset, length, rec)) {
        damage(offset, "the summary's Metadata Index points at a record that is not there");
        continue;
      }
      detail::Cursor m(rec.data(), rec.size());
      const auto mop = m.get<std::uint8_t>();
      (void)m.get<std::uint64_t>();
      Metadata md;
      md.name = m.str();
      md.values = m.strMap();
      if (mop != detail::kMetadata || !m.ok()) {
        damage(offset, "the summary's Metadata Index points at a malformed record");
        continue;
      }
      s.metadata.push_back(std::move(md));
    }
  }

  /// The file ends with a Footer record and the magic.
  [[nodiscard]] bool tailIntact() const {
    const std::uint64_t size = source->size();
    if (size < sizeof detail::kMagic * 2 + kFooterRecord) return false;
    std::vector<std::uint8_t> tail;
    if (!source->read(size - sizeof detail::kMagic - kFooterRecord,
                      kFooterRecord + sizeof detail::kMagic, tail)) {
      return false;
    }
    return tail[0] == detail::kFooter &&
           std::equal(std::begin(detail::kMagic), std::end(detail::kMagic),
                      tail.begin() + kFooterRecord);
  }
  // ---- Scan: every record from the start. ----------------------------------------------------

  void scan(const Progress& progress) {
    ScanState state;
    state.size = source->size();
    startScan(state.size);
    state.crc = detail::crc32Update(0, detail::kMagic, sizeof detail::kMagic);
    state.at = sizeof detail::kMagic;
    while (scanRecord(state, progress)) {
    }
    finishScan(state.size, progress);
  }

  /// Forgets what was read of a file of `size` bytes before the scan, except the damage found.
  void startScan(std::uint64_t size) {
    FileSummary kept_damage;
    kept_damage.damage = std::move(summary.damage);
    summary = FileSummary{};
    summary.damage = std::move(kept_damage.damage);
    summary.file_size = size;
    loose.clear();
    tally.clear();
  }

  /// Reads the record at `state.at` and moves past it; false when the scan stops there (the
  /// end of the data section, or damage that leaves nothing after it readable).
  bool scanRecord(ScanState& state, const Progress& progress) {
    const std::uint64_t size = state.size;
    const std::uint64_t at = state.at;
    summary.intact_bytes = at;
    if (progress && (at - state.last_report > (8u << 20) || at == size)) {
      progress(at, size);
      state.last_report = at;
    }
    if (at == size) {
      damage(at, "the file ends after byte " + std::to_string(at) +
                     " without a Data End record or footer (the writer did not finish)");
      return false;
    }
    ScanRecord rec;
    if (!readRecordHead(state, rec)) return false;
    const std::uint8_t op = rec.op;
    const std::uint64_t len = rec.len;
    const std::string& where = rec.where;
    if (op == detail::kAttachment) {
      skipAttachment(state, len);
      return true;
    }
    std::vector<std::uint8_t> content;
    if (!source->read(at + kRecordHead, len, content)) {
      damage(at, "truncated: " + where + " cannot be read");
      return false;
    }
    if (state.first && op != detail::kHeader) {
      damage(at, "malformed: the first record is a " + where + ", not a Header");
      return false;
    }
    state.first = false;
    if (op == detail::kDataEnd) {
      checkDataEnd(state, len, content);
      return false;
    }
    if (op == detail::kFooter) {
      summary.intact_bytes = size;
      return false;  // a file without a Data End record
    }
    state.crc = detail::crc32Update(state.crc, state.buf.data(), state.buf.size());
    state.crc = detail::crc32Update(state.crc, content.data(), content.size());
    scanContent(state, rec, content);
    state.at += kRecordHead + len;
    return true;
  }

  /// The opcode and length of the record at `state.at` (read into `state.buf`); false, the
  /// damage reported, when they cannot be read or the record cannot be.
  bool readRecordHead(ScanState& state, ScanRecord& rec) {
    const std::uint64_t size = state.size;
    const std::uint64_t at = state.at;
    if (!source->read(at, kRecordHead, state.buf)) {
      damage(at, "truncated: a record header at byte " + std::to_string(at) +
                     " is cut off by the end of the file");
      return false;
    }
    detail::Cursor h(state.buf.data(), state.buf.size());
    const auto op = h.get<std::uint8_t>();
    const auto len = h.get<std::uint64_t>();
    rec.op = op;
    rec.len = len;
    rec.where = recordName(op) + " at byte " + std::to_string(at);
    const std::string& where = rec.where;
    if (op == 0) {
      damage(at,
             "corrupt: opcode 0 at byte " + std::to_string(at) + "; nothing after it can be read");
      return false;
    }
    if (len > size - at - kRecordHead) {
      damage(at, "truncated: " + where + " claims " + std::to_string(len) + " bytes, " +
                     std::to_string(size - at - kRecordHead) + " remain");
      return false;
    }
    const std::uint64_t limit = op == detail::kChunk ? kMaxChunkBytes + 4096 : kMaxRecordBytes;
    if (len > limit && op != detail::kAttachment) {
      damage(at, "corrupt: " + where + " claims " + std::to_string(len) +
                     " bytes, more than this reader accepts");
      return false;
    }
    return true;
  }

  /// Counts the attachment at `state.at`, of `len` content bytes, into the CRC and moves past.
  void skipAttachment(ScanState& state, std::uint64_t len) {
    // Skipped unread: an attachment can be large and we do not show them.
    std::vector<std::uint8_t> piece;
    std::uint64_t done = 0;
    state.crc = detail::crc32Update(state.crc, state.buf.data(), state.buf.size());
    while (done < len) {
      const std::uint64_t n = std::min<std::uint64_t>(len - done, 8u << 20);
      if (!source->read(state.at + kRecordHead + done, n, piece)) break;
      state.crc = detail::crc32Update(state.crc, piece.data(), piece.size());
      done += n;
    }
    ++summary.statistics.attachment_count;
    state.at += kRecordHead + len;
  }

  /// The Data End record at `state.at` (`len` content bytes): the data section's CRC, then
  /// whether the summary and footer after it are whole.
  void checkDataEnd(const ScanState& state, std::uint64_t len,
                    const std::vector<std::uint8_t>& content) {
    const std::uint64_t at = state.at;
    const std::uint32_t crc = state.crc;
    detail::Cursor c(content.data(), content.size());
    const auto expected = c.get<std::uint32_t>();
    summary.data_section_verified = c.ok() && (expected == 0 || expected == crc);
    if (c.ok() && expected != 0 && expected != crc) {
      damage(at, "data section CRC mismatch: the records give " + std::to_string(crc) +
                     ", the Data End record says " + std::to_string(expected));
    }
    summary.intact_bytes = state.size;
    if (!tailIntact()) {
      damage(at + kRecordHead + len,
             "the summary or footer after the data section is cut off or damaged "
             "(the data section is whole)");
    }
  }

  /// A data section record at `state.at` by its opcode; a malformed one is reported and left
  /// out.
  void scanContent(ScanState& state, const ScanRecord& rec,
                   const std::vector<std::uint8_t>& content) {
    const std::uint64_t at = state.at;
    const std::string& where = rec.where;
    detail::Cursor c(content.data(), content.size());
    switch (rec.op) {
      case detail::kHeader:
        summary.profile = c.str();
        summary.library = c.str();
        if (!c.ok()) damage(at, "malformed " + where);
        break;
      case detail::kSchema: {
        Schema s;
        if (parseSchema(c, s))
          addSchema(s);
        else
          damage(at, "malformed " + where + " (left out)");
        break;
      }
      case detail::kChannel: {
        Channel ch;
        if (parseChannel(c, ch))
          addChannel(ch);
        else
          damage(at, "malformed " + where + " (left out)");
        break;
      }
      case detail::kMessage: {
        MessageView m;
        if (parseMessageHead(c, m)) {
          countMessage(m);
          loose.emplace_back(at, m.log_time);
        } else {
          damage(at, "malformed " + where + " (left out)");
        }
        break;
      }
      case detail::kChunk: scanChunk(state, rec, content); break;
      case detail::kMetadata: {
        Metadata md;
        md.name = c.str();
        md.values = c.strMap();
        if (c.ok())
          summary.metadata.push_back(std::move(md));
        else
          damage(at, "malformed " + where + " (left out)");
        break;
      }
      default: break;  // message indexes, attachments' indexes, unknown records: skipped
    }
  }

  /// The chunk at `state.at`: its schemas, channels and message counts, and its entry in the
  /// summary; a damaged chunk is reported and what it holds left out.
  void scanChunk(ScanState& state, const ScanRecord& rec,
                 const std::vector<std::uint8_t>& content) {
    const std::uint64_t at = state.at;
    const std::string& where = rec.where;
    ChunkHead ch;
    if (std::string why = openChunk(content.data(), content.size(), ch, state.records);
        !why.empty()) {
      damage(at, "damaged " + where + ": " + why + " (its messages are left out)");
      return;
    }
    ChunkInfo info;
    info.message_start_time = ch.start;
    info.message_end_time = ch.end;
    info.offset = at;
    info.length = kRecordHead + rec.len;
    info.compression = ch.compression;
    info.compressed_size = ch.compressed_size;
    info.uncompressed_size = ch.uncompressed_size;
    const std::map<std::uint16_t, Tally> before = tally;
    const std::string why = walkRecords(
        state.records, [&](std::uint8_t rop, detail::Cursor& rc, std::uint64_t) -> std::string {
          if (rop == detail::kSchema) {
            Schema s;
            if (!parseSchema(rc, s)) return "a malformed Schema record";
            addSchema(s);
          } else if (rop == detail::kChannel) {
            Channel chl;
            if (!parseChannel(rc, chl)) return "a malformed Channel record";
            addChannel(chl);
          } else if (rop == detail::kMessage) {
            MessageView m;
            if (!parseMessageHead(rc, m)) return "a malformed Message record";
            countMessage(m);
          }
          return {};
        });
    if (!why.empty()) {
      tally = before;
      damage(at, "damaged " + where + ": " + why + " (its messages are left out)");
      return;
    }
    summary.chunks.push_back(std::move(info));
    ++summary.statistics.chunk_count;
  }

  /// The statistics once the scan has stopped, and the last progress report.
  void finishScan(std::uint64_t size, const Progress& progress) {
    finishStatistics();
    Statistics& st = summary.statistics;
    st.schema_count = static_cast<std::uint16_t>(summary.schemas.size());
    st.channel_count = static_cast<std::uint32_t>(summary.channels.size());
    st.metadata_count = static_cast<std::uint32_t>(summary.metadata.size());
    summary.indexed = false;
    if (progress) progress(size, size);
  }
};

McapReader::McapReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
McapReader::McapReader(McapReader&&) noexcept = default;
McapReader& McapReader::operator=(McapReader&&) noexcept = default;
McapReader::~McapReader() = default;

Expected<McapReader> McapReader::open(const std::string& path, OpenMode mode,
                                      const Progress& progress) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return Status(ErrorCode::NotFound, "cannot open " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status(ErrorCode::InvalidArgument, path + " is not a regular file");
  }
  auto impl = std::make_unique<Impl>();
  impl->name = path;
  impl->source = std::make_unique<FileSource>(fd, static_cast<std::uint64_t>(st.st_size));
  return finishOpen(std::move(impl), mode, progress);
}

Expected<McapReader> McapReader::fromBytes(std::vector<std::uint8_t> bytes, OpenMode mode,
                                           const std::string& name) {
  auto impl = std::make_unique<Impl>();
  impl->name = name;
  impl->source = std::make_unique<MemorySource>(std::move(bytes));
  return finishOpen(std::move(impl), mode, {});
}

Expected<McapReader> McapReader::finishOpen(std::unique_ptr<Impl> impl, OpenMode mode,
                                            const Progress& progress) {
  std::vector<std::uint8_t> magic;
  if (!impl->source->read(0, sizeof detail::kMagic, magic) ||
      !std::equal(magic.begin(), magic.end(), std::begin(detail::kMagic))) {
    return Status(
        ErrorCode::InvalidArgument,
        impl->name +
            " is not an MCAP file: its first 8 bytes are not the MCAP magic (\\x89MCAP0\\r\\n)");
  }
  if (mode == OpenMode::Scan || !impl->readSummary()) impl->scan(progress);
  return McapReader(std::move(impl));
}

const FileSummary& McapReader::summary() const { return impl_->summary; }

Status McapReader::readMessages(TimeNs start, TimeNs end, const MessageFn& fn,
                                std::vector<Damage>* damage) const {
  const FileSummary& s = impl_->summary;
  const auto report = [&](std::uint64_t offset, std::string what) {
    if (damage != nullptr) damage->push_back({offset, impl_->name + ": " + std::move(what)});
  };
  // Chunks overlapping [start, end], by start time; chunks whose times overlap each other
  // are read together so that the messages come out in log-time order.
  std::vector<const ChunkInfo*> chunks;
  for (const ChunkInfo& c : s.chunks) {
    if (c.message_end_time >= start && c.message_start_time <= end) chunks.push_back(&c);
  }
  std::stable_sort(chunks.begin(), chunks.end(), [](const ChunkInfo* a, const ChunkInfo* b) {
    return a->message_start_time < b->message_start_time;
  });

  struct Pending {
    TimeNs log_time;
    std::size_t buffer;
    std::size_t offset;  // of the message record in its buffer
  };
  std::vector<std::vector<std::uint8_t>> buffers;
  std::vector<Pending> pending;
  bool stopped = false;
  const auto emit = [&]() {
    std::stable_sort(pending.begin(), pending.end(),
                     [](const Pending& a, const Pending& b) { return a.log_time < b.log_time; });
    for (const Pending& p : pending) {
      if (stopped) break;
      const std::vector<std::uint8_t>& b = buffers[p.buffer];
      detail::Cursor h(b.data() + p.offset, kRecordHead);
      (void)h.get<std::uint8_t>();
      const auto len = h.get<std::uint64_t>();
      detail::Cursor c(b.data() + p.offset + kRecordHead, len);
      MessageView m;
      (void)parseMessageHead(c, m);
      const auto ch = s.channels.find(m.channel_id);
      if (ch == s.channels.end()) continue;
      if (!fn(ch->second, m)) stopped = true;
    }
    pending.clear();
    buffers.clear();
  };

  // Loose messages (not in chunks) join the first batch; our writer never makes them.
  if (!impl_->loose.empty()) {
    for (const auto& [offset, log_time] : impl_->loose) {
      if (log_time < start || log_time > end) continue;
      std::vector<std::uint8_t> head;
      if (!impl_->source->read(offset, kRecordHead, head)) continue;
      detail::Cursor h(head.data(), head.size());
      (void)h.get<std::uint8_t>();
      const auto len = h.get<std::uint64_t>();
      std::vector<std::uint8_t> rec;
      if (len > kMaxRecordBytes || !impl_->source->read(offset, kRecordHead + len, rec)) continue;
      buffers.push_back(std::move(rec));
      pending.push_back({log_time, buffers.size() - 1, 0});
    }
  }

  TimeNs batch_end = 0;
  for (const Pending& p : pending) batch_end = std::max(batch_end, p.log_time);
  std::vector<std::uint8_t> content;
  // Chunks of overlapping times are held together; never more than this at once, whatever the
  // index says (past it, what is held goes out first: still every message, maybe not quite in
  // log-time order across the cut, which is reported).
  std::uint64_t held_bytes = 0;
  for (const ChunkInfo* c : chunks) {
    if (stopped) break;
    if (!pending.empty() && c->message_start_time > batch_end) {
      emit();
      held_bytes = 0;
    }
    if (held_bytes + c->uncompressed_size > kMaxHeldBytes && !buffers.empty()) {
      report(c->offset, "chunks of overlapping times hold more than " +
                            std::to_string(kMaxHeldBytes >> 20) +
                            " MiB together: messages go out in two batches");
      emit();
      held_bytes = 0;
    }
    if (c->length < kRecordHead || !impl_->source->read(c->offset, c->length, content)) {
      report(c->offset, "the chunk at byte " + std::to_string(c->offset) +
                            " is not all in the file (left out)");
      continue;
    }
    detail::Cursor h(content.data(), kRecordHead);
    const auto op = h.get<std::uint8_t>();
    const auto len = h.get<std::uint64_t>();
    if (op != detail::kChunk || len != c->length - kRecordHead) {
      report(c->offset, "the chunk index points at byte " + std::to_string(c->offset) +
                            ", where there is no chunk of that length (left out)");
      continue;
    }
    ChunkHead head;
    std::vector<std::uint8_t> records;
    if (std::string why = openChunk(content.data() + kRecordHead, len, head, records);
        !why.empty()) {
      report(c->offset,
             "damaged chunk at byte " + std::to_string(c->offset) + ": " + why + " (left out)");
      continue;
    }
    buffers.push_back(std::move(records));
    held_bytes += buffers.back().size();
    const std::size_t bi = buffers.size() - 1;
    const std::size_t first_pending = pending.size();
    const std::string why = walkRecords(
        buffers[bi], [&](std::uint8_t rop, detail::Cursor& rc, std::uint64_t at) -> std::string {
          if (rop != detail::kMessage) return {};
          MessageView m;
          if (!parseMessageHead(rc, m))
            return "a malformed Message record at chunk byte " + std::to_string(at);
          if (m.log_time >= start && m.log_time <= end) pending.push_back({m.log_time, bi, at});
          return {};
        });
    if (!why.empty()) {
      pending.resize(first_pending);
      report(c->offset,
             "damaged chunk at byte " + std::to_string(c->offset) + ": " + why + " (left out)");
      continue;
    }
    batch_end = std::max(batch_end, c->message_end_time);
  }
  if (!stopped) emit();
  return {};
}

}  // namespace apscr::recording
