#include "apscr/localization/rgbd_odometry.hpp"

#include "dense_icp.hpp"
#include "orb_matcher.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/features2d.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace apscr::localization {

std::optional<OdometryMethod> parseOdometryMethod(std::string_view name) {
  if (name == "features") return OdometryMethod::Features;
  if (name == "features-icp") return OdometryMethod::FeaturesIcp;
  if (name == "icp") return OdometryMethod::Icp;
  return std::nullopt;
}
std::string_view odometryMethodName(OdometryMethod method) {
  switch (method) {
    case OdometryMethod::Features: return "features";
    case OdometryMethod::FeaturesIcp: return "features-icp";
    case OdometryMethod::Icp: return "icp";
  }
  return "?";
}
std::optional<FeatureKind> parseFeatureKind(std::string_view name) {
  if (name == "orb") return FeatureKind::Orb;
  if (name == "sift") return FeatureKind::Sift;
  return std::nullopt;
}
std::string_view featureKindName(FeatureKind kind) {
  return kind == FeatureKind::Orb ? "orb" : "sift";
}

namespace {

using Clock = std::chrono::steady_clock;
double microsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

// One frame, as the odometry keeps it while it may serve as the reference.
using detail::Knn2;
using detail::OrbBits;

struct Frame {
  int index = 0;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  std::vector<float> depth_m;  // full resolution; 0 when no reading in range
  // Full resolution, built when it first serves as reference: what the ICP reads of a pixel.
  std::vector<detail::Surfel> surfels;
  bool has_normals = false;
  detail::SampleSet samples;                    // every icp_stride-th valid point
  detail::SampleSet coarse_samples;             // every other one of those
  std::vector<Eigen::Vector3d> feature_points;  // 3-D point of each kept feature
  cv::Mat descriptors;                          // one row per kept feature
  std::vector<OrbBits> orb;                     // the same, ORB's, for our own matcher
};

struct Correspondence {
  Eigen::Vector3d ref;
  Eigen::Vector3d cur;
  double sigma_m = 0.01;  // combined 3-D noise of the pair
};

// Weighted least-squares rigid motion taking cur onto ref.
Eigen::Isometry3d weightedRigid(const std::vector<Correspondence>& pairs,
                                const std::vector<int>& use) {
  double wsum = 0.0;
  Eigen::Vector3d c_ref = Eigen::Vector3d::Zero();
  Eigen::Vector3d c_cur = Eigen::Vector3d::Zero();
  for (const int i : use) {
    const double w = 1.0 / (pairs[i].sigma_m * pairs[i].sigma_m);
    wsum += w;
    c_ref += w * pairs[i].ref;
    c_cur += w * pairs[i].cur;
  }
  c_ref /= wsum;
  c_cur /= wsum;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (const int i : use) {
    const double w = 1.0 / (pairs[i].sigma_m * pairs[i].sigma_m);
    h += w * (pairs[i].cur - c_cur) * (pairs[i].ref - c_ref).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = svd.matrixV() * d * svd.matrixU().transpose();
  t.translation() = c_ref - t.linear() * c_cur;
  return t;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// exp of a twist (rotation part first), as a rigid motion.
Eigen::Isometry3d expTwist(const Eigen::Matrix<double, 6, 1>& xi) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = xi.head<3>();
  const double angle = w.norm();
  t.linear() = angle < 1e-12 ? Eigen::Matrix3d::Identity()
                             : Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  t.translation() = xi.tail<3>();
  return t;
}

// The nearest rigid motion: composing many estimates must not let the rotation drift off SO(3).
Eigen::Isometry3d orthonormalized(const Eigen::Isometry3d& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(t.linear()).normalized().toRotationMatrix();
  out.translation() = t.translation();
  return out;
}

double huberWeight(double r_over_sigma, double k) {
  const double a = std::abs(r_over_sigma);
  return a <= k ? 1.0 : k / a;
}

}  // namespace

struct RgbdOdometry::Impl {
  CameraModel camera;
  RgbdOdometryOptions options;
  std::vector<Eigen::Vector2f> normalized;  // undistorted x/z, y/z of every pixel
  cv::Ptr<cv::Feature2D> detector;
  cv::Ptr<cv::DescriptorMatcher> matcher;
  std::shared_ptr<Frame> keyframe;  // shared with `previous` when the same frame
  std::shared_ptr<Frame> previous;
  std::shared_ptr<Frame> spare;
  Eigen::Isometry3d last_motion =
      Eigen::Isometry3d::Identity();  // previous_from_current of the last step
  int frame_count = 0;
  bool popcnt = detail::hasPopcnt();
  detail::IcpCamera icp_camera;  // the camera in float, for the dense terms
  std::vector<Knn2> knn;         // scratch, reused frame after frame

