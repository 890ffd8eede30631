#include "apscr/localization/pose_solver.hpp"

#include "apscr/localization/landmark_ids.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <cstdio>

namespace apscr::localization {
namespace {

// ", one flip (bit b) from mapped ID M" (or "N flips (bits ...)") for the first other ID of
// the map that flipping only bits among `bits` gives; empty when none does.
std::string flipsTo(const LandmarkObservation& o, const LandmarkMap& map, std::uint32_t bits) {
  const std::uint32_t mask = bits & ((1U << idBits(o.family)) - 1U);
  if (mask == 0) return {};
  for (const MapLandmark& l : map.landmarks()) {
    if (l.family != o.family || l.id == o.id) continue;
    const auto diff = static_cast<std::uint32_t>(l.id ^ o.id);
    if ((diff & ~mask) != 0) continue;
    std::string which;
    for (int bit = 0; bit < idBits(o.family); ++bit) {
      if (((diff >> bit) & 1U) != 0) which += (which.empty() ? "" : ", ") + std::to_string(bit);
    }
    const int n = hammingDistance(l.id, o.id);
    return ", " + (n == 1 ? std::string("one flip (bit ") : std::to_string(n) + " flips (bits ") +
           which + ") from mapped ID " + std::to_string(l.id) + ": not used";
  }
  return {};
}

// ", one flip (bit b) from mapped ID M" for an unmapped ID one bit from a mapped one (the
// inspector's hint that a disc may have been lost or added); empty otherwise.
std::string nearestMapped(const LandmarkObservation& o, const LandmarkMap& map) {
  for (int bit = 0; bit < idBits(o.family); ++bit) {
    const int other = o.id ^ (1 << bit);
    if (map.find(o.family, other) != nullptr) {
      return ", one flip (bit " + std::to_string(bit) + ") from mapped ID " + std::to_string(other);
    }
  }
  return {};
}

Eigen::Matrix3d tiltRotation(const Attitude& a) {
  return (Eigen::AngleAxisd(a.pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Predicted normalised ray of world point `world` for robot pose (x, y, yaw).
std::optional<Eigen::Vector2d> predict(const Eigen::Vector3d& world, const Eigen::Vector3d& params,
                                       const Eigen::Matrix3d& tilt_t, double camera_z_m) {
  const double c = std::cos(params.z());
  const double s = std::sin(params.z());
  const Eigen::Vector3d d = world - Eigen::Vector3d(params.x(), params.y(), 0.0);
  const Eigen::Vector3d q{c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};  // Rz(yaw)^T d
  const Eigen::Vector3d p = tilt_t * q - Eigen::Vector3d(0.0, 0.0, camera_z_m);
  if (p.z() <= 1e-6) return std::nullopt;
  return Eigen::Vector2d{p.x() / p.z(), p.y() / p.z()};
}

// Residuals in pixels (normalised error times the focal length).
bool residuals(const std::vector<Correspondence>& points, const Eigen::Vector3d& params,
               const Eigen::Matrix3d& tilt_t, double camera_z_m, double f, Eigen::VectorXd& r) {
  r.resize(static_cast<Eigen::Index>(2 * points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto pred = predict(points[k].world, params, tilt_t, camera_z_m);
    if (!pred) return false;
    r.segment<2>(static_cast<Eigen::Index>(2 * k)) = f * (*pred - points[k].normalized);
  }
  return true;
}

}  // namespace

std::optional<LeastSquaresPose> solvePoseLeastSquares(const std::vector<Correspondence>& points,
                                                      const CameraModel& camera,
                                                      const Attitude& attitude,
                                                      const core::Pose2& initial,
                                                      const PoseSolverOptions& options) {
  if (points.size() < 2) return std::nullopt;
  const Eigen::Matrix3d tilt_t = tiltRotation(attitude).transpose();
  const double f = std::sqrt(camera.fx * camera.fy);
  Eigen::Vector3d params{initial.x_m, initial.y_m, initial.yaw_rad};
  Eigen::VectorXd r;
  Eigen::VectorXd r_plus;
  Eigen::VectorXd r_minus;
  Eigen::MatrixXd jac(static_cast<Eigen::Index>(2 * points.size()), 3);
  const std::array<double, 3> step{1e-6, 1e-6, 1e-7};
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    if (!residuals(points, params, tilt_t, options.camera_z_m, f, r)) return std::nullopt;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d plus = params;
      Eigen::Vector3d minus = params;
      plus[k] += step[static_cast<std::size_t>(k)];
      minus[k] -= step[static_cast<std::size_t>(k)];
      if (!residuals(points, plus, tilt_t, options.camera_z_m, f, r_plus) ||
          !residuals(points, minus, tilt_t, options.camera_z_m, f, r_minus)) {
        return std::nullopt;
      }
      jac.col(k) = (r_plus - r_minus) / (2.0 * step[static_cast<std::size_t>(k)]);
    }
    const Eigen::Matrix3d jtj = jac.transpose() * jac;
    const Eigen::Vector3d delta = jtj.ldlt().solve(-jac.transpose() * r);
    if (!delta.allFinite()) return std::nullopt;
    params += delta;
    if (delta.head<2>().norm() < 1e-9 && std::abs(delta.z()) < 1e-10) break;
  }
  if (!residuals(points, params, tilt_t, options.camera_z_m, f, r)) return std::nullopt;
  const Eigen::Matrix3d jtj = jac.transpose() * jac;
  if (std::abs(jtj.determinant()) < 1e-30) return std::nullopt;
  const auto m = static_cast<double>(r.size());
  const double rms = std::sqrt(r.squaredNorm() / m);
  const double dof = std::max(1.0, m - 3.0);
  const double sigma = std::max(options.pixel_sigma, std::sqrt(r.squaredNorm() / dof));
  LeastSquaresPose out;
  out.pose = {params.x(), params.y(), core::wrapAngleRad(params.z())};
  out.covariance = sigma * sigma * jtj.inverse();
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose()).eval();
  out.rms_px = rms;
  return out;
}

core::Pose2 centroidAzimuthPose(const std::array<Correspondence, 3>& marks,
                                const Attitude& attitude, double camera_z_m) {
  const Eigen::Matrix3d tilt = tiltRotation(attitude);
  // Rays in the level (yaw-only) frame of the camera.
  std::array<Eigen::Vector3d, 3> level;
  for (std::size_t k = 0; k < 3; ++k) {
    level[k] = tilt * Eigen::Vector3d(marks[k].normalized.x(), marks[k].normalized.y(), 1.0);
  }
  const Eigen::Vector3d g_world = (marks[0].world + marks[1].world + marks[2].world) / 3.0;
  // Each mark's horizontal offset from the camera, at the mark's height above the camera.
  Eigen::Vector2d g_cam = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, 3> offsets;
  for (std::size_t k = 0; k < 3; ++k) {
    const double depth = marks[k].world.z() - camera_z_m;
    offsets[k] = level[k].head<2>() / level[k].z() * depth;
    g_cam += offsets[k] / 3.0;
  }
  const Eigen::Vector2d dir_world =
      (marks[2].world - marks[0].world + marks[1].world - marks[0].world).head<2>();
  const Eigen::Vector2d dir_cam = offsets[2] - offsets[0] + offsets[1] - offsets[0];
  const double yaw =
      std::atan2(dir_world.y(), dir_world.x()) - std::atan2(dir_cam.y(), dir_cam.x());
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  // The camera centre sits above O shifted by the tilt; O = G - Rz(yaw) g_cam - (tilt shift).
  const Eigen::Vector3d centre_shift = tilt * Eigen::Vector3d(0.0, 0.0, camera_z_m);
  const Eigen::Vector2d o =
      g_world.head<2>() -
      Eigen::Vector2d(c * g_cam.x() - s * g_cam.y(), s * g_cam.x() + c * g_cam.y()) -
      Eigen::Vector2d(c * centre_shift.x() - s * centre_shift.y(),
                      s * centre_shift.x() + c * centre_shift.y());
  return {o.x(), o.y(), core::wrapAngleRad(yaw)};
}

std::vector<LandmarkObservation> observationsOf(const IrDetectorResult& detections) {
  std::vector<LandmarkObservation> out;
  for (const IrDetection& det : detections.landmarks) {
    LandmarkObservation o;
    o.family = LandmarkFamily::Ir3x3;
    o.id = det.id;
    o.weak_bits = det.weak_bits;
    o.leg_normalized = det.leg_normalized;
    o.marks_px.assign(det.position_px.begin(), det.position_px.end());
    for (const auto& mark : det.marks)
      o.points.push_back(
          {static_cast<double>(mark.i), static_cast<double>(mark.j), mark.normalized});
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<LandmarkObservation> observationsOf(const CircleDetectorResult& detections) {
  std::vector<LandmarkObservation> out;
  for (const CircleDetection& det : detections.markers) {
    LandmarkObservation o;
    o.family = LandmarkFamily::Circle4x4;
    o.id = det.id;
    o.weak_bits = det.weak_bits;
    o.leg_normalized = det.side_normalized;
    o.marks_px.assign(det.discs_px.begin(), det.discs_px.end());
    // Corners (0,0), (4,0), (0,4) first, then (4,4), then every disc's measured centre.
    o.points = {{0.0, 0.0, det.corners_normalized[0]},
                {4.0, 0.0, det.corners_normalized[1]},
                {0.0, 4.0, det.corners_normalized[3]},
                {4.0, 4.0, det.corners_normalized[2]}};
    for (const auto& disc : det.discs) o.points.push_back({disc.u, disc.v, disc.normalized});
    out.push_back(std::move(o));
  }
  return out;
}

core::Pose2 pixelSizePose(const CircleDetection& marker, const MapLandmark& landmark,
                          const CameraModel& camera) {
  const Eigen::Vector2d centre_px = 0.25 * (marker.corners_px[0] + marker.corners_px[1] +
                                            marker.corners_px[2] + marker.corners_px[3]);
  const double metres_per_px = landmark.size_m / marker.side_px;  // rp of Eq. (2)
  // Offset of the image centre from the marker centre, in metres along the camera's axes.
  const Eigen::Vector2d offset =
      (Eigen::Vector2d(camera.cx, camera.cy) - centre_px) * metres_per_px;
  const Eigen::Vector2d x_axis_img = marker.corners_px[1] - marker.corners_px[0];
  const double yaw = landmark.yaw_rad - std::atan2(x_axis_img.y(), x_axis_img.x());
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {landmark.centre_w.x() + c * offset.x() - s * offset.y(),
          landmark.centre_w.y() + s * offset.x() + c * offset.y(), core::wrapAngleRad(yaw)};
}

LocalizationResult localizeLandmarks(const std::vector<LandmarkObservation>& seen,
                                     const LandmarkMap& map, const CameraModel& camera,
                                     const Attitude& inclinometer,
                                     const PoseSolverOptions& options) {
  // The camera's own tilt against the inclinometer (align-inclinometer) adds to every reading;
  // for these small angles the rotations compose as a sum to first order.
  const Attitude attitude{inclinometer.roll_rad + camera.inclinometer_offset_roll_rad,
                          inclinometer.pitch_rad + camera.inclinometer_offset_pitch_rad};
  LocalizationResult result;
  for (const auto& o : seen) {
    LandmarkReport rep;
    rep.family = o.family;
    rep.id = o.id;
    rep.marks_px = o.marks_px;
    rep.in_map = map.find(o.family, o.id) != nullptr;
    if (!rep.in_map) rep.note = "not in the map" + nearestMapped(o, map);
    // A mapped ID that flipping weakly read bits turns into another mapped ID: the reading
    // could be either landmark, many metres apart.
    if (rep.in_map) {
      const std::string flip = flipsTo(o, map, o.weak_bits);
      if (!flip.empty()) {
        rep.id_uncertain = true;
        rep.note = "ID " + std::to_string(o.id) + " read with a weak bit" + flip;
      }
    }
    result.landmarks.push_back(std::move(rep));
  }
  const double tilt = std::hypot(attitude.roll_rad, attitude.pitch_rad);
  if (tilt > options.max_tilt_rad) {
    char buf[128];
    std::snprintf(buf, sizeof(buf), "tilt %.2f deg exceeds the limit of %.2f deg",
                  tilt * 180.0 / M_PI, options.max_tilt_rad * 180.0 / M_PI);
    result.error = buf;
    for (auto& rep : result.landmarks) {
      if (rep.in_map && !rep.id_uncertain) rep.note = "frame refused: tilt";
    }
    return result;
  }
  std::vector<Correspondence> points;
  std::optional<core::Pose2> initial;
  // Each used landmark's points in `points` and its own start, for leaving one out.
  struct Group {
    std::size_t report = 0;
    std::size_t first = 0;
    std::size_t count = 0;
    core::Pose2 start;
  };
  std::vector<Group> groups;
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const LandmarkObservation& o = seen[k];
    LandmarkReport& rep = result.landmarks[k];
    const MapLandmark* l = map.find(o.family, o.id);
    if (l == nullptr || o.points.size() < 3 || rep.id_uncertain) continue;
    // The plate's size in the image must match the map: a triple of ID marks (or another
    // plate's) is half as large or less.
    const double depth = l->centre_w.z() - options.camera_z_m;
    if (depth <= 0.0) {
      rep.note = "landmark is not above the camera";
      continue;
    }
    const double expected_leg = 4.0 * l->plateUnit() / depth;
    if (std::abs(o.leg_normalized / expected_leg - 1.0) > options.max_scale_mismatch) {
      char buf[128];
      std::snprintf(buf, sizeof(buf), "size in the image %.0f%% of what the map predicts",
                    100.0 * o.leg_normalized / expected_leg);
      rep.note = buf;
      continue;
    }
    const std::size_t first = points.size();
    for (const auto& p : o.points) points.push_back({l->platePoint(p.u, p.v), p.normalized});
    const std::array<Correspondence, 3> start{
        Correspondence{l->platePoint(o.points[0].u, o.points[0].v), o.points[0].normalized},
        Correspondence{l->platePoint(o.points[1].u, o.points[1].v), o.points[1].normalized},
        Correspondence{l->platePoint(o.points[2].u, o.points[2].v), o.points[2].normalized}};
    groups.push_back(
        {k, first, o.points.size(), centroidAzimuthPose(start, attitude, options.camera_z_m)});
    if (!initial) initial = groups.back().start;
    rep.used = true;
  }
  if (!initial) {
    result.error = seen.empty() ? "no landmark in view" : "no mapped landmark in view";
    for (const auto& rep : result.landmarks) {
      if (rep.id_uncertain) {
        result.error = "no mapped landmark in view whose ID is certain: " + rep.note;
        break;
      }
    }
    return result;
  }
  result.centroid_azimuth = *initial;
  auto solved = solvePoseLeastSquares(points, camera, attitude, *initial, options);
  if (solved && solved->rms_px > options.max_rms_px && groups.size() >= 3) {
    // One landmark disagreeing with all the others (an ID misread into another mapped one, a
    // landmark moved): the others agree without it. Only when exactly one such landmark
    // explains the disagreement; with two landmarks there is no telling which is wrong.
    std::optional<std::size_t> culprit;
    std::optional<LeastSquaresPose> without;
    int explanations = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::vector<Correspondence> rest;
      for (std::size_t h = 0; h < groups.size(); ++h) {
        if (h == g) continue;
        rest.insert(
            rest.end(), points.begin() + static_cast<std::ptrdiff_t>(groups[h].first),
            points.begin() + static_cast<std::ptrdiff_t>(groups[h].first + groups[h].count));
      }
      auto attempt =
          solvePoseLeastSquares(rest, camera, attitude, groups[g == 0 ? 1 : 0].start, options);
      if (attempt && attempt->rms_px <= options.max_rms_px) {
        ++explanations;
        culprit = g;
        without = std::move(attempt);
      }
    }
    if (explanations == 1) {
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "left out: its marks disagree with the other landmarks' (RMS %.1f px with "
                    "it; a misread ID?)",
                    solved->rms_px);
      LandmarkReport& rep = result.landmarks[groups[*culprit].report];
      rep.used = false;
      rep.note = buf;
      points.erase(points.begin() + static_cast<std::ptrdiff_t>(groups[*culprit].first),
                   points.begin() + static_cast<std::ptrdiff_t>(groups[*culprit].first +
                                                                groups[*culprit].count));
      solved = std::move(without);
    }
  }
  if (!solved) {
    result.error = "the pose solver did not converge";
    return result;
  }
  if (solved->rms_px > options.max_rms_px) {
    char buf[128];
    std::snprintf(buf, sizeof(buf), "reprojection RMS %.2f px exceeds %.2f px", solved->rms_px,
                  options.max_rms_px);
    result.error = buf;
    return result;
  }
  result.ok = true;
  result.pose.pose = solved->pose;
  result.pose.covariance = solved->covariance;
  result.rms_px = solved->rms_px;
  result.marks_used = static_cast<int>(points.size());
  return result;
}

LocalizationResult localizeIr(const IrDetectorResult& detections, const LandmarkMap& map,
                              const CameraModel& camera, const Attitude& attitude,
                              const PoseSolverOptions& options) {
  LocalizationResult result =
      localizeLandmarks(observationsOf(detections), map, camera, attitude, options);
  if (!result.ok && detections.overloaded && detections.landmarks.empty()) {
    result.error = "too many bright regions (" + std::to_string(detections.candidates.size()) +
                   " candidates): glare or lamps; the frame was not searched";
  }
  return result;
}

namespace {
core::LocalizationFix fixOf(const LocalizationResult& result, std::int64_t robot_ns) {
  core::LocalizationFix fix;
  fix.robot_ns = robot_ns;
  fix.ok = result.ok;
  fix.pose = result.pose;
  fix.rms_px = result.rms_px;
  fix.error = result.error;
  for (const auto& rep : result.landmarks) {
    if (fix.landmarks.size() == core::LocalizationFix::kMaxLandmarks) break;
    core::SeenLandmark seen;
    seen.id = rep.id;
    seen.circle_family = rep.family == LandmarkFamily::Circle4x4;
    seen.used = rep.used;
    for (std::size_t k = 0; k < 3 && k < rep.marks_px.size(); ++k)
      seen.marks_px[k] = rep.marks_px[k];
    fix.landmarks.push_back(seen);
  }
  return fix;
}
double micros(std::chrono::nanoseconds d) { return static_cast<double>(d.count()) / 1e3; }
}  // namespace

core::LocalizationFix makeFix(const IrDetectorResult& detections, const LocalizationResult& result,
                              std::int64_t robot_ns) {
  core::LocalizationFix fix = fixOf(result, robot_ns);
  const IrStageTimes& t = detections.times;
  fix.stage_us = {micros(t.threshold),  micros(t.runs),    micros(t.labeling),
                  micros(t.candidates), micros(t.triples), micros(t.decode)};
  fix.threshold = detections.threshold;
  return fix;
}

core::LocalizationFix makeFix(const CircleDetectorResult& detections,
                              const LocalizationResult& result, std::int64_t robot_ns) {
  core::LocalizationFix fix = fixOf(result, robot_ns);
  fix.circle_family = true;
  const CircleStageTimes& t = detections.times;
  fix.stage_us = {micros(t.binarize), micros(t.morphology), micros(t.edges),
                  micros(t.hough),    micros(t.subpixel),   micros(t.decode)};
  return fix;
}

}  // namespace apscr::localization
