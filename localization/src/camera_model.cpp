#include "apscr/localization/camera_model.hpp"

#include <opencv2/core.hpp>

#include <Eigen/LU>

#include <cmath>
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

int readPositiveInt(const cv::FileNode& root, const char* key, const std::string& origin) {
  const cv::FileNode node = root[key];
  if (node.empty()) throw CameraFileError(origin + ": missing key '" + key + "'");
  if (!node.isInt()) throw CameraFileError(origin + ": '" + key + "' must be an integer");
  const int value = static_cast<int>(node);
  if (value <= 0) throw CameraFileError(origin + ": '" + key + "' must be positive");
  return value;
}

cv::Mat readMatrix(const cv::FileNode& root, const char* key, const std::string& origin) {
  const cv::FileNode node = root[key];
  if (node.empty()) throw CameraFileError(origin + ": missing key '" + key + "'");
  if (!node.isMap() || node["rows"].empty() || node["data"].empty()) {
    throw CameraFileError(origin + ": '" + key + "' must be an opencv-matrix");
  }
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    throw CameraFileError(origin + ": '" + key + "' is not a readable matrix: " + e.what());
  }
  if (m.empty()) throw CameraFileError(origin + ": '" + key + "' is empty");
  m.convertTo(m, CV_64F);
  for (int i = 0; i < m.rows * m.cols; ++i) {
    if (!std::isfinite(m.at<double>(i))) {
      throw CameraFileError(origin + ": '" + key + "' element " + std::to_string(i) +
                            " is not finite");
    }
  }
  return m;
}

CameraModel readFromStorage(cv::FileStorage& fs, const std::string& origin) {
  const cv::FileNode root = fs.root();
  CameraModel cam;
  cam.width_px = readPositiveInt(root, "image_width", origin);
  cam.height_px = readPositiveInt(root, "image_height", origin);
  const cv::Mat k = readMatrix(root, "camera_matrix", origin);
  if (k.rows != 3 || k.cols != 3) throw CameraFileError(origin + ": 'camera_matrix' must be 3 x 3");
  cam.fx = k.at<double>(0, 0);
  cam.fy = k.at<double>(1, 1);
  cam.cx = k.at<double>(0, 2);
  cam.cy = k.at<double>(1, 2);
  const cv::Mat d = readMatrix(root, "distortion_coefficients", origin);
  if (d.rows * d.cols != 5 || (d.rows != 1 && d.cols != 1)) {
    throw CameraFileError(origin + ": 'distortion_coefficients' must be 5 x 1 or 1 x 5");
  }
  for (int i = 0; i < 5; ++i) cam.distortion[static_cast<std::size_t>(i)] = d.at<double>(i);
  if (const std::string why = cam.validate(); !why.empty()) {
    throw CameraFileError(origin + ": " + why);
  }
  return cam;
}

}  // namespace

CameraModel parseCameraYaml(const std::string& text, const std::string& origin) {
  cv::FileStorage fs;
  try {
    if (!fs.open(text,
                 cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML)) {
      throw CameraFileError(origin + ": not an OpenCV YAML file");
    }
  } catch (const cv::Exception& e) {
    throw CameraFileError(origin + ": not an OpenCV YAML file: " + e.msg);
  }
  return readFromStorage(fs, origin);
}

CameraModel readCameraFile(const std::filesystem::path& path) {
  const std::string origin = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw CameraFileError(origin + ": no such file");
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(origin, cv::FileStorage::READ)) throw CameraFileError(origin + ": cannot be read");
  } catch (const cv::Exception& e) {
    throw CameraFileError(origin + ": not an OpenCV YAML file: " + e.msg);
  }
  return readFromStorage(fs, origin);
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
}

}  // namespace apscr::localization
