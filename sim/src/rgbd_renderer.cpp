#include "apscr/sim/rgbd_renderer.hpp"

#include "apscr/localization/camera_source.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace apscr::sim {
namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A mosaic of cells `cell_m` across with a grey level each, a second finer mosaic over it,
// on surface coordinates (u, v): corners and blobs for the features, fixed in the world.
double texture(double u, double v, double cell_m, std::uint64_t surface, double base,
               double contrast) {
  const auto cell = [&](double scale, std::uint64_t salt) {
    const auto iu = static_cast<std::int64_t>(std::floor(u / scale));
    const auto iv = static_cast<std::int64_t>(std::floor(v / scale));
    const std::uint64_t h = mix(static_cast<std::uint64_t>(iu) * 0x1f1f1f1fULL ^
                                mix(static_cast<std::uint64_t>(iv)) ^ (surface << 40) ^ salt);
    return static_cast<double>(h & 0xffff) / 65535.0 - 0.5;
  };
  return base + contrast * (cell(cell_m, 1) + 0.5 * cell(cell_m * 0.37, 2));
}

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  double gray = 0.0;
  int surface = 0;
};

// Each surface's colour, scaled to luminance 1 (0.299 R + 0.587 G + 0.114 B): 0 nothing,
// 1 concrete floor, 2 the fence's yellow paint, 3 steel columns, 4 the wall, 5 the hot strip,
// 6 the conveyor's rollers, 7 end walls, 8 the roof.
constexpr std::array<double, 3> tint(double r, double g, double b) {
  const double y = 0.299 * r + 0.587 * g + 0.114 * b;
  return {r / y, g / y, b / y};
}
constexpr std::array<std::array<double, 3>, 9> kTints{
    tint(1, 1, 1),         tint(1.0, 0.97, 0.9), tint(1.0, 0.8, 0.15),
    tint(0.7, 0.75, 0.85), tint(0.9, 0.92, 1.0), tint(1.0, 0.45, 0.15),
    tint(0.8, 0.8, 0.8),   tint(0.85, 0.9, 1.0), tint(0.9, 0.9, 0.95)};

}  // namespace

Eigen::Isometry3d RgbdMount::robotFromCamera() const {
  return localization::forwardCameraMount(position_m, tilt_down_rad);
}

Eigen::Vector3d RgbdMount::upInCamera() const {
  return robotFromCamera().rotation().transpose() * Eigen::Vector3d::UnitZ();
}

localization::CameraModel RgbdRenderer::defaultCamera() {
  localization::CameraModel c;
  c.width_px = 320;
  c.height_px = 240;
  c.fx = 260.0;
  c.fy = 260.0;
  c.cx = 159.5;
  c.cy = 119.5;
  return c;
}

RgbdRenderer::RgbdRenderer(const localization::CameraModel& camera, const core::PlantLayout& layout,
                           const RgbdMount& mount)
    : camera_(camera), layout_(layout), mount_(mount) {}

