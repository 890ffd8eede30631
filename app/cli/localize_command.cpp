// apscr localize: poses from ceiling-landmark images, as shared/spec/localization-contract.md says.
#include "apscr/core/pose2.hpp"
#include "apscr/link/frame_recording.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/landmark_observer.hpp"
#include "apscr/localization/pose_solver.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

namespace apscr::cli {
namespace {

struct LocalizeArgs {
  std::string camera;
  std::string map;
  double camera_z_m = 0.0;
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  std::vector<std::string> images;
};

nlohmann::json point(const Eigen::Vector2d& p) { return nlohmann::json::array({p.x(), p.y()}); }

bool isRecording(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".mcap") == 0;
}

// The pose of one grey frame into `line` (ok, x, y, yaw_deg or error, landmarks).
void localizeFrame(const localization::GrayImageView& frame,
                   const localization::CameraModel& camera, const localization::LandmarkMap& map,
                   localization::LandmarkObserver& observer, const localization::Attitude& attitude,
                   const localization::PoseSolverOptions& options, nlohmann::json& line) {
  if (frame.width != camera.width_px || frame.height != camera.height_px) {
    line["ok"] = false;
    line["error"] = "image is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                    ", the camera file is for " + std::to_string(camera.width_px) + "x" +
                    std::to_string(camera.height_px);
    line["landmarks"] = nlohmann::json::array();
    return;
  }
  const std::vector<localization::LandmarkObservation> seen = observer.observe(frame);
  const localization::LocalizationResult result =
      localization::localizeLandmarks(seen, map, camera, attitude, options);
  line["ok"] = result.ok;
  if (result.ok) {
    line["x"] = result.pose.pose.x_m;
    line["y"] = result.pose.pose.y_m;
    line["yaw_deg"] = core::radToDeg(core::wrapAngleRad(result.pose.pose.yaw_rad));
  } else {
    line["error"] = result.error;
    if (!observer.rejected().empty()) {
      line["error"] = result.error + "; " + std::to_string(observer.rejected().size()) +
                      " landmark(s) found with an ID that is not certain (see rejected): " +
                      observer.rejected().front().reason;
    }
  }
  nlohmann::json landmarks = nlohmann::json::array();
  // A mapped ID one weakly read flip from another mapped ID is not certain: under "rejected".
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& rep : result.landmarks) {
    nlohmann::json marks = nlohmann::json::array();
    for (const auto& m : rep.marks_px) marks.push_back(point(m));
    if (rep.id_uncertain) {
      rejected.push_back({{"family", std::string(localization::familyName(rep.family))},
                          {"reason", rep.note},
                          {"marks_px", marks},
                          {"id_guess", rep.id}});
      continue;
    }
    landmarks.push_back({{"id", rep.id},
                         {"family", std::string(localization::familyName(rep.family))},
                         {"marks_px", marks}});
  }
  line["landmarks"] = landmarks;
  // Candidates whose ID is not certain: never in the pose, their ID only a guess.
  for (const auto& r : observer.rejected()) {
    nlohmann::json marks = nlohmann::json::array();
    for (const auto& m : r.marks_px) marks.push_back(point(m));
    nlohmann::json entry{{"family", std::string(localization::familyName(r.family))},
                         {"reason", r.reason},
                         {"marks_px", marks}};
    if (r.id_guess >= 0) entry["id_guess"] = r.id_guess;
    rejected.push_back(std::move(entry));
  }
  line["rejected"] = rejected;
}

// Every full-resolution ceiling frame of a recording, each solved with the inclinometer
// reading the robot solved it with (the command line's when the frame has none). The
// `image` field names the recording and the frame's log time (ns since the epoch).
int localizeRecording(const std::string& path, const localization::CameraModel& camera,
                      const localization::LandmarkMap& map,
                      localization::LandmarkObserver& observer, const localization::Attitude& given,
                      const localization::PoseSolverOptions& options) {
  link::FrameReadReport report;
  std::size_t done = 0;
  core::Status s;
  try {
    s = link::readCeilingFrames(
        path,
        [&](const link::FullCeilingFrame& f, recording::TimeNs log_time) {
          nlohmann::json line;
          line["image"] = path + "@" + std::to_string(log_time);
          line["recording"] = path;
          line["log_time_ns"] = log_time;
          line["stamp_ns"] = f.stamp_ns;
          line["frame_index"] = f.frame_index;
          line["reason"] = link::frameReasonName(f.reason);
          line["robot_fix"] = {{"ok", f.fix_ok}, {"outcome", f.fix_outcome}};
          const localization::Attitude attitude =
              f.attitude_valid ? localization::Attitude{f.roll_rad, f.pitch_rad} : given;
          line["attitude"] = {{"roll_deg", core::radToDeg(attitude.roll_rad)},
                              {"pitch_deg", core::radToDeg(attitude.pitch_rad)},
                              {"recorded", f.attitude_valid}};
          const localization::GrayImageView view{f.pixels->data(), f.width, f.height,
                                                 static_cast<std::ptrdiff_t>(f.width)};
          localizeFrame(view, camera, map, observer, attitude, options, line);
          // The recording's texts may hold any bytes: replaced, never a reason to stop.
          std::cout << line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                    << std::endl;
          ++done;
          app::showProgress("localize", done, std::max<std::size_t>(done, report.listed),
                            std::to_string(f.frame_index));
          return true;
        },
        &report);
  } catch (const std::exception& e) {
    s = core::Status(core::ErrorCode::InvalidArgument, path + ": " + e.what());
  }
  if (!s.ok()) {
    std::cerr << "apscr localize: " << s.message() << "\n";
    return kExitBadInput;
  }
  for (const recording::Damage& d : report.damage) {
    std::cerr << "apscr localize: " << path << ": damaged at byte " << d.offset << ": " << d.what
              << " (what is intact was read)\n";
  }
  if (report.undecoded > 0) {
    std::cerr << "apscr localize: " << path << ": " << report.undecoded
              << " ceiling frames did not decode and were left out\n";
  }
  return report.damage.empty() && report.undecoded == 0 ? kExitOk : kExitBadInput;
}

