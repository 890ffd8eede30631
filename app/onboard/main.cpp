// apscr-onboard: the robot's process. It runs the controller on the robot's I/O board over
// Modbus (--hardware), or against the built-in plant simulator (--sim), and serves the link to
// the station.
#include "apscr/cameras/aravis_camera.hpp"
#include "apscr/cameras/freenect_camera.hpp"
#include "apscr/cameras/mcap_camera.hpp"
#include "apscr/cameras/opencv_cameras.hpp"
#include "apscr/cameras/tum_rgbd_camera.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/core/version.hpp"
#include "apscr/hardware/modbus_hardware.hpp"
#include "apscr/link/frame_recording.hpp"
#include "apscr/link/robot_link.hpp"
#include "apscr/onboard/log.hpp"
#include "apscr/onboard/onboard_loop.hpp"
#include "apscr/recording/retention.hpp"
#include "apscr/sim/simulated_cameras.hpp"
#include "robot_config.hpp"
#include "run_summary.hpp"
#include "security_options.hpp"
#include "service_notifier.hpp"
#include "simulator_robot.hpp"
#include "version_flag.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include <unistd.h>

namespace {
std::atomic<bool> g_stop{false};
std::atomic<bool> g_reload{false};
void onSignal(int) { g_stop.store(true); }
void onHangup(int) { g_reload.store(true); }

/// The camera file's modification time, or nullopt when it cannot be read.
std::optional<std::filesystem::file_time_type> modified(const std::string& path) {
  std::error_code ec;
  const auto t = std::filesystem::last_write_time(path, ec);
  if (ec) return std::nullopt;
  return t;
}
}  // namespace

