#include "onboard_options.hpp"

#include "finite_numbers.hpp"
#include "security_options.hpp"
#include "version_flag.hpp"

#include <chrono>

namespace apscr::app {

namespace {

// What the loop drives: --sim, or --hardware and the board's register map and timing.
void declareDriveOptions(CLI::App& cli, OnboardCommandLine& values) {
  auto* sim_flag = cli.add_flag("--sim", values.sim, "run against the built-in plant simulator");
  cli.add_option("--hardware", values.hardware_spec,
                 "the robot's I/O board: modbus-tcp:HOST:PORT[,unit=N][,timeout_ms=N] or "
                 "modbus-rtu:DEVICE[,BAUD][,8N1][,unit=N][,timeout_ms=N][,silence_ms=X]")
      ->excludes(sim_flag);
  cli.add_option("--register-map", values.register_map_file,
                 "with --hardware: the board's register map (YAML, resources/hardware/)")
      ->capture_default_str();
  cli.add_option("--control-tick-ms", values.control_tick_ms,
                 "with --hardware: the control tick, one read and one write of the board")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  cli.add_option("--max-stall-ms", values.max_stall_ms,
                 "with --hardware: a loop gap longer than this latches a fault; at most the "
                 "board's watchdog time less one tick (default: the watchdog less two ticks)")
      ->check(CLI::Range(1, 5000));
  cli.add_flag("--board-is-simulated", values.board_is_simulated,
               "with --hardware: the board is apscr-io-sim in lockstep, so --time-scale may "
               "differ from 1 (on a real board every safety timer would stretch with it)");
}

// The link: DDS domain, partition, configuration, and its security.
void declareLinkOptions(CLI::App& cli, OnboardCommandLine& values) {
  cli.add_option("--domain", values.link_config.domain_id, "DDS domain id")
      ->check(CLI::Range(0, 230))
      ->capture_default_str();
  cli.add_option("--partition", values.link_config.partition, "DDS partition")
      ->capture_default_str();
  addSecurityOptions(&cli, values.link_config);
  cli.add_flag("--insecure", values.insecure,
               "run without DDS Security: anyone who reaches the link may command the robot "
               "(implied by --sim on the project's loopback configuration)");
  cli.add_option(
      "--dds-config", values.link_config.dds_config,
      "Cyclone DDS configuration file (default: $CYCLONEDDS_URI, else resources/dds/loopback.xml)");
}

// The procedure's travel and start, the strip and the crane.
void declareProcedureOptions(CLI::App& cli, OnboardCommandLine& values) {
  values.speed_mps = values.robot_options.controller.procedure.travel_speed_mps;
  cli.add_option("--speed-mps", values.speed_mps, "travel speed along the fence between cuts")
      ->check(CLI::Range(0.01, 0.6))
      ->capture_default_str();
  cli.add_option("--start-x-m", values.robot_options.plant.start_x_m,
                 "start position along the fence")
      ->capture_default_str();
  cli.add_option("--strip", values.strip, "the poor strip: WIDTHxLENGTHxTHICKNESS in metres")
      ->capture_default_str();
  cli.add_option("--crane-capacity", values.robot_options.controller.plan.crane_capacity_t,
                 "heaviest piece the crane lifts, tonnes")
      ->check(CLI::Range(0.5, 500.0))
      ->capture_default_str();
}

// The controller's tuning and the safety rules' limits (behaviors/README.md says what each
// guards); the cutting tables.
void declareControllerOptions(CLI::App& cli, OnboardCommandLine& values) {
  cli.add_option("--insertion-table", values.insertion_table,
                 "the cutting tables' insertion table (CSV: thickness to tip, oxygen, preheat)")
      ->capture_default_str();
  cli.add_option("--speed-table", values.speed_table,
                 "the cutting tables' speed table (CSV: thickness to cutting speed)")
      ->capture_default_str();
  cli.add_option("--steer-gain", values.robot_options.controller.procedure.steer_gain_per_s,
                 "steering toward the fence line, per second")
      ->check(CLI::Range(0.05, 10.0))
      ->capture_default_str();
  values.preheat_confirm_timeout_s =
      core::toSeconds(values.robot_options.controller.procedure.preheat_confirm_timeout);
  cli.add_option("--preheat-confirm-timeout-s", values.preheat_confirm_timeout_s,
                 "how long the robot waits for the operator's go after preheat")
      ->check(CLI::Range(10.0, 3600.0))
      ->capture_default_str();
  cli.add_flag("--confirm-each-move", values.robot_options.controller.procedure.confirm_each_move,
               "the robot waits for the operator's release-move before each move to the next "
               "cutting position (off: that move is autonomous, as the source has it)");
  values.max_sensor_age_ms =
      static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                           values.robot_options.controller.supervisor.max_sensor_age)
                           .count());
  cli.add_option("--max-sensor-age-ms", values.max_sensor_age_ms,
                 "a sensor reading older than this stops the robot")
      ->check(CLI::Range(5, 1000))
      ->capture_default_str();
  values.max_future_stamp_ms =
      static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                           values.robot_options.controller.supervisor.max_future_stamp)
                           .count());
  cli.add_option("--max-future-stamp-ms", values.max_future_stamp_ms,
                 "a reading stamped later than now by more than this stops the robot")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  values.station_timeout_ms = static_cast<int>(values.options.station_timeout.count());
  cli.add_option("--station-timeout-ms", values.station_timeout_ms,
                 "no station heartbeat for this long is a lost link (the robot stops when active)")
      ->check(CLI::Range(100, 5000))
      ->capture_default_str();
  cli.add_option("--ignition-attempts",
                 values.robot_options.controller.supervisor.max_ignition_attempts,
                 "ignition attempts on one cut before a lockout that only an abort clears")
      ->check(CLI::Range(1, 10))
      ->capture_default_str();
  values.purge_s = core::toSeconds(values.robot_options.controller.supervisor.purge_interval);
  cli.add_option("--purge-s", values.purge_s,
                 "after gas flowed without a flame, how long the gas stays shut")
      ->check(CLI::Range(1.0, 300.0))
      ->capture_default_str();
}