  Impl(const CameraModel& cam, const RgbdOdometryOptions& opts) : camera(cam), options(opts) {
    const auto f = [](double v) { return static_cast<float>(v); };
    icp_camera = {f(camera.fx),
                  f(camera.fy),
                  f(camera.cx),
                  f(camera.cy),
                  f(camera.distortion[0]),
                  f(camera.distortion[1]),
                  f(camera.distortion[2]),
                  f(camera.distortion[3]),
                  f(camera.distortion[4]),
                  camera.width_px,
                  camera.height_px};
    const int n = camera.width_px * camera.height_px;
    std::vector<cv::Point2f> pixels;
    pixels.reserve(static_cast<std::size_t>(n));
    for (int y = 0; y < camera.height_px; ++y) {
      for (int x = 0; x < camera.width_px; ++x)
        pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
    }
    std::vector<cv::Point2f> undistorted;
    const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    const std::vector<double> dist(camera.distortion.begin(), camera.distortion.end());
    if (n > 0) cv::undistortPoints(pixels, undistorted, k, dist);
    normalized.resize(undistorted.size());
    for (std::size_t i = 0; i < undistorted.size(); ++i)
      normalized[i] = {undistorted[i].x, undistorted[i].y};
    if (options.features == FeatureKind::Orb) {
      detector = cv::ORB::create(options.max_features);
      matcher = cv::BFMatcher::create(cv::NORM_HAMMING);
    } else {
      detector = cv::SIFT::create(options.max_features);
      matcher = cv::BFMatcher::create(cv::NORM_L2);
    }
  }

  [[nodiscard]] double depthSigma(double z) const { return options.depth_noise_per_m * z * z; }
  // 3-D noise of a feature point: depth noise plus the lateral pixel noise at that range.
  [[nodiscard]] double pointSigma(double z) const {
    const double lateral = z * options.pixel_noise_px / camera.fx;
    return std::sqrt(depthSigma(z) * depthSigma(z) + lateral * lateral);
  }

  [[nodiscard]] Eigen::Vector3f pointAt(const Frame& frame, std::size_t k) const {
    const float z = frame.depth_m[k];
    return {normalized[k].x() * z, normalized[k].y() * z, z};
  }

  void buildDepth(const DepthImageView& depth, Frame& frame) const {
    const int w = camera.width_px;
    const int h = camera.height_px;
    frame.depth_m.assign(static_cast<std::size_t>(w * h), 0.0f);
    frame.samples.clear();
    frame.coarse_samples.clear();
    const int stride = std::max(1, options.icp_stride_px);
    const auto min_z = static_cast<float>(options.min_depth_m);
    const auto max_z = static_cast<float>(options.max_depth_m);
    const auto scale = static_cast<float>(depth.metres_per_unit);
    for (int y = 0; y < h; ++y) {
      const std::uint16_t* row = depth.row(y);
      float* out = frame.depth_m.data() + static_cast<std::size_t>(y * w);
      for (int x = 0; x < w; ++x) {
        const float z = static_cast<float>(row[x]) * scale;
        if (z >= min_z && z <= max_z) out[x] = z;
      }
      if (y % stride != 0) continue;
      for (int x = 0; x < w; x += stride) {
        if (out[x] > 0.0f) frame.samples.push(pointAt(frame, static_cast<std::size_t>(y * w + x)));
      }
    }
    for (std::size_t i = 0; i < frame.samples.size(); i += 2)
      frame.coarse_samples.push({frame.samples.x[i], frame.samples.y[i], frame.samples.z[i]});
    frame.samples.pad();
    frame.coarse_samples.pad();
  }

