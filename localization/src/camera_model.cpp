#include "apscr/localization/camera_model.hpp"

#include <yaml-cpp/yaml.h>
#include <opencv2/core.hpp>

#include <Eigen/LU>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace apscr::localization {

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_camera) const {
  if (!(p_camera.z() > 0.0)) return std::nullopt;
  const double x = p_camera.x() / p_camera.z();
  const double y = p_camera.y() / p_camera.z();
  const auto [k1, k2, p1, p2, k3] = distortion;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  return Eigen::Vector2d{fx * xd + cx, fy * yd + cy};
}

Eigen::Vector2d CameraModel::undistortToNormalized(const Eigen::Vector2d& pixel) const {
  // Newton's method on the distortion function, started at the distorted point: converges
  // in a few steps even near the border of a wide-angle lens.
  const Eigen::Vector2d target{(pixel.x() - cx) / fx, (pixel.y() - cy) / fy};
  const auto [k1, k2, p1, p2, k3] = distortion;
  Eigen::Vector2d n = target;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const double x = n.x();
    const double y = n.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);
    const Eigen::Vector2d f{x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x) - target.x(),
                            y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y - target.y()};
    if (f.squaredNorm() < 1e-30) break;
    Eigen::Matrix2d j;
    j(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
    j(0, 1) = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    j(1, 0) = j(0, 1);
    j(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
    const double det = j.determinant();
    if (std::abs(det) < 1e-12) break;  // outside the lens model's invertible region
    n -= j.inverse() * f;
  }
  return n;
}

std::string CameraModel::validate() const {
  if (width_px <= 0 || height_px <= 0) return "image_width and image_height must be positive";
  for (const double v : {fx, fy, cx, cy}) {
    if (!std::isfinite(v)) return "camera_matrix holds a non-finite value";
  }
  if (fx <= 0.0 || fy <= 0.0) return "camera_matrix focal lengths (fx, fy) must be positive";
  for (const double v : distortion) {
    if (!std::isfinite(v)) return "distortion_coefficients holds a non-finite value";
  }
  return {};
}

