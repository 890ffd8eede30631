#include "apscr/link/frame_recording.hpp"

#include "apscr/core/version.hpp"
#include "apscr/link/session_recorder.hpp"
#include "apscr/recording/mcap_reader.hpp"
#include "apscr/recording/mcap_writer.hpp"
#include "apscr_link.h"
#include "cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>
#include <variant>

namespace apscr::link {

using core::ErrorCode;
using core::Status;

const char* frameReasonName(FrameReason reason) {
  switch (reason) {
    case FrameReason::Periodic: return "periodic";
    case FrameReason::BeforeRejected: return "before-rejected";
    case FrameReason::Rejected: return "rejected";
    case FrameReason::AfterRejected: return "after-rejected";
  }
  return "unknown";
}

namespace {

constexpr const char* kCeilingType = "apscr::msg::CeilingFrameFull";
constexpr const char* kRgbdType = "apscr::msg::RgbdFrameFull";

// Decodes into a zeroed generated sample whose sequences the decoder allocates; frees them
// when it goes.
template <typename T>
struct DecodedSample {
  const dds_topic_descriptor_t& desc;
  T sample{};
  bool ok = false;
  DecodedSample(const dds_topic_descriptor_t& d, std::span<const std::uint8_t> bytes,
                std::vector<std::uint8_t>& scratch)
      : desc(d) {
    ok = detail::decodeCdr(&desc, bytes, &sample, scratch);
  }
  ~DecodedSample() { dds_stream_free_sample(&sample, desc.m_ops); }
  DecodedSample(const DecodedSample&) = delete;
  DecodedSample& operator=(const DecodedSample&) = delete;
};

std::string boundedText(const char* text, std::size_t capacity) {
  return {text, strnlen(text, capacity)};
}

recording::TimeNs defaultClock() {
  using namespace std::chrono;
  static const auto wall0 = system_clock::now();
  static const auto mono0 = steady_clock::now();
  return static_cast<recording::TimeNs>(
      duration_cast<nanoseconds>((wall0 + (steady_clock::now() - mono0)).time_since_epoch())
          .count());
}

bool frameFits(int width, int height, std::size_t have) {
  return width > 0 && height > 0 && width <= 65535 && height <= 65535 &&
         static_cast<std::size_t>(width) * static_cast<std::size_t>(height) <=
             kFullFrameMaxPixels &&
         have == static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
}

}  // namespace

struct FrameRecorder::Impl {
  struct Queued {
    std::variant<FullCeilingFrame, FullRgbdFrame> frame;
    recording::TimeNs log_time = 0;
  };

  FrameRecorderOptions options;
  std::unique_ptr<recording::McapWriter> writer;  // the writer's thread only, then close()
  std::uint16_t ceiling_channel = 0;
  std::uint16_t rgbd_channel = 0;
  std::uint32_t ceiling_sequence = 0;
  std::uint32_t rgbd_sequence = 0;

  mutable std::mutex mutex;
  std::condition_variable wake;
  std::deque<Queued> queue;
  bool closing = false;
  FrameRecorderStats stats;
  std::thread thread;
  std::mutex close_mutex;  ///< held through close()
  bool closed = false;     ///< close() has finished (close_mutex)
  Status close_status;

