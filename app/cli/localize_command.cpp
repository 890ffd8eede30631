// apscr localize: poses from ceiling-landmark images, as shared/spec/localization-contract.md says.
#include "apscr/core/pose2.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/landmark_observer.hpp"
#include "apscr/localization/pose_solver.hpp"
#include "commands.hpp"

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
    const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) {
      std::cerr << "apscr localize: " << path << ": cannot be read as an image\n";
      status = kExitBadInput;
      continue;
    }
    nlohmann::json line;
    line["image"] = path;
    if (image.cols != camera.width_px || image.rows != camera.height_px) {
      line["ok"] = false;
      line["error"] = "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                      ", the camera file is for " + std::to_string(camera.width_px) + "x" +
                      std::to_string(camera.height_px);
      line["landmarks"] = nlohmann::json::array();
      std::cout << line.dump() << "\n";
      continue;
    }
    const localization::GrayImageView frame{image.data, image.cols, image.rows,
                                            static_cast<std::ptrdiff_t>(image.step)};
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
    }
    nlohmann::json landmarks = nlohmann::json::array();
    for (const auto& rep : result.landmarks) {
      nlohmann::json marks = nlohmann::json::array();
      for (const auto& m : rep.marks_px) marks.push_back(point(m));
      landmarks.push_back({{"id", rep.id},
                           {"family", std::string(localization::familyName(rep.family))},
                           {"marks_px", marks}});
    }
    line["landmarks"] = landmarks;
    std::cout << line.dump() << std::endl;  // one line per image, flushed for a reading program
  }
  return status;
}

}  // namespace

void addLocalizeCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<LocalizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "localize",
      "Robot pose from upward ceiling-landmark images, one JSON line per image.\n\n"
      "Examples:\n"
      "  apscr localize --camera camera.yml --map map.yaml --camera-z 1.2 frame.png\n"
      "  apscr localize --camera camera.yml --map map.yaml --camera-z 1.2 --roll-deg 0.8 \\\n"
      "                 --pitch-deg -1.5 frames/*.png | jq .x\n\n"
      "Exit status: 0 when every image was read; 2 for a bad argument, an unreadable image,\n"
      "or a refused map or camera file (the reason on standard error).");
  cmd->add_option("--camera", args->camera, "camera file (OpenCV YAML)")->required();
  cmd->add_option("--map", args->map, "landmark map (YAML)")->required();
  cmd->add_option("--camera-z", args->camera_z_m,
                  "camera optical centre above the robot origin, metres")
      ->required();
  cmd->add_option("--roll-deg", args->roll_deg, "inclinometer roll, degrees");
  cmd->add_option("--pitch-deg", args->pitch_deg, "inclinometer pitch, degrees");
  cmd->add_option("IMAGE", args->images, "images to localize")->required();
  cmd->callback([args, &exit_code] { exit_code = runLocalize(*args); });
}

}  // namespace apscr::cli