// The wheels' odometry as the filter weighs it, the simulated encoder and floor, and how far
// the encoder and the fused pose may differ.
void declarePositioningOptions(CLI::App& cli, OnboardCommandLine& values) {
  cli.add_option("--wheel-noise-along-sqrt", values.options.wheels.noise.along_per_sqrt_m,
                 "the wheels' odometry as the filter weighs it: sigma along growing with the "
                 "distance itself, m per square root of a metre (a wheel's scale error)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cli.add_option("--wheel-noise-along", values.options.wheels.noise.along_per_m,
                 "the wheels' odometry as the filter weighs it: sigma along, m per m")
      ->check(CLI::Range(1e-5, 1.0))
      ->capture_default_str();
  cli.add_option("--wheel-noise-across", values.options.wheels.noise.across_per_m,
                 "the wheels' odometry: sigma across, m per m")
      ->check(CLI::Range(1e-5, 1.0))
      ->capture_default_str();
  cli.add_option("--wheel-noise-yaw", values.options.wheels.noise.yaw_per_m,
                 "the wheels' odometry: sigma of heading, rad per m")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  cli.add_option("--sim-encoder-scale-error", values.sim_encoder_scale,
                 "with --sim: the travel encoder reads this much more per metre than the robot "
                 "travels (0.01: 1 %, 0.6 m over 60 m), its own error, not the filter's model")
      ->check(CLI::Range(-0.1, 0.1))
      ->capture_default_str();
  cli.add_option("--sim-encoder-seed", values.sim_encoder_seed,
                 "with --sim: the seed of the travel encoder's random slip")
      ->capture_default_str();
  values.position_disagreement_m = values.robot_options.controller.positioning.disagreement_m;
  cli.add_option("--position-disagreement-m", values.position_disagreement_m,
                 "the travel encoder and the fused pose may differ by this much (plus 3 % of "
                 "the travel) over each 2 m before the robot stops and says which it distrusts")
      ->check(CLI::Range(0.005, 1.0))
      ->capture_default_str();
  cli.add_option("--sim-tilt-deg", values.sim_tilt_deg,
                 "with --sim: the floor under the fence rolls the base by up to this much (pitch "
                 "half as much) over 12 m; the inclinometer reads it, the ceiling camera looks "
                 "through it")
      ->check(CLI::Range(0.0, 4.5))
      ->capture_default_str();
}