localization::RgbdImages RgbdRenderer::render(const core::Pose2& pose, std::uint64_t frame_index,
                                              const RgbdRenderOptions& options) const {
  localization::RgbdImages out;
  out.width = camera_.width_px;
  out.height = camera_.height_px;
  out.metres_per_unit = 0.001;
  out.gray.assign(static_cast<std::size_t>(out.width * out.height), 0);
  out.depth.assign(out.gray.size(), 0);
  out.rgb.assign(out.gray.size() * 3, 0);
  Eigen::Isometry3d world_from_robot = Eigen::Isometry3d::Identity();
  world_from_robot.linear() =
      Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_from_robot.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  const Eigen::Isometry3d world_from_camera = world_from_robot * mount_.robotFromCamera();
  const Eigen::Vector3d o = world_from_camera.translation();
  const Eigen::Matrix3d r = world_from_camera.rotation();
  std::mt19937_64 rng(mix(options.seed ^ mix(frame_index)));
  std::normal_distribution<double> unit(0.0, 1.0);

  // The scene's surfaces, world frame (z up). Heights are the plant's usual ones.
  const core::PlantLayout& l = layout_;
  const double fence_top = 0.45;
  const double conveyor_top = 0.55;
  const double strip_top = conveyor_top + 0.15;
  const double wall_y = l.robot_lane_y_m - 3.0;  // the hall's side wall, across the lane
  const double beam_y = l.fence_y_m + 0.02;
  const double far_wall_y = l.conveyor.max_y_m + 2.5;
  const double far_x = l.conveyor.max_x_m + 8.0;
  const double near_x = l.conveyor.min_x_m - 8.0;
  const double ceiling = 9.0;

  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const Eigen::Vector3d ray_c((x - camera_.cx) / camera_.fx, (y - camera_.cy) / camera_.fy,
                                  1.0);
      const Eigen::Vector3d d = r * ray_c;  // not normalised: t is then the camera-frame depth
      Hit hit;
      int surface = 0;  // of the last tex() call: consider() takes it with the grey it made
      const auto tex = [&](double u, double v, double cell_m, int id, double base,
                           double contrast) {
        surface = id;
        return texture(u, v, cell_m, static_cast<std::uint64_t>(id), base, contrast);
      };
      const auto consider = [&](double t, double gray) {
        if (t > 1e-3 && t < hit.t) {
          hit.t = t;
          hit.gray = gray;
          hit.surface = surface;
        }
      };
      // Floor (concrete), z = 0.
      if (d.z() < 0.0) {
        const double t = -o.z() / d.z();
        const Eigen::Vector3d p = o + t * d;
        const bool under_conveyor = p.y() > l.fence_y_m && p.y() < l.conveyor.max_y_m;
        if (!under_conveyor) consider(t, tex(p.x(), p.y(), 0.09, 1, 120.0, 70.0));
      }
      // Guide fence face (painted steel with bolts), y = fence_y, facing the lane.
      if (std::abs(d.y()) > 1e-9) {
        const double t = (l.fence_y_m - o.y()) / d.y();
        const Eigen::Vector3d p = o + t * d;
        if (p.z() >= 0.0 && p.z() <= fence_top && p.x() >= l.conveyor.min_x_m &&
            p.x() <= l.conveyor.max_x_m) {
          const double bolt =
              (std::fmod(std::abs(p.x()), 0.25) < 0.03 && std::abs(p.z() - 0.3) < 0.03) ? -60.0
                                                                                        : 0.0;
          consider(t, tex(p.x(), p.z(), 0.06, 2, 150.0, 60.0) + bolt);
        }
        // The side wall (concrete with panel joints), y = wall_y.
        const double tw = (wall_y - o.y()) / d.y();
        const Eigen::Vector3d pw = o + tw * d;
        if (pw.z() >= 0.0 && pw.z() <= ceiling) {
          const bool column = std::fmod(std::abs(pw.x()) + 0.4, 6.0) < 0.8;
          consider(tw, tex(pw.x(), pw.z(), column ? 0.05 : 0.15, column ? 3 : 4,
                           column ? 90.0 : 140.0, 80.0));
        }
        // The conveyor's side beam just behind the fence, up to the rollers.
        const double tb = (beam_y - o.y()) / d.y();
        const Eigen::Vector3d pb = o + tb * d;
        if (pb.z() >= 0.0 && pb.z() <= conveyor_top && pb.x() >= l.conveyor.min_x_m &&
            pb.x() <= l.conveyor.max_x_m) {
          consider(tb, tex(pb.x(), pb.z(), 0.08, 6, 70.0, 40.0));
        }
        // The strip's near edge, glowing, on the rollers.
        const double ts = (l.strip.min_y_m - o.y()) / d.y();
        const Eigen::Vector3d ps = o + ts * d;
        if (ps.z() >= conveyor_top && ps.z() <= strip_top && ps.x() >= l.strip.min_x_m &&
            ps.x() <= l.strip.max_x_m) {
          consider(ts, tex(ps.x(), ps.z(), 0.05, 5, 210.0, 40.0));
        }
        // The hall's far wall, beyond the conveyor.
        const double tf = (far_wall_y - o.y()) / d.y();
        const Eigen::Vector3d pf = o + tf * d;
        if (pf.z() >= 0.0 && pf.z() <= ceiling)
          consider(tf, tex(pf.x(), pf.z(), 0.2, 4, 120.0, 70.0));
      }
      // Conveyor top beyond the fence, and the strip on it (hot steel: bright, scaled).
      if (d.z() < 0.0 || o.z() < strip_top) {
        for (const auto& [height, is_strip] :
             {std::pair{strip_top, true}, std::pair{conveyor_top, false}}) {
          if (std::abs(d.z()) < 1e-9) continue;
          const double t = (height - o.z()) / d.z();
          const Eigen::Vector3d p = o + t * d;
          const bool on_strip = p.x() >= l.strip.min_x_m && p.x() <= l.strip.max_x_m &&
                                p.y() >= l.strip.min_y_m && p.y() <= l.strip.max_y_m;
          const bool on_conveyor = p.x() >= l.conveyor.min_x_m && p.x() <= l.conveyor.max_x_m &&
                                   p.y() >= l.fence_y_m && p.y() <= l.conveyor.max_y_m;
          if (is_strip && on_strip) consider(t, tex(p.x(), p.y(), 0.12, 5, 200.0, 50.0));
          if (!is_strip && on_conveyor && !on_strip) {
            const double roller = std::fmod(std::abs(p.x()), 0.4) < 0.2 ? 30.0 : -30.0;
            consider(t, tex(p.x(), p.y(), 0.2, 6, 100.0, 30.0) + roller);
          }
        }
      }
      // End walls and the ceiling.
      if (std::abs(d.x()) > 1e-9) {
        for (const double wall_x : {far_x, near_x}) {
          const double t = (wall_x - o.x()) / d.x();
          const Eigen::Vector3d p = o + t * d;
          if (p.z() >= 0.0 && p.z() <= ceiling) consider(t, tex(p.y(), p.z(), 0.3, 7, 130.0, 70.0));
        }
      }
      if (d.z() > 0.0)
        consider((ceiling - o.z()) / d.z(),
                 tex(o.x() + (ceiling - o.z()) / d.z() * d.x(), 0.0, 0.5, 8, 60.0, 20.0));
      if (!std::isfinite(hit.t)) continue;
      const std::size_t i = static_cast<std::size_t>(y * out.width + x);
      const double shade = 1.0 / (1.0 + 0.02 * hit.t);  // falling light with distance
      const double level = hit.gray * shade + options.gray_noise_sigma * unit(rng);
      out.gray[i] = static_cast<std::uint8_t>(std::clamp(level, 0.0, 255.0));
      // Colour: the grey level times the surface's tint (of luminance 1, so the grey image is
      // the colour image's luminance).
      const std::array<double, 3>& tint = kTints[static_cast<std::size_t>(hit.surface)];
      for (int c = 0; c < 3; ++c) {
        out.rgb[3 * i + static_cast<std::size_t>(c)] =
            static_cast<std::uint8_t>(std::clamp(level * tint[c], 0.0, 255.0));
      }
      const double z = hit.t;  // camera-frame depth, as the ray's z component is 1
      if (z <= options.max_range_m) {
        const double noisy = z + options.depth_noise_per_m * z * z * unit(rng);
        out.depth[i] =
            static_cast<std::uint16_t>(std::clamp(std::lround(noisy * 1000.0), 1L, 65535L));
      }
    }
  }
  return out;
}

}  // namespace apscr::sim
