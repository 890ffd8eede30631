// The MCAP writer and reader on files of known content: round trips, seeking, and every kind
// of damage a killed recorder or a bad disk leaves.

#include "apscr/recording/mcap_reader.hpp"
#include "apscr/recording/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

namespace apscr::recording {
namespace {

namespace fs = std::filesystem;
constexpr TimeNs kT0 = 1'765'000'000'000'000'000ull;  // a plausible epoch time
constexpr TimeNs kMs = 1'000'000;

struct Sent {
  std::uint16_t channel;
  std::uint32_t sequence;
  TimeNs log_time;
  std::vector<std::uint8_t> data;
};

fs::path tempFile(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return fs::temp_directory_path() / ("apscr_mcap_" + std::string(info->name()) + "_" +
                                      std::to_string(::getpid()) + "_" + name);
}

std::vector<std::uint8_t> readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Writes three channels for `seconds` of log time (messages every 10, 25 and 100 ms) and
/// returns what it wrote.
std::vector<Sent> writeSample(const fs::path& path, double seconds, WriterOptions options = {}) {
  auto w = McapWriter::create(path.string(), options);
  EXPECT_TRUE(w.ok()) << w.status().message();
  McapWriter& writer = **w;
  const auto s1 = writer.addSchema("apscr::msg::A", "omgidl",
                                   "module apscr { module msg { struct A { long x; }; }; };");
  const auto s2 = writer.addSchema("apscr::msg::B", "omgidl",
                                   "module apscr { module msg { struct B { octet y[100]; }; }; };");
  EXPECT_TRUE(s1.ok() && s2.ok());
  const std::uint16_t c0 = *writer.addChannel(*s1, "fast", "cdr", {{"qos", "reliable"}});
  const std::uint16_t c1 = *writer.addChannel(*s2, "mid", "cdr");
  const std::uint16_t c2 = *writer.addChannel(*s1, "slow", "cdr");
  EXPECT_TRUE(writer.addMetadata("session", {{"robot", "apscr-1"}, {"station", "test"}}).ok());
  std::vector<Sent> sent;
  std::mt19937 rng(7);
  const auto total_ms = static_cast<int>(seconds * 1000);
  std::uint32_t seq[3] = {0, 0, 0};
  for (int ms = 0; ms < total_ms; ++ms) {
    for (int k = 0; k < 3; ++k) {
      const int period = k == 0 ? 10 : k == 1 ? 25 : 100;
      if (ms % period != 0) continue;
      const std::uint16_t ch = k == 0 ? c0 : k == 1 ? c1 : c2;
      Sent s{ch, seq[k]++, kT0 + static_cast<TimeNs>(ms) * kMs, {}};
      s.data.resize(k == 1 ? 104 : 8);
      for (auto& b : s.data) b = static_cast<std::uint8_t>(rng() % 16);  // compressible
      EXPECT_TRUE(writer.write(s.channel, s.sequence, s.log_time, s.log_time - 3, s.data).ok());
      sent.push_back(std::move(s));
    }
  }
  EXPECT_TRUE(writer.close().ok());
  return sent;
}

std::vector<Sent> readBack(const McapReader& r, TimeNs from = 0, TimeNs to = ~TimeNs{0},
                           std::vector<Damage>* damage = nullptr) {
  std::vector<Sent> got;
  const core::Status s = r.readMessages(
      from, to,
      [&](const Channel& c, const MessageView& m) {
        EXPECT_EQ(c.id, m.channel_id);
        got.push_back({m.channel_id, m.sequence, m.log_time, {m.data.begin(), m.data.end()}});
        return true;
      },
      damage);
  EXPECT_TRUE(s.ok()) << s.message();
  return got;
}

/// Flips bits of the byte `from_end` bytes before the end of chunk `bad` in the file, and
/// returns how many of `sent` lie outside that chunk's time range (what a reader still gives).
std::size_t damageChunk(const fs::path& path, const ChunkInfo& bad, std::uint64_t from_end,
                        std::uint8_t flip, const std::vector<Sent>& sent) {
  auto bytes = readBytes(path);
  bytes[bad.offset + bad.length - from_end] ^= flip;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  }
  std::size_t outside = 0;
  for (const Sent& m : sent) {
    if (m.log_time < bad.message_start_time || m.log_time > bad.message_end_time) ++outside;
  }
  return outside;
}

bool sameMessage(const Sent& a, const Sent& b) {
  return a.channel == b.channel && a.sequence == b.sequence && a.log_time == b.log_time &&
         a.data == b.data;
}

/// The sent messages in the order a reader hands them out: by log time, stable.
std::vector<Sent> inLogOrder(std::vector<Sent> v) {
  std::stable_sort(v.begin(), v.end(),
                   [](const Sent& a, const Sent& b) { return a.log_time < b.log_time; });
  return v;
}

TEST(Mcap, RoundTripKeepsEveryMessageSchemaChannelAndMetadata) {
  const fs::path path = tempFile("rt.mcap");
  const auto sent = inLogOrder(writeSample(path, 5.0));
  auto r = McapReader::open(path.string());
  ASSERT_TRUE(r.ok()) << r.status().message();
  const FileSummary& s = r->summary();
  EXPECT_TRUE(s.indexed);
  EXPECT_TRUE(s.damage.empty());
  EXPECT_EQ(s.statistics.message_count, sent.size());
  EXPECT_EQ(s.statistics.channel_count, 3u);
  EXPECT_EQ(s.statistics.schema_count, 2u);
  EXPECT_EQ(s.statistics.channel_message_counts.at(0), 500u);
  EXPECT_EQ(s.statistics.channel_message_counts.at(1), 200u);
  EXPECT_EQ(s.statistics.channel_message_counts.at(2), 50u);
  EXPECT_EQ(s.statistics.message_start_time, kT0);
  EXPECT_EQ(s.statistics.message_end_time, kT0 + 4990 * kMs);
  // A chunk at most every 500 ms of log time.
  EXPECT_GE(s.chunks.size(), 10u);
  EXPECT_EQ(s.statistics.chunk_count, s.chunks.size());
  ASSERT_EQ(s.channels.size(), 3u);
  EXPECT_EQ(s.channels.at(0).topic, "fast");
  EXPECT_EQ(s.channels.at(0).metadata.at("qos"), "reliable");
  EXPECT_EQ(s.schemas.at(s.channels.at(1).schema_id).name, "apscr::msg::B");
  ASSERT_EQ(s.metadata.size(), 1u);
  EXPECT_EQ(s.metadata[0].values.at("robot"), "apscr-1");
  const auto got = readBack(*r);
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(sameMessage(got[i], sent[i])) << i;

  // A scan of the same file finds the same and verifies the data section's CRC.
  auto scanned = McapReader::open(path.string(), OpenMode::Scan);
  ASSERT_TRUE(scanned.ok());
  EXPECT_FALSE(scanned->summary().indexed);
  EXPECT_TRUE(scanned->summary().data_section_verified);
  EXPECT_TRUE(scanned->summary().damage.empty()) << scanned->summary().damage[0].what;
  EXPECT_EQ(scanned->summary().statistics.message_count, sent.size());
  EXPECT_EQ(scanned->summary().chunks.size(), s.chunks.size());
  fs::remove(path);
}

TEST(Mcap, UncompressedChunksReadTheSame) {
  const fs::path path = tempFile("raw.mcap");
  WriterOptions o;
  o.zstd_level = 0;
  const auto sent = inLogOrder(writeSample(path, 1.0, o));
  auto r = McapReader::open(path.string());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->summary().chunks.at(0).compression, "");
  const auto got = readBack(*r);
  ASSERT_EQ(got.size(), sent.size());
  EXPECT_TRUE(sameMessage(got.back(), sent.back()));
  fs::remove(path);
}