  // Normals by the cross product of neighbours two pixels away, kept only where the surface is
  // continuous (a jump in depth makes no normal).
  void buildNormals(Frame& frame) const {
    if (frame.has_normals) return;
    frame.has_normals = true;
    const int w = camera.width_px;
    const int h = camera.height_px;
    frame.surfels.assign(frame.depth_m.size(), detail::Surfel{});
    const auto depth_k = static_cast<float>(options.depth_noise_per_m);
    constexpr int kStep = 2;
    const auto sw = static_cast<std::size_t>(w);
    for (int y = kStep; y < h - kStep; ++y) {
      for (int x = kStep; x < w - kStep; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * sw + static_cast<std::size_t>(x);
        const float zc = frame.depth_m[i];
        const float zl = frame.depth_m[i - kStep];
        const float zr = frame.depth_m[i + kStep];
        const float zu = frame.depth_m[i - kStep * sw];
        const float zd = frame.depth_m[i + kStep * sw];
        if (zc <= 0.0f || zl <= 0.0f || zr <= 0.0f || zu <= 0.0f || zd <= 0.0f) continue;
        const float jump = 0.05f * zc;
        if (std::abs(zl - zr) > jump || std::abs(zu - zd) > jump) continue;
        Eigen::Vector3f n =
            (pointAt(frame, i + kStep) - pointAt(frame, i - kStep))
                .cross(pointAt(frame, i + kStep * sw) - pointAt(frame, i - kStep * sw));
        const float len = n.norm();
        if (len <= 0.0f) continue;
        n /= len;
        if (n.dot(pointAt(frame, i)) > 0.0f) n = -n;  // towards the camera
        detail::Surfel& out = frame.surfels[i];
        const Eigen::Vector3f p = pointAt(frame, i);
        out.x_m = p.x();
        out.y_m = p.y();
        out.z_m = p.z();
        out.nx = n.x();
        out.ny = n.y();
        out.nz = n.z();
        out.sigma_m = depth_k * zc * zc;
      }
    }
  }