  Status writeOne(const Queued& q) {
    std::vector<std::uint8_t> bytes;
    std::uint16_t channel = 0;
    std::uint32_t sequence = 0;
    if (const auto* c = std::get_if<FullCeilingFrame>(&q.frame)) {
      apscr_msg_CeilingFrameFull m{};
      m.stamp_ns = c->stamp_ns;
      m.frame_index = c->frame_index;
      m.width = static_cast<std::uint16_t>(c->width);
      m.height = static_cast<std::uint16_t>(c->height);
      m.attitude_valid = c->attitude_valid;
      m.roll_rad = c->roll_rad;
      m.pitch_rad = c->pitch_rad;
      m.reason = static_cast<apscr_msg_FrameReason>(c->reason);
      m.fix_ok = c->fix_ok;
      std::strncpy(m.fix_outcome, c->fix_outcome.c_str(), sizeof m.fix_outcome - 1);
      m.pixels._length = m.pixels._maximum = static_cast<std::uint32_t>(c->pixels->size());
      m.pixels._buffer = const_cast<std::uint8_t*>(c->pixels->data());  // read only
      m.pixels._release = false;
      bytes = detail::encodeCdr(apscr_msg_CeilingFrameFull_desc, &m);
      channel = ceiling_channel;
      sequence = ceiling_sequence++;
    } else {
      const auto& r = std::get<FullRgbdFrame>(q.frame);
      apscr_msg_RgbdFrameFull m{};
      m.stamp_ns = r.stamp_ns;
      m.frame_index = r.frame_index;
      m.width = static_cast<std::uint16_t>(r.width);
      m.height = static_cast<std::uint16_t>(r.height);
      m.metres_per_unit = static_cast<float>(r.metres_per_unit);
      m.gray._length = m.gray._maximum = static_cast<std::uint32_t>(r.gray->size());
      m.gray._buffer = const_cast<std::uint8_t*>(r.gray->data());
      m.depth._length = m.depth._maximum = static_cast<std::uint32_t>(r.depth->size());
      m.depth._buffer = const_cast<std::uint16_t*>(r.depth->data());
      bytes = detail::encodeCdr(apscr_msg_RgbdFrameFull_desc, &m);
      channel = rgbd_channel;
      sequence = rgbd_sequence++;
    }
    if (bytes.empty()) {
      return Status(ErrorCode::InvalidArgument, "a frame that does not fit its IDL type");
    }
    return writer->write(channel, sequence, q.log_time, q.log_time, bytes);
  }

  void run() {
    std::unique_lock lock(mutex);
    while (true) {
      wake.wait_for(lock, std::chrono::milliseconds(100),
                    [&] { return closing || !queue.empty(); });
      if (queue.empty()) {
        if (closing) return;
        lock.unlock();
        const Status s = writer->closeChunkIfOlder(options.clock());
        lock.lock();
        if (!s.ok()) stop(s.message());
        if (stats.stopped) return;
        continue;
      }
      Queued q = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      const Status s = writeOne(q);
      // The open chunk counts as written (uncompressed): the limit holds whatever the
      // compression does.
      const std::uint64_t bytes = writer->bytesWritten();
      lock.lock();
      stats.bytes = bytes;
      if (!s.ok()) {
        stop("writing " + options.path + ": " + s.message());
        return;
      }
      if (std::holds_alternative<FullCeilingFrame>(q.frame)) {
        ++stats.ceiling_frames;
      } else {
        ++stats.rgbd_frames;
      }
      if (bytes >= options.max_bytes) {
        stop(options.path + " reached its limit of " + std::to_string(options.max_bytes / 1000000) +
             " MB: frames are no longer recorded");
        return;
      }
    }
  }

  // Caller holds mutex; the writer's thread ends after it.
  void stop(const std::string& why) {
    stats.stopped = true;
    stats.error = why;
    stats.dropped += queue.size();
    queue.clear();
  }

