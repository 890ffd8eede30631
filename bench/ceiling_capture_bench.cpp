// The ceiling camera's path from capture to fix, through Aravis's in-process fake camera (its
// real stream and buffers, no network): 1280 x 960 at 30 frames a second into the robot's
// cameras' worker, as apscr-onboard runs it, for ten minutes. Each frame is stamped when the
// fake camera exposes it (the moment its pixels are drawn); each fix is timed the moment the
// worker hands it to the link (the on_fix hook the onboard loop publishes from). Reported:
// capture to fix, and the same less the detector's own time (its stages, as the fix carries
// them): the cost of our path around the detector. Frames dropped are counted against the
// camera's frame ids.
//
//   ceiling_capture_bench [--seconds S] [--fps F] [--quick]
//
// One JSON line at the end ("bench":"ceiling_capture"), a table before it.
#include "apscr/cameras/aravis_camera.hpp"
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/onboard/camera_worker.hpp"
#include "apscr/sim/simulated_cameras.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace apscr;

std::int64_t steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// One rendered ceiling frame, drawn into every buffer the fake camera fills, stamped with the
// moment it is drawn (the exposure).
class StaticFeed final : public localization::FrameFeed {
 public:
  explicit StaticFeed(localization::CameraFrame frame) : frame_(std::move(frame)) {}
  void trigger(std::int64_t) override {}
  std::optional<std::int64_t> draw(std::uint8_t* pixels, int width, int height,
                                   std::ptrdiff_t stride) override {
    const std::int64_t now = steadyNs();
    for (int y = 0; y < height && y < frame_.height; ++y) {
      std::memcpy(pixels + y * stride,
                  frame_.pixels.data() + static_cast<std::size_t>(y) * frame_.width,
                  static_cast<std::size_t>(std::min(width, frame_.width)));
    }
    return now;
  }

