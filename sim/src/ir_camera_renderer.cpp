#include "apscr/sim/ir_camera_renderer.hpp"

#include "apscr/localization/circle_detector.hpp"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace apscr::sim {
namespace {

Eigen::Matrix3d robotRotation(const core::Pose2& pose, const localization::Attitude& a) {
  return (Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(a.pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// What every plate of one frame is drawn with: the camera, its ray table and its pose.
struct FrameView {
  const localization::CameraModel& camera;
  const std::vector<Eigen::Vector2f>& rays;  ///< pixel-corner rays, (width + 1) per row
  Eigen::Matrix3d r;                         ///< world from camera
  Eigen::Vector3d centre;                    ///< the camera's centre, world frame (m)
  int ss;                                    ///< anti-aliasing samples per pixel side
};

/// One landmark's plate as it is drawn. Plate coordinates: ir3x3 lattice units (pitch) from B;
/// circle4x4 cells (side / 4) from the square's corner (0, 0). `marked` is 1 on a bright IR
/// disc, or on the black square outside its white discs.
struct Plate {
  bool circle = false;
  double unit_m = 0.0;
  double lo = 0.0;  ///< the plate's extent along both axes, plate units
  double hi = 0.0;
  double c = 1.0;    ///< cosine of the plate's yaw
  double s = 0.0;    ///< sine of the plate's yaw
  double z_m = 0.0;  ///< height of the plate's plane
  Eigen::Vector3d origin_w = Eigen::Vector3d::Zero();
  std::array<double, 25> ir_radius{};
  std::array<bool, 16> disc{};

  /// Value at one sample and the distance to the nearest boundary there (plate units).
  bool sample(double u, double v, double& edge) const {
    if (!circle) {
      const int ni = static_cast<int>(std::lround(u));
      const int nj = static_cast<int>(std::lround(v));
      if (ni < 0 || ni > 4 || nj < 0 || nj > 4) {
        edge = 0.25;
        return false;
      }
      const double rad = ir_radius[static_cast<std::size_t>(nj * 5 + ni)];
      const double dist = std::hypot(u - ni, v - nj);
      edge = rad > 0.0 ? std::abs(dist - rad)
                       : 0.5 - std::max(std::abs(u - ni), std::abs(v - nj)) + 0.2;
      return dist <= rad;
    }
    const double square_edge =
        std::min({std::abs(u), std::abs(v), std::abs(4.0 - u), std::abs(4.0 - v)});
    if (u < 0.0 || v < 0.0 || u > 4.0 || v > 4.0) {
      edge = square_edge;
      return false;
    }
    const int ci = std::clamp(static_cast<int>(u), 0, 3);
    const int cj = std::clamp(static_cast<int>(v), 0, 3);
    const double dist = std::hypot(u - (ci + 0.5), v - (cj + 0.5));
    constexpr double kDiscRadius = 0.3;  // disc diameter 0.6 cell (the contract)
    const bool has_disc = disc[static_cast<std::size_t>(cj * 4 + ci)];
    edge = std::min(square_edge, has_disc ? std::abs(dist - kDiscRadius) : 0.5);
    return !(has_disc && dist <= kDiscRadius);
  }

  /// Plate coordinates where the ray of normalised position n meets the plate.
  bool rayToPlate(const FrameView& view, const Eigen::Vector2f& n, double& pu, double& pv) const {
    const Eigen::Vector3d d = view.r * Eigen::Vector3d(n.x(), n.y(), 1.0);
    if (d.z() <= 1e-9) return false;
    const double t = (z_m - view.centre.z()) / d.z();
    const Eigen::Vector3d p = view.centre + t * d - origin_w;
    pu = (c * p.x() + s * p.y()) / unit_m;
    pv = (-s * p.x() + c * p.y()) / unit_m;
    return true;
  }
};

/// The plate of landmark `l`, of the circle4x4 family when `circle`.
Plate makePlate(const localization::MapLandmark& l, bool circle) {
  Plate plate;
  plate.circle = circle;
  plate.z_m = l.centre_w.z();
  const double unit_m = circle ? l.size_m / 4.0 : l.size_m;
  plate.unit_m = unit_m;
  plate.lo = circle ? -0.4 : -0.6;
  plate.hi = circle ? 4.4 : 4.6;
  std::array<double, 25>& ir_radius = plate.ir_radius;
  ir_radius[0] = ir_radius[4] = ir_radius[20] = 0.225;  // B (0,0), C (4,0), A (0,4)
  for (int bit = 0; bit < 9; ++bit) {
    if ((l.id >> bit) & 1)
      ir_radius[static_cast<std::size_t>((bit / 3 + 1) * 5 + bit % 3 + 1)] = 0.15;
  }
  if (circle) {
    const auto cells = localization::circle4x4Cells(l.id);
    for (std::size_t k = 0; k < 16; ++k) plate.disc[k] = cells[k];
  }
  const double c = std::cos(l.yaw_rad);
  const double s = std::sin(l.yaw_rad);
  plate.c = c;
  plate.s = s;
  plate.origin_w = l.centre_w + Eigen::Vector3d(c * (-2.0 * unit_m) - s * (-2.0 * unit_m),
                                                s * (-2.0 * unit_m) + c * (-2.0 * unit_m), 0.0);
  return plate;
}

/// A box of pixels, bounds included.
struct PixelBox {
  int x0 = 0;
  int y0 = 0;
  int x1 = -1;
  int y1 = -1;
};

/// The plate's box in the image, from its corners, clipped to the image; false when none of it
/// is in view.
bool plateBox(const FrameView& view, const Plate& plate, PixelBox& box) {
  const int width = view.camera.width_px;
  const int height = view.camera.height_px;
  const double unit_m = plate.unit_m;
  const double c = plate.c;
  const double s = plate.s;
  int x0 = width, y0 = height, x1 = -1, y1 = -1;
  bool any = false;
  for (const double i : {plate.lo, plate.hi}) {
    for (const double j : {plate.lo, plate.hi}) {
      const Eigen::Vector3d corner =
          plate.origin_w +
          Eigen::Vector3d(c * i * unit_m - s * j * unit_m, s * i * unit_m + c * j * unit_m, 0.0);
      const auto px = view.camera.project(view.r.transpose() * (corner - view.centre));
      if (!px) continue;
      any = true;
      x0 = std::min(x0, static_cast<int>(std::floor(px->x())) - 2);
      y0 = std::min(y0, static_cast<int>(std::floor(px->y())) - 2);
      x1 = std::max(x1, static_cast<int>(std::ceil(px->x())) + 2);
      y1 = std::max(y1, static_cast<int>(std::ceil(px->y())) + 2);
    }
  }
  if (!any) return false;
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width - 1);
  y1 = std::min(y1, height - 1);
  if (x0 > x1 || y0 > y1) return false;
  box = {x0, y0, x1, y1};
  return true;
}

/// Draws the plate into `coverage` (the marked share of each pixel of `box`, kept where it is
/// larger than what is there).
void drawPlate(const FrameView& view, const Plate& plate, const PixelBox& box, cv::Mat& coverage) {
  const int grid_w = view.camera.width_px + 1;
  const int ss = view.ss;
  const std::vector<Eigen::Vector2f>& rays = view.rays;
  for (int v = box.y0; v <= box.y1; ++v) {
    float* out = coverage.ptr<float>(v);
    for (int u = box.x0; u <= box.x1; ++u) {
      // Bilinear interpolation of the plate position between the pixel's four corner rays.
      std::array<double, 4> ci{}, cj{};
      const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(grid_w) +
                               static_cast<std::size_t>(u);
      if (!plate.rayToPlate(view, rays[base], ci[0], cj[0]) ||
          !plate.rayToPlate(view, rays[base + 1], ci[1], cj[1]) ||
          !plate.rayToPlate(view, rays[base + static_cast<std::size_t>(grid_w)], ci[2], cj[2]) ||
          !plate.rayToPlate(view, rays[base + static_cast<std::size_t>(grid_w) + 1], ci[3],
                            cj[3])) {
        continue;
      }
      const double mid_i = 0.25 * (ci[0] + ci[1] + ci[2] + ci[3]);
      const double mid_j = 0.25 * (cj[0] + cj[1] + cj[2] + cj[3]);
      const double pixel_size =
          std::hypot(ci[1] - ci[0], cj[1] - cj[0]) + std::hypot(ci[2] - ci[0], cj[2] - cj[0]);
      double edge = 0.0;
      const bool mid_marked = plate.sample(mid_i, mid_j, edge);
      float value = mid_marked ? 1.0f : 0.0f;
      if (edge <= pixel_size) {  // a boundary crosses the pixel: anti-alias it
        int hits = 0;
        // An n-rooks pattern: ss * ss distinct offsets along each axis, so an edge along a
        // row or column is not quantised to 1 / ss of a pixel.
        for (int sy = 0; sy < ss; ++sy) {
          for (int sx = 0; sx < ss; ++sx) {
            const double fx = (sx + (sy + 0.5) / ss) / ss;
            const double fy = (sy + (sx + 0.5) / ss) / ss;
            const double si =
                (1 - fy) * ((1 - fx) * ci[0] + fx * ci[1]) + fy * ((1 - fx) * ci[2] + fx * ci[3]);
            const double sj =
                (1 - fy) * ((1 - fx) * cj[0] + fx * cj[1]) + fy * ((1 - fx) * cj[2] + fx * cj[3]);
            double unused = 0.0;
            if (plate.sample(si, sj, unused)) ++hits;
          }
        }
        value = static_cast<float>(hits) / static_cast<float>(ss * ss);
      }
      out[u] = std::max(out[u], value);
    }
  }
}

/// Step 2. Distractors: lamps (round, larger than any mark) and glints (long thin streaks), placed
/// off the landmarks' plates unless asked otherwise (a lamp in front of a plate hides it).
void drawDistractors(const IrRenderOptions& options, const std::vector<cv::Rect>& plates_px,
                     int width, int height, cv::RNG& rng, cv::Mat& coverage) {
  const auto clear = [&](const cv::Rect& box) {
    if (!options.distractors_off_plates) return true;
    return std::none_of(plates_px.begin(), plates_px.end(),
                        [&](const cv::Rect& p) { return (p & box).area() > 0; });
  };
  constexpr int kPlacementTries = 50;
  // A round distractor of a radius in [min_r, max_r) pixels, where it may go.
  const auto placeDisc = [&](int min_r, int max_r, double level) {
    for (int attempt = 0; attempt < kPlacementTries; ++attempt) {
      const cv::Point centre_px(rng.uniform(0, width), rng.uniform(0, height));
      const int radius_px = rng.uniform(min_r, max_r);
      const cv::Rect box(centre_px.x - radius_px - 3, centre_px.y - radius_px - 3,
                         2 * radius_px + 7, 2 * radius_px + 7);
      if (!clear(box)) continue;
      cv::circle(coverage, centre_px, radius_px, cv::Scalar(level), cv::FILLED, cv::LINE_AA);
      return;
    }
  };
  for (int k = 0; k < options.lamps; ++k) {
    placeDisc(std::max(8, width / 40), std::max(9, width / 15), 1.2);
  }
  for (int k = 0; k < options.glints; ++k) {
    for (int attempt = 0; attempt < kPlacementTries; ++attempt) {
      const cv::Point a(rng.uniform(0, width), rng.uniform(0, height));
      const double angle = rng.uniform(0.0, CV_PI);
      const double length = rng.uniform(width / 20.0, width / 6.0);
      const cv::Point b(a.x + static_cast<int>(length * std::cos(angle)),
                        a.y + static_cast<int>(length * std::sin(angle)));
      const cv::Rect box = cv::Rect(a, b) + cv::Size(1, 1);
      if (!clear(cv::Rect(box.x - 4, box.y - 4, box.width + 8, box.height + 8))) continue;
      cv::line(coverage, a, b, cv::Scalar(1.0), 2, cv::LINE_AA);
      break;
    }
  }

  for (int k = 0; k < options.dots; ++k) {
    placeDisc(std::max(1, width / 300), std::max(2, width / 140), 1.0);
  }
}

/// Step 3: the frame's grey levels, `coverage` under the scene's light, into `image`.
void lightFrame(const localization::CameraModel& camera, const IrRenderOptions& options,
                const cv::Mat& coverage, cv::Mat& image) {
  const int width = camera.width_px;
  const int height = camera.height_px;
  const bool white_ceiling = options.scene == CameraScene::WhiteCeiling;
  const double half_diag2 =
      0.25 * (static_cast<double>(width) * width + static_cast<double>(height) * height);
  const double sc = std::cos(options.shadow_angle_rad);
  const double sn = std::sin(options.shadow_angle_rad);
  for (int v = 0; v < height; ++v) {
    const float* cov = coverage.ptr<float>(v);
    float* out = image.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      const double du = u - camera.cx;
      const double dv = v - camera.cy;
      const double fall =
          1.0 - options.vignetting * std::min(1.0, (du * du + dv * dv) / half_diag2);
      const double ambient = options.background + options.ambient_gradient * u / width;
      if (white_ceiling) {
        const bool shaded =
            options.shadow_depth > 0.0 && (du * sc + dv * sn) > options.shadow_offset_px;
        const double light = (options.ceiling_level * fall + options.ambient_gradient * u / width) *
                             (shaded ? 1.0 - options.shadow_depth : 1.0);
        out[u] = static_cast<float>(light * (1.0 - cov[u] * (1.0 - options.black_reflectance)));
      } else {
        out[u] = static_cast<float>(ambient + cov[u] * (options.mark_level * fall - ambient));
      }
    }
  }
}

}  // namespace

IrCameraRenderer::IrCameraRenderer(const localization::CameraModel& camera,
                                   localization::LandmarkMap map)
    : camera_(camera), map_(std::move(map)) {
  // Rays of the pixel-corner grid: corner (u, v) is at pixel position (u - 0.5, v - 0.5).
  const int w = camera_.width_px + 1;
  const int h = camera_.height_px + 1;
  rays_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      rays_[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) +
            static_cast<std::size_t>(u)] =
          camera_.undistortToNormalized({u - 0.5, v - 0.5}).cast<float>();
    }
  }
}