// The run: injected faults, the dry run, the time scale and the duration.
void declareRunOptions(CLI::App& cli, OnboardCommandLine& values) {
  cli.add_option(
      "--fault", values.faults,
      "inject a fault KIND@CUT:PHASE (repeatable), e.g. flame-loss@2:Preheating4Cutting");
  cli.add_flag("--dry-run", values.dry_run,
               "stop when the procedure finishes or stops, and print the run's JSON summary on "
               "standard output");
  cli.add_option("--max-plant-s", values.max_plant_s,
                 "with --dry-run: give up after this much plant time")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--time-scale", values.options.time_scale, "plant seconds per real second")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cli.add_option("--duration", values.duration_s,
                 "stop after this many real seconds (0: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--stop-trace", values.stop_trace,
                 "append a line per emergency stop carried out to this file: its command id and "
                 "this machine's monotonic clock in ns the moment the safe outputs were written "
                 "(for the benches: station_bench times the stop end to end with it)");
}

// The cameras: the upward ceiling camera and its landmark map, the forward RGB-D camera.
void declareCameraOptions(CLI::App& cli, OnboardCommandLine& values) {
  cli.add_option("--sim-lens", values.true_camera_file,
                 "camera file of the simulated lens (default: the same as --camera)");
  cli.add_option("--camera", values.camera_file,
                 "upward IR camera file (OpenCV YAML); re-read when it changes or on SIGHUP")
      ->capture_default_str();
  cli.add_option("--ceiling", values.ceiling,
                 "what the simulated upward camera sees: 'ir' (ir3x3 landmarks, IR camera) or "
                 "'circle' (circle4x4 markers on a white ceiling)")
      ->check(CLI::IsMember({"ir", "circle"}))
      ->capture_default_str();
  cli.add_option("--ceiling-camera", values.ceiling_camera,
                 "the upward ceiling camera: sim (the simulator's renderer; the default with "
                 "--sim), aravis-fake (Aravis's in-process fake camera serving the simulator's "
                 "frames, with --sim); with --hardware: aravis:DEVICE_ID (a GenICam camera "
                 "through Aravis), v4l2:/dev/videoN, video:FILE, folder:DIR (its images in name "
                 "order), mcap:FILE (the full-resolution frames of a --record-frames recording, "
                 "at their recorded times), or none (the default)");
  cli.add_option("--ceiling-fps", values.ceiling_fps,
                 "frame rate of a free-running ceiling camera (aravis, aravis-fake, folder, video; "
                 "a V4L2 device is asked for it)")
      ->check(CLI::Range(1.0, 120.0))
      ->capture_default_str();
  cli.add_option("--landmarks", values.landmark_file,
                 "ceiling landmark map (YAML); default resources/maps/plant_landmarks.yaml, or "
                 "plant_circle_markers.yaml with --ceiling circle");
  cli.add_option("--camera-z", values.options.camera_z_m,
                 "camera optical centre above the robot origin, metres")
      ->check(CLI::Range(0.0, 5.0))
      ->capture_default_str();
  cli.add_option("--camera-every", values.options.camera_every_loops,
                 "render and localize a camera frame every N ticks (0: no camera)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cli.add_option("--forward-camera-every", values.options.forward_camera_every_loops,
                 "render the forward RGB-D camera and run visual odometry every N ticks (0: the "
                 "wheels alone)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cli.add_option("--forward-camera", values.forward_camera,
                 "the forward RGB-D camera: sim (the simulator's renderer; the default with "
                 "--sim), tum:DIR (a TUM RGB-D sequence played as the camera at its recorded "
                 "rate, from the start again at its end; its lens from --forward-camera-file), "
                 "freenect:N (Kinect N through libfreenect, its depth registered to its colour "
                 "camera by --forward-camera-depth-file and --forward-camera-baseline; with "
                 "--hardware), or none (the wheels alone; the default with --hardware)");
  cli.add_option("--forward-camera-depth-file", values.forward_depth_file,
                 "freenect: the Kinect's depth (IR) camera lens (OpenCV YAML); default: the "
                 "colour camera's");
  cli.add_option("--forward-camera-baseline", values.forward_baseline_text,
                 "freenect: X,Y,Z of the depth camera seen from the colour camera, metres")
      ->capture_default_str();
  cli.add_option("--forward-camera-file", values.forward_camera_file,
                 "the forward camera's lens (OpenCV YAML); default for tum:DIR "
                 "resources/cameras/tum_freiburg1.yml (the TUM sequences' Kinect)");
  cli.add_option("--forward-camera-mount", values.forward_mount_text,
                 "X,Y,Z,TILT_DEG: where the forward camera sits on the robot (metres from the "
                 "robot origin, forward, left, up) and how far it looks down (degrees)")
      ->capture_default_str();
}