// Chunks in the LZ4 frame format (MCAP's "lz4", as other MCAP tools write them) read as zstd
// ones do; a damaged one is reported naming lz4 and the others are still read.
TEST(Mcap, Lz4ChunksReadTheSameAndADamagedOneIsLeftOut) {
  const fs::path path = tempFile("lz4.mcap");
  WriterOptions o;
  o.lz4 = true;
  const auto sent = inLogOrder(writeSample(path, 3.0, o));
  {
    auto r = McapReader::open(path.string());
    ASSERT_TRUE(r.ok()) << r.status().message();
    ASSERT_GE(r->summary().chunks.size(), 4u);
    for (const ChunkInfo& c : r->summary().chunks) EXPECT_EQ(c.compression, "lz4");
    const auto got = readBack(*r);
    ASSERT_EQ(got.size(), sent.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(sameMessage(got[i], sent[i])) << i;
  }
  auto full = McapReader::open(path.string());
  ASSERT_TRUE(full.ok());
  const ChunkInfo bad = full->summary().chunks[1];
  const std::size_t expected = damageChunk(path, bad, 9, 0xA5, sent);  // in the lz4 frame
  auto r = McapReader::open(path.string());
  ASSERT_TRUE(r.ok());
  std::vector<Damage> damage;
  const auto got = readBack(*r, 0, ~TimeNs{0}, &damage);
  EXPECT_EQ(got.size(), expected);
  ASSERT_EQ(damage.size(), 1u);
  EXPECT_EQ(damage[0].offset, bad.offset);
  EXPECT_TRUE(damage[0].what.find("lz4") != std::string::npos ||
              damage[0].what.find("CRC") != std::string::npos)
      << damage[0].what;
  fs::remove(path);
}

TEST(Mcap, ASeekReturnsExactlyTheMessagesOfTheRange) {
  const fs::path path = tempFile("seek.mcap");
  const auto sent = inLogOrder(writeSample(path, 5.0));
  auto r = McapReader::open(path.string());
  ASSERT_TRUE(r.ok());
  for (const auto& [from_ms, to_ms] : {std::pair{0, 0}, {1234, 2345}, {4990, 6000}, {2500, 2500}}) {
    const TimeNs from = kT0 + static_cast<TimeNs>(from_ms) * kMs;
    const TimeNs to = kT0 + static_cast<TimeNs>(to_ms) * kMs;
    std::vector<Sent> want;
    for (const Sent& s : sent) {
      if (s.log_time >= from && s.log_time <= to) want.push_back(s);
    }
    const auto got = readBack(*r, from, to);
    ASSERT_EQ(got.size(), want.size()) << from_ms << ".." << to_ms;
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(sameMessage(got[i], want[i]));
  }
  // Stopping early stops.
  int n = 0;
  ASSERT_TRUE(r->readAll([&](const Channel&, const MessageView&) { return ++n < 7; }).ok());
  EXPECT_EQ(n, 7);
  fs::remove(path);
}

TEST(Mcap, ATruncatedFileIsReadUpToTheCutAtEveryLength) {
  const fs::path path = tempFile("cut.mcap");
  const auto sent = inLogOrder(writeSample(path, 3.0));
  const auto bytes = readBytes(path);
  auto full = McapReader::open(path.string());
  ASSERT_TRUE(full.ok());
  const auto chunks = full->summary().chunks;
  // Cuts: everywhere near each chunk's start and end, and a stride through the whole file.
  std::vector<std::size_t> cuts;
  for (std::size_t c = 8; c < bytes.size(); c += 97) cuts.push_back(c);
  for (const ChunkInfo& c : chunks) {
    for (int d = -10; d <= 10; ++d) {
      cuts.push_back(static_cast<std::size_t>(static_cast<std::int64_t>(c.offset) + d));
      cuts.push_back(static_cast<std::size_t>(static_cast<std::int64_t>(c.offset + c.length) + d));
    }
  }
  for (const std::size_t cut : cuts) {
    if (cut < 8 || cut >= bytes.size()) continue;
    std::vector<std::uint8_t> prefix(bytes.begin(),
                                     bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    auto r = McapReader::fromBytes(prefix);
    ASSERT_TRUE(r.ok()) << "cut at " << cut << ": " << r.status().message();
    const FileSummary& s = r->summary();
    // Everything before the footer's end is data; a cut inside the summary loses no message.
    ASSERT_FALSE(s.damage.empty()) << "cut at " << cut;
    std::size_t whole_chunks_messages = 0;
    // Messages of every chunk wholly before the cut are there, and only real ones, in order.
    TimeNs covered_until = 0;
    bool any = false;
    for (const ChunkInfo& c : chunks) {
      if (c.offset + c.length <= cut) {
        covered_until = c.message_end_time;
        any = true;
      }
    }
    for (const Sent& m : sent) {
      if (any && m.log_time <= covered_until) ++whole_chunks_messages;
    }
    const auto got = readBack(*r);
    ASSERT_EQ(got.size(), whole_chunks_messages) << "cut at " << cut;
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(sameMessage(got[i], sent[i])) << cut;
    EXPECT_EQ(s.statistics.message_count, got.size());
    if (cut >= chunks.front().offset) {
      EXPECT_EQ(s.channels.size(), 3u)
          << "channels are written before any chunk (cut " << cut << ")";
    }
  }
  fs::remove(path);
}

TEST(Mcap, ACorruptChunkIsLeftOutAndReportedWhileTheOthersAreRead) {
  const fs::path path = tempFile("flip.mcap");
  const auto sent = inLogOrder(writeSample(path, 3.0));
  auto full = McapReader::open(path.string());
  ASSERT_TRUE(full.ok());
  const auto chunks = full->summary().chunks;
  ASSERT_GE(chunks.size(), 4u);
  const ChunkInfo bad = chunks[2];
  const std::size_t expected =
      damageChunk(path, bad, 5, 0x5A, sent);  // inside the compressed records
  for (const OpenMode mode : {OpenMode::Auto, OpenMode::Scan}) {
    auto r = McapReader::open(path.string(), mode);
    ASSERT_TRUE(r.ok());
    std::vector<Damage> damage;
    const auto got = readBack(*r, 0, ~TimeNs{0}, &damage);
    EXPECT_EQ(got.size(), expected);
    if (mode == OpenMode::Auto) {
      ASSERT_EQ(damage.size(), 1u);
      EXPECT_EQ(damage[0].offset, bad.offset);
    } else {
      // The scan found it (and the data section CRC no longer matches).
      ASSERT_GE(r->summary().damage.size(), 2u);
      EXPECT_EQ(r->summary().damage[0].offset, bad.offset);
      EXPECT_NE(r->summary().damage[0].what.find("damaged Chunk"), std::string::npos)
          << r->summary().damage[0].what;
      EXPECT_NE(r->summary().damage.back().what.find("data section CRC"), std::string::npos);
      EXPECT_FALSE(r->summary().data_section_verified);
    }
  }
  // recover writes the intact messages into a valid, indexed file.
  const fs::path out = tempFile("flip_recovered.mcap");
  RecoverReport report;
  ASSERT_TRUE(recover(path.string(), out.string(), &report).ok());
  EXPECT_EQ(report.messages, expected);
  EXPECT_FALSE(report.damage.empty());
  auto rec = McapReader::open(out.string(), OpenMode::Scan);
  ASSERT_TRUE(rec.ok());
  EXPECT_TRUE(rec->summary().damage.empty());
  EXPECT_TRUE(rec->summary().data_section_verified);
  auto rec_indexed = McapReader::open(out.string());
  ASSERT_TRUE(rec_indexed.ok());
  EXPECT_TRUE(rec_indexed->summary().indexed);
  EXPECT_EQ(rec_indexed->summary().statistics.message_count, expected);
  EXPECT_EQ(rec_indexed->summary().metadata.size(), 1u);
  fs::remove(path);
  fs::remove(out);
}

TEST(Mcap, ABadSummaryCrcFallsBackToAScanThatReadsEverything) {
  const fs::path path = tempFile("sum.mcap");
  const auto sent = writeSample(path, 2.0);
  auto bytes = readBytes(path);
  auto good = McapReader::open(path.string());
  ASSERT_TRUE(good.ok());
  bytes[bytes.size() - 8 - 29 - 20] ^= 1;  // a byte of the summary offsets
  auto r = McapReader::fromBytes(bytes);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->summary().indexed);
  ASSERT_FALSE(r->summary().damage.empty());
  EXPECT_NE(r->summary().damage[0].what.find("summary CRC"), std::string::npos)
      << r->summary().damage[0].what;
  EXPECT_EQ(readBack(*r).size(), sent.size());
  fs::remove(path);
}

TEST(Mcap, InputThatIsNotMcapIsRefusedWithTheReason) {
  std::vector<std::uint8_t> junk = {'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0};
  auto r = McapReader::fromBytes(junk, OpenMode::Auto, "junk.zip");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("junk.zip is not an MCAP file"), std::string::npos);
  EXPECT_FALSE(McapReader::fromBytes({}).ok());
  auto missing = McapReader::open("/nonexistent/x.mcap");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/nonexistent/x.mcap"), std::string::npos);
}

TEST(Mcap, AHugeLengthFieldIsReportedNotAllocated) {
  const fs::path path = tempFile("huge.mcap");
  (void)writeSample(path, 1.0);
  auto bytes = readBytes(path);
  auto good = McapReader::open(path.string());
  ASSERT_TRUE(good.ok());
  const ChunkInfo c = good->summary().chunks.at(1);
  // The chunk's record length: 0xFFFF... claims more than the file.
  for (int i = 0; i < 8; ++i) bytes[c.offset + 1 + static_cast<std::size_t>(i)] = 0xFF;
  auto r = McapReader::fromBytes(bytes, OpenMode::Scan);
  ASSERT_TRUE(r.ok());
  ASSERT_FALSE(r->summary().damage.empty());
  EXPECT_EQ(r->summary().damage[0].offset, c.offset);
  EXPECT_NE(r->summary().damage[0].what.find("claims"), std::string::npos);
  EXPECT_EQ(r->summary().chunks.size(), 1u);  // the first chunk is intact
  EXPECT_EQ(r->summary().intact_bytes, c.offset);
  // The uncompressed size of a chunk claiming gigabytes is refused the same way.
  auto bytes2 = readBytes(path);
  const std::size_t usize_at = c.offset + 9 + 16;
  for (int i = 0; i < 8; ++i) bytes2[usize_at + static_cast<std::size_t>(i)] = i == 4 ? 0x10 : 0;
  auto r2 = McapReader::fromBytes(bytes2, OpenMode::Scan);
  ASSERT_TRUE(r2.ok());
  ASSERT_FALSE(r2->summary().damage.empty());
  EXPECT_NE(r2->summary().damage[0].what.find("more than this reader accepts"), std::string::npos)
      << r2->summary().damage[0].what;
  fs::remove(path);
}

// A crafted summary: the Chunk Index lists the first chunk 200 times more (as one large chunk
// listed over and over would, to make a reader decompress it without end). The footer's CRC is
// 0 ("not given") and the Summary Offset records are left out, as the format allows. The
// repeats are reported and read once: every message comes out exactly once.
TEST(Mcap, AChunkIndexListingOneChunkManyTimesIsReadOnce) {
  const fs::path path = tempFile("amplified.mcap");
  const auto sent = writeSample(path, 2.0);
  const auto bytes = readBytes(path);
  auto good = McapReader::open(path.string());
  ASSERT_TRUE(good.ok());
  const std::size_t chunks = good->summary().chunks.size();
  ASSERT_GE(chunks, 2U);
  // The footer: opcode, length 20, summary start, summary offset start, CRC; then the magic.
  constexpr std::size_t kMagic = 8;
  constexpr std::size_t kFooter = 1 + 8 + 20;
  const std::size_t footer_at = bytes.size() - kMagic - kFooter;
  std::uint64_t summary_start = 0;
  std::memcpy(&summary_start, &bytes[footer_at + 9], 8);
  ASSERT_GT(summary_start, 0U);
  std::vector<std::uint8_t> out(bytes.begin(), bytes.begin() + static_cast<long>(summary_start));
  std::vector<std::uint8_t> first_index;
  for (std::size_t at = summary_start; at < footer_at;) {
    const std::uint8_t op = bytes[at];
    std::uint64_t len = 0;
    std::memcpy(&len, &bytes[at + 1], 8);
    const auto begin = bytes.begin() + static_cast<long>(at);
    const auto end = begin + static_cast<long>(9 + len);
    if (op == 0x08 && first_index.empty()) first_index.assign(begin, end);
    if (op != 0x0E) out.insert(out.end(), begin, end);  // summary offsets left out
    at += 9 + len;
  }
  ASSERT_FALSE(first_index.empty());
  for (int i = 0; i < 200; ++i) out.insert(out.end(), first_index.begin(), first_index.end());
  std::vector<std::uint8_t> footer(kFooter, 0);
  footer[0] = 0x02;
  const std::uint64_t twenty = 20;
  std::memcpy(&footer[1], &twenty, 8);
  std::memcpy(&footer[9], &summary_start, 8);  // summary offset start 0, CRC 0
  out.insert(out.end(), footer.begin(), footer.end());
  out.insert(out.end(), bytes.end() - kMagic, bytes.end());

  auto r = McapReader::fromBytes(out);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->summary().indexed);
  EXPECT_EQ(r->summary().chunks.size(), chunks);
  ASSERT_FALSE(r->summary().damage.empty());
  EXPECT_NE(r->summary().damage[0].what.find("lists the chunk at byte"), std::string::npos)
      << r->summary().damage[0].what;
  const auto got = readBack(*r);
  ASSERT_EQ(got.size(), sent.size()) << "a chunk listed twice was read twice";
  const auto expected = inLogOrder(sent);
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(sameMessage(got[i], expected[i])) << "message " << i;
  }
  fs::remove(path);
}

