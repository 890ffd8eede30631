#include "apscr/cameras/mcap_camera.hpp"

#include "apscr/link/frame_recording.hpp"
#include "robot_clock.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace apscr::cameras {

namespace {
constexpr std::size_t kReadAhead = 4;  ///< frames decoded ahead of the worker
}  // namespace

struct McapCamera::Impl {
  explicit Impl(const PlaybackOptions& o) : options(o), clock(o.time_scale) {}
  PlaybackOptions options;
  std::filesystem::path file;
  std::string description;

  mutable std::mutex mutex;
  std::condition_variable changed;
  std::deque<link::FullCeilingFrame> ahead;
  bool ended = false;  ///< the reader has handed out the last frame of the file
  bool stopping = false;
  std::string read_error;  ///< what the reader found wrong with the file
  std::uint64_t read_frames = 0;
  RobotClockMap clock;
  localization::CameraSourceStats stats;
  std::string error;
  std::thread reader;

  // The grabbing thread's own: the replay's time base.
  std::optional<std::int64_t> first_stamp_ns;
  std::int64_t first_steady_ns = 0;
  std::int64_t previous_stamp_ns = 0;

  void read() {
    while (true) {
      link::FrameReadReport report;
      const core::Status s = link::readCeilingFrames(
          file.string(),
          [&](const link::FullCeilingFrame& f, recording::TimeNs) {
            std::unique_lock lock(mutex);
            changed.wait(lock, [&] { return stopping || ahead.size() < kReadAhead; });
            if (stopping) return false;
            ahead.push_back(f);
            ++read_frames;
            changed.notify_all();
            return true;
          },
          &report);
      std::lock_guard lock(mutex);
      if (!s.ok()) {
        read_error = s.message();
      } else if (report.undecoded > 0 || !report.damage.empty()) {
        read_error =
            file.string() + ": " + std::to_string(report.undecoded) + " frames did not decode" +
            (report.damage.empty() ? std::string() : ", damaged: " + report.damage.front().what);
      }
      if (stopping || !options.loop || !s.ok() || report.frames == 0) {
        ended = true;
        changed.notify_all();
        return;
      }
    }
  }
};

McapCamera::McapCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {
  Impl* raw = impl_.get();
  impl_->reader = std::thread([raw] { raw->read(); });
}

McapCamera::~McapCamera() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->changed.notify_all();
  if (impl_->reader.joinable()) impl_->reader.join();
}

core::Expected<std::unique_ptr<McapCamera>> McapCamera::open(const std::filesystem::path& file,
                                                             const PlaybackOptions& options) {
  // The first frame read through: a file that is not MCAP, or holds no ceiling frames, is
  // refused here with the reason, before the robot starts.
  std::string first;
  const core::Status s = link::readCeilingFrames(
      file.string(), [&](const link::FullCeilingFrame& f, recording::TimeNs) {
        first = std::to_string(f.width) + " x " + std::to_string(f.height);
        return false;
      });
  if (!s.ok()) return s;
  if (first.empty()) {
    return core::Status(core::ErrorCode::NotFound,
                        file.string() + ": its ceiling frame channel holds no frame that decodes");
  }
  auto impl = std::make_unique<Impl>(options);
  impl->file = file;
  impl->description = "recording " + file.string() + " (" + first +
                      " ceiling frames at their recorded times" +
                      (options.loop ? ", looped)" : ")");
  return std::unique_ptr<McapCamera>(new McapCamera(std::move(impl)));
}

void McapCamera::trigger(std::int64_t stamp_ns) {
  std::lock_guard lock(impl_->mutex);
  ++impl_->stats.triggers;
  impl_->clock.trigger(stamp_ns);
}

std::optional<localization::CameraFrame> McapCamera::grab(std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(m.mutex);
  if (!m.clock.started()) {
    m.changed.wait_for(lock, std::min(timeout, std::chrono::milliseconds(20)));
    m.error = "waiting for the first trigger (the robot's clock)";
    return std::nullopt;
  }
  if (!m.changed.wait_until(lock, deadline, [&] { return !m.ahead.empty() || m.ended; })) {
    m.error = "the recording's next frame is not read yet";
    return std::nullopt;
  }
  if (m.ahead.empty()) {
    lock.unlock();
    std::this_thread::sleep_until(deadline);
    lock.lock();
    m.error = "end of the recording " + m.file.string() + " after " +
              std::to_string(m.read_frames) + " frames" +
              (m.read_error.empty() ? std::string() : " (" + m.read_error + ")");
    return std::nullopt;
  }
  // When the frame is due: its stamp's distance from the first frame's, in real time.
  const std::int64_t stamp = m.ahead.front().stamp_ns;
  const std::int64_t now = RobotClockMap::steadyNowNs();
  // The start, or time going back (the loop begins again, or a file stamped out of order).
  if (!m.first_stamp_ns || stamp < m.previous_stamp_ns) {
    m.first_stamp_ns = stamp;
    m.first_steady_ns = now;
  }
  m.previous_stamp_ns = stamp;
  // In double, clamped: a crafted stamp far from the first waits at most a minute.
  const double scale = std::isfinite(m.options.time_scale) && m.options.time_scale > 1e-6
                           ? m.options.time_scale
                           : 1.0;
  const double wait_ns = std::clamp(
      (static_cast<double>(stamp) - static_cast<double>(*m.first_stamp_ns)) / scale, 0.0, 6e10);
  const auto due = m.first_steady_ns + static_cast<std::int64_t>(wait_ns);
  const std::int64_t deadline_ns = now + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             deadline - std::chrono::steady_clock::now())
                                             .count();
  if (due > deadline_ns) {
    lock.unlock();
    std::this_thread::sleep_until(deadline);
    lock.lock();
    m.error = "the recording's next frame is not due yet";
    return std::nullopt;
  }
  lock.unlock();
  if (due > now) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
  lock.lock();
  link::FullCeilingFrame f = std::move(m.ahead.front());
  m.ahead.pop_front();
  m.changed.notify_all();
  const std::optional<std::int64_t> robot = m.clock.robotNs(RobotClockMap::steadyNowNs());
  if (!robot) {
    ++m.stats.dropped;
    m.error = "no robot time for the frame";
    return std::nullopt;
  }
  ++m.stats.frames;
  m.error.clear();
  localization::CameraFrame out;
  out.stamp_ns = *robot;
  out.width = f.width;
  out.height = f.height;
  out.pixels = *f.pixels;
  return out;
}

std::string McapCamera::describe() const { return impl_->description; }

localization::CameraSourceStats McapCamera::stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

std::string McapCamera::lastError() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->error;
}

}  // namespace apscr::cameras
