// `apscr odometry`: RGB-D visual odometry over a TUM RGB-D sequence, the camera trajectory in
// TUM format. `apscr evaluate`: ATE and RPE of a trajectory against ground truth, as TUM's
// evaluate_ate.py and evaluate_rpe.py compute them.
#include "apscr/core/resources.hpp"
#include "apscr/link/frame_recording.hpp"
#include "apscr/localization/rgbd_odometry.hpp"
#include "apscr/localization/trajectory.hpp"
#include "apscr/localization/tum_dataset.hpp"
#include "apscr/recording/mcap_reader.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

namespace apscr::cli {
namespace {

namespace fs = std::filesystem;

struct OdometryArgs {
  std::string tum;
  std::string recording;
  std::string camera;
  std::string method = "features-icp";
  std::string features = "orb";
  int keyframe_threshold = localization::RgbdOdometryOptions{}.keyframe_min_inliers;
  std::string output;
  std::string log;
  int max_frames = 0;
};

// The camera file of a TUM sequence: given, or the freiburg1 file when the sequence's list
// says it was recorded with the freiburg1 Kinect.
fs::path cameraFor(const OdometryArgs& args, std::string& why) {
  if (!args.camera.empty()) return args.camera;
  std::ifstream in(fs::path(args.tum) / "rgb.txt");
  std::string line;
  for (int i = 0; i < 5 && std::getline(in, line); ++i) {
    if (line.rfind('#', 0) == 0 && line.find("freiburg1") != std::string::npos) {
      return core::findResource("cameras/tum_freiburg1.yml");
    }
  }
  why = "the sequence is not a freiburg1 one; give its camera file with --camera";
  return {};
}

// The forward camera a frame recording names in its metadata (apscr-onboard writes it).
std::optional<localization::CameraModel> recordedForwardCamera(const std::string& path,
                                                               std::string& why) {
  auto reader = recording::McapReader::open(path);
  if (!reader) {
    why = reader.status().message();
    return std::nullopt;
  }
  for (const recording::Metadata& m : reader->summary().metadata) {
    if (m.name != "forward_camera") continue;
    try {
      const auto num = [&](const char* key) { return std::stod(m.values.at(key)); };
      const auto pixels = [&](const char* key) {
        const int v = std::stoi(m.values.at(key));
        if (v <= 0 || v > 16384) throw std::out_of_range(key);
        return v;
      };
      localization::CameraModel c;
      c.width_px = pixels("width");
      c.height_px = pixels("height");
      c.fx = num("fx");
      c.fy = num("fy");
      c.cx = num("cx");
      c.cy = num("cy");
      const char* keys[] = {"k1", "k2", "p1", "p2", "k3"};
      for (std::size_t i = 0; i < 5; ++i) c.distortion[i] = num(keys[i]);
      if (const std::string bad = c.validate(); !bad.empty()) {
        why = path + ": its forward_camera metadata: " + bad;
        return std::nullopt;
      }
      return c;
    } catch (const std::exception&) {
      why = path + ": its forward_camera metadata is incomplete or not numbers";
      return std::nullopt;
    }
  }
  why = path + ": no forward_camera metadata; give the camera file with --camera";
  return std::nullopt;
}

/// The odometry's options from the command line; none (the reason said) when a name is unknown
/// or the input is not one of --tum and --recording.
std::optional<localization::RgbdOdometryOptions> odometryOptions(const OdometryArgs& args) {
  localization::RgbdOdometryOptions options;
  const auto method = localization::parseOdometryMethod(args.method);
  const auto features = localization::parseFeatureKind(args.features);
  if (!method || !features) {
    std::cerr << "apscr odometry: unknown "
              << (method ? "--features '" + args.features : "--method '" + args.method) << "'\n";
    return std::nullopt;
  }
  if (args.tum.empty() == args.recording.empty()) {
    std::cerr << "apscr odometry: give one input: --tum DIR or --recording FILE.mcap\n";
    return std::nullopt;
  }
  options.method = *method;
  options.features = *features;
  options.keyframe_min_inliers = args.keyframe_threshold;
  return options;
}

/// The TUM sequence (with --tum) and the camera: kExitOk, or kExitBadInput with the reason said.
int readInputs(const OdometryArgs& args, localization::TumSequence& sequence,
               localization::CameraModel& camera) {
  try {
    std::string why;
    if (!args.tum.empty()) {
      sequence = localization::readTumSequence(args.tum);
      const fs::path camera_path = cameraFor(args, why);
      if (camera_path.empty()) {
        std::cerr << "apscr odometry: " << why << "\n";
        return kExitBadInput;
      }
      camera = localization::readCameraFile(camera_path);
    } else if (!args.camera.empty()) {
      camera = localization::readCameraFile(args.camera);
    } else if (const auto recorded = recordedForwardCamera(args.recording, why)) {
      camera = *recorded;
    } else {
      std::cerr << "apscr odometry: " << why << "\n";
      return kExitBadInput;
    }
  } catch (const std::exception& e) {
    std::cerr << "apscr odometry: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!args.tum.empty() && sequence.frames.empty()) {
    std::cerr << "apscr odometry: " << args.tum
              << ": no RGB frame has a depth frame within 20 ms\n";
    return kExitBadInput;
  }
  return kExitOk;
}

/// Frame `i`'s line of the --log.
nlohmann::json logLine(std::size_t i, double stamp_s, const localization::OdometryStep& step) {
  nlohmann::json line;
  line["frame"] = i;
  line["stamp"] = stamp_s;
  line["ok"] = step.ok;
  if (!step.ok) line["error"] = step.error;
  line["keyframe"] = step.keyframe_index;
  line["new_keyframe"] = step.new_keyframe;
  line["features"] = step.features;
  line["matches"] = step.matches;
  line["inliers"] = step.inliers;
  line["icp_points"] = step.icp_points;
  line["icp_rms_m"] = step.icp_rms_m;
  for (std::size_t s = 0; s < step.stage_us.size(); ++s) {
    line["stage_us"][localization::OdometryStep::kStageNames[s]] = step.stage_us[s];
  }
  return line;
}

/// The odometry over the frames, the trajectory it gives and the counts the summary says.
struct OdometryRun {
  OdometryRun(const localization::CameraModel& camera,
              const localization::RgbdOdometryOptions& options, const OdometryArgs& run_args,
              std::ofstream& log_out)
      : args(run_args), log_file(log_out), odometry(camera, options) {}

