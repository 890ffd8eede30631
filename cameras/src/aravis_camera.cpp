#include "apscr/cameras/aravis_camera.hpp"

#include "robot_clock.hpp"

#include <arv.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <mutex>
#include <vector>

namespace apscr::cameras {

namespace {

// The error a GLib call left, as our Status (and the GError freed); ok when there is none.
core::Status take(GError*& error, const std::string& what) {
  if (error == nullptr) return {};
  core::Status s(core::ErrorCode::Unavailable, what + ": " + error->message);
  g_clear_error(&error);
  return s;
}

std::int64_t clockNs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

struct AravisCamera::Impl {
  AravisCameraOptions options;
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  localization::FrameFeed* feed = nullptr;
  int width = 0;
  int height = 0;
  std::size_t payload = 0;
  std::string description;

  mutable std::mutex mutex;
  std::map<const ArvBuffer*, std::optional<std::int64_t>> fed_stamps;  ///< the feed's, per buffer
  std::optional<RobotClockMap> clock;  ///< the robot's clock at the last trigger
  std::uint64_t last_raw_id = 0;       ///< the camera's own id of the last frame taken
  std::uint64_t triggers = 0;
  AravisStats stats;
  std::string last_error;
  std::vector<std::uint8_t>
      scratch;  ///< the fake's 8-bit frame before a 16-bit format (its thread)

  ~Impl() {
    if (camera != nullptr) arv_camera_stop_acquisition(camera, nullptr);
    if (stream != nullptr) g_object_unref(stream);
    if (camera != nullptr) g_object_unref(camera);
  }

  // Aravis's fake camera asks for each frame's pixels on its own thread.
  static void fill(ArvBuffer* buffer, void* data, guint32 /*exposure_us*/, guint32 /*gain*/,
                   ArvPixelFormat format) {
    auto* self = static_cast<Impl*>(data);
    auto* pixels =
        static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
    const int w = arv_buffer_get_image_width(buffer);
    const int h = arv_buffer_get_image_height(buffer);
    if (pixels == nullptr || w <= 0 || h <= 0) return;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    const bool sixteen = format == ARV_PIXEL_FORMAT_MONO_12 || format == ARV_PIXEL_FORMAT_MONO_16;
    std::optional<std::int64_t> stamp;
    if ((format != ARV_PIXEL_FORMAT_MONO_8 && !sixteen) || (sixteen ? 2 * n : n) > self->payload) {
      // Not a layout the feed can draw into this buffer: the frame shows nothing.
    } else if (format == ARV_PIXEL_FORMAT_MONO_8) {
      stamp = self->feed->draw(pixels, w, h, w);
    } else {
      // 16-bit containers: the feed's grey level in the format's top bits.
      self->scratch.assign(static_cast<std::size_t>(w) * h, 0);
      stamp = self->feed->draw(self->scratch.data(), w, h, w);
      const int shift = format == ARV_PIXEL_FORMAT_MONO_12 ? 4 : 8;
      auto* out = reinterpret_cast<std::uint16_t*>(pixels);
      for (std::size_t i = 0; i < self->scratch.size(); ++i) {
        out[i] = static_cast<std::uint16_t>(self->scratch[i] << shift);
      }
    }
    std::lock_guard lock(self->mutex);
    self->fed_stamps[buffer] = stamp;
  }