// The robot's own recording of full-resolution frames.
void declareRecordingOptions(CLI::App& cli, OnboardCommandLine& values) {
  cli.add_option("--record-frames", values.record_frames_dir,
                 "a folder to record full-resolution camera frames in, on the robot's own disk "
                 "(one MCAP file per run, frames-<UTC time>.mcap; the link carries only the "
                 "station's downscaled view), for apscr localize / apscr odometry "
                 "RECORDING.mcap or --ceiling-camera mcap:FILE; none by default");
  cli.add_option("--record-ceiling-every", values.record_ceiling_every_s,
                 "with --record-frames: seconds between recorded ceiling frames (0: only the "
                 "frames before, of and after each rejected fix, which are always recorded)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  cli.add_option("--record-forward-every", values.record_forward_every_s,
                 "with --record-frames: seconds between recorded forward RGB-D frames (0: none; "
                 "0.1 at the camera's 10 Hz: every one, for apscr odometry)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  cli.add_option("--record-frames-keep-gb", values.record_frames_keep_gb,
                 "with --record-frames: the folder's frames-*.mcap files kept over the runs; "
                 "the oldest go first, at the start of each run")
      ->check(CLI::Range(0.01, 100000.0))
      ->capture_default_str();
  cli.add_option("--record-frames-max-mb", values.record_frames_max_mb,
                 "with --record-frames: the file's size at which recording stops (the robot "
                 "says so)")
      ->check(CLI::Range(10, 1000000))
      ->capture_default_str();
}

// The configuration file, the log, and --print-config.
void declareConfigOptions(CLI::App& cli, OnboardCommandLine& values) {
  cli.add_option("--config", values.config_file,
                 "the robot's configuration (YAML, resources/robot/): every option below as a "
                 "key; options on the command line override it");
  cli.add_option("--log-level", values.log_level,
                 "the least a message must matter to be logged: debug, info, warning or error "
                 "(to the journal under systemd, else standard error)")
      ->check(CLI::IsMember({"debug", "info", "warning", "error"}))
      ->capture_default_str();
  cli.add_flag("--print-config", values.print_config,
               "print the effective configuration (the file with the command line applied, "
               "each value with its source) and exit");
}

}  // namespace

void declareOnboardOptions(CLI::App& cli, OnboardCommandLine& values) {
  addVersionFlag(cli, "apscr-onboard");
  declareDriveOptions(cli, values);
  declareLinkOptions(cli, values);
  declareProcedureOptions(cli, values);
  declareControllerOptions(cli, values);
  declarePositioningOptions(cli, values);
  declareRunOptions(cli, values);
  declareCameraOptions(cli, values);
  declareRecordingOptions(cli, values);
  declareConfigOptions(cli, values);
  refuseNonFiniteNumbers(cli);
}

}  // namespace apscr::app