  /// One frame through the odometry, into the trajectory and the log.
  void track(const localization::RgbdImages& images, double stamp_s) {
    const std::size_t i = count++;
    const localization::OdometryStep step = odometry.track(images.grayView(), images.depthView());
    if (!step.ok && i > 0) {
      ++failed;
      if (args.log.empty())
        std::cerr << "\napscr odometry: frame " << i << ": " << step.error << "\n";
    }
    if (step.new_keyframe) ++keyframes;
    total_us += step.stage_us.back();
    trajectory.push_back({stamp_s, step.world_from_camera});
    if (log_file) log_file << logLine(i, stamp_s, step).dump() << "\n";
  }

  const OdometryArgs& args;
  std::ofstream& log_file;  ///< open with --log
  localization::RgbdOdometry odometry;
  localization::Trajectory trajectory;
  std::size_t failed = 0;
  std::size_t keyframes = 0;
  std::size_t count = 0;
  bool damaged = false;
  double total_us = 0.0;
};

/// A TUM sequence: its frames, or the first --max-frames of them: kExitOk, or kExitBadInput
/// (the reason said) when a frame does not load.
int trackTum(const OdometryArgs& args, const localization::TumSequence& sequence,
             OdometryRun& run) {
  const std::size_t total = args.max_frames > 0
                                ? std::min<std::size_t>(sequence.frames.size(), args.max_frames)
                                : sequence.frames.size();
  for (std::size_t i = 0; i < total; ++i) {
    const localization::TumFrame& frame = sequence.frames[i];
    app::showProgress("odometry", i, total, frame.rgb_path.filename().string());
    localization::RgbdImages images;
    try {
      images = localization::loadTumFrame(frame);
    } catch (const std::exception& e) {
      std::cerr << "\napscr odometry: " << e.what() << "\n";
      return kExitBadInput;
    }
    run.track(images, frame.rgb_stamp_s);
  }
  app::showProgress("odometry", total, total, "");
  return kExitOk;
}

/// A frame recording: every forward frame, stamped with its capture on the robot's clock.
/// kExitOk (run.damaged when the recording is damaged), or kExitBadInput with the reason said.
int trackRecording(const OdometryArgs& args, const localization::CameraModel& camera,
                   OdometryRun& run) {
  link::FrameReadReport report;
  std::string refused;
  core::Status s;
  try {
    s = link::readRgbdFrames(
        args.recording,
        [&](const link::FullRgbdFrame& f, recording::TimeNs) {
          if (f.width != camera.width_px || f.height != camera.height_px) {
            refused = "frame " + std::to_string(f.frame_index) + " is " + std::to_string(f.width) +
                      "x" + std::to_string(f.height) + ", the camera is " +
                      std::to_string(camera.width_px) + "x" + std::to_string(camera.height_px);
            return false;
          }
          localization::RgbdImages images;
          images.width = f.width;
          images.height = f.height;
          images.gray = *f.gray;
          images.depth = *f.depth;
          images.metres_per_unit = f.metres_per_unit;
          const std::size_t total = std::max<std::size_t>(run.count + 1, report.listed);
          app::showProgress("odometry", run.count, total, std::to_string(f.frame_index));
          run.track(images, static_cast<double>(f.stamp_ns) * 1e-9);
          return args.max_frames == 0 || run.count < static_cast<std::size_t>(args.max_frames);
        },
        &report);
  } catch (const std::exception& e) {
    s = core::Status(core::ErrorCode::InvalidArgument, args.recording + ": " + e.what());
  }
  app::showProgress("odometry", run.count, run.count, "");
  if (!s.ok() || !refused.empty()) {
    std::cerr << "apscr odometry: " << (s.ok() ? args.recording + ": " + refused : s.message())
              << "\n";
    return kExitBadInput;
  }
  for (const recording::Damage& d : report.damage) {
    std::cerr << "apscr odometry: " << args.recording << ": damaged at byte " << d.offset << ": "
              << d.what << " (what is intact was read)\n";
  }
  if (report.undecoded > 0) {
    std::cerr << "apscr odometry: " << args.recording << ": " << report.undecoded
              << " frames did not decode and were left out\n";
  }
  if (run.count == 0) {
    std::cerr << "apscr odometry: " << args.recording
              << ": no forward RGB-D frame in it (apscr-onboard --record-forward-every)\n";
    return kExitBadInput;
  }
  // A damaged recording gives what is intact, and says it is damaged by its exit status too
  // (as apscr localize does).
  run.damaged = !report.damage.empty() || report.undecoded > 0;
  return kExitOk;
}

/// The trajectory in TUM format, on standard output or in --output: kExitOk, or kExitBadInput
/// (the reason said) when it cannot be written.
int writeTrajectory(const OdometryArgs& args, const localization::Trajectory& trajectory) {
  const std::string text = localization::formatTumTrajectory(trajectory);
  if (args.output.empty() || args.output == "-") {
    std::cout << "# timestamp tx ty tz qx qy qz qw\n" << text;
  } else {
    std::ofstream out(args.output);
    out << "# apscr odometry --method " << args.method << " --features " << args.features
        << " --keyframe-threshold " << args.keyframe_threshold
        << "\n# timestamp tx ty tz qx qy qz qw\n"
        << text;
    if (!out) {
      std::cerr << "apscr odometry: " << args.output << ": cannot be written\n";
      return kExitBadInput;
    }
  }
  return kExitOk;
}

int runOdometry(const OdometryArgs& args) {
  const std::optional<localization::RgbdOdometryOptions> options = odometryOptions(args);
  if (!options) return kExitBadInput;
  localization::TumSequence sequence;
  localization::CameraModel camera;
  if (const int bad = readInputs(args, sequence, camera); bad != kExitOk) return bad;
  std::ofstream log_file;
  if (!args.log.empty()) {
    log_file.open(args.log);
    if (!log_file) {
      std::cerr << "apscr odometry: " << args.log << ": cannot be written\n";
      return kExitBadInput;
    }
  }
  OdometryRun run(camera, *options, args, log_file);
  const int tracked =
      !args.tum.empty() ? trackTum(args, sequence, run) : trackRecording(args, camera, run);
  if (tracked != kExitOk) return tracked;
  if (const int written = writeTrajectory(args, run.trajectory); written != kExitOk) {
    return written;
  }
  std::fprintf(
      stderr, "apscr odometry: %zu frames, %zu not tracked, %zu keyframes, %.1f ms per frame\n",
      run.count, run.failed, run.keyframes, run.total_us / 1000.0 / static_cast<double>(run.count));
  return run.damaged ? kExitBadInput : kExitOk;
}

struct EvaluateArgs {
  std::string groundtruth;
  std::string estimate;
  double max_difference_s = 0.02;
  bool json = false;
};

nlohmann::json statsJson(const localization::ErrorStats& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std_dev}, {"min", s.min},   {"max", s.max}};
}