std::optional<Eigen::Vector2d> IrCameraRenderer::projectWorld(
    const Eigen::Vector3d& world, const core::Pose2& pose, const localization::Attitude& attitude,
    double camera_z_m) const {
  const Eigen::Matrix3d r = robotRotation(pose, attitude);
  const Eigen::Vector3d centre =
      Eigen::Vector3d(pose.x_m, pose.y_m, 0.0) + r * Eigen::Vector3d(0, 0, camera_z_m);
  return camera_.project(r.transpose() * (world - centre));
}

cv::Mat IrCameraRenderer::render(const core::Pose2& pose, const localization::Attitude& attitude,
                                 double camera_z_m, const IrRenderOptions& options) const {
  const int width = camera_.width_px;
  const int height = camera_.height_px;
  cv::Mat coverage(height, width, CV_32F, cv::Scalar(0.0f));
  const Eigen::Matrix3d r = robotRotation(pose, attitude);
  const Eigen::Vector3d centre =
      Eigen::Vector3d(pose.x_m, pose.y_m, 0.0) + r * Eigen::Vector3d(0, 0, camera_z_m);
  const int ss = std::max(1, options.supersample);
  const FrameView view{camera_, rays_, r, centre, ss};
  std::vector<cv::Rect> plates_px;  // where distractors may not go

  // Step 1. The landmarks' plates, as the share of each pixel that is marked.
  const bool white_ceiling = options.scene == CameraScene::WhiteCeiling;
  for (const auto& l : map_.landmarks()) {
    const bool circle = l.family == localization::LandmarkFamily::Circle4x4;
    if (circle != white_ceiling) continue;  // each camera sees its own family
    if (l.centre_w.z() <= centre.z()) continue;
    const Plate plate = makePlate(l, circle);
    PixelBox box;
    if (!plateBox(view, plate, box)) continue;
    plates_px.emplace_back(cv::Point(box.x0 - 8, box.y0 - 8), cv::Point(box.x1 + 9, box.y1 + 9));
    drawPlate(view, plate, box, coverage);
  }

  // Step 2. Distractors.
  cv::RNG rng(options.seed);
  drawDistractors(options, plates_px, width, height, rng, coverage);

  // Step 3. Light. IR: the projector's light reflected by the discs falls off towards the
  // corners (vignetting) over uneven ambient infrared. White ceiling: the hall's light on the
  // ceiling, with vignetting, a gradient, and a partial shadow across part of the view; the
  // markers' black squares reflect little of it. Then (Step 4) the optics' blur and the
  // sensor's noise.
  cv::Mat image(height, width, CV_32F);
  lightFrame(camera_, options, coverage, image);

  // Step 4. The optics' blur and the sensor's noise.
  if (options.blur_sigma_px > 0.0)
    cv::GaussianBlur(image, image, cv::Size(0, 0), options.blur_sigma_px);
  if (options.noise_sigma > 0.0) {
    cv::Mat noise(height, width, CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
    image += noise;
  }
  cv::Mat out;
  image.convertTo(out, CV_8U);  // rounds and saturates to 0..255
  return out;
}

}  // namespace apscr::sim
