// The robot's own recording of full-resolution frames: what is written is read back exactly,
// a cut file gives what is intact, and the recorder never grows past its limit.
#include "apscr/link/frame_recording.hpp"
#include "apscr/recording/mcap_reader.hpp"
#include "apscr/recording/mcap_writer.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <thread>

namespace apscr::link {
namespace {

namespace fs = std::filesystem;

FullCeilingFrame ceilingFrame(int index, int width = 640, int height = 480) {
  FullCeilingFrame f;
  f.stamp_ns = 1'000'000'000LL + index * 100'000'000LL;
  f.frame_index = static_cast<std::uint64_t>(index);
  f.width = width;
  f.height = height;
  f.attitude_valid = index % 2 == 0;
  f.roll_rad = 0.01 * index;
  f.pitch_rad = -0.02 * index;
  f.reason = static_cast<FrameReason>(index % 4);
  f.fix_ok = index % 3 == 0;
  f.fix_outcome = "outcome " + std::to_string(index);
  auto pixels = std::make_shared<std::vector<std::uint8_t>>(static_cast<std::size_t>(width) *
                                                            static_cast<std::size_t>(height));
  // Noise-like content, so that compression cannot make the frames vanish.
  std::uint32_t x = 2463534242u + static_cast<std::uint32_t>(index);
  for (auto& p : *pixels) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    p = static_cast<std::uint8_t>(x);
  }
  f.pixels = pixels;
  return f;
}

FullRgbdFrame rgbdFrame(int index) {
  FullRgbdFrame f;
  f.stamp_ns = 2'000'000'000LL + index * 100'000'000LL;
  f.frame_index = static_cast<std::uint64_t>(index);
  f.width = 64;
  f.height = 48;
  f.metres_per_unit = 0.0002;
  auto gray = std::make_shared<std::vector<std::uint8_t>>(64 * 48);
  auto depth = std::make_shared<std::vector<std::uint16_t>>(64 * 48);
  std::iota(gray->begin(), gray->end(), static_cast<std::uint8_t>(index));
  std::iota(depth->begin(), depth->end(), static_cast<std::uint16_t>(1000 + index));
  f.gray = gray;
  f.depth = depth;
  return f;
}

// Waits until the recorder has written `frames` frames (its thread writes them).
bool written(const FrameRecorder& r, std::uint64_t frames) {
  return test::waitFor(
      [&] {
        const FrameRecorderStats s = r.stats();
        return s.ceiling_frames + s.rgbd_frames >= frames;
      },
      std::chrono::seconds(20));
}

TEST(FrameRecording, EveryFrameIsReadBackAsItWasWrittenWithWhyItWasRecorded) {
  test::ScratchDir dir("frames");
  FrameRecorderOptions o;
  o.path = (dir / "run.mcap").string();
  o.metadata.push_back({"robot", {{"identity", "robot-1"}}});
  auto made = FrameRecorder::create(o);
  ASSERT_TRUE(made) << made.status().message();
  FrameRecorder& recorder = **made;
  std::vector<FullCeilingFrame> sent;
  for (int i = 0; i < 5; ++i) {
    sent.push_back(ceilingFrame(i));
    ASSERT_TRUE(recorder.post(sent.back()));
    ASSERT_TRUE(written(recorder, static_cast<std::uint64_t>(i) + 1));  // never a full queue
    ASSERT_TRUE(recorder.post(rgbdFrame(i)));
    ASSERT_TRUE(written(recorder, static_cast<std::uint64_t>(i) + 2));
  }
  ASSERT_TRUE(recorder.close().ok());
  const FrameRecorderStats st = recorder.stats();
  EXPECT_EQ(st.ceiling_frames, 5U);
  EXPECT_EQ(st.rgbd_frames, 5U);
  EXPECT_EQ(st.dropped, 0U);
  EXPECT_EQ(st.bytes, fs::file_size(o.path));

  std::size_t n = 0;
  FrameReadReport report;
  ASSERT_TRUE(readCeilingFrames(
                  o.path,
                  [&](const FullCeilingFrame& f, recording::TimeNs log_time) {
                    const FullCeilingFrame& want = sent.at(n++);
                    EXPECT_GT(log_time, 0);
                    EXPECT_EQ(f.stamp_ns, want.stamp_ns);
                    EXPECT_EQ(f.frame_index, want.frame_index);
                    EXPECT_EQ(f.width, want.width);
                    EXPECT_EQ(f.height, want.height);
                    EXPECT_EQ(f.attitude_valid, want.attitude_valid);
                    EXPECT_DOUBLE_EQ(f.roll_rad, want.roll_rad);
                    EXPECT_DOUBLE_EQ(f.pitch_rad, want.pitch_rad);
                    EXPECT_EQ(f.reason, want.reason);
                    EXPECT_EQ(f.fix_ok, want.fix_ok);
                    EXPECT_EQ(f.fix_outcome, want.fix_outcome);
                    EXPECT_TRUE(*f.pixels == *want.pixels) << "frame " << f.frame_index;
                    return true;
                  },
                  &report)
                  .ok());
  EXPECT_EQ(n, 5U);
  EXPECT_EQ(report.listed, 5U);
  EXPECT_EQ(report.undecoded, 0U);
  EXPECT_TRUE(report.damage.empty());

  std::size_t m = 0;
  ASSERT_TRUE(readRgbdFrames(o.path, [&](const FullRgbdFrame& f, recording::TimeNs) {
                const FullRgbdFrame want = rgbdFrame(static_cast<int>(m++));
                EXPECT_EQ(f.stamp_ns, want.stamp_ns);
                EXPECT_NEAR(f.metres_per_unit, 0.0002, 1e-9);
                EXPECT_TRUE(*f.gray == *want.gray);
                EXPECT_TRUE(*f.depth == *want.depth);
                return true;
              }).ok());
  EXPECT_EQ(m, 5U);
  // The robot's metadata is in the file, for a reader that wants to know whose frames they are.
  auto reader = recording::McapReader::open(o.path);
  ASSERT_TRUE(reader);
  ASSERT_EQ(reader->summary().metadata.size(), 1U);
  EXPECT_EQ(reader->summary().metadata[0].values.at("identity"), "robot-1");
}

// An inclinometer reading that is not a number reads back as no reading: a re-localization
// then solves the frame as the command line says, never with NaN.
TEST(FrameRecording, AnAttitudeThatIsNotANumberReadsBackAsNone) {
  test::ScratchDir dir("frames");
  FrameRecorderOptions o;
  o.path = (dir / "nan.mcap").string();
  auto made = FrameRecorder::create(o);
  ASSERT_TRUE(made);
  FullCeilingFrame f = ceilingFrame(0, 64, 48);
  f.attitude_valid = true;
  f.roll_rad = std::nan("");
  ASSERT_TRUE((*made)->post(f));
  ASSERT_TRUE((*made)->close().ok());
  int read = 0;
  ASSERT_TRUE(readCeilingFrames(o.path, [&](const FullCeilingFrame& g, recording::TimeNs) {
                EXPECT_FALSE(g.attitude_valid);
                return ++read, true;
              }).ok());
  EXPECT_EQ(read, 1);
}

TEST(FrameRecording, ACutFileGivesEveryIntactFrameAndSaysWhereItIsDamaged) {
  test::ScratchDir dir("frames");
  FrameRecorderOptions o;
  o.path = (dir / "cut.mcap").string();
  auto made = FrameRecorder::create(o);
  ASSERT_TRUE(made);
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE((*made)->post(ceilingFrame(i, 1280, 960)));  // 4 MiB chunks: several
    ASSERT_TRUE(written(**made, static_cast<std::uint64_t>(i) + 1));
  }
  ASSERT_TRUE((*made)->close().ok());
  // Cut in the middle of the last frames (a robot whose power failed while it wrote).
  const auto size = fs::file_size(o.path);
  fs::resize_file(o.path, size - size / 5);
  std::vector<std::uint64_t> got;
  FrameReadReport report;
  ASSERT_TRUE(readCeilingFrames(
                  o.path,
                  [&](const FullCeilingFrame& f, recording::TimeNs) {
                    EXPECT_TRUE(*f.pixels ==
                                *ceilingFrame(static_cast<int>(f.frame_index), 1280, 960).pixels);
                    got.push_back(f.frame_index);
                    return true;
                  },
                  &report)
                  .ok());
  ASSERT_FALSE(got.empty());
  EXPECT_LT(got.size(), 8U);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], i);  // in order, none skipped
  EXPECT_FALSE(report.damage.empty());
}