namespace {
// "a,b,c": the numbers, or nothing when one is not a finite number or there are not `count`.
std::optional<std::vector<double>> parseNumbers(const std::string& text, std::size_t count) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) return std::nullopt;
      out.push_back(v);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  if (out.size() != count) return std::nullopt;
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  // To the journal under systemd, else standard error with time stamps (the level from
  // --log-level once the command line is read).
  (void)apscr::onboard::configureLog("apscr-onboard", apscr::onboard::LogLevel::Info);
  CLI::App cli{
      "apscr-onboard: the APSCR robot controller and its link to the station.\n\n"
      "Examples:\n"
      "  apscr-onboard --sim                     simulated plant, default loopback link\n"
      "  apscr-onboard --sim --time-scale 10     plant time runs 10x faster\n"
      "  apscr-onboard --sim --strip 1.5x60x0.15 --crane-capacity 25\n"
      "  apscr-onboard --sim --dry-run --time-scale 200 --fault backfire@2:StartFiring\n"
      "  apscr-onboard --hardware modbus-rtu:/dev/ttyUSB0,460800,8N1,unit=1 \\\n"
      "      --security /etc/apscr/pki/robot --security-identity robot     the robot\n"
      "  apscr-onboard --hardware modbus-tcp:127.0.0.1:1502 --insecure \\\n"
      "      --time-scale 20 --board-is-simulated          against apscr-io-sim\n",
      "apscr-onboard"};
  apscr::app::addVersionFlag(cli, "apscr-onboard");
  bool sim = false;
  std::string hardware_spec;
  std::string register_map_file = apscr::core::findResource("hardware/io_board_v1.yaml").string();
  int control_tick_ms = 10;
  int max_stall_ms = -1;  // from the map's watchdog
  bool board_is_simulated = false;
  apscr::link::LinkConfig link_config;
  apscr::onboard::OnboardOptions options;
  apscr::sim::SimulatedRobotOptions robot_options;  // the controller's, and with --sim the plant's
  double duration_s = 0.0;
  std::string camera_file = apscr::core::findResource("cameras/ir_upward.yml").string();
  std::string landmark_file;
  std::string ceiling = "ir";
  auto* sim_flag = cli.add_flag("--sim", sim, "run against the built-in plant simulator");
  cli.add_option("--hardware", hardware_spec,
                 "the robot's I/O board: modbus-tcp:HOST:PORT[,unit=N][,timeout_ms=N] or "
                 "modbus-rtu:DEVICE[,BAUD][,8N1][,unit=N][,timeout_ms=N][,silence_ms=X]")
      ->excludes(sim_flag);
  cli.add_option("--register-map", register_map_file,
                 "with --hardware: the board's register map (YAML, resources/hardware/)")
      ->capture_default_str();
  cli.add_option("--control-tick-ms", control_tick_ms,
                 "with --hardware: the control tick, one read and one write of the board")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  cli.add_option("--max-stall-ms", max_stall_ms,
                 "with --hardware: a loop gap longer than this latches a fault; at most the "
                 "board's watchdog time less one tick (default: the watchdog less two ticks)")
      ->check(CLI::Range(1, 5000));
  cli.add_flag("--board-is-simulated", board_is_simulated,
               "with --hardware: the board is apscr-io-sim in lockstep, so --time-scale may "
               "differ from 1 (on a real board every safety timer would stretch with it)");
  cli.add_option("--domain", link_config.domain_id, "DDS domain id")
      ->check(CLI::Range(0, 230))
      ->capture_default_str();
  cli.add_option("--partition", link_config.partition, "DDS partition")->capture_default_str();
  apscr::app::addSecurityOptions(&cli, link_config);
  bool insecure = false;
  cli.add_flag("--insecure", insecure,
               "run without DDS Security: anyone who reaches the link may command the robot "
               "(implied by --sim on the project's loopback configuration)");
  cli.add_option(
      "--dds-config", link_config.dds_config,
      "Cyclone DDS configuration file (default: $CYCLONEDDS_URI, else resources/dds/loopback.xml)");
  double speed_mps = robot_options.controller.procedure.travel_speed_mps;
  cli.add_option("--speed-mps", speed_mps, "travel speed along the fence between cuts")
      ->check(CLI::Range(0.01, 0.6))
      ->capture_default_str();
  cli.add_option("--start-x-m", robot_options.plant.start_x_m, "start position along the fence")
      ->capture_default_str();
  std::string strip = "1.5x60x0.1";
  cli.add_option("--strip", strip, "the poor strip: WIDTHxLENGTHxTHICKNESS in metres")
      ->capture_default_str();
  cli.add_option("--crane-capacity", robot_options.controller.plan.crane_capacity_t,
                 "heaviest piece the crane lifts, tonnes")
      ->check(CLI::Range(0.5, 500.0))
      ->capture_default_str();
  // The controller's tuning and the safety rules' limits (behaviors/README.md says what each
  // guards); the cutting tables.
  std::string insertion_table = apscr::core::findResource("cutting/insertion_table.csv").string();
  std::string speed_table = apscr::core::findResource("cutting/speed_table.csv").string();
  cli.add_option("--insertion-table", insertion_table,
                 "the cutting tables' insertion table (CSV: thickness to tip, oxygen, preheat)")
      ->capture_default_str();
  cli.add_option("--speed-table", speed_table,
                 "the cutting tables' speed table (CSV: thickness to cutting speed)")
      ->capture_default_str();
  cli.add_option("--steer-gain", robot_options.controller.procedure.steer_gain_per_s,
                 "steering toward the fence line, per second")
      ->check(CLI::Range(0.05, 10.0))
      ->capture_default_str();
  cli.add_option("--preheat-confirm-timeout-s",
                 robot_options.controller.procedure.preheat_confirm_timeout_s,
                 "how long the robot waits for the operator's go after preheat")
      ->check(CLI::Range(10.0, 3600.0))
      ->capture_default_str();
  cli.add_flag("--confirm-each-move", robot_options.controller.procedure.confirm_each_move,
               "the robot waits for the operator's release-move before each move to the next "
               "cutting position (off: that move is autonomous, as the source has it)");
  int max_sensor_age_ms = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                               robot_options.controller.supervisor.max_sensor_age)
                                               .count());
  cli.add_option("--max-sensor-age-ms", max_sensor_age_ms,
                 "a sensor reading older than this stops the robot")
      ->check(CLI::Range(5, 1000))
      ->capture_default_str();
  int max_future_stamp_ms =
      static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                           robot_options.controller.supervisor.max_future_stamp)
                           .count());
  cli.add_option("--max-future-stamp-ms", max_future_stamp_ms,
                 "a reading stamped later than now by more than this stops the robot")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  int station_timeout_ms = static_cast<int>(options.station_timeout.count());
  cli.add_option("--station-timeout-ms", station_timeout_ms,
                 "no station heartbeat for this long is a lost link (the robot stops when active)")
      ->check(CLI::Range(100, 5000))
      ->capture_default_str();
  cli.add_option("--ignition-attempts", robot_options.controller.supervisor.max_ignition_attempts,
                 "ignition attempts on one cut before a lockout that only an abort clears")
      ->check(CLI::Range(1, 10))
      ->capture_default_str();
  double purge_s = apscr::core::toSeconds(robot_options.controller.supervisor.purge_interval);
  cli.add_option("--purge-s", purge_s,
                 "after gas flowed without a flame, how long the gas stays shut")
      ->check(CLI::Range(1.0, 300.0))
      ->capture_default_str();
  cli.add_option("--wheel-noise-along-sqrt", options.wheels.noise.along_per_sqrt_m,
                 "the wheels' odometry as the filter weighs it: sigma along growing with the "
                 "distance itself, m per square root of a metre (a wheel's scale error)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cli.add_option("--wheel-noise-along", options.wheels.noise.along_per_m,
                 "the wheels' odometry as the filter weighs it: sigma along, m per m")
      ->check(CLI::Range(1e-5, 1.0))
      ->capture_default_str();
  cli.add_option("--wheel-noise-across", options.wheels.noise.across_per_m,
                 "the wheels' odometry: sigma across, m per m")
      ->check(CLI::Range(1e-5, 1.0))
      ->capture_default_str();
  cli.add_option("--wheel-noise-yaw", options.wheels.noise.yaw_per_m,
                 "the wheels' odometry: sigma of heading, rad per m")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  double sim_encoder_scale = 0.0;
  cli.add_option("--sim-encoder-scale-error", sim_encoder_scale,
                 "with --sim: the travel encoder reads this much more per metre than the robot "
                 "travels (0.01: 1 %, 0.6 m over 60 m), its own error, not the filter's model")
      ->check(CLI::Range(-0.1, 0.1))
      ->capture_default_str();
  std::uint64_t sim_encoder_seed = 17;
  cli.add_option("--sim-encoder-seed", sim_encoder_seed,
                 "with --sim: the seed of the travel encoder's random slip")
      ->capture_default_str();
  double position_disagreement_m = robot_options.controller.positioning.disagreement_m;
  cli.add_option("--position-disagreement-m", position_disagreement_m,
                 "the travel encoder and the fused pose may differ by this much (plus 3 % of "
                 "the travel) over each 2 m before the robot stops and says which it distrusts")
      ->check(CLI::Range(0.005, 1.0))
      ->capture_default_str();
  double sim_tilt_deg = 0.0;
  cli.add_option("--sim-tilt-deg", sim_tilt_deg,
                 "with --sim: the floor under the fence rolls the base by up to this much (pitch "
                 "half as much) over 12 m; the inclinometer reads it, the ceiling camera looks "
                 "through it")
      ->check(CLI::Range(0.0, 4.5))
      ->capture_default_str();
  std::vector<std::string> faults;
  cli.add_option(
      "--fault", faults,
      "inject a fault KIND@CUT:PHASE (repeatable), e.g. flame-loss@2:Preheating4Cutting");
  bool dry_run = false;
  cli.add_flag("--dry-run", dry_run,
               "stop when the procedure finishes or stops, and print the run's JSON summary on "
               "standard output");
  double max_plant_s = 4.0 * 3600.0;
  cli.add_option("--max-plant-s", max_plant_s, "with --dry-run: give up after this much plant time")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--time-scale", options.time_scale, "plant seconds per real second")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cli.add_option("--duration", duration_s,
                 "stop after this many real seconds (0: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  std::string true_camera_file;
  cli.add_option("--sim-lens", true_camera_file,
                 "camera file of the simulated lens (default: the same as --camera)");
  cli.add_option("--camera", camera_file,
                 "upward IR camera file (OpenCV YAML); re-read when it changes or on SIGHUP")
      ->capture_default_str();
  cli.add_option("--ceiling", ceiling,
                 "what the simulated upward camera sees: 'ir' (ir3x3 landmarks, IR camera) or "
                 "'circle' (circle4x4 markers on a white ceiling)")
      ->check(CLI::IsMember({"ir", "circle"}))
      ->capture_default_str();
  std::string ceiling_camera;
  cli.add_option("--ceiling-camera", ceiling_camera,
                 "the upward ceiling camera: sim (the simulator's renderer; the default with "
                 "--sim), aravis-fake (Aravis's in-process fake camera serving the simulator's "
                 "frames, with --sim); with --hardware: aravis:DEVICE_ID (a GenICam camera "
                 "through Aravis), v4l2:/dev/videoN, video:FILE, folder:DIR (its images in name "
                 "order), mcap:FILE (the full-resolution frames of a --record-frames recording, "
                 "at their recorded times), or none (the default)");
  double ceiling_fps = 10.0;
  cli.add_option("--ceiling-fps", ceiling_fps,
                 "frame rate of a free-running ceiling camera (aravis, aravis-fake, folder, video; "
                 "a V4L2 device is asked for it)")
      ->check(CLI::Range(1.0, 120.0))
      ->capture_default_str();
  cli.add_option("--landmarks", landmark_file,
                 "ceiling landmark map (YAML); default resources/maps/plant_landmarks.yaml, or "
                 "plant_circle_markers.yaml with --ceiling circle");
  cli.add_option("--camera-z", options.camera_z_m,
                 "camera optical centre above the robot origin, metres")
      ->check(CLI::Range(0.0, 5.0))
      ->capture_default_str();
  cli.add_option("--camera-every", options.camera_every_loops,
                 "render and localize a camera frame every N ticks (0: no camera)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cli.add_option("--forward-camera-every", options.forward_camera_every_loops,
                 "render the forward RGB-D camera and run visual odometry every N ticks (0: the "
                 "wheels alone)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  std::string forward_camera;
  cli.add_option("--forward-camera", forward_camera,
                 "the forward RGB-D camera: sim (the simulator's renderer; the default with "
                 "--sim), tum:DIR (a TUM RGB-D sequence played as the camera at its recorded "
                 "rate, from the start again at its end; its lens from --forward-camera-file), "
                 "freenect:N (Kinect N through libfreenect, its depth registered to its colour "
                 "camera by --forward-camera-depth-file and --forward-camera-baseline; with "
                 "--hardware), or none (the wheels alone; the default with --hardware)");
  std::string forward_depth_file;
  cli.add_option("--forward-camera-depth-file", forward_depth_file,
                 "freenect: the Kinect's depth (IR) camera lens (OpenCV YAML); default: the "
                 "colour camera's");
  std::string forward_baseline_text = "-0.025,0,0";
  cli.add_option("--forward-camera-baseline", forward_baseline_text,
                 "freenect: X,Y,Z of the depth camera seen from the colour camera, metres")
      ->capture_default_str();
  std::string forward_camera_file;
  cli.add_option("--forward-camera-file", forward_camera_file,
                 "the forward camera's lens (OpenCV YAML); default for tum:DIR "
                 "resources/cameras/tum_freiburg1.yml (the TUM sequences' Kinect)");
  std::string forward_mount_text = "0.75,0,0.65,10";
  cli.add_option("--forward-camera-mount", forward_mount_text,
                 "X,Y,Z,TILT_DEG: where the forward camera sits on the robot (metres from the "
                 "robot origin, forward, left, up) and how far it looks down (degrees)")
      ->capture_default_str();
  std::string record_frames_dir;
  cli.add_option("--record-frames", record_frames_dir,
                 "a folder to record full-resolution camera frames in, on the robot's own disk "
                 "(one MCAP file per run, frames-<UTC time>.mcap; the link carries only the "
                 "station's downscaled view), for apscr localize / apscr odometry "
                 "RECORDING.mcap or --ceiling-camera mcap:FILE; none by default");
  double record_ceiling_every_s = 1.0;
  cli.add_option("--record-ceiling-every", record_ceiling_every_s,
                 "with --record-frames: seconds between recorded ceiling frames (0: only the "
                 "frames before, of and after each rejected fix, which are always recorded)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  double record_forward_every_s = 0.0;
  cli.add_option("--record-forward-every", record_forward_every_s,
                 "with --record-frames: seconds between recorded forward RGB-D frames (0: none; "
                 "0.1 at the camera's 10 Hz: every one, for apscr odometry)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  double record_frames_keep_gb = 20.0;
  cli.add_option("--record-frames-keep-gb", record_frames_keep_gb,
                 "with --record-frames: the folder's frames-*.mcap files kept over the runs; "
                 "the oldest go first, at the start of each run")
      ->check(CLI::Range(0.01, 100000.0))
      ->capture_default_str();
  int record_frames_max_mb = 4000;
  cli.add_option("--record-frames-max-mb", record_frames_max_mb,
                 "with --record-frames: the file's size at which recording stops (the robot "
                 "says so)")
      ->check(CLI::Range(10, 1000000))
      ->capture_default_str();
  std::string config_file;
  cli.add_option("--config", config_file,
                 "the robot's configuration (YAML, resources/robot/): every option below as a "
                 "key; options on the command line override it");
  std::string log_level = "info";
  cli.add_option("--log-level", log_level,
                 "the least a message must matter to be logged: debug, info, warning or error "
                 "(to the journal under systemd, else standard error)")
      ->check(CLI::IsMember({"debug", "info", "warning", "error"}))
      ->capture_default_str();
  bool print_config = false;
  cli.add_flag("--print-config", print_config,
               "print the effective configuration (the file with the command line applied, "
               "each value with its source) and exit");
  // The configuration file's settings go in front of the command line, which overrides them.
  const std::vector<std::string> args(argv, argv + argc);
  std::vector<apscr::app::ConfigSetting> settings;
  if (const std::string file = apscr::app::configFileArgument(args); !file.empty()) {
    try {
      settings = apscr::app::readRobotConfig(file);
    } catch (const apscr::app::RobotConfigError& e) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s", e.what());
      return 2;
    }
  }
  {
    std::vector<std::string> merged = apscr::app::mergeConfig(settings, args);
    std::vector<char*> merged_argv;
    for (std::string& a : merged) merged_argv.push_back(a.data());
    try {
      cli.parse(static_cast<int>(merged_argv.size()), merged_argv.data());
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == 0 || settings.empty()) return cli.exit(e);  // help, version
      const std::string explained = apscr::app::explainParseError(e.what(), settings, args);
      apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s", explained.c_str());
      return explained != e.what() ? 2 : e.get_exit_code();  // 2: the file is wrong
    }
  }
  apscr::onboard::setLogLevel(
      apscr::onboard::parseLogLevel(log_level).value_or(apscr::onboard::LogLevel::Info));
  if (print_config) {
    std::cout << apscr::app::printRobotConfig(cli, settings, args) << std::flush;
    return 0;
  }

  if (!sim && hardware_spec.empty()) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                         "say what to drive: --hardware modbus-tcp:HOST:PORT or "
                         "modbus-rtu:DEVICE (the robot's I/O board), or --sim (the built-in plant "
                         "simulator)");
    return 2;
  }
  if (ceiling_camera.empty()) ceiling_camera = sim ? "sim" : "none";
  const auto source_is = [&](const char* prefix) { return ceiling_camera.rfind(prefix, 0) == 0; };
  // A camera of the robot itself (not the simulator's): with --hardware only.
  const bool real_camera = source_is("aravis:") || source_is("v4l2:") || source_is("video:") ||
                           source_is("folder:") || source_is("mcap:");
  if (ceiling_camera != "sim" && ceiling_camera != "aravis-fake" && ceiling_camera != "none" &&
      !real_camera) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                         "--ceiling-camera %s: unknown; one of sim, aravis-fake, "
                         "aravis:DEVICE_ID, v4l2:/dev/videoN, video:FILE, folder:DIR, mcap:FILE, "
                         "none",
                         ceiling_camera.c_str());
    return 2;
  }
  if (!sim && (ceiling_camera == "sim" || ceiling_camera == "aravis-fake")) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                         "--ceiling-camera %s needs --sim: it shows the simulated plant's ceiling",
                         ceiling_camera.c_str());
    return 2;
  }
  if (sim && (real_camera || ceiling_camera == "none")) {
    if (real_camera) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                           "--ceiling-camera %s with --sim: a real camera sees the real ceiling, "
                           "not the simulated plant's (use aravis-fake)",
                           ceiling_camera.c_str());
      return 2;
    }
    options.camera_every_loops = 0;
  }
  if (!sim && !faults.empty()) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                         "--fault needs --sim (the built-in plant); through the I/O "
                         "board's simulator, inject faults on apscr-io-sim's standard input");
    return 2;
  }
  if (!sim && dry_run && !board_is_simulated) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                         "--dry-run with --hardware needs --board-is-simulated: a "
                         "rehearsal never drives a real robot");
    return 2;
  }
  if (forward_camera.empty()) forward_camera = sim ? "sim" : "none";
  const bool tum_camera = forward_camera.rfind("tum:", 0) == 0;
  const bool kinect = forward_camera.rfind("freenect:", 0) == 0;
  if (forward_camera != "sim" && forward_camera != "none" && !tum_camera && !kinect) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                         "--forward-camera %s: unknown; one of sim, tum:DIR, freenect:N, none",
                         forward_camera.c_str());
    return 2;
  }
  int kinect_index = 0;
  std::vector<double> forward_baseline;
  if (kinect) {
    const std::string n = forward_camera.substr(9);
    if (n.empty() || n.size() > 2 ||
        !std::all_of(n.begin(), n.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                           "--forward-camera %s: N is the Kinect's index, 0 to 99",
                           forward_camera.c_str());
      return 2;
    }
    kinect_index = std::stoi(n);
    if (sim) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                           "--forward-camera %s with --sim: a real camera sees the real hall, "
                           "not the simulated plant's",
                           forward_camera.c_str());
      return 2;
    }
    forward_baseline = parseNumbers(forward_baseline_text, 3).value_or(std::vector<double>{});
    if (forward_baseline.size() != 3 ||
        !std::all_of(forward_baseline.begin(), forward_baseline.end(),
                     [](double v) { return std::abs(v) < 1.0; })) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                           "--forward-camera-baseline: three numbers within 1 m");
      return 2;
    }
  }
  if (!sim && forward_camera == "sim") {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                         "--forward-camera sim needs --sim: it shows the simulated plant");
    return 2;
  }
  // A recorded camera (a video, a folder of images, a recording, a TUM sequence) shows another
  // time and place: on a real board it would position a real torch by it.
  const bool recorded_camera =
      source_is("video:") || source_is("folder:") || source_is("mcap:") || tum_camera;
  if (!sim && recorded_camera && !board_is_simulated) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                         "a recorded camera (--ceiling-camera %s, --forward-camera %s) with "
                         "--hardware needs --board-is-simulated: it shows another time and "
                         "place, and would position a real robot by it",
                         ceiling_camera.c_str(), forward_camera.c_str());
    return 2;
  }
  // Numbers that are not numbers (CLI11's ranges let NaN through) are refused by name.
  for (const auto& [name, value] : std::vector<std::pair<const char*, double>>{
           {"--time-scale", options.time_scale},
           {"--record-ceiling-every", record_ceiling_every_s},
           {"--record-forward-every", record_forward_every_s},
           {"--record-frames-keep-gb", record_frames_keep_gb},
           {"--ceiling-fps", ceiling_fps},
           {"--camera-z", options.camera_z_m}}) {
    if (!std::isfinite(value)) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s %g: not a number", name, value);
      return 2;
    }
  }
  const std::vector<double> forward_mount =
      parseNumbers(forward_mount_text, 4).value_or(std::vector<double>{});
  if (forward_mount.size() != 4 || std::abs(forward_mount[0]) > 10.0 ||
      std::abs(forward_mount[1]) > 10.0 || std::abs(forward_mount[2]) > 10.0 ||
      std::abs(forward_mount[3]) > 90.0) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                         "--forward-camera-mount: X,Y,Z within 10 m of the robot origin and a "
                         "tilt of at most 90 degrees, four numbers");
    return 2;
  }
  // The recording's folder is checked before anything is opened or announced.
  if (!record_frames_dir.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(record_frames_dir, ec) ||
        ::access(record_frames_dir.c_str(), W_OK) != 0) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                           "--record-frames %s: no such folder, or not writable",
                           record_frames_dir.c_str());
      return 2;
    }
  }
  if (link_config.identity.empty()) link_config.identity = apscr::link::defaultIdentity("robot");

  robot_options.controller.procedure.travel_speed_mps = speed_mps;
  robot_options.plant.tilt_amplitude_rad = sim_tilt_deg * std::numbers::pi / 180.0;
  robot_options.plant.travel_encoder.scale_error = sim_encoder_scale;
  robot_options.plant.travel_encoder.seed = sim_encoder_seed;
  robot_options.controller.positioning.disagreement_m = position_disagreement_m;
  robot_options.controller.supervisor.max_sensor_age = std::chrono::milliseconds(max_sensor_age_ms);
  robot_options.controller.supervisor.max_future_stamp =
      std::chrono::milliseconds(max_future_stamp_ms);
  robot_options.controller.supervisor.purge_interval =
      std::chrono::duration_cast<apscr::core::Duration>(std::chrono::duration<double>(purge_s));
  options.station_timeout = std::chrono::milliseconds(station_timeout_ms);
  std::optional<apscr::behaviors::CuttingTables> tables;
  try {
    tables = apscr::behaviors::CuttingTables::read(insertion_table, speed_table);
  } catch (const apscr::behaviors::TableFileError& e) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s", e.what());
    return 2;
  }
  {
    const auto& layout = robot_options.plant.layout;
    const auto parsed = apscr::behaviors::parseStripSpec(strip, layout.strip.min_x_m);
    if (!parsed) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s",
                           parsed.status().message().c_str());
      return 2;
    }
    apscr::sim::placeStrip(robot_options.plant, *parsed);
    robot_options.controller.strip = *parsed;
  }
  for (const std::string& text : faults) {
    auto spec = apscr::sim::parseFaultSpec(text);
    if (!spec) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s", spec.status().message().c_str());
      return 2;
    }
    robot_options.faults.push_back(*spec);
  }
  try {
    const apscr::link::ResolvedDdsConfig dds = apscr::link::resolveDdsConfig(link_config);
    // Who may command comes from the link's authentication: without it the robot runs only
    // when told so, or as the simulator on the loopback configuration.
    if (!link_config.security.enabled() && !insecure && !(sim && dds.source == "default")) {
      apscr::onboard::logf(
          apscr::onboard::LogLevel::Error,
          "refusing to run on an unauthenticated link (%s, %s): anyone "
          "who reaches it could command the robot. Pass --security DIR "
          "--security-identity NAME (scripts/make_pki.sh makes them), or --insecure "
          "to accept that",
          dds.value.c_str(), dds.source.c_str());
      return 2;
    }
    options.camera = apscr::localization::readCameraFile(camera_file);
    const apscr::localization::CameraModel true_camera =
        true_camera_file.empty() ? options.camera
                                 : apscr::localization::readCameraFile(true_camera_file);
    options.circle_markers = ceiling == "circle";
    if (landmark_file.empty()) {
      landmark_file =
          apscr::core::findResource(options.circle_markers ? "maps/plant_circle_markers.yaml"
                                                           : "maps/plant_landmarks.yaml")
              .string();
    }
    options.landmarks = apscr::localization::readLandmarkMap(landmark_file);

    // What the loop drives: the I/O board over Modbus, or the built-in simulator.
    apscr::core::ManualClock plant_clock;
    std::unique_ptr<apscr::hardware::ModbusHardware> board;
    std::unique_ptr<apscr::sim::SimulatedRobot> simulated;
    std::unique_ptr<apscr::onboard::RobotSystem> robot;
    // The robot's cameras: with --sim the simulator's, rendered where the plant has the robot.
    std::unique_ptr<apscr::sim::SimulatedCeilingCamera> sim_ceiling;
    std::unique_ptr<apscr::sim::SimulatedRgbdCamera> sim_forward;
    std::unique_ptr<apscr::sim::RenderedCeilingFeed> fake_feed;  // before the camera it feeds
    std::unique_ptr<apscr::cameras::AravisCamera> aravis;
    std::unique_ptr<apscr::localization::CeilingCameraSource> real_ceiling;  // --hardware
    std::unique_ptr<apscr::localization::RgbdCameraSource> real_forward;     // tum: or freenect:
    if (tum_camera || kinect) {
      // The forward camera's lens (a TUM sequence's and a Kinect's default: the TUM Kinect's)
      // and where it sits on the robot.
      const apscr::localization::CameraModel lens = apscr::localization::readCameraFile(
          forward_camera_file.empty()
              ? apscr::core::findResource("cameras/tum_freiburg1.yml").string()
              : forward_camera_file);
      const Eigen::Isometry3d mount = apscr::localization::forwardCameraMount(
          Eigen::Vector3d(forward_mount[0], forward_mount[1], forward_mount[2]),
          forward_mount[3] * std::numbers::pi / 180.0);
      apscr::core::Status opened_forward;
      if (tum_camera) {
        apscr::cameras::PlaybackOptions playback;
        playback.time_scale = options.time_scale;
        playback.loop = true;
        auto opened =
            apscr::cameras::TumRgbdCamera::open(forward_camera.substr(4), lens, mount, playback);
        if (opened) real_forward = std::move(*opened);
        opened_forward = opened.status();
      } else {
        apscr::cameras::FreenectOptions fo;
        fo.device_index = kinect_index;
        fo.color_lens = lens;
        if (!forward_depth_file.empty()) {
          fo.depth_lens = apscr::localization::readCameraFile(forward_depth_file);
        }
        fo.depth_in_color_m = {forward_baseline[0], forward_baseline[1], forward_baseline[2]};
        fo.robot_from_camera = mount;
        fo.time_scale = options.time_scale;
        auto opened = apscr::cameras::FreenectRgbdCamera::open(fo);
        if (opened) real_forward = std::move(*opened);
        opened_forward = opened.status();
      }
      if (!opened_forward.ok()) {
        apscr::onboard::logf(apscr::onboard::LogLevel::Error, "--forward-camera %s: %s",
                             forward_camera.c_str(), opened_forward.message().c_str());
        return 2;
      }
      apscr::onboard::logf(apscr::onboard::LogLevel::Info, "forward camera: %s",
                           real_forward->describe().c_str());
    }
    // The move policy, said at every start: a configuration without the key moves on by itself.
    apscr::onboard::logf(apscr::onboard::LogLevel::Info, "move to the next cut: %s",
                         robot_options.controller.procedure.confirm_each_move
                             ? "released by the operator (procedure.confirm_each_move)"
                             : "autonomous, as the source's (procedure.confirm_each_move off)");
    apscr::onboard::OnboardCameras cameras;
    if (sim) {
      simulated =
          std::make_unique<apscr::sim::SimulatedRobot>(robot_options, *tables, plant_clock.now());
      robot = std::make_unique<apscr::app::SimulatorRobot>(*simulated);
      const apscr::sim::CuttingPlant& plant = simulated->plant();
      const auto true_pose = [&plant] { return plant.truePose(); };
      const auto true_attitude = [&plant, &plant_clock] {
        const auto [roll, pitch] = plant.trueRollPitch(plant_clock.now());
        return apscr::localization::Attitude{roll, pitch};
      };
      apscr::sim::SimulatedCeilingCameraOptions ceiling_options;
      ceiling_options.lens = true_camera;
      ceiling_options.ceiling = options.landmarks;
      ceiling_options.circle_markers = options.circle_markers;
      ceiling_options.camera_z_m = options.camera_z_m;
      ceiling_options.attitude = true_attitude;
      if (ceiling_camera == "aravis-fake") {
        // Through Aravis's real stream and buffers: its fake camera draws the rendered ceiling.
        fake_feed = std::make_unique<apscr::sim::RenderedCeilingFeed>(true_pose, ceiling_options);
        apscr::cameras::AravisCameraOptions ao;
        ao.width = true_camera.width_px;
        ao.height = true_camera.height_px;
        ao.frame_rate_hz = ceiling_fps;
        ao.time_scale = options.time_scale;
        auto opened = apscr::cameras::AravisCamera::openFake(ao, *fake_feed);
        if (!opened) {
          apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s",
                               opened.status().message().c_str());
          return 1;
        }
        aravis = std::move(*opened);
        apscr::onboard::logf(apscr::onboard::LogLevel::Info, "ceiling camera: %s",
                             aravis->describe().c_str());
      } else {
        sim_ceiling =
            std::make_unique<apscr::sim::SimulatedCeilingCamera>(true_pose, ceiling_options);
      }
      if (forward_camera == "sim") {
        sim_forward = std::make_unique<apscr::sim::SimulatedRgbdCamera>(true_pose,
                                                                        robot_options.plant.layout);
      }
      cameras = {sim_ceiling
                     ? static_cast<apscr::localization::CeilingCameraSource*>(sim_ceiling.get())
                     : aravis.get(),
                 real_forward ? real_forward.get() : sim_forward.get()};
    } else {
      const auto endpoint = apscr::hardware::parseModbusEndpoint(hardware_spec);
      if (!endpoint) {
        apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s",
                             endpoint.status().message().c_str());
        return 2;
      }
      // The camera before the board: a camera that cannot be opened is a configuration
      // error, refused before anything is driven.
      if (real_camera) {
        const std::string what = ceiling_camera.substr(ceiling_camera.find(':') + 1);
        apscr::cameras::PlaybackOptions playback;
        playback.frame_rate_hz = ceiling_fps;
        playback.time_scale = options.time_scale;
        apscr::core::Status opened_camera;
        if (source_is("aravis:")) {
          apscr::cameras::AravisCameraOptions ao;
          ao.device_id = what;
          ao.width = options.camera.width_px;
          ao.height = options.camera.height_px;
          ao.frame_rate_hz = ceiling_fps;
          ao.time_scale = options.time_scale;
          auto camera = apscr::cameras::AravisCamera::open(ao);
          if (camera) real_ceiling = std::move(*camera);
          opened_camera = camera.status();
        } else if (source_is("mcap:")) {
          auto camera = apscr::cameras::McapCamera::open(what, playback);
          if (camera) real_ceiling = std::move(*camera);
          opened_camera = camera.status();
        } else if (source_is("folder:")) {
          auto camera = apscr::cameras::FolderCamera::open(what, playback);
          if (camera) real_ceiling = std::move(*camera);
          opened_camera = camera.status();
        } else {
          auto camera = source_is("video:")
                            ? apscr::cameras::VideoCaptureCamera::openFile(what, playback)
                            : apscr::cameras::VideoCaptureCamera::openDevice(what, playback);
          if (camera) real_ceiling = std::move(*camera);
          opened_camera = camera.status();
        }
        if (!opened_camera.ok()) {
          apscr::onboard::logf(apscr::onboard::LogLevel::Error, "--ceiling-camera %s: %s",
                               ceiling_camera.c_str(), opened_camera.message().c_str());
          return 2;
        }
        apscr::onboard::logf(apscr::onboard::LogLevel::Info, "ceiling camera: %s",
                             real_ceiling->describe().c_str());
        cameras.ceiling = real_ceiling.get();
      }
      cameras.forward = real_forward.get();
      apscr::hardware::RegisterMap map = apscr::hardware::readRegisterMap(register_map_file);
      const auto watchdog_ms = static_cast<int>(
          std::chrono::duration_cast<std::chrono::milliseconds>(map.watchdog_timeout).count());
      // The board must hear a toggle at least twice per watchdog time.
      if (2 * control_tick_ms > watchdog_ms) {
        apscr::onboard::logf(
            apscr::onboard::LogLevel::Error,
            "refusing to start: a %d ms tick toggles the watchdog less "
            "than twice in the board's %d ms (%s); use --control-tick-ms %d or less",
            control_tick_ms, watchdog_ms, register_map_file.c_str(), watchdog_ms / 2);
        return 2;
      }
      // A stall the board's watchdog may have caught must latch on the robot too: the bound
      // lies below the watchdog time, so the robot never goes on after a trip it did not see.
      if (max_stall_ms < 0) max_stall_ms = watchdog_ms - 2 * control_tick_ms;
      if (max_stall_ms < control_tick_ms || max_stall_ms > watchdog_ms - control_tick_ms) {
        apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                             "--max-stall-ms %d: must be %d to %d ms (one tick to the "
                             "board's %d ms watchdog less one tick)",
                             max_stall_ms, control_tick_ms, watchdog_ms - control_tick_ms,
                             watchdog_ms);
        return 2;
      }
      if (options.time_scale != 1.0 && !board_is_simulated) {
        apscr::onboard::logf(
            apscr::onboard::LogLevel::Error,
            "--time-scale %g with --hardware: only against a simulated "
            "board in lockstep (--board-is-simulated); on a real board the ignition "
            "window, the valve travel and the teleoperation timeout would stretch with "
            "the clock",
            options.time_scale);
        return 2;
      }
      options.control_tick = std::chrono::milliseconds(control_tick_ms);
      options.loop_period = std::chrono::milliseconds(control_tick_ms);
      options.max_catch_up = std::max(options.max_catch_up, 2 * options.loop_period);
      // Faster than real time the board is apscr-io-sim in lockstep: a stall there is the
      // rehearsal's, not the robot's.
      if (options.time_scale == 1.0) {
        options.follow_real_time = true;
        options.max_stall = std::chrono::milliseconds(max_stall_ms);
      }
      // The link's rates stay as with the simulator's 20 ms loop.
      const int per20 = std::max(1, 20 / control_tick_ms);
      options.heartbeat_every_loops *= per20;
      options.state_every_loops *= per20;
      options.sensor_health_every_loops *= per20;
      if (!real_camera) options.camera_every_loops = 0;              // no ceiling camera configured
      if (!cameras.forward) options.forward_camera_every_loops = 0;  // no forward camera
      if (endpoint->kind == apscr::hardware::ModbusEndpoint::Kind::Rtu) {
        const apscr::hardware::BusBudget budget =
            apscr::hardware::rtuTickBudget(map, endpoint->line, endpoint->turnaround);
        const double allowed_s = 0.8 * control_tick_ms * 1e-3;
        apscr::onboard::logf(
            apscr::onboard::LogLevel::Info,
            "one tick needs %.2f ms on the line (%d transactions, %d "
            "bytes at %d baud, %.2f ms with the board's turnaround) of the %d ms tick",
            budget.bus_s * 1e3, budget.transactions, budget.bytes, endpoint->line.baud,
            budget.total_s * 1e3, control_tick_ms);
        if (budget.total_s > allowed_s) {
          apscr::onboard::logf(
              apscr::onboard::LogLevel::Error,
              "refusing to start: the register map %s needs %.2f ms of "
              "bus time per tick at %d baud, more than %.2f ms (80 %% of the %d ms "
              "tick); use a faster line or a longer --control-tick-ms",
              register_map_file.c_str(), budget.total_s * 1e3, endpoint->line.baud, allowed_s * 1e3,
              control_tick_ms);
          return 2;
        }
      }
      auto opened = apscr::hardware::ModbusHardware::open(
          *endpoint, std::move(map), [](const std::string& line) {
            apscr::onboard::logf(apscr::onboard::LogLevel::Warning, "%s", line.c_str());
          });
      if (!opened) {
        apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s",
                             opened.status().message().c_str());
        return 1;
      }
      board = std::move(*opened);
      robot = std::make_unique<apscr::onboard::HardwareRobot>(robot_options.controller, *tables,
                                                              *board);
    }
    // Whatever ends this process from here on, the outputs go safe on the way out.
    // Written at once when the loop ends or throws (before the link is torn down, which may
    // take longer than the board's watchdog), and by the destructor on any other way out.
    struct SafeOnExit {
      apscr::onboard::RobotSystem& robot;
      apscr::core::ManualClock& clock;
      bool written = false;
      void write() {
        if (written) return;
        written = true;
        if (const apscr::core::Status s = robot.writeSafe(clock.now()); !s.ok()) {
          apscr::onboard::logf(apscr::onboard::LogLevel::Error,
                               "the safe state was not written on exit: %s", s.message().c_str());
        }
      }
      ~SafeOnExit() { write(); }
    } safe_on_exit{*robot, plant_clock};

    apscr::link::RobotLink link(link_config);
    link.setSimulated(sim || board_is_simulated);
    {
      // What the robot works with, for every station (durable: late joiners get it too).
      const auto text = [](const std::string& path) {
        std::ifstream in(path);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
      };
      apscr::core::StaticConfig config;
      config.robot = link.identity();
      config.layout = robot_options.plant.layout;
      config.landmark_map_file = landmark_file;
      config.landmark_map_yaml = text(landmark_file);
      config.camera_file = camera_file;
      config.camera_yaml = text(camera_file);
      config.sim_faults = robot->simFaults();
      if (const apscr::core::Status s = link.publishStaticConfig(config); !s.ok()) {
        apscr::onboard::logf(apscr::onboard::LogLevel::Warning,
                             "the stations get no static configuration: %s", s.message().c_str());
      }
    }
    const apscr::core::SystemClock wall_clock;
    // Parked at the start of the fence, known to a few centimetres until the first fix.
    options.localization.start.pose = {robot_options.plant.start_x_m,
                                       robot_options.plant.layout.robot_lane_y_m, 0.0};
    options.localization.start.covariance = Eigen::Vector3d(4e-4, 2.5e-3, 1e-4).asDiagonal();
    // The robot's own recording of full-resolution frames.
    std::unique_ptr<apscr::link::FrameRecorder> frames;
    if (!record_frames_dir.empty()) {
      const std::time_t now = std::time(nullptr);
      char stamp[32];
      std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
      apscr::link::FrameRecorderOptions fo;
      fo.path = (std::filesystem::path(record_frames_dir) /
                 ("frames-" + std::string(stamp) + "-" + std::to_string(::getpid()) + ".mcap"))
                    .string();
      fo.max_bytes = static_cast<std::uint64_t>(record_frames_max_mb) * 1000000u;
      fo.metadata.push_back({"robot",
                             {{"identity", link.identity()},
                              {"software", std::string("apscr-onboard ") + apscr::core::kVersion},
                              {"camera_file", camera_file},
                              {"camera_z_m", std::to_string(options.camera_z_m)},
                              {"ceiling_camera", ceiling_camera}}});
      if (cameras.forward != nullptr) {
        // The forward camera's lens, so that `apscr odometry --recording` needs no camera file.
        const apscr::localization::CameraModel& c = cameras.forward->camera();
        const auto num = [](double v) {
          char b[32];
          std::snprintf(b, sizeof b, "%.17g", v);
          return std::string(b);
        };
        fo.metadata.push_back({"forward_camera",
                               {{"width", std::to_string(c.width_px)},
                                {"height", std::to_string(c.height_px)},
                                {"fx", num(c.fx)},
                                {"fy", num(c.fy)},
                                {"cx", num(c.cx)},
                                {"cy", num(c.cy)},
                                {"k1", num(c.distortion[0])},
                                {"k2", num(c.distortion[1])},
                                {"p1", num(c.distortion[2])},
                                {"p2", num(c.distortion[3])},
                                {"k3", num(c.distortion[4])}}});
      }
      // The runs before within their share of the robot's disk, this one's file counted in.
      apscr::recording::RetentionPolicy retention;
      retention.prefixes = {"frames-"};
      retention.max_bytes = static_cast<std::uint64_t>(record_frames_keep_gb * 1e9);
      retention.max_bytes -= std::min(retention.max_bytes, fo.max_bytes);
      if (const auto pruned = apscr::recording::pruneRecordings(
              record_frames_dir, retention, std::filesystem::file_time_type::clock::now());
          !pruned) {
        apscr::onboard::logf(apscr::onboard::LogLevel::Warning, "--record-frames: %s",
                             pruned.status().message().c_str());
      } else if (!pruned->removed.empty()) {
        apscr::onboard::logf(apscr::onboard::LogLevel::Info,
                             "removed %zu older frame recordings (%.1f MB) to stay within "
                             "--record-frames-keep-gb %g",
                             pruned->removed.size(),
                             static_cast<double>(pruned->removed_bytes) / 1e6,
                             record_frames_keep_gb);
      }
      auto made = apscr::link::FrameRecorder::create(fo);
      if (!made) {
        apscr::onboard::logf(apscr::onboard::LogLevel::Error, "--record-frames: %s",
                             made.status().message().c_str());
        return 2;
      }
      frames = std::move(*made);
      cameras.frames = frames.get();
      options.record_ceiling_every =
          std::chrono::milliseconds(static_cast<std::int64_t>(record_ceiling_every_s * 1000.0));
      options.record_forward_every =
          std::chrono::milliseconds(static_cast<std::int64_t>(record_forward_every_s * 1000.0));
      apscr::onboard::logf(apscr::onboard::LogLevel::Info,
                           "recording full-resolution frames into %s (ceiling every %g s and "
                           "around rejected fixes, forward %s)",
                           fo.path.c_str(), record_ceiling_every_s,
                           record_forward_every_s > 0.0
                               ? ("every " + std::to_string(record_forward_every_s) + " s").c_str()
                               : "none");
    }
    apscr::onboard::OnboardLoop loop(options, *robot, link, plant_clock, wall_clock, cameras);
    std::signal(SIGHUP, onHangup);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    apscr::onboard::logf(
        apscr::onboard::LogLevel::Info,
        "version %s: %s; DDS domain %d, partition '%s', config %s (%s)%s; "
        "control tick %lld ms of plant time, time scale %.1f",
        apscr::core::kVersion, board ? board->endpoint().describe().c_str() : "simulated plant",
        link_config.domain_id, link_config.partition.c_str(), dds.value.c_str(), dds.source.c_str(),
        link_config.security.enabled()
            ? (", DDS Security as " + link_config.security.identity_certificate.filename().string())
                  .c_str()
            : ", no DDS Security",
        static_cast<long long>(
            std::chrono::duration_cast<std::chrono::milliseconds>(options.control_tick).count()),
        options.time_scale);

    // Under systemd (Type=notify): ready now, and the service watchdog petted by every tick.
    apscr::app::ServiceNotifier service;
    service.ready(std::string("controlling ") +
                  (board ? board->endpoint().describe() : std::string("the simulated plant")) +
                  ", partition " + link_config.partition);
    if (service.watchdogInterval().count() > 0) {
      apscr::onboard::logf(apscr::onboard::LogLevel::Info,
                           "petting systemd's watchdog (%lld ms) from the loop",
                           static_cast<long long>(service.watchdogInterval().count() / 1000));
    }

    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    std::vector<double> work_ms;  // how long each tick's work took, for the exit summary
    std::uint64_t overruns = 0;
    auto camera_stamp = modified(camera_file);
    auto next_camera_check = start;
    try {
      while (!g_stop.load()) {
        const auto t0 = std::chrono::steady_clock::now();
        // A new camera file (a calibration saved, an alignment stored) is taken without a
        // restart; one that does not read is reported and the old one kept.
        const bool forced = g_reload.exchange(false);
        if (forced || t0 >= next_camera_check) {
          next_camera_check = t0 + std::chrono::seconds(1);
          const auto stamp = modified(camera_file);
          if (stamp && (forced || stamp != camera_stamp)) {
            camera_stamp = stamp;
            try {
              loop.setCamera(apscr::localization::readCameraFile(camera_file));
              apscr::onboard::logf(apscr::onboard::LogLevel::Info, "camera file %s reloaded",
                                   camera_file.c_str());
            } catch (const apscr::localization::CameraFileError& e) {
              apscr::onboard::logf(apscr::onboard::LogLevel::Warning,
                                   "%s; keeping the camera in use", e.what());
            }
          }
        }
        loop.iterate();
        const auto t1 = std::chrono::steady_clock::now();
        service.loopAlive(t1);
        if (work_ms.size() < 1'000'000)
          work_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        next += options.loop_period;
        if (t1 > next) ++overruns;
        // Following real time the clock has skipped a long gap already: the slots missed in it
        // are skipped too, not run back to back with nothing to do.
        if (options.follow_real_time && t1 > next + options.loop_period) next = t1;
        if (duration_s > 0.0 && std::chrono::duration<double>(next - start).count() >= duration_s)
          break;
        if (dry_run &&
            (loop.robot().settled() ||
             apscr::core::toSeconds(plant_clock.now() - loop.startTime()) > max_plant_s)) {
          break;
        }
        // Until the next iteration, commands are answered as they arrive.
        for (auto now = std::chrono::steady_clock::now(); now < next;
             now = std::chrono::steady_clock::now()) {
          if (link.waitForCommands(next - now)) loop.answerCommandsNow();
        }
      }
    } catch (...) {
      safe_on_exit.write();
      service.stopping();
      throw;
    }
    safe_on_exit.write();
    service.stopping();
    std::sort(work_ms.begin(), work_ms.end());
    const double median = work_ms.empty() ? 0.0 : work_ms[work_ms.size() / 2];
    const double worst = work_ms.empty() ? 0.0 : work_ms.back();
    apscr::onboard::logf(apscr::onboard::LogLevel::Info,
                         "stopped after %zu ticks; tick work median %.2f ms, max %.2f ms; "
                         "%llu overruns of the %lld ms period",
                         work_ms.size(), median, worst, static_cast<unsigned long long>(overruns),
                         static_cast<long long>(options.loop_period.count()));
    if (board) {
      const apscr::hardware::BusStats& b = board->stats();
      apscr::onboard::logf(
          apscr::onboard::LogLevel::Info,
          "bus: %llu transactions, %llu failed (%llu timeouts, %llu CRC, "
          "%llu exceptions), %llu disconnects, %llu fault values, %llu out of range; "
          "%llu loop stalls",
          static_cast<unsigned long long>(b.transactions),
          static_cast<unsigned long long>(b.failed), static_cast<unsigned long long>(b.timeouts),
          static_cast<unsigned long long>(b.crc_errors),
          static_cast<unsigned long long>(b.exceptions),
          static_cast<unsigned long long>(b.disconnects),
          static_cast<unsigned long long>(b.fault_values),
          static_cast<unsigned long long>(b.out_of_range),
          static_cast<unsigned long long>(loop.stalls()));
    }
    if (frames) {
      const apscr::core::Status closed = frames->close();
      const apscr::link::FrameRecorderStats fs = frames->stats();
      apscr::onboard::logf(closed.ok() && fs.error.empty() ? apscr::onboard::LogLevel::Info
                                                           : apscr::onboard::LogLevel::Warning,
                           "recorded %llu ceiling and %llu forward frames (%.1f MB) into %s; "
                           "%llu dropped%s%s",
                           static_cast<unsigned long long>(fs.ceiling_frames),
                           static_cast<unsigned long long>(fs.rgbd_frames),
                           static_cast<double>(fs.bytes) / 1e6, frames->path().c_str(),
                           static_cast<unsigned long long>(fs.dropped),
                           fs.error.empty() ? "" : "; ", fs.error.c_str());
    }
    if (dry_run) {
      nlohmann::json summary =
          simulated ? apscr::app::runSummary(*simulated, loop.startTime(), plant_clock.now())
                    : apscr::app::runSummary(loop.robot().controller(), loop.robot().record(),
                                             loop.startTime(), plant_clock.now());
      const apscr::core::LocalizationHealth h = loop.localization().health();
      summary["localization"] = {{"localized", h.localized},
                                 {"fixes_applied", h.fixes_applied},
                                 {"fixes_rejected", h.fixes_rejected},
                                 {"fixes_too_old", h.fixes_too_old},
                                 {"fixes_invalid", h.fixes_invalid}};
      std::cout << summary.dump() << std::endl;
    }
    return 0;
  } catch (const apscr::localization::CameraFileError& e) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s", e.what());
    return 2;
  } catch (const apscr::localization::MapFileError& e) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s", e.what());
    return 2;
  } catch (const apscr::hardware::RegisterMapError& e) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s", e.what());
    return 2;
  } catch (const std::exception& e) {
    apscr::onboard::logf(apscr::onboard::LogLevel::Error, "%s", e.what());
    return 1;
  }
}