  core::Status configure() {
    GError* error = nullptr;
    arv_camera_set_acquisition_mode(camera, ARV_ACQUISITION_MODE_CONTINUOUS, &error);
    if (auto s = take(error, "acquisition mode continuous"); !s.ok()) return s;
    arv_camera_clear_triggers(camera, &error);   // free-running
    (void)take(error, "clearing the triggers");  // a camera without triggers has none to clear
    gint sensor_w = 0;
    gint sensor_h = 0;
    arv_camera_get_sensor_size(camera, &sensor_w, &sensor_h, &error);
    if (auto s = take(error, "sensor size"); !s.ok()) return s;
    const int w = options.width > 0 ? options.width : sensor_w;
    const int h = options.height > 0 ? options.height : sensor_h;
    if (w > sensor_w || h > sensor_h) {
      return {core::ErrorCode::InvalidArgument,
              "a " + std::to_string(w) + " x " + std::to_string(h) + " region does not fit the " +
                  std::to_string(sensor_w) + " x " + std::to_string(sensor_h) + " sensor"};
    }
    arv_camera_set_region(camera, 0, 0, w, h, &error);
    if (auto s = take(error, "region " + std::to_string(w) + " x " + std::to_string(h)); !s.ok())
      return s;
    if (options.pixel_format != "Mono8" && options.pixel_format != "Mono12" &&
        options.pixel_format != "Mono16") {
      return {core::ErrorCode::InvalidArgument,
              "pixel format '" + options.pixel_format + "': Mono8, Mono12 or Mono16"};
    }
    arv_camera_set_pixel_format_from_string(camera, options.pixel_format.c_str(), &error);
    if (auto s = take(error, "pixel format " + options.pixel_format); !s.ok()) return s;
    if (!(options.frame_rate_hz > 0.0 && options.frame_rate_hz <= 1000.0)) {
      return {core::ErrorCode::InvalidArgument,
              "frame rate " + std::to_string(options.frame_rate_hz) + " Hz: 0 to 1000"};
    }
    arv_camera_set_frame_rate(camera, options.frame_rate_hz, &error);
    if (auto s = take(error, "frame rate"); !s.ok()) return s;
    if (options.exposure_us > 0.0) {
      arv_camera_set_exposure_time(camera, options.exposure_us, &error);
      if (auto s = take(error, "exposure time"); !s.ok()) return s;
    }
    if (options.gain >= 0.0) {
      arv_camera_set_gain(camera, options.gain, &error);
      if (auto s = take(error, "gain"); !s.ok()) return s;
    }
    gint x = 0;
    gint y = 0;
    arv_camera_get_region(camera, &x, &y, &width, &height, &error);
    if (auto s = take(error, "region"); !s.ok()) return s;
    payload = arv_camera_get_payload(camera, &error);
    if (auto s = take(error, "payload size"); !s.ok()) return s;
    stream = arv_camera_create_stream(camera, nullptr, nullptr, &error);
    if (auto s = take(error, "stream"); !s.ok()) return s;
    if (stream == nullptr) return {core::ErrorCode::Unavailable, "no stream"};
    for (int k = 0; k < std::max(2, options.buffers); ++k) {
      arv_stream_push_buffer(stream, arv_buffer_new_allocate(payload));
    }
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", options.frame_rate_hz);
    const char* vendor = arv_camera_get_vendor_name(camera, nullptr);
    const char* model = arv_camera_get_model_name(camera, nullptr);
    description = std::string("Aravis camera ") + (vendor ? vendor : "?") + " " +
                  (model ? model : "?") + " (" + options.device_id + ") " + std::to_string(width) +
                  " x " + std::to_string(height) + " " + options.pixel_format + " at " +
                  std::to_string(options.frame_rate_hz) + " Hz";
    arv_camera_start_acquisition(camera, &error);
    return take(error, "starting the acquisition");
  }
};

AravisCamera::AravisCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AravisCamera::~AravisCamera() = default;

core::Expected<std::unique_ptr<AravisCamera>> AravisCamera::open(
    const AravisCameraOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  GError* error = nullptr;
  impl->camera = arv_camera_new(options.device_id.c_str(), &error);
  if (auto s = take(error, "Aravis camera '" + options.device_id + "'"); !s.ok()) return s;
  if (impl->camera == nullptr) {
    return core::Status(core::ErrorCode::NotFound,
                        "Aravis camera '" + options.device_id + "' not found");
  }
  if (auto s = impl->configure(); !s.ok()) {
    return core::Status(s.code(), "Aravis camera '" + options.device_id + "': " + s.message());
  }
  return std::unique_ptr<AravisCamera>(new AravisCamera(std::move(impl)));
}

core::Expected<std::unique_ptr<AravisCamera>> AravisCamera::openFake(
    AravisCameraOptions options, localization::FrameFeed& feed) {
  // The fake camera only: no interface that could discover devices on a network.
  arv_disable_interface("GigEVision");
  arv_disable_interface("USB3Vision");
  arv_enable_interface("Fake");
  if (options.device_id.empty()) options.device_id = "Fake_1";
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->feed = &feed;
  GError* error = nullptr;
  impl->camera = arv_camera_new(options.device_id.c_str(), &error);
  if (auto s = take(error, "Aravis fake camera '" + options.device_id + "'"); !s.ok()) return s;
  ArvDevice* device = impl->camera ? arv_camera_get_device(impl->camera) : nullptr;
  if (device == nullptr || !ARV_IS_FAKE_DEVICE(device)) {
    return core::Status(core::ErrorCode::NotFound,
                        "'" + options.device_id + "' is not Aravis's fake camera");
  }
  arv_fake_camera_set_fill_pattern(arv_fake_device_get_fake_camera(ARV_FAKE_DEVICE(device)),
                                   &Impl::fill, impl.get());
  if (auto s = impl->configure(); !s.ok()) {
    return core::Status(s.code(), "Aravis fake camera: " + s.message());
  }
  return std::unique_ptr<AravisCamera>(new AravisCamera(std::move(impl)));
}

void AravisCamera::trigger(std::int64_t stamp_ns) {
  {
    std::lock_guard lock(impl_->mutex);
    ++impl_->triggers;
    if (!impl_->clock) impl_->clock.emplace(impl_->options.time_scale);
    impl_->clock->trigger(stamp_ns);
  }
  if (impl_->feed != nullptr) impl_->feed->trigger(stamp_ns);
}

std::optional<localization::CameraFrame> AravisCamera::grab(std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  ArvBuffer* buffer = arv_stream_timeout_pop_buffer(
      m.stream, static_cast<guint64>(std::max<std::int64_t>(0, timeout.count())) * 1000);
  guint64 completed = 0;
  guint64 failures = 0;
  guint64 underruns = 0;
  arv_stream_get_statistics(m.stream, &completed, &failures, &underruns);
  // The lock guards the counts, the stamps and the clock only: never held over a copy, so the
  // loop's trigger() never waits for a frame's work.
  const auto fail = [&](std::string why) {
    std::lock_guard lock(m.mutex);
    m.stats.underruns = underruns;
    m.last_error = std::move(why);
    return std::nullopt;
  };
  if (buffer == nullptr) {
    return fail("no frame within " + std::to_string(timeout.count()) + " ms");
  }
  // Behind (the worker slower than the camera): the newest frame only, the older ones given
  // back unread and counted as skipped, so the latency stays one frame, not the pool.
  std::uint64_t skipped = 0;
  const auto forget = [&](ArvBuffer* b) {
    std::lock_guard lock(m.mutex);
    m.fed_stamps.erase(b);
  };
  while (ArvBuffer* newer = arv_stream_try_pop_buffer(m.stream)) {
    forget(buffer);
    arv_stream_push_buffer(m.stream, buffer);
    buffer = newer;
    ++skipped;
  }
  std::optional<std::optional<std::int64_t>> fed_stamp;
  std::optional<RobotClockMap> clock;
  {
    std::lock_guard lock(m.mutex);
    m.stats.underruns = underruns;
    m.stats.skipped += skipped;
    if (const auto fed = m.fed_stamps.find(buffer); fed != m.fed_stamps.end()) {
      fed_stamp = fed->second;
      m.fed_stamps.erase(fed);
    }
    clock = m.clock;
  }
  const auto give_back = [&] { arv_stream_push_buffer(m.stream, buffer); };
  if (arv_buffer_get_status(buffer) != ARV_BUFFER_STATUS_SUCCESS ||
      arv_buffer_get_payload_type(buffer) != ARV_BUFFER_PAYLOAD_TYPE_IMAGE) {
    const int status = arv_buffer_get_status(buffer);
    give_back();
    {
      std::lock_guard lock(m.mutex);
      ++m.stats.incomplete;
    }
    return fail("an incomplete frame (status " + std::to_string(status) + ")");
  }
  const std::uint64_t id = arv_buffer_get_frame_id(buffer);
  localization::CameraFrame frame;
  frame.width = arv_buffer_get_image_width(buffer);
  frame.height = arv_buffer_get_image_height(buffer);
  size_t size = 0;
  const auto* data = static_cast<const std::uint8_t*>(arv_buffer_get_image_data(buffer, &size));
  // The fake camera leaves the received size at 0 when a fill callback drew the frame: the
  // whole buffer (the payload allocated) holds it.
  if (size == 0 && m.feed != nullptr) size = m.payload;
  const ArvPixelFormat format = arv_buffer_get_image_pixel_format(buffer);
  const std::size_t n = static_cast<std::size_t>(std::max(0, frame.width)) *
                        static_cast<std::size_t>(std::max(0, frame.height));
  const std::size_t bytes = format == ARV_PIXEL_FORMAT_MONO_8 ? n : 2 * n;
  if (data == nullptr || frame.width <= 0 || frame.height <= 0 || size < bytes ||
      (format != ARV_PIXEL_FORMAT_MONO_8 && format != ARV_PIXEL_FORMAT_MONO_12 &&
       format != ARV_PIXEL_FORMAT_MONO_16)) {
    give_back();
    {
      std::lock_guard lock(m.mutex);
      ++m.stats.incomplete;
    }
    return fail("a frame of " + std::to_string(size) + " bytes for " + std::to_string(frame.width) +
                " x " + std::to_string(frame.height) + " in pixel format " +
                std::to_string(format));
  }
  frame.pixels.resize(n);
  if (format == ARV_PIXEL_FORMAT_MONO_8) {
    std::copy(data, data + n, frame.pixels.begin());
  } else {
    const int shift = format == ARV_PIXEL_FORMAT_MONO_12 ? 4 : 8;
    const unsigned top = format == ARV_PIXEL_FORMAT_MONO_12 ? 4095 : 65535;
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned v =
          static_cast<unsigned>(data[2 * i]) | (static_cast<unsigned>(data[2 * i + 1]) << 8);
      frame.pixels[i] = static_cast<std::uint8_t>(std::min(v, top) >> shift);
    }
  }
  const auto system_ns = static_cast<std::int64_t>(arv_buffer_get_system_timestamp(buffer));
  give_back();
  // The robot's clock: the feed's stamp for a fake frame (none: it had nothing new to show),
  // else the frame's arrival on this machine carried over from the last trigger (the
  // real-time clock's reading as one of the monotonic clock), never later than now.
  std::optional<std::int64_t> stamp;
  if (m.feed != nullptr) {
    if (fed_stamp) stamp = *fed_stamp;
    if (!stamp) return fail("the fake camera's feed had no new instant to show");
  } else {
    if (!clock) return fail("a frame before the first trigger: no robot time for it yet");
    const std::int64_t now_steady = RobotClockMap::steadyNowNs();
    const std::int64_t arrival = system_ns - (clockNs(CLOCK_REALTIME) - clockNs(CLOCK_MONOTONIC));
    stamp = clock->robotNs(std::min(arrival, now_steady));
    if (!stamp) return fail("a frame whose time stamp maps to no robot time");
  }
  frame.stamp_ns = *stamp;
  std::lock_guard lock(m.mutex);
  if (m.stats.frames == 0) {
    m.stats.first_frame_id = id;
    m.stats.last_frame_id = id;
  } else {
    // GigE Vision's block ids are 16 bits and skip 0: 65535 is followed by 1. Counted on
    // unwrapped, so a wrap is no gap (and a gap across it is one).
    // A wrap goes from near the top of the 16-bit range to near its start; an id repeated,
    // or one that went back otherwise (the camera restarted its count), is no gap.
    const bool wrapped =
        id < m.last_raw_id && m.last_raw_id <= 65535 && m.last_raw_id > 65535 - 1024 && id < 1024;
    const std::uint64_t step = id > m.last_raw_id ? id - m.last_raw_id
                               : wrapped ? 65535 - m.last_raw_id + std::max<std::uint64_t>(id, 1)
                                         : 1;
    const std::uint64_t gap = step - 1;
    m.stats.missing_ids += gap > skipped ? gap - skipped : 0;  // skipped ones were ours
    m.stats.last_frame_id += step;
  }
  m.last_raw_id = id;
  ++m.stats.frames;
  m.last_error.clear();
  return frame;
}

std::string AravisCamera::describe() const { return impl_->description; }

localization::CameraSourceStats AravisCamera::stats() const {
  std::lock_guard lock(impl_->mutex);
  const AravisStats& a = impl_->stats;
  return {impl_->triggers, a.frames, a.incomplete + a.missing_ids + a.underruns + a.skipped};
}

AravisStats AravisCamera::aravisStats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

std::string AravisCamera::lastError() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->last_error;
}

int AravisCamera::width() const { return impl_->width; }
int AravisCamera::height() const { return impl_->height; }

}  // namespace apscr::cameras