  bool post(Queued q) {
    std::lock_guard lock(mutex);
    if (stats.stopped || closing || queue.size() >= options.queue_frames) {
      ++stats.dropped;
      return false;
    }
    queue.push_back(std::move(q));
    wake.notify_one();
    return true;
  }
};

FrameRecorder::FrameRecorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

// discarded: a destructor cannot report; close() is called first by every owner that needs its
// status.
FrameRecorder::~FrameRecorder() { (void)close(); }

core::Expected<std::unique_ptr<FrameRecorder>> FrameRecorder::create(FrameRecorderOptions options) {
  if (!options.clock) options.clock = defaultClock;
  if (options.queue_frames == 0) options.queue_frames = 1;
  recording::WriterOptions w;
  w.library = std::string("apscr ") + core::kVersion;
  w.zstd_level = options.zstd_level;
  w.exclusive = true;  // never replaces a file, nor follows a link planted at the name
  auto writer = recording::McapWriter::create(options.path, w);
  if (!writer) return writer.status();
  auto impl = std::make_unique<Impl>();
  const auto channelOf = [&](const char* type, const char* topic) -> core::Expected<std::uint16_t> {
    auto schema = (*writer)->addSchema(type, "omgidl", SessionRecorder::idlText());
    if (!schema) return schema.status();
    return (*writer)->addChannel(*schema, topic, "cdr", {{"dds_type", type}});
  };
  auto ceiling = channelOf(kCeilingType, kCeilingFrameChannel);
  if (!ceiling) return ceiling.status();
  auto rgbd = channelOf(kRgbdType, kRgbdFrameChannel);
  if (!rgbd) return rgbd.status();
  for (const recording::Metadata& m : options.metadata) {
    if (Status s = (*writer)->addMetadata(m.name, m.values); !s.ok()) return s;
  }
  impl->ceiling_channel = *ceiling;
  impl->rgbd_channel = *rgbd;
  impl->writer = std::move(*writer);
  impl->stats.bytes = impl->writer->bytesWritten();
  impl->options = std::move(options);
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->run(); });
  return std::unique_ptr<FrameRecorder>(new FrameRecorder(std::move(impl)));
}

bool FrameRecorder::post(FullCeilingFrame frame) {
  if (!frame.pixels || !frameFits(frame.width, frame.height, frame.pixels->size())) {
    std::lock_guard lock(impl_->mutex);
    ++impl_->stats.dropped;
    return false;
  }
  return impl_->post({std::move(frame), impl_->options.clock()});
}

bool FrameRecorder::post(FullRgbdFrame frame) {
  if (!frame.gray || !frame.depth || !frameFits(frame.width, frame.height, frame.gray->size()) ||
      frame.depth->size() != frame.gray->size()) {
    std::lock_guard lock(impl_->mutex);
    ++impl_->stats.dropped;
    return false;
  }
  return impl_->post({std::move(frame), impl_->options.clock()});
}

Status FrameRecorder::close() {
  // One closer at a time, the whole way (the destructor is one too); a second close answers
  // what the first found.
  std::lock_guard closing(impl_->close_mutex);
  if (impl_->closed) return impl_->close_status;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->closing = true;
  }
  impl_->wake.notify_one();
  if (impl_->thread.joinable()) impl_->thread.join();
  Status s = impl_->writer->close();
  std::lock_guard lock(impl_->mutex);
  impl_->stats.bytes = impl_->writer->bytesWritten();
  impl_->stats.stopped = true;
  if (!s.ok() && impl_->stats.error.empty()) impl_->stats.error = s.message();
  impl_->closed = true;
  impl_->close_status = s;
  return s;
}

FrameRecorderStats FrameRecorder::stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

const std::string& FrameRecorder::path() const { return impl_->options.path; }

namespace {

// Opens `path` and finds the channel named `topic`; the error names the channels it holds.
core::Expected<std::pair<recording::McapReader, std::uint16_t>> openChannel(const std::string& path,
                                                                            const char* topic,
                                                                            const char* type) {
  auto reader = recording::McapReader::open(path);
  if (!reader) return reader.status();
  std::string have;
  for (const auto& [id, channel] : reader->summary().channels) {
    if (channel.topic == topic) {
      const auto& schemas = reader->summary().schemas;
      const auto schema = schemas.find(channel.schema_id);
      if (channel.message_encoding != "cdr" || schema == schemas.end() ||
          schema->second.name != type) {
        return Status(ErrorCode::InvalidArgument,
                      path + ": its " + topic + " channel is not " + type + " in CDR (" +
                          channel.message_encoding + ", schema " +
                          (schema == schemas.end() ? std::string("none") : schema->second.name) +
                          ")");
      }
      return std::make_pair(std::move(*reader), id);
    }
    have += (have.empty() ? "" : ", ") + channel.topic;
  }
  return Status(ErrorCode::InvalidArgument,
                path + ": no " + topic + " channel (full-resolution frames are recorded by " +
                    "apscr-onboard --record-frames); the file holds " +
                    (have.empty() ? std::string("no channel") : have));
}

template <typename Decode>
Status readChannel(const std::string& path, const char* topic, const char* type,
                   FrameReadReport* report, const Decode& decode) {
  auto opened = openChannel(path, topic, type);
  if (!opened) return opened.status();
  auto& [reader, channel_id] = *opened;
  FrameReadReport local;
  FrameReadReport& out = report ? *report : local;
  out.damage = reader.summary().damage;
  const auto& counts = reader.summary().statistics.channel_message_counts;
  if (const auto it = counts.find(channel_id); it != counts.end()) out.listed = it->second;
  std::vector<recording::Damage> read_damage;
  const Status s = reader.readAll(
      [&, id = channel_id](const recording::Channel& channel, const recording::MessageView& m) {
        if (channel.id != id) return true;
        return decode(m, out);
      },
      &read_damage);
  out.damage.insert(out.damage.end(), read_damage.begin(), read_damage.end());
  return s;
}

}  // namespace

