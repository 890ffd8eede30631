#pragma once
// Full-resolution camera frames the robot records on its own disk (the link carries only the
// station's downscaled view): ceiling frames at a configured rate and around every fix it
// rejected, forward RGB-D frames on request. The file is MCAP with the link's IDL as the
// schema (channels apscr_ceiling_frame_full and apscr_rgbd_frame_full, CDR), so `apscr info`
// and any MCAP tool read it, and `apscr localize` / `apscr odometry` localize it again.

#include "apscr/core/status.hpp"
#include "apscr/recording/mcap_types.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace apscr::link {

inline constexpr const char* kCeilingFrameChannel = "apscr_ceiling_frame_full";
inline constexpr const char* kRgbdFrameChannel = "apscr_rgbd_frame_full";
/// The largest frame a recording holds (the IDL's bound): 4 Mi pixels.
inline constexpr std::size_t kFullFrameMaxPixels = 4194304;

/// Why a ceiling frame was recorded.
enum class FrameReason {
  Periodic,        ///< the configured rate
  BeforeRejected,  ///< the frame before a rejected fix's
  Rejected,        ///< the frame of a fix the robot rejected
  AfterRejected,   ///< the frame after a rejected fix's
};
/// "periodic", "before-rejected", "rejected", "after-rejected".
[[nodiscard]] const char* frameReasonName(FrameReason reason);

/// One ceiling frame at full resolution and what the robot made of it.
struct FullCeilingFrame {
  std::int64_t stamp_ns = 0;      ///< the capture, on the robot's clock
  std::uint64_t frame_index = 0;  ///< frames the ceiling camera delivered before this one
  int width = 0;
  int height = 0;
  bool attitude_valid = false;  ///< the inclinometer reading the robot solved the frame with
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  FrameReason reason = FrameReason::Periodic;
  bool fix_ok = false;
  std::string fix_outcome;  ///< "applied", or why the fix was rejected
  /// 8-bit mono, row-major, width x height; shared so that a frame kept for "before a
  /// rejected fix" costs no copy.
  std::shared_ptr<const std::vector<std::uint8_t>> pixels;
};

/// One forward RGB-D frame: grey levels and the depth registered to them.
struct FullRgbdFrame {
  std::int64_t stamp_ns = 0;
  std::uint64_t frame_index = 0;
  int width = 0;
  int height = 0;
  double metres_per_unit = 0.0;  ///< depth unit; 0 in depth: no measurement
  std::shared_ptr<const std::vector<std::uint8_t>> gray;
  std::shared_ptr<const std::vector<std::uint16_t>> depth;
};

struct FrameRecorderOptions {
  std::string path;  ///< the file to write; an existing one is kept (an error, nothing lost)
  /// Recording stops (the file is finished, the robot says so) when the file reaches this.
  std::uint64_t max_bytes = std::uint64_t{4} << 30;
  /// Frames waiting for the writer's thread; a frame posted to a full queue is dropped and
  /// counted (the control loop never waits for a disk).
  std::size_t queue_frames = 8;
  int zstd_level = 1;  ///< fast: frames are large and the robot's CPU is for the robot
  std::vector<recording::Metadata> metadata;
  /// Log time, ns since the Unix epoch; empty: the wall clock read once at the start, then
  /// the monotonic clock's time since.
  std::function<recording::TimeNs()> clock;
};

struct FrameRecorderStats {
  std::uint64_t ceiling_frames = 0;  ///< written
  std::uint64_t rgbd_frames = 0;     ///< written
  std::uint64_t dropped = 0;         ///< posted to a full queue, or after recording stopped
  std::uint64_t bytes = 0;           ///< the file's size so far
  bool stopped = false;              ///< the file is finished: closed, full, or failed
  std::string error;                 ///< why recording stopped early; empty while it works
};

/// Writes full-resolution frames into one MCAP file on a thread of its own. post() never
/// blocks: it queues the frame (or drops and counts it when the queue is full). The public
/// functions may be called from any thread.
class FrameRecorder {
 public:
  /// Creates the file (refusing to replace an existing one) with its schemas, channels and
  /// metadata, and starts the writer's thread.
  [[nodiscard]] static core::Expected<std::unique_ptr<FrameRecorder>> create(
      FrameRecorderOptions options);
  ~FrameRecorder();
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;

  /// False: dropped (queue full, a frame over the bound, or recording stopped).
  bool post(FullCeilingFrame frame);
  bool post(FullRgbdFrame frame);
  /// Writes what is queued and finishes the file; safe to call twice.
  [[nodiscard]] core::Status close();
  [[nodiscard]] FrameRecorderStats stats() const;
  [[nodiscard]] const std::string& path() const;

 private:
  struct Impl;
  explicit FrameRecorder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// What a read of recorded frames found.
struct FrameReadReport {
  /// The channel's message count by the file's summary, known before the first frame is
  /// handed out (for a progress bar); 0 when the file has no summary (cut off).
  std::uint64_t listed = 0;
  std::uint64_t frames = 0;               ///< handed out
  std::uint64_t undecoded = 0;            ///< messages of the channel that did not decode (corrupt)
  std::vector<recording::Damage> damage;  ///< the file's damage (what is intact is read)
};

using CeilingFrameFn = std::function<bool(const FullCeilingFrame&, recording::TimeNs log_time)>;
using RgbdFrameFn = std::function<bool(const FullRgbdFrame&, recording::TimeNs log_time)>;

/// Hands out every full-resolution ceiling frame of an MCAP recording in log-time order
/// (return false to stop). An error when the file cannot be read or holds no such channel
/// (naming the channels it does hold); a damaged file is read as far as it is intact, the
/// damage and any message that does not decode reported in `report`.
[[nodiscard]] core::Status readCeilingFrames(const std::string& path, const CeilingFrameFn& fn,
                                             FrameReadReport* report = nullptr);
/// The same for the forward RGB-D frames.
[[nodiscard]] core::Status readRgbdFrames(const std::string& path, const RgbdFrameFn& fn,
                                          FrameReadReport* report = nullptr);

}  // namespace apscr::link