 private:
  localization::CameraFrame frame_;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 600.0;
  double fps = 30.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      seconds = 5.0;
    } else if (a == "--seconds" && i + 1 < argc) {
      seconds = std::stod(argv[++i]);
    } else if (a == "--fps" && i + 1 < argc) {
      fps = std::stod(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: ceiling_capture_bench [--seconds S] [--fps F] [--quick]\n"
                   "  Aravis's fake camera at 1280 x 960 into the cameras' worker: capture to "
                   "fix,\n  and frames dropped by the camera's frame ids. Example:\n"
                   "  build/ci/bin/ceiling_capture_bench --seconds 600\n");
      return 2;
    }
  }
  // The plant's IR lens at twice the resolution: 1280 x 960.
  localization::CameraModel lens =
      localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
  lens.width_px *= 2;
  lens.height_px *= 2;
  lens.fx *= 2.0;
  lens.fy *= 2.0;
  lens.cx = 2.0 * lens.cx + 0.5;
  lens.cy = 2.0 * lens.cy + 0.5;
  const localization::LandmarkMap map =
      localization::readLandmarkMap(core::findResource("maps/plant_landmarks.yaml"));
  sim::SimulatedCeilingCameraOptions ceiling;
  ceiling.lens = lens;
  ceiling.ceiling = map;
  const core::Pose2 truth{14.0, core::defaultPlantLayout().robot_lane_y_m - 0.02, -0.003};
  sim::SimulatedCeilingCamera renderer([&truth] { return truth; }, ceiling);
  renderer.trigger(1);
  const auto rendered = renderer.grab(std::chrono::seconds(5));
  if (!rendered) {
    std::fprintf(stderr, "ceiling_capture_bench: the renderer gave no frame\n");
    return 1;
  }
  StaticFeed feed(*rendered);
  cameras::AravisCameraOptions o;
  o.width = lens.width_px;
  o.height = lens.height_px;
  o.frame_rate_hz = fps;
  auto camera = cameras::AravisCamera::openFake(o, feed);
  if (!camera) {
    std::fprintf(stderr, "ceiling_capture_bench: %s\n", camera.status().message().c_str());
    return 1;
  }
  std::mutex mutex;
  std::vector<double> total_us;
  std::vector<double> beyond_us;
  std::vector<double> detector_us;
  std::uint64_t fixes_ok = 0;
  std::uint64_t results = 0;
  onboard::CameraWorkerOptions w;
  w.camera = lens;
  w.landmarks = map;
  w.on_fix = [&](const core::LocalizationFix& fix) {
    const double total = static_cast<double>(steadyNs() - fix.robot_ns) / 1000.0;
    const double detector = std::accumulate(fix.stage_us.begin(), fix.stage_us.end(), 0.0);
    std::lock_guard lock(mutex);
    ++results;
    if (fix.error.find("ceiling camera (") == 0) return;  // no frame: not a capture
    if (fix.ok) ++fixes_ok;
    total_us.push_back(total);
    detector_us.push_back(detector);
    beyond_us.push_back(total - detector);
  };
  {
    onboard::CameraWorker worker(w, camera->get(), nullptr);
    // The onboard loop's trigger at 10 Hz (the robot's clock: this machine's steady clock).
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    auto next_print = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
      worker.requestCeiling(steadyNs());
      (void)worker.takeCeiling();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (std::chrono::steady_clock::now() >= next_print) {
        next_print += std::chrono::seconds(60);
        std::lock_guard lock(mutex);
        std::fprintf(stderr, "ceiling_capture_bench: %zu frames so far\n", total_us.size());
      }
    }
  }
  const cameras::AravisStats st = (*camera)->aravisStats();
  const std::uint64_t span = st.frames > 0 ? st.last_frame_id - st.first_frame_id + 1 : 0;
  // Frames the camera made in the span that never became a fix: lost in our code (skipped,
  // incomplete or never taken); the camera's own losses are its missing ids.
  const std::uint64_t got = total_us.size();
  const std::uint64_t ours = span > got + st.missing_ids ? span - got - st.missing_ids : 0;
  const double p99_beyond_ms = percentile(beyond_us, 0.99) / 1000.0;
  std::printf("ceiling camera: Aravis fake, %d x %d at %.0f frames/s, %.0f s\n", lens.width_px,
              lens.height_px, fps, seconds);
  std::printf(
      "frames: %zu fixes made (%llu with a pose) of %llu frame ids; camera lost %llu, "
      "incomplete %llu, underruns %llu, skipped by the worker %llu\n",
      total_us.size(), static_cast<unsigned long long>(fixes_ok),
      static_cast<unsigned long long>(span), static_cast<unsigned long long>(st.missing_ids),
      static_cast<unsigned long long>(st.incomplete), static_cast<unsigned long long>(st.underruns),
      static_cast<unsigned long long>(st.skipped));
  std::printf("%-34s %10s %10s %10s\n", "ms", "median", "p99", "max");
  const auto row = [](const char* name, const std::vector<double>& v) {
    std::printf("%-34s %10.2f %10.2f %10.2f\n", name, percentile(v, 0.5) / 1000.0,
                percentile(v, 0.99) / 1000.0,
                v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()) / 1000.0);
  };
  row("capture to fix", total_us);
  row("the detector (its stages)", detector_us);
  row("capture to fix less the detector", beyond_us);
  std::printf(
      "target: p99 beyond the detector <= 5 ms (%.2f ms), no frame dropped by our code "
      "(%llu)\n",
      p99_beyond_ms, static_cast<unsigned long long>(ours));
  const nlohmann::json out{
      {"bench", "ceiling_capture"},
      {"frame", std::to_string(lens.width_px) + "x" + std::to_string(lens.height_px)},
      {"fps", fps},
      {"seconds", seconds},
      {"frames", total_us.size()},
      {"frame_ids", span},
      {"fixes_with_pose", fixes_ok},
      {"camera_missing_ids", st.missing_ids},
      {"dropped_by_us", ours},
      {"skipped", st.skipped},
      {"capture_to_fix_p50_ms", percentile(total_us, 0.5) / 1000.0},
      {"capture_to_fix_p99_ms", percentile(total_us, 0.99) / 1000.0},
      {"detector_p50_ms", percentile(detector_us, 0.5) / 1000.0},
      {"beyond_detector_p99_ms", p99_beyond_ms},
      {"ok", !total_us.empty() && fixes_ok == total_us.size()}};
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
