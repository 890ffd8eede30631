// `apscr align-inclinometer`: the fixed roll/pitch offset between the inclinometer and the
// camera, from frames of a mapped landmark taken on level floor at several headings, stored
// with the camera file so the pose solver applies it.
#include "apscr/localization/landmark_observer.hpp"
#include "apscr/localization/mount_alignment.hpp"
#include "commands.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace apscr::cli {
namespace {

struct AlignOptions {
  std::string camera;
  std::string map;
  std::string output;
  std::string inclinometer;
  double camera_z_m = 0.0;
  std::vector<std::string> images;
};

/// "image,roll_deg,pitch_deg" lines (a header line allowed); the readings taken with each frame.
bool readInclinometer(const std::string& path, std::map<std::string, localization::Attitude>& out) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "apscr align-inclinometer: %s: cannot be read\n", path.c_str());
    return false;
  }
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#' || line.rfind("image,", 0) == 0) continue;
    std::stringstream ss(line);
    std::string image, roll, pitch;
    std::getline(ss, image, ',');
    std::getline(ss, roll, ',');
    std::getline(ss, pitch, ',');
    char* e1 = nullptr;
    char* e2 = nullptr;
    const double r = std::strtod(roll.c_str(), &e1);
    const double p = std::strtod(pitch.c_str(), &e2);
    if (image.empty() || roll.empty() || pitch.empty() || *e1 != '\0' || *e2 != '\0' ||
        !std::isfinite(r) || !std::isfinite(p)) {
      std::fprintf(stderr, "apscr align-inclinometer: %s:%d: expected 'image,roll_deg,pitch_deg'\n",
                   path.c_str(), number);
      return false;
    }
    out[image] = {r * M_PI / 180.0, p * M_PI / 180.0};
  }
  return true;
}

int runAlign(const AlignOptions& o) {
  localization::CameraModel camera;
  localization::LandmarkMap map;
  try {
    camera = localization::readCameraFile(o.camera);
    map = localization::readLandmarkMap(o.map);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apscr align-inclinometer: %s\n", e.what());
    return kExitBadInput;
  }
  std::map<std::string, localization::Attitude> readings;
  if (!o.inclinometer.empty() && !readInclinometer(o.inclinometer, readings)) return kExitBadInput;
  // Measure from the camera as it is mounted: any offset already in the file is replaced.
  localization::CameraModel raw = camera;
  raw.inclinometer_offset_roll_rad = raw.inclinometer_offset_pitch_rad = 0.0;
  localization::LandmarkObserver observer(raw, map);
  std::vector<localization::AlignmentFrame> frames;
  for (const std::string& path : o.images) {
    const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) {
      std::fprintf(stderr, "apscr align-inclinometer: %s: cannot be read as an image\n",
                   path.c_str());
      return kExitBadInput;
    }
    if (image.cols != raw.width_px || image.rows != raw.height_px) {
      std::fprintf(stderr, "apscr align-inclinometer: %s: %d x %d, the camera is %d x %d\n",
                   path.c_str(), image.cols, image.rows, raw.width_px, raw.height_px);
      return kExitBadInput;
    }
    const localization::GrayImageView view{image.data, image.cols, image.rows,
                                           static_cast<std::ptrdiff_t>(image.step[0])};
    localization::AlignmentFrame frame{observer.observe(view), {}};
    const std::string name = std::filesystem::path(path).filename().string();
    if (const auto it = readings.find(name); it != readings.end()) frame.inclinometer = it->second;
    frames.push_back(std::move(frame));
  }
  localization::PoseSolverOptions options;
  options.camera_z_m = o.camera_z_m;
  const auto alignment = localization::estimateMountOffset(frames, map, raw, options);
  if (!alignment) {
    std::fprintf(stderr, "apscr align-inclinometer: %s\n", alignment.status().message().c_str());
    return kExitBadInput;
  }
  const double roll_deg = alignment->roll_rad * 180.0 / M_PI;
  const double pitch_deg = alignment->pitch_rad * 180.0 / M_PI;
  std::cout << nlohmann::json{{"roll_deg", roll_deg},
                              {"pitch_deg", pitch_deg},
                              {"frames_used", alignment->frames_used},
                              {"heading_span_deg", alignment->heading_span_deg},
                              {"spread_before_m", alignment->spread_before_m},
                              {"spread_after_m", alignment->spread_after_m},
                              {"output", o.output}}
                   .dump()
            << std::endl;
  if (!o.output.empty()) {
    // The camera file as it was, with the two offset keys set (replaced if present).
    std::ifstream in(o.camera);
    std::ostringstream text;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("inclinometer_offset_", 0) == 0) continue;
      text << line << "\n";
    }
    char keys[160];
    std::snprintf(keys, sizeof keys,
                  "inclinometer_offset_roll_deg: %.6f\ninclinometer_offset_pitch_deg: %.6f\n",
                  roll_deg, pitch_deg);
    text << keys;
    try {
      (void)localization::parseCameraYaml(text.str(), o.output);  // it reads back
    } catch (const std::exception& e) {
      std::fprintf(stderr, "apscr align-inclinometer: %s\n", e.what());
      return 1;
    }
    std::ofstream out(o.output);
    out << text.str();
    if (!out) {
      std::fprintf(stderr, "apscr align-inclinometer: %s: cannot be written\n", o.output.c_str());
      return 1;
    }
  }
  return kExitOk;
}

}  // namespace

void addAlignCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<AlignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "align-inclinometer",
      "Estimate the fixed roll/pitch offset between the inclinometer and the upward camera "
      "from frames of a mapped landmark, taken with the robot on level floor turning in place "
      "through at least 90 deg (best a full turn, 8 or more frames). Prints one JSON line and "
      "writes the camera file with the offset, which the pose solver then applies.\n\n"
      "Examples:\n"
      "  apscr align-inclinometer --camera camera.yml --map map.yaml --camera-z 1.2 \\\n"
      "        -o camera_aligned.yml turn/*.png\n"
      "  apscr align-inclinometer ... --inclinometer readings.csv turn/*.png   # "
      "image,roll_deg,pitch_deg\n");
  cmd->add_option("--camera", o->camera, "camera file (OpenCV YAML)")->required();
  cmd->add_option("--map", o->map, "landmark map (YAML)")->required();
  cmd->add_option("--camera-z", o->camera_z_m, "camera optical centre above the robot origin, m")
      ->required();
  cmd->add_option("-o,--output", o->output, "write the camera file with the offset here");
  cmd->add_option("--inclinometer", o->inclinometer,
                  "CSV of the inclinometer with each frame (image,roll_deg,pitch_deg); default "
                  "level");
  cmd->add_option("images", o->images, "frames at several headings")->required();
  cmd->callback([o, &exit_code] { exit_code = runAlign(*o); });
}

}  // namespace apscr::cli
