#pragma once
// Shared scenes of the ir3x3 tests and benchmarks: a camera, a map, and rendering helpers.

#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/landmark_map.hpp"

namespace apscr::test {

/// A 1280x960 (scale 1) or 640x480 (scale 0.5) upward camera with mild barrel distortion.
inline localization::CameraModel testCamera(double scale = 1.0) {
  localization::CameraModel c;
  c.width_px = static_cast<int>(1280 * scale);
  c.height_px = static_cast<int>(960 * scale);
  c.fx = 1000.0 * scale;
  c.fy = 1000.0 * scale;
  c.cx = 639.5 * scale + 3.0 * scale;
  c.cy = 479.5 * scale - 2.0 * scale;
  c.distortion = {-0.12, 0.03, 0.0004, -0.0003, 0.0};
  return c;
}

/// One ir3x3 landmark (pitch 0.1 m) at (x, y, z) with yaw.
inline localization::MapLandmark irLandmark(int id, double x, double y, double z, double yaw_rad,
                                            double pitch_m = 0.10) {
  localization::MapLandmark l;
  l.id = id;
  l.family = localization::LandmarkFamily::Ir3x3;
  l.centre_w = {x, y, z};
  l.yaw_rad = yaw_rad;
  l.size_m = pitch_m;
  return l;
}

}  // namespace apscr::test
