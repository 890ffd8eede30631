// apscr-onboard: the robot's process. With --sim it runs the controller against the built-in
// plant simulator and serves the link to the station.
#include "apscr/core/resources.hpp"
#include "apscr/core/version.hpp"
#include "apscr/link/robot_link.hpp"
#include "onboard_loop.hpp"
#include "version_flag.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>
#include <vector>

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "apscr-onboard: the APSCR robot controller and its link to the station.\n\n"
      "Examples:\n"
      "  apscr-onboard --sim                     simulated plant, default loopback link\n"
      "  apscr-onboard --sim --time-scale 10     plant time runs 10x faster\n"
      "  apscr-onboard --sim --cut-pitch-m 2 --speed-mps 0.5 --domain 7\n",
      "apscr-onboard"};
  apscr::app::addVersionFlag(cli, "apscr-onboard");
  bool sim = false;
  apscr::link::LinkConfig link_config;
  apscr::app::OnboardOptions options;
  double duration_s = 0.0;
  std::string camera_file = apscr::core::findResource("cameras/ir_upward.yml").string();
  std::string landmark_file;
  std::string ceiling = "ir";
  cli.add_flag("--sim", sim, "run against the built-in plant simulator");
  cli.add_option("--domain", link_config.domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  cli.add_option("--partition", link_config.partition, "DDS partition")->capture_default_str();
  cli.add_option(
      "--dds-config", link_config.dds_config,
      "Cyclone DDS configuration file (default: $CYCLONEDDS_URI, else resources/dds/loopback.xml)");
  cli.add_option("--speed-mps", options.traverse.speed_mps, "travel speed along the fence")
      ->check(CLI::Range(0.01, 0.6))
      ->capture_default_str();
  cli.add_option("--cut-pitch-m", options.traverse.cut_pitch_m,
                 "distance between cutting positions")
      ->check(CLI::Range(0.1, 60.0))
      ->capture_default_str();
  cli.add_option("--start-x-m", options.start_x_m, "start position along the fence")
      ->capture_default_str();
  cli.add_option("--time-scale", options.time_scale, "plant seconds per real second")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cli.add_option("--duration", duration_s,
                 "stop after this many real seconds (0: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--camera", camera_file, "upward IR camera file (OpenCV YAML)")
      ->capture_default_str();
  cli.add_option("--ceiling", ceiling,
                 "what the simulated upward camera sees: 'ir' (ir3x3 landmarks, IR camera) or "
                 "'circle' (circle4x4 markers on a white ceiling)")
      ->check(CLI::IsMember({"ir", "circle"}))
      ->capture_default_str();
  cli.add_option("--landmarks", landmark_file,
                 "ceiling landmark map (YAML); default resources/maps/plant_landmarks.yaml, or "
                 "plant_circle_markers.yaml with --ceiling circle");
  cli.add_option("--camera-z", options.camera_z_m,
                 "camera optical centre above the robot origin, metres")
      ->check(CLI::Range(0.0, 5.0))
      ->capture_default_str();
  cli.add_option("--camera-every", options.camera_every_ticks,
                 "render and localize a camera frame every N ticks (0: no camera)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);

  if (!sim) {
    std::fprintf(stderr, "apscr-onboard: this build drives only the simulated plant; pass --sim\n");
    return 2;
  }
  if (link_config.identity.empty()) link_config.identity = apscr::link::defaultIdentity("robot");

  try {
    const apscr::link::ResolvedDdsConfig dds = apscr::link::resolveDdsConfig(link_config);
    options.camera = apscr::localization::readCameraFile(camera_file);
    options.circle_markers = ceiling == "circle";
    if (landmark_file.empty()) {
      landmark_file =
          apscr::core::findResource(options.circle_markers ? "maps/plant_circle_markers.yaml"
                                                           : "maps/plant_landmarks.yaml")
              .string();
    }
    options.landmarks = apscr::localization::readLandmarkMap(landmark_file);
    apscr::link::RobotLink link(link_config);
    apscr::core::ManualClock plant_clock;
    apscr::app::OnboardLoop loop(options, link, plant_clock);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::fprintf(
        stderr,
        "apscr-onboard %s: simulated plant; DDS domain %d, partition '%s', config %s (%s); "
        "tick %lld ms\n",
        apscr::core::kVersion, link_config.domain_id, link_config.partition.c_str(),
        dds.value.c_str(), dds.source.c_str(), static_cast<long long>(options.tick.count()));

    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    std::vector<double> work_ms;  // how long each tick's work took, for the exit summary
    std::uint64_t overruns = 0;
    while (!g_stop.load()) {
      const auto t0 = std::chrono::steady_clock::now();
      loop.tick();
      const auto t1 = std::chrono::steady_clock::now();
      if (work_ms.size() < 1'000'000)
        work_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      next += options.tick;
      if (t1 > next) ++overruns;
      if (duration_s > 0.0 && std::chrono::duration<double>(next - start).count() >= duration_s)
        break;
      std::this_thread::sleep_until(next);
    }
    std::sort(work_ms.begin(), work_ms.end());
    const double median = work_ms.empty() ? 0.0 : work_ms[work_ms.size() / 2];
    const double worst = work_ms.empty() ? 0.0 : work_ms.back();
    std::fprintf(stderr,
                 "apscr-onboard: stopped after %zu ticks; tick work median %.2f ms, max %.2f ms; "
                 "%llu overruns of the %lld ms period\n",
                 work_ms.size(), median, worst, static_cast<unsigned long long>(overruns),
                 static_cast<long long>(options.tick.count()));
    return 0;
  } catch (const apscr::localization::CameraFileError& e) {
    std::fprintf(stderr, "apscr-onboard: %s\n", e.what());
    return 2;
  } catch (const apscr::localization::MapFileError& e) {
    std::fprintf(stderr, "apscr-onboard: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apscr-onboard: %s\n", e.what());
    return 1;
  }
}