int runEvaluate(const EvaluateArgs& args) {
  localization::Trajectory gt;
  localization::Trajectory est;
  try {
    gt = localization::readTumTrajectory(args.groundtruth);
    if (args.estimate == "-") {
      std::ostringstream text;
      text << std::cin.rdbuf();
      est = localization::parseTumTrajectory(text.str(), "<standard input>");
    } else {
      est = localization::readTumTrajectory(args.estimate);
    }
  } catch (const std::exception& e) {
    std::cerr << "apscr evaluate: " << e.what() << "\n";
    return kExitBadInput;
  }
  const localization::AteResult ate = localization::evaluateAte(gt, est, args.max_difference_s);
  if (ate.translation_m.count < 3) {
    std::cerr << "apscr evaluate: only " << ate.translation_m.count << " poses of " << args.estimate
              << " have a ground-truth pose within " << args.max_difference_s * 1000.0
              << " ms; are they the same sequence?\n";
    return kExitBadInput;
  }
  const auto rpe_frame = localization::evaluateRpe(gt, est, 1.0, localization::DeltaUnit::Frames);
  const auto rpe_second = localization::evaluateRpe(gt, est, 1.0, localization::DeltaUnit::Seconds);
  if (args.json) {
    nlohmann::json out;
    out["ate_m"] = statsJson(ate.translation_m);
    out["rpe_per_frame"] = {{"translation_m", statsJson(rpe_frame.translation_m)},
                            {"rotation_deg", statsJson(rpe_frame.rotation_deg)}};
    out["rpe_per_second"] = {{"translation_m", statsJson(rpe_second.translation_m)},
                             {"rotation_deg", statsJson(rpe_second.rotation_deg)}};
    std::cout << out.dump() << "\n";
    return kExitOk;
  }
  const auto print = [](const char* name, const localization::ErrorStats& s, const char* unit) {
    std::printf(
        "%-32s rmse %.6f  mean %.6f  median %.6f  std %.6f  min %.6f  max %.6f %s  (%zu pairs)\n",
        name, s.rmse, s.mean, s.median, s.std_dev, s.min, s.max, unit, s.count);
  };
  print("absolute_translational_error", ate.translation_m, "m");
  print("rpe_per_frame.translational", rpe_frame.translation_m, "m");
  print("rpe_per_frame.rotational", rpe_frame.rotation_deg, "deg");
  if (rpe_second.translation_m.count > 0) {
    print("rpe_per_second.translational", rpe_second.translation_m, "m");
    print("rpe_per_second.rotational", rpe_second.rotation_deg, "deg");
  } else {
    std::printf("rpe_per_second: the trajectory is shorter than a second\n");
  }
  return kExitOk;
}

}  // namespace

void addOdometryCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<OdometryArgs>();
  CLI::App* cmd = app.add_subcommand(
      "odometry",
      "RGB-D visual odometry over a TUM RGB-D sequence or a recording of the robot's forward\n"
      "frames; writes the camera trajectory in TUM format\n"
      "(timestamp tx ty tz qx qy qz qw, one line per RGB frame, the first frame at the origin).\n\n"
      "Examples:\n"
      "  apscr odometry --tum rgbd_dataset_freiburg1_rpy -o trajectory.txt\n"
      "  apscr odometry --tum DIR --method features --features sift --keyframe-threshold 75\n"
      "  apscr odometry --tum DIR --log steps.jsonl | apscr evaluate DIR/groundtruth.txt -\n"
      "  apscr odometry --recording frames-20261222T091500Z.mcap -o trajectory.txt\n"
      "      (the forward frames the robot recorded, apscr-onboard --record-forward-every 0.1;\n"
      "      stamps are the robot's clock, the camera file the one the recording names)\n");
  auto* tum = cmd->add_option("--tum", args->tum,
                              "the sequence's directory (rgb.txt, depth.txt, rgb/, depth/)")
                  ->check(CLI::ExistingDirectory);
  auto* rec = cmd->add_option("--recording", args->recording,
                              "or a recording of the robot's full-resolution forward frames "
                              "(MCAP, apscr-onboard --record-frames)")
                  ->check(CLI::ExistingFile);
  tum->excludes(rec);
  rec->excludes(tum);
  cmd->add_option(
      "--camera", args->camera,
      "its colour camera file (default: the freiburg1 one when the lists name freiburg1; for a "
      "recording, the forward camera it names)");
  cmd->add_option("--method", args->method, "features, features-icp or icp")->capture_default_str();
  cmd->add_option("--features", args->features, "orb or sift")->capture_default_str();
  cmd->add_option("--keyframe-threshold", args->keyframe_threshold,
                  "a new keyframe when the RANSAC inliers fall below this; 0: frame to frame")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("-o,--output", args->output, "the trajectory file (default: standard output)");
  cmd->add_option("--log", args->log,
                  "one JSON line per frame: matches, inliers, keyframe, stage times");
  cmd->add_option("--max-frames", args->max_frames, "stop after this many frames")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args, &exit_code] { exit_code = runOdometry(*args); });
}

void addEvaluateCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "ATE (after the least-squares rigid alignment) and RPE per frame and per second of a "
      "trajectory\n"
      "against ground truth, both in TUM format, as TUM's evaluate_ate.py and evaluate_rpe.py\n"
      "(--fixed_delta) compute them.\n\n"
      "Examples:\n"
      "  apscr evaluate DIR/groundtruth.txt trajectory.txt\n"
      "  apscr evaluate --json DIR/groundtruth.txt trajectory.txt\n");
  cmd->add_option("GROUNDTRUTH", args->groundtruth, "the ground-truth trajectory")->required();
  cmd->add_option("TRAJECTORY", args->estimate, "the estimated trajectory ('-': standard input)")
      ->required();
  cmd->add_option("--max-difference", args->max_difference_s, "association limit, seconds")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "one JSON object instead of the table");
  cmd->callback([args, &exit_code] { exit_code = runEvaluate(*args); });
}

}  // namespace apscr::cli