TEST(FrameRecording, RecordingStopsAtItsLimitAndSaysSo) {
  test::ScratchDir dir("frames");
  FrameRecorderOptions o;
  o.path = (dir / "limited.mcap").string();
  o.max_bytes = 1'000'000;  // about three 640 x 480 frames of noise
  auto made = FrameRecorder::create(o);
  ASSERT_TRUE(made);
  FrameRecorder& r = **made;
  int posted = 0;
  while (!r.stats().stopped && posted < 50) {
    if (r.post(ceilingFrame(posted))) ++posted;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(r.stats().stopped);
  EXPECT_FALSE(r.post(ceilingFrame(99)));  // refused once stopped, and counted
  const FrameRecorderStats st = r.stats();
  EXPECT_NE(st.error.find("reached its limit of 1 MB"), std::string::npos) << st.error;
  EXPECT_GE(st.dropped, 1U);
  EXPECT_LT(st.ceiling_frames, 10U);
  ASSERT_TRUE(r.close().ok());
  // What was written is a whole file.
  std::uint64_t read = 0;
  FrameReadReport report;
  ASSERT_TRUE(
      readCeilingFrames(
          o.path, [&](const FullCeilingFrame&, recording::TimeNs) { return ++read, true; }, &report)
          .ok());
  EXPECT_EQ(read, st.ceiling_frames);
  EXPECT_TRUE(report.damage.empty());
  EXPECT_LT(fs::file_size(o.path), o.max_bytes + 600'000);
}

// Posting, closing and asking from several threads at once: one close finishes the file, the
// others answer what it found, and what was written reads back whole.
TEST(FrameRecording, ClosedFromTwoThreadsWhileAThirdPostsTheFileIsWhole) {
  test::ScratchDir dir("frames");
  FrameRecorderOptions o;
  o.path = (dir / "busy.mcap").string();
  auto made = FrameRecorder::create(o);
  ASSERT_TRUE(made);
  FrameRecorder& r = **made;
  std::atomic<bool> go{false};
  std::thread poster([&] {
    while (!go.load()) std::this_thread::yield();
    for (int i = 0; i < 40; ++i) {
      (void)r.post(ceilingFrame(i, 64, 48));
      (void)r.stats();
    }
  });
  std::thread closer([&] {
    while (!go.load()) std::this_thread::yield();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_TRUE(r.close().ok());
  });
  go.store(true);
  const core::Status mine = r.close();
  poster.join();
  closer.join();
  EXPECT_TRUE(mine.ok()) << mine.message();
  EXPECT_TRUE(r.close().ok());  // and once more: the same answer
  const FrameRecorderStats st = r.stats();
  EXPECT_TRUE(st.stopped);
  EXPECT_EQ(st.ceiling_frames + st.dropped, 40U);  // each frame written or counted dropped
  std::uint64_t read = 0;
  FrameReadReport report;
  ASSERT_TRUE(
      readCeilingFrames(
          o.path, [&](const FullCeilingFrame&, recording::TimeNs) { return ++read, true; }, &report)
          .ok());
  EXPECT_EQ(read, st.ceiling_frames);
  EXPECT_TRUE(report.damage.empty());
}

TEST(FrameRecording, AnExistingFileAFrameUnlikeItsSizeAndAFileWithoutFramesAreRefused) {
  test::ScratchDir dir("frames");
  const fs::path existing = dir / "kept.mcap";
  std::ofstream(existing) << "an earlier recording";
  FrameRecorderOptions o;
  o.path = existing.string();
  auto refused = FrameRecorder::create(o);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.status().message().find("exists already"), std::string::npos);
  std::ifstream in(existing);
  std::string kept;
  std::getline(in, kept);
  EXPECT_EQ(kept, "an earlier recording");  // nothing lost
  // Nor a link planted at the name, dangling or not: its target is never created or truncated.
  const fs::path link = dir / "planted.mcap";
  fs::create_symlink(dir / "target.mcap", link);
  o.path = link.string();
  EXPECT_FALSE(FrameRecorder::create(o));
  EXPECT_FALSE(fs::exists(dir / "target.mcap"));

  o.path = (dir / "new.mcap").string();
  auto made = FrameRecorder::create(o);
  ASSERT_TRUE(made);
  FullCeilingFrame wrong = ceilingFrame(0);
  wrong.width = 641;  // its pixels are for 640
  EXPECT_FALSE((*made)->post(wrong));
  FullCeilingFrame none = ceilingFrame(1);
  none.pixels.reset();
  EXPECT_FALSE((*made)->post(none));
  EXPECT_EQ((*made)->stats().dropped, 2U);
  ASSERT_TRUE((*made)->close().ok());

  // Not MCAP, and MCAP without the channel: both refused, saying which.
  const core::Status not_mcap = readCeilingFrames(existing.string(), {});
  EXPECT_FALSE(not_mcap.ok());
  EXPECT_NE(not_mcap.message().find("kept.mcap"), std::string::npos) << not_mcap.message();
  std::uint64_t frames = 0;
  ASSERT_TRUE(readCeilingFrames(o.path, [&](const FullCeilingFrame&, recording::TimeNs) {
                return ++frames, true;
              }).ok());
  EXPECT_EQ(frames, 0U);
  const std::string session = (dir / "session.mcap").string();
  {
    auto w = recording::McapWriter::create(session);
    ASSERT_TRUE(w);
    ASSERT_TRUE((*w)->addChannel(0, "apscr_pose", "cdr"));
    ASSERT_TRUE((*w)->close().ok());
  }
  const core::Status no_channel = readCeilingFrames(session, {});
  EXPECT_FALSE(no_channel.ok());
  EXPECT_NE(no_channel.message().find("no apscr_ceiling_frame_full channel"), std::string::npos)
      << no_channel.message();
  EXPECT_NE(no_channel.message().find("holds apscr_pose"), std::string::npos)
      << no_channel.message();
}

}  // namespace
}  // namespace apscr::link