namespace {

// The camera file is read with yaml-cpp rather than cv::FileStorage: OpenCV 4.6's parser
// loops forever, aborts or allocates gigabytes on some corrupt files (found by fuzz_camera).
// The form is the one cv::FileStorage writes: a "%YAML:1.0" line, then plain YAML with
// !!opencv-matrix maps of rows, cols, dt and data.

int readPositiveInt(const YAML::Node& root, const char* key, const std::string& origin) {
  const YAML::Node node = root[key];
  if (!node) throw CameraFileError(origin + ": missing key '" + key + "'");
  int value = 0;
  try {
    if (!node.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    value = node.as<int>();
  } catch (const YAML::Exception&) {
    throw CameraFileError(origin + ": '" + key + "' must be an integer");
  }
  if (value <= 0) throw CameraFileError(origin + ": '" + key + "' must be positive");
  return value;
}

// An optional angle in degrees (at most 10), returned in radians; 0 when absent.
double readOptionalDegrees(const YAML::Node& root, const char* key, const std::string& origin) {
  const YAML::Node node = root[key];
  if (!node) return 0.0;
  double deg = 0.0;
  try {
    if (!node.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    deg = node.as<double>();
  } catch (const YAML::Exception&) {
    throw CameraFileError(origin + ": '" + key + "' must be a number of degrees");
  }
  if (!std::isfinite(deg) || std::abs(deg) > 10.0) {
    throw CameraFileError(origin + ": '" + key + "' must be within +-10 degrees");
  }
  return deg * M_PI / 180.0;
}

// A matrix's elements, row-major, after checking its declared shape.
std::vector<double> readMatrix(const YAML::Node& root, const char* key, const std::string& origin,
                               int& rows, int& cols) {
  constexpr int kMaxDim = 16;
  const YAML::Node node = root[key];
  if (!node) throw CameraFileError(origin + ": missing key '" + key + "'");
  const std::string where = origin + ": '" + key + "'";
  if (!node.IsMap() || !node["rows"] || !node["cols"] || !node["data"]) {
    throw CameraFileError(where + " must be an opencv-matrix (rows, cols, dt, data)");
  }
  try {
    rows = node["rows"].as<int>();
    cols = node["cols"].as<int>();
  } catch (const YAML::Exception&) {
    throw CameraFileError(where + " has a malformed shape: rows and cols must be integers");
  }
  const YAML::Node data = node["data"];
  if (rows < 1 || cols < 1 || rows > kMaxDim || cols > kMaxDim || !data.IsSequence() ||
      data.size() != static_cast<std::size_t>(rows * cols)) {
    throw CameraFileError(where + " has a malformed shape or data");
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < data.size(); ++i) {
    double v = 0.0;
    try {
      v = data[i].as<double>();
    } catch (const YAML::Exception&) {
      throw CameraFileError(where + " element " + std::to_string(i) + " is not a number");
    }
    if (!std::isfinite(v)) {
      throw CameraFileError(where + " element " + std::to_string(i) + " is not finite");
    }
    values.push_back(v);
  }
  return values;
}

CameraModel parseText(std::string text, const std::string& origin) {
  if (text.rfind("%YAML:", 0) == 0) {
    // OpenCV's header is not a YAML directive; the document starts after it.
    const auto eol = text.find('\n');
    text.erase(0, eol == std::string::npos ? text.size() : eol + 1);
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw CameraFileError(origin + ": not an OpenCV YAML file: " + e.what());
  }
  if (!root.IsMap()) throw CameraFileError(origin + ": the top level is not a mapping of keys");
  CameraModel cam;
  cam.width_px = readPositiveInt(root, "image_width", origin);
  cam.height_px = readPositiveInt(root, "image_height", origin);
  int rows = 0;
  int cols = 0;
  const std::vector<double> k = readMatrix(root, "camera_matrix", origin, rows, cols);
  if (rows != 3 || cols != 3) throw CameraFileError(origin + ": 'camera_matrix' must be 3 x 3");
  cam.fx = k[0];
  cam.cx = k[2];
  cam.fy = k[4];
  cam.cy = k[5];
  const std::vector<double> d = readMatrix(root, "distortion_coefficients", origin, rows, cols);
  if (rows * cols != 5 || (rows != 1 && cols != 1)) {
    throw CameraFileError(origin + ": 'distortion_coefficients' must be 5 x 1 or 1 x 5");
  }
  for (std::size_t i = 0; i < 5; ++i) cam.distortion[i] = d[i];
  cam.inclinometer_offset_roll_rad =
      readOptionalDegrees(root, "inclinometer_offset_roll_deg", origin);
  cam.inclinometer_offset_pitch_rad =
      readOptionalDegrees(root, "inclinometer_offset_pitch_deg", origin);
  if (const std::string why = cam.validate(); !why.empty()) {
    throw CameraFileError(origin + ": " + why);
  }
  return cam;
}

}  // namespace

CameraModel parseCameraYaml(const std::string& text, const std::string& origin) {
  return parseText(text, origin);
}

CameraModel readCameraFile(const std::filesystem::path& path) {
  const std::string origin = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw CameraFileError(origin + ": no such file");
  }
  std::ifstream in(path);
  if (!in) throw CameraFileError(origin + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseText(ss.str(), origin);
}

void writeCameraFile(const std::filesystem::path& path, const CameraModel& camera) {
  cv::FileStorage fs(path.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!fs.isOpened()) throw CameraFileError(path.string() + ": cannot be written");
  fs << "image_width" << camera.width_px << "image_height" << camera.height_px;
  const cv::Mat k =
      (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  fs << "camera_matrix" << k;
  cv::Mat d(5, 1, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = camera.distortion[static_cast<std::size_t>(i)];
  fs << "distortion_coefficients" << d;
  if (camera.inclinometer_offset_roll_rad != 0.0 || camera.inclinometer_offset_pitch_rad != 0.0) {
    fs << "inclinometer_offset_roll_deg" << camera.inclinometer_offset_roll_rad * 180.0 / M_PI;
    fs << "inclinometer_offset_pitch_deg" << camera.inclinometer_offset_pitch_rad * 180.0 / M_PI;
  }
}

}  // namespace apscr::localization