int runLocalize(const LocalizeArgs& args) {
  localization::CameraModel camera;
  localization::LandmarkMap map;
  try {
    camera = localization::readCameraFile(args.camera);
    map = localization::readLandmarkMap(args.map);
  } catch (const std::exception& e) {
    std::cerr << "apscr localize: " << e.what() << "\n";
    return kExitBadInput;
  }
  // Each family present in the map has its detector run on every image; all landmarks seen
  // are solved together.
  localization::LandmarkObserver observer(camera, map);
  localization::PoseSolverOptions options;
  options.camera_z_m = args.camera_z_m;
  const localization::Attitude attitude{core::degToRad(args.roll_deg),
                                        core::degToRad(args.pitch_deg)};
  int status = kExitOk;
  for (const std::string& path : args.images) {
    if (isRecording(path)) {
      if (const int st = localizeRecording(path, camera, map, observer, attitude, options);
          st != kExitOk) {
        status = st;
      }
      continue;
    }
    const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) {
      std::cerr << "apscr localize: " << path << ": cannot be read as an image\n";
      status = kExitBadInput;
      continue;
    }
    nlohmann::json line;
    line["image"] = path;
    const localization::GrayImageView frame{image.data, image.cols, image.rows,
                                            static_cast<std::ptrdiff_t>(image.step)};
    localizeFrame(frame, camera, map, observer, attitude, options, line);
    std::cout << line.dump() << std::endl;  // one line per image, flushed for a reading program
  }
  return status;
}

}  // namespace

void addLocalizeCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<LocalizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "localize",
      "Robot pose from upward ceiling-landmark images, one JSON line per image. A file\n"
      "ending in .mcap is a recording of the robot's full-resolution ceiling frames\n"
      "(apscr-onboard --record-frames): every frame is localized, each with the inclinometer\n"
      "reading the robot solved it with; its line's \"image\" is FILE@LOG_TIME_NS and it\n"
      "also says why the frame was recorded and what the robot made of it.\n"
      "\"landmarks\" holds only landmarks whose ID was read with certainty; a landmark whose\n"
      "ID is not certain (a cell neither clearly lit nor dark, its lattice cut by the border,\n"
      "a streak or glint on its plate) is in \"rejected\" with the reason, never in the pose.\n\n"
      "Examples:\n"
      "  apscr localize --camera camera.yml --map map.yaml --camera-z 1.2 frame.png\n"
      "  apscr localize --camera camera.yml --map map.yaml --camera-z 1.2 --roll-deg 0.8 \\\n"
      "                 --pitch-deg -1.5 frames/*.png | jq .x\n"
      "  apscr localize --camera camera.yml --map map.yaml --camera-z 1.2 \\\n"
      "                 frames-20261222T091500Z.mcap | jq 'select(.reason == \"rejected\")'\n"
      "  apscr localize --camera camera.yml --map map.yaml --camera-z 1.2 frames/*.png \\\n"
      "                 | jq -c '.rejected[] | [.reason, .id_guess]'\n\n"
      "Exit status: 0 when every image was read; 2 for a bad argument, an unreadable image or\n"
      "recording (a damaged recording is read as far as it is intact), or a refused map or\n"
      "camera file (the reason on standard error).");
  cmd->add_option("--camera", args->camera, "camera file (OpenCV YAML)")->required();
  cmd->add_option("--map", args->map, "landmark map (YAML)")->required();
  cmd->add_option("--camera-z", args->camera_z_m,
                  "camera optical centre above the robot origin, metres")
      ->required();
  cmd->add_option("--roll-deg", args->roll_deg,
                  "inclinometer roll, degrees (a recorded frame's own reading is used instead)");
  cmd->add_option("--pitch-deg", args->pitch_deg, "inclinometer pitch, degrees (likewise)");
  cmd->add_option("IMAGE", args->images, "images, or recordings (.mcap), to localize")->required();
  cmd->callback([args, &exit_code] { exit_code = runLocalize(*args); });
}

}  // namespace apscr::cli