TEST(Mcap, AnOpenFileHoldsEveryChunkClosedByTime) {
  const fs::path path = tempFile("open.mcap");
  auto w = McapWriter::create(path.string());
  ASSERT_TRUE(w.ok());
  McapWriter& writer = **w;
  const auto ch = *writer.addChannel(0, "t", "cdr");
  const std::vector<std::uint8_t> data = {1, 2, 3};
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(writer
                    .write(ch, static_cast<std::uint32_t>(i),
                           kT0 + static_cast<TimeNs>(i) * 10 * kMs, 0, data)
                    .ok());
  }
  // Nothing is on disk yet but the header and the channel; after the chunk's time is up it is.
  auto before = McapReader::fromBytes(readBytes(path));
  ASSERT_TRUE(before.ok());
  EXPECT_EQ(before->summary().statistics.message_count, 0u);
  ASSERT_TRUE(writer.closeChunkIfOlder(kT0 + 400 * kMs).ok());  // younger than 500 ms: kept
  EXPECT_EQ(McapReader::fromBytes(readBytes(path))->summary().statistics.message_count, 0u);
  ASSERT_TRUE(writer.closeChunkIfOlder(kT0 + 500 * kMs).ok());
  auto after = McapReader::fromBytes(readBytes(path));
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(after->summary().statistics.message_count, 20u);
  EXPECT_FALSE(after->summary().indexed);
  // Refused calls change nothing.
  EXPECT_FALSE(writer.write(7, 0, kT0, 0, data).ok());
  EXPECT_FALSE(writer.addChannel(9, "bad", "cdr").ok());
  EXPECT_EQ(writer.messageCount(), 20u);
  ASSERT_TRUE(writer.close().ok());
  EXPECT_FALSE(writer.write(ch, 0, kT0, 0, data).ok());
  auto done = McapReader::open(path.string());
  ASSERT_TRUE(done.ok());
  EXPECT_TRUE(done->summary().indexed);
  EXPECT_EQ(done->summary().channels.size(), 1u);
  fs::remove(path);
}

}  // namespace
}  // namespace apscr::recording
