#pragma once
// apscr-onboard's command line: every value it takes (each also a key of the --config file),
// and the CLI11 options bound to them.

#include "apscr/core/resources.hpp"
#include "apscr/link/link_config.hpp"
#include "apscr/onboard/onboard_loop.hpp"
#include "apscr/sim/simulated_robot.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace apscr::app {

/// Every value of apscr-onboard's command line. CLI11's options point at these fields: the
/// struct must outlive the parse and the run. A default not given here is the controller's or
/// the loop's own, taken where the option is declared (in the command line's units).
struct OnboardCommandLine {
  // What the loop drives: the built-in plant simulator or the robot's I/O board.
  bool sim = false;
  std::string hardware_spec;
  std::string register_map_file = core::findResource("hardware/io_board_v1.yaml").string();
  int control_tick_ms = 10;
  int max_stall_ms = -1;  // from the map's watchdog
  bool board_is_simulated = false;

  // The link and its security.
  link::LinkConfig link_config;
  bool insecure = false;

  // The loop's options and the robot's.
  onboard::OnboardOptions options;
  sim::SimulatedRobotOptions robot_options;  // the controller's, and with --sim the plant's

  // The procedure, the strip and the cutting tables.
  double speed_mps = 0.0;  // the controller's travel speed
  std::string strip = "1.5x60x0.1";
  std::string insertion_table = core::findResource("cutting/insertion_table.csv").string();
  std::string speed_table = core::findResource("cutting/speed_table.csv").string();

  // The safety rules' limits (the supervisor's) and the station's timeout (the loop's).
  int max_sensor_age_ms = 0;
  int max_future_stamp_ms = 0;
  int station_timeout_ms = 0;
  double purge_s = 0.0;
  double preheat_confirm_timeout_s = 0.0;  ///< the robot's wait for Moving Forward

  // The simulated travel encoder and floor; how far the encoder and the fused pose may differ.
  double sim_encoder_scale = 0.0;
  std::uint64_t sim_encoder_seed = 17;
  double position_disagreement_m = 0.0;  // the controller's
  double sim_tilt_deg = 0.0;

  // The run: faults, the dry run, its length.
  std::vector<std::string> faults;
  bool dry_run = false;
  double max_plant_s = 4.0 * 3600.0;
  double duration_s = 0.0;
  std::string stop_trace;  ///< --stop-trace: a line per emergency stop carried out

  // The cameras.
  std::string true_camera_file;
  std::string camera_file = core::findResource("cameras/ir_upward.yml").string();
  std::string ceiling = "ir";
  std::string ceiling_camera;
  double ceiling_fps = 10.0;
  std::string landmark_file;
  std::string forward_camera;
  std::string forward_depth_file;
  std::string forward_baseline_text = "-0.025,0,0";
  std::string forward_camera_file;
  std::string forward_mount_text = "0.75,0,0.65,10";

  // The robot's own recording of full-resolution frames.
  std::string record_frames_dir;
  double record_ceiling_every_s = 1.0;
  double record_forward_every_s = 0.0;
  double record_frames_keep_gb = 20.0;
  int record_frames_max_mb = 4000;

  // The configuration file and the log.
  std::string config_file;
  std::string log_level = "info";
  bool print_config = false;
};

/// Declares --version and every option on `cli`, bound to `values`, in the order --help and
/// --print-config list them. `values` must outlive the parse and the run.
void declareOnboardOptions(CLI::App& cli, OnboardCommandLine& values);

}  // namespace apscr::app