  void buildFeatures(const GrayImageView& gray, const DepthImageView& depth, Frame& frame) const {
    const cv::Mat image(gray.height, gray.width, CV_8UC1, const_cast<std::uint8_t*>(gray.data),
                        static_cast<std::size_t>(gray.stride));
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
    detector->detectAndCompute(image, cv::noArray(), keypoints, descriptors);
    frame.feature_points.clear();
    std::vector<int> keep;
    for (std::size_t k = 0; k < keypoints.size(); ++k) {
      const int x = static_cast<int>(std::lround(keypoints[k].pt.x));
      const int y = static_cast<int>(std::lround(keypoints[k].pt.y));
      if (x < 0 || y < 0 || x >= camera.width_px || y >= camera.height_px) continue;
      // Depth at the sub-pixel position: bilinear where the four neighbours lie on one surface
      // (a sloped floor changes depth by centimetres per pixel at range, so any one pixel of a
      // neighbourhood would bias the scale); on an edge or a hole, the nearest reading around.
      double z = std::numeric_limits<double>::infinity();
      {
        const float px =
            std::clamp(keypoints[k].pt.x, 0.0f, static_cast<float>(camera.width_px - 2));
        const float py =
            std::clamp(keypoints[k].pt.y, 0.0f, static_cast<float>(camera.height_px - 2));
        const int x0 = static_cast<int>(px);
        const int y0 = static_cast<int>(py);
        const double ax = px - static_cast<float>(x0);
        const double ay = py - static_cast<float>(y0);
        const double d00 = depth.row(y0)[x0];
        const double d10 = depth.row(y0)[x0 + 1];
        const double d01 = depth.row(y0 + 1)[x0];
        const double d11 = depth.row(y0 + 1)[x0 + 1];
        const double lo = std::min({d00, d10, d01, d11});
        const double hi = std::max({d00, d10, d01, d11});
        if (lo > 0.0 && hi < 1.05 * lo) {
          z = depth.metres_per_unit *
              ((1 - ay) * ((1 - ax) * d00 + ax * d10) + ay * ((1 - ax) * d01 + ax * d11));
        } else {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const int yy = std::clamp(y + dy, 0, camera.height_px - 1);
              const int xx = std::clamp(x + dx, 0, camera.width_px - 1);
              const std::uint16_t raw = depth.row(yy)[xx];
              if (raw != 0) z = std::min(z, raw * depth.metres_per_unit);
            }
          }
        }
      }
      if (!std::isfinite(z) || z < options.min_depth_m || z > options.max_depth_m) continue;
      // Undistort the sub-pixel feature position (bilinear in the per-pixel table).
      const float fx = std::clamp(keypoints[k].pt.x, 0.0f, static_cast<float>(camera.width_px - 1));
      const float fy =
          std::clamp(keypoints[k].pt.y, 0.0f, static_cast<float>(camera.height_px - 1));
      const int x0 = std::min(static_cast<int>(fx), camera.width_px - 2);
      const int y0 = std::min(static_cast<int>(fy), camera.height_px - 2);
      const float ax = fx - static_cast<float>(x0);
      const float ay = fy - static_cast<float>(y0);
      const auto at = [&](int xx, int yy) {
        return normalized[static_cast<std::size_t>(yy * camera.width_px + xx)];
      };
      const Eigen::Vector2f n = (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) +
                                ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
      frame.feature_points.emplace_back(n.x() * z, n.y() * z, z);
      keep.push_back(static_cast<int>(k));
    }
    frame.descriptors =
        cv::Mat(static_cast<int>(keep.size()), descriptors.cols, descriptors.type());
    for (std::size_t i = 0; i < keep.size(); ++i)
      descriptors.row(keep[i]).copyTo(frame.descriptors.row(static_cast<int>(i)));
    frame.orb.clear();
    if (options.features == FeatureKind::Orb && descriptors.cols == sizeof(OrbBits)) {
      frame.orb.resize(keep.size());
      for (std::size_t i = 0; i < keep.size(); ++i)
        std::memcpy(frame.orb[i].w.data(), descriptors.ptr(keep[i]), sizeof(OrbBits));
    }
  }

  [[nodiscard]] Correspondence pairOf(const Frame& ref, const Frame& cur, std::size_t r,
                                      std::size_t q) const {
    Correspondence c;
    c.cur = cur.feature_points[q];
    c.ref = ref.feature_points[r];
    const double s_ref = pointSigma(c.ref.z());
    const double s_cur = pointSigma(c.cur.z());
    c.sigma_m = std::sqrt(s_ref * s_ref + s_cur * s_cur);
    return c;
  }

  // Each current feature's nearest reference descriptor, kept when it passes Lowe's ratio test
  // (ORB: our own matcher, exactly OpenCV's brute force without its per-pair call; SIFT:
  // OpenCV's).
  std::vector<Correspondence> match(const Frame& ref, const Frame& cur) {
    std::vector<Correspondence> pairs;
    if (ref.descriptors.empty() || cur.descriptors.empty()) return pairs;
    if (cur.orb.empty() || ref.orb.empty()) {
      std::vector<std::vector<cv::DMatch>> matches;
      matcher->knnMatch(cur.descriptors, ref.descriptors, matches, 2);
      for (const auto& m : matches) {
        if (m.empty()) continue;
        if (m.size() == 2 &&
            m[0].distance >= static_cast<float>(options.ratio_test) * m[1].distance)
          continue;
        pairs.push_back(pairOf(ref, cur, static_cast<std::size_t>(m[0].trainIdx),
                               static_cast<std::size_t>(m[0].queryIdx)));
      }
      return pairs;
    }
    detail::nearestTwo(cur.orb, ref.orb, knn, popcnt);
    const auto ratio = static_cast<float>(options.ratio_test);
    for (std::size_t q = 0; q < knn.size(); ++q) {
      const Knn2& k = knn[q];
      if (k.best < 0) continue;
      if (k.second_distance != std::numeric_limits<int>::max() &&
          static_cast<float>(k.best_distance) >= ratio * static_cast<float>(k.second_distance))
        continue;
      pairs.push_back(pairOf(ref, cur, static_cast<std::size_t>(k.best), q));
    }
    return pairs;
  }

  // RANSAC over 3-point samples; returns the inlier indices of the best hypothesis, refit.
  std::vector<int> ransac(const std::vector<Correspondence>& pairs,
                          Eigen::Isometry3d& ref_from_cur) const {
    std::vector<int> best;
    const int n = static_cast<int>(pairs.size());
    if (n < 3) return best;
    std::mt19937 rng(0x5eed);  // fixed: the same frames give the same trajectory
    std::uniform_int_distribution<int> pick(0, n - 1);
    const auto inliersOf = [&](const Eigen::Isometry3d& t) {
      std::vector<int> in;
      for (int i = 0; i < n; ++i) {
        const double threshold =
            std::max(options.ransac_min_threshold_m, options.ransac_sigmas * pairs[i].sigma_m);
        if ((t * pairs[i].cur - pairs[i].ref).squaredNorm() < threshold * threshold)
          in.push_back(i);
      }
      return in;
    };
    int iterations = options.ransac_iterations;
    for (int it = 0; it < iterations; ++it) {
      const int a = pick(rng);
      const int b = pick(rng);
      const int c = pick(rng);
      if (a == b || b == c || a == c) continue;
      // A degenerate (nearly collinear) sample fixes no rotation.
      const Eigen::Vector3d ab = pairs[b].cur - pairs[a].cur;
      const Eigen::Vector3d ac = pairs[c].cur - pairs[a].cur;
      if (ab.cross(ac).norm() < 1e-4) continue;
      const Eigen::Isometry3d t = weightedRigid(pairs, {a, b, c});
      std::vector<int> in = inliersOf(t);
      if (in.size() > best.size()) {
        best = std::move(in);
        ref_from_cur = t;
        const double w = static_cast<double>(best.size()) / n;
        const double p_good = w * w * w;
        if (p_good > 0.999999) break;
        // (In double: with few inliers the count is far beyond an int.)
        const double needed = std::ceil(std::log(1e-3) / std::log(1.0 - p_good));
        if (needed < iterations) iterations = std::max(static_cast<int>(needed), it + 1);
      }
    }
    // Refit on the inliers until the inlier set stops growing.
    for (int round = 0; round < 3 && best.size() >= 3; ++round) {
      const Eigen::Isometry3d t = weightedRigid(pairs, best);
      std::vector<int> in = inliersOf(t);
      if (in.size() < best.size()) break;  // keep the motion that goes with `best`
      ref_from_cur = t;
      if (in.size() == best.size()) break;
      best = std::move(in);
    }
    return best;
  }

  // Gauss-Newton on ref_from_cur: feature inliers (3-D, weighted by their noise), dense
  // point-to-plane terms (projective association into the reference, weighted by the
  // reference's depth noise) and the vertical prior.
  void refine(const Frame& ref, const Frame& cur, const std::vector<Correspondence>& pairs,
              const std::vector<int>& inliers, bool dense, Eigen::Isometry3d& ref_from_cur,
              OdometryStep& step) const {
    using Vec6 = Eigen::Matrix<double, 6, 1>;
    using Mat6 = Eigen::Matrix<double, 6, 6>;
    const int iterations = std::max(1, options.icp_iterations);
    const double cos_max_angle = std::cos(options.icp_max_normal_angle_deg * M_PI / 180.0);
    for (int it = 0; it < iterations; ++it) {
      Mat6 h = Mat6::Zero();
      Vec6 g = Vec6::Zero();
      // Wide association first, the configured gate by the last third.
      const double gate = options.icp_max_distance_m * std::max(1.0, 3.0 - 3.0 * it / iterations);
      for (const int i : inliers) {
        const Eigen::Vector3d q = ref_from_cur * pairs[i].cur;
        const Eigen::Vector3d r = q - pairs[i].ref;
        const double s = pairs[i].sigma_m;
        const double w = huberWeight(r.norm() / s, 2.0) / (s * s);
        Eigen::Matrix<double, 3, 6> j;
        j.leftCols<3>() = -skew(q);
        j.rightCols<3>().setIdentity();
        h += w * j.transpose() * j;
        g += w * j.transpose() * r;
      }
      int associated = 0;
      double sum_sq = 0.0;
      if (dense) {
        detail::IcpStepParams params;
        params.rotation = ref_from_cur.rotation().cast<float>();
        params.translation = ref_from_cur.translation().cast<float>();
        params.gate_sq_m2 = static_cast<float>(gate * gate);
        params.min_facing = static_cast<float>(cos_max_angle) * 0.5f;
        params.sqrt_weight = std::sqrt(static_cast<float>(options.icp_weight));
        // Coarse to fine: every other sample in the first half of the iterations.
        const detail::SampleSet& samples = it < iterations / 2 ? cur.coarse_samples : cur.samples;
        const detail::DenseIcpSums sums =
            detail::denseIcpTerms(samples, ref.surfels, icp_camera, params);
        int e = 0;
        for (int a = 0; a < 6; ++a) {
          g(a) += sums.g[static_cast<std::size_t>(a)];
          for (int b = a; b < 6; ++b) {
            h(a, b) += sums.h[static_cast<std::size_t>(e)];
            if (a != b) h(b, a) += sums.h[static_cast<std::size_t>(e)];
            ++e;
          }
        }
        associated = sums.associated;
        sum_sq = sums.sum_sq;
      }
      if (options.vertical_axis_camera) {
        // Residual: displacement along the up axis; d(a.t)/dxi = [(t x a), a].
        const Eigen::Vector3d a = options.vertical_axis_camera->normalized();
        const Eigen::Vector3d t = ref_from_cur.translation();
        const double r = a.dot(t);
        // The prior is per frame: against a keyframe some frames back, it widens with them.
        const double frames = std::max(1, cur.index - ref.index);
        const double w = 1.0 / (options.vertical_sigma_m * options.vertical_sigma_m * frames);
        Vec6 j;
        j.head<3>() = t.cross(a);
        j.tail<3>() = a;
        h += w * j * j.transpose();
        g += w * j * r;
      }
      step.icp_points = associated;
      step.icp_rms_m = associated > 0 ? std::sqrt(sum_sq / associated) : 0.0;
      const Eigen::LDLT<Mat6> ldlt(h);
      if (ldlt.info() != Eigen::Success || h.diagonal().minCoeff() <= 0.0) break;
      const Vec6 delta = -ldlt.solve(g);
      if (!delta.allFinite()) break;
      ref_from_cur = expTwist(delta) * ref_from_cur;
      if (delta.head<3>().norm() < 5e-5 && delta.tail<3>().norm() < 5e-5) break;
    }
  }

  // Motion of cur against ref. `guess` is the constant-velocity prediction of ref_from_cur.
  bool estimate(Frame& ref, const Frame& cur, const Eigen::Isometry3d& guess,
                Eigen::Isometry3d& ref_from_cur, OdometryStep& step) {
    ref_from_cur = guess;
    std::vector<Correspondence> pairs;
    std::vector<int> inliers;
    if (options.method != OdometryMethod::Icp) {
      auto t0 = Clock::now();
      pairs = match(ref, cur);
      step.stage_us[2] += microsSince(t0);
      t0 = Clock::now();
      Eigen::Isometry3d t = guess;
      inliers = ransac(pairs, t);
      step.stage_us[3] += microsSince(t0);
      step.matches = static_cast<int>(pairs.size());
      step.inliers = static_cast<int>(inliers.size());
      if (step.inliers < options.min_inliers) {
        step.error = "too few feature matches (" + std::to_string(step.inliers) +
                     " RANSAC inliers of " + std::to_string(step.matches) + ")";
        return false;
      }
      ref_from_cur = t;
    }
    if (options.method != OdometryMethod::Features) {
      const auto t0 = Clock::now();
      buildNormals(ref);
      refine(ref, cur, pairs, inliers, true, ref_from_cur, step);
      step.stage_us[4] += microsSince(t0);
      if (options.method == OdometryMethod::Icp && step.icp_points < 100) {
        step.error = "ICP associated only " + std::to_string(step.icp_points) + " points";
        return false;
      }
    } else if (options.vertical_axis_camera) {
      refine(ref, cur, pairs, inliers, false, ref_from_cur, step);
    }
    if (!ref_from_cur.matrix().allFinite()) {
      step.error = "the estimate is not finite";
      return false;
    }
    // Against the constant-velocity prediction: a jump beyond the limits is a wrong solution.
    const Eigen::Isometry3d jump = guess.inverse() * ref_from_cur;
    const double jump_deg = Eigen::AngleAxisd(jump.rotation()).angle() * 180.0 / M_PI;
    if (jump.translation().norm() > options.max_jump_m || jump_deg > options.max_jump_deg) {
      step.error = "estimate departs from the prediction by " +
                   std::to_string(jump.translation().norm()) + " m, " + std::to_string(jump_deg) +
                   " deg";
      return false;
    }
    return true;
  }

  OdometryStep track(const GrayImageView& gray, const DepthImageView& depth) {
    const auto start = Clock::now();
    OdometryStep step;
    if (gray.width != camera.width_px || gray.height != camera.height_px ||
        depth.width != camera.width_px || depth.height != camera.height_px ||
        gray.data == nullptr || depth.data == nullptr) {
      step.error = "frame is " + std::to_string(gray.width) + "x" + std::to_string(gray.height) +
                   " colour, " + std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                   " depth; the camera is " + std::to_string(camera.width_px) + "x" +
                   std::to_string(camera.height_px);
      return step;
    }
    // A frame no longer needed lends its buffers (no fresh pages to fault in every frame).
    std::shared_ptr<Frame> current = spare ? std::move(spare) : std::make_shared<Frame>();
    spare.reset();
    current->has_normals = false;
    Frame& frame = *current;
    frame.index = frame_count++;
    auto t0 = Clock::now();
    buildDepth(depth, frame);
    step.stage_us[0] = microsSince(t0);
    if (options.method != OdometryMethod::Icp) {
      t0 = Clock::now();
      buildFeatures(gray, depth, frame);
      step.stage_us[1] = microsSince(t0);
      step.features = static_cast<int>(frame.feature_points.size());
    }
    if (!keyframe) {
      // The origin (a recycled frame still holds its old pose).
      frame.world_from_camera = Eigen::Isometry3d::Identity();
      step.ok = true;
      step.new_keyframe = true;
      keyframe = current;
      previous = current;
      step.stage_us[5] = microsSince(start);
      return step;
    }
    // Constant velocity: the last motion once more.
    const Eigen::Isometry3d predicted_world = previous->world_from_camera * last_motion;
    Eigen::Isometry3d ref_from_cur;
    Frame* ref = options.keyframe_min_inliers > 0 ? keyframe.get() : previous.get();
    bool ok = estimate(*ref, frame, ref->world_from_camera.inverse() * predicted_world,
                       ref_from_cur, step);
    const bool weak =
        options.method != OdometryMethod::Icp && step.inliers < options.keyframe_min_inliers;
    if ((!ok || weak) && ref->index != previous->index) {
      // The keyframe is wearing out: the previous frame becomes the keyframe, and this frame is
      // measured against it.
      const std::shared_ptr<Frame> old_keyframe = keyframe;
      const OdometryStep first = step;
      keyframe = previous;
      ref = keyframe.get();
      OdometryStep retry = step;
      retry.error.clear();
      retry.new_keyframe = true;
      Eigen::Isometry3d retry_motion;
      if (estimate(*ref, frame, ref->world_from_camera.inverse() * predicted_world, retry_motion,
                   retry)) {
        ok = true;
        ref_from_cur = retry_motion;
        step = retry;
      } else if (ok) {
        // The previous frame does no better: keep the (weak but sound) keyframe estimate.
        keyframe = old_keyframe;
        ref = keyframe.get();
        step = first;
        step.stage_us = retry.stage_us;
      } else {
        step = retry;
      }
    }
    step.keyframe_index = ref->index;
    if (ok) {
      step.ok = true;
      step.error.clear();
      step.keyframe_from_camera = orthonormalized(ref_from_cur);
      frame.world_from_camera = orthonormalized(ref->world_from_camera * ref_from_cur);
      last_motion =
          orthonormalized(previous->world_from_camera.inverse() * frame.world_from_camera);
    } else {
      // Lost: the prediction once, and no further extrapolation of a motion nobody measured.
      frame.world_from_camera = orthonormalized(predicted_world);
      step.keyframe_from_camera = ref->world_from_camera.inverse() * frame.world_from_camera;
      last_motion = Eigen::Isometry3d::Identity();
    }
    step.world_from_camera = frame.world_from_camera;
    if (options.keyframe_min_inliers <= 0 || !ok) {
      // Frame to frame, or lost: this frame is the next reference.
      keyframe = current;
      step.new_keyframe = true;
    }
    if (previous != keyframe && previous.use_count() == 1) spare = std::move(previous);
    previous = current;
    step.stage_us[5] = microsSince(start);
    return step;
  }
};

RgbdOdometry::RgbdOdometry(const CameraModel& camera, const RgbdOdometryOptions& options)
    : impl_(std::make_unique<Impl>(camera, options)) {}
RgbdOdometry::~RgbdOdometry() = default;
RgbdOdometry::RgbdOdometry(RgbdOdometry&&) noexcept = default;
RgbdOdometry& RgbdOdometry::operator=(RgbdOdometry&&) noexcept = default;

OdometryStep RgbdOdometry::track(const GrayImageView& gray, const DepthImageView& depth) {
  return impl_->track(gray, depth);
}
void RgbdOdometry::reset() {
  impl_->keyframe.reset();
  impl_->previous.reset();
  impl_->spare.reset();
  impl_->last_motion = Eigen::Isometry3d::Identity();
  impl_->frame_count = 0;
}
const RgbdOdometryOptions& RgbdOdometry::options() const { return impl_->options; }

}  // namespace apscr::localization