Status readCeilingFrames(const std::string& path, const CeilingFrameFn& fn,
                         FrameReadReport* report) {
  std::vector<std::uint8_t> scratch;
  return readChannel(path, kCeilingFrameChannel, kCeilingType, report,
                     [&](const recording::MessageView& m, FrameReadReport& out) {
                       DecodedSample<apscr_msg_CeilingFrameFull> d(apscr_msg_CeilingFrameFull_desc,
                                                                   m.data, scratch);
                       const apscr_msg_CeilingFrameFull& s = d.sample;
                       if (!d.ok || !frameFits(s.width, s.height, s.pixels._length)) {
                         ++out.undecoded;
                         return true;
                       }
                       FullCeilingFrame f;
                       f.stamp_ns = s.stamp_ns;
                       f.frame_index = s.frame_index;
                       f.width = s.width;
                       f.height = s.height;
                       // A reading that is not a number is no reading (a damaged or crafted file).
                       f.attitude_valid = s.attitude_valid && std::isfinite(s.roll_rad) &&
                                          std::isfinite(s.pitch_rad);
                       f.roll_rad = s.roll_rad;
                       f.pitch_rad = s.pitch_rad;
                       f.reason = s.reason <= apscr_msg_FRAME_AFTER_REJECTED
                                      ? static_cast<FrameReason>(s.reason)
                                      : FrameReason::Periodic;
                       f.fix_ok = s.fix_ok;
                       f.fix_outcome = boundedText(s.fix_outcome, sizeof s.fix_outcome);
                       f.pixels = std::make_shared<const std::vector<std::uint8_t>>(
                           s.pixels._buffer, s.pixels._buffer + s.pixels._length);
                       ++out.frames;
                       return fn(f, m.log_time);
                     });
}

Status readRgbdFrames(const std::string& path, const RgbdFrameFn& fn, FrameReadReport* report) {
  std::vector<std::uint8_t> scratch;
  return readChannel(path, kRgbdFrameChannel, kRgbdType, report,
                     [&](const recording::MessageView& m, FrameReadReport& out) {
                       DecodedSample<apscr_msg_RgbdFrameFull> d(apscr_msg_RgbdFrameFull_desc,
                                                                m.data, scratch);
                       const apscr_msg_RgbdFrameFull& s = d.sample;
                       if (!d.ok || !frameFits(s.width, s.height, s.gray._length) ||
                           s.depth._length != s.gray._length || !std::isfinite(s.metres_per_unit) ||
                           s.metres_per_unit <= 0.0f) {
                         ++out.undecoded;
                         return true;
                       }
                       FullRgbdFrame f;
                       f.stamp_ns = s.stamp_ns;
                       f.frame_index = s.frame_index;
                       f.width = s.width;
                       f.height = s.height;
                       f.metres_per_unit = s.metres_per_unit;
                       f.gray = std::make_shared<const std::vector<std::uint8_t>>(
                           s.gray._buffer, s.gray._buffer + s.gray._length);
                       f.depth = std::make_shared<const std::vector<std::uint16_t>>(
                           s.depth._buffer, s.depth._buffer + s.depth._length);
                       ++out.frames;
                       return fn(f, m.log_time);
                     });
}

}  // namespace apscr::link
