// The SIMD sums of the dense ICP terms against the same sums written plainly, in double, from
// their definition (rgbd_odometry.hpp, localization/README.md "RGB-D odometry").

#include "dense_icp.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace {

using apscr::localization::detail::DenseIcpSums;
using apscr::localization::detail::denseIcpTerms;
using apscr::localization::detail::IcpCamera;
using apscr::localization::detail::IcpStepParams;
using apscr::localization::detail::SampleSet;
using apscr::localization::detail::Surfel;

constexpr int kWidth = 640;
constexpr int kHeight = 480;

IcpCamera camera() {
  IcpCamera c;
  c.fx = 520.0f;
  c.fy = 518.0f;
  c.cx = 319.5f;
  c.cy = 239.5f;
  // Every term of the model, small: the test's surfels lie on pinhole rays, a pixel or so off.
  c.k1 = 0.01f;
  c.k2 = -0.004f;
  c.k3 = 0.002f;
  c.p1 = 0.0005f;
  c.p2 = -0.0003f;
  c.width = kWidth;
  c.height = kHeight;
  return c;
}

// The reference: a curved wall z = 1.5 + 0.2 x + 0.3 y^2 (camera frame), its normal at every
// pixel (turning with y, so every component of it counts). Rows 0-29 face away from the camera;
// rows 30-49 are seen at a grazing angle, just past 90 degrees; columns 300-309 have no normal.
constexpr int kAwayRows = 30;
constexpr int kGrazingRows = 50;
std::vector<Surfel> wall(const IcpCamera& c, float depth_k) {
  std::vector<Surfel> out(static_cast<std::size_t>(kWidth * kHeight));
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const double rx = (u - c.cx) / c.fx;
      const double ry = (v - c.cy) / c.fy;
      double z = 1.5;
      for (int i = 0; i < 20; ++i) z = 1.5 + 0.2 * rx * z + 0.3 * (ry * z) * (ry * z);
      const Eigen::Vector3d p(rx * z, ry * z, z);
      Surfel& s = out[static_cast<std::size_t>(v * kWidth + u)];
      s.x_m = static_cast<float>(p.x());
      s.y_m = static_cast<float>(p.y());
      s.z_m = static_cast<float>(p.z());
      s.sigma_m = depth_k * s.z_m * s.z_m;
      if (u >= 300 && u < 310) continue;                                         // NaN normal
      Eigen::Vector3d n = Eigen::Vector3d(0.2, 0.6 * p.y(), -1.0).normalized();  // to camera
      if (v < kAwayRows) {
        n = Eigen::Vector3d(0.0, 0.0, 1.0);
      } else if (v < kGrazingRows) {
        const Eigen::Vector3d ray = p.normalized();
        n = (ray.cross(Eigen::Vector3d::UnitX()).normalized() + 0.05 * ray).normalized();
      }
      s.nx = static_cast<float>(n.x());
      s.ny = static_cast<float>(n.y());
      s.nz = static_cast<float>(n.z());
    }
  }
  return out;
}

// The definition, sample by sample, in double; with each entry of J^T W r also summed in
// absolute value (the residuals change sign, so the sum is far smaller than its terms, and a
// float sum is as exact as its terms).
struct PlainSums : DenseIcpSums {
  std::array<double, 6> g_abs{};
};

PlainSums plainSums(const SampleSet& samples, const std::vector<Surfel>& reference,
                    const IcpCamera& c, const IcpStepParams& p, double weight) {
  PlainSums out;
  const Eigen::Matrix3d r = p.rotation.cast<double>();
  const Eigen::Vector3d t = p.translation.cast<double>();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3d q = r * Eigen::Vector3d(samples.x[i], samples.y[i], samples.z[i]) + t;
    if (!(q.z() > 0.0)) continue;
    const double x = q.x() / q.z();
    const double y = q.y() / q.z();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
    const double xd = x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x);
    const double yd = y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y;
    const double u = c.fx * xd + c.cx + 0.5;
    const double v = c.fy * yd + c.cy + 0.5;
    if (!(u >= 0.0 && v >= 0.0 && u < c.width && v < c.height)) continue;
    const Surfel& s =
        reference[static_cast<std::size_t>(static_cast<int>(v) * c.width + static_cast<int>(u))];
    if (std::isnan(s.nx)) continue;
    const Eigen::Vector3d n(s.nx, s.ny, s.nz);
    const Eigen::Vector3d d = q - Eigen::Vector3d(s.x_m, s.y_m, s.z_m);
    if (d.squaredNorm() > p.gate_sq_m2) continue;
    if (-n.dot(q) < p.min_facing * q.norm()) continue;
    const double res = n.dot(d);
    const double huber = std::abs(res) <= 2.0 * s.sigma_m ? 1.0 : 2.0 * s.sigma_m / std::abs(res);
    const double w = weight * huber / (s.sigma_m * s.sigma_m);
    Eigen::Matrix<double, 6, 1> j;
    j.head<3>() = q.cross(n);
    j.tail<3>() = n;
    std::size_t e = 0;
    for (int a = 0; a < 6; ++a) {
      out.g[static_cast<std::size_t>(a)] += w * j(a) * res;
      out.g_abs[static_cast<std::size_t>(a)] += std::abs(w * j(a) * res);
      for (int b = a; b < 6; ++b) out.h[e++] += w * j(a) * j(b);
    }
    ++out.associated;
    out.sum_sq += res * res;
  }
  return out;
}

struct Scene {
  IcpCamera cam = camera();
  std::vector<Surfel> reference;
  SampleSet samples;
  IcpStepParams step;
  double weight = 0.2;
  int on_the_wall = 0;  // by construction: kept at the default angle limit
  int grazing = 0;      // kept only when the limit is past 90 degrees
};

float halfCos(double deg) { return static_cast<float>(0.5 * std::cos(deg * M_PI / 180.0)); }

// Samples on the wall (1-15 mm off it along the view ray: kept, some beyond Huber's 2 sigma),
// off it by 20 cm (beyond the gate), mirrored behind the camera (their rays fall in the image),
// outside the image on every side, on pixels without a normal, on the rows facing away and on
// the grazing rows; seen from a camera moved by `step`.
Scene scene() {
  Scene s;
  s.reference = wall(s.cam, 1.425e-3f);
  s.step.rotation =
      Eigen::AngleAxisf(0.02f, Eigen::Vector3f(0.3f, 1.0f, 0.1f).normalized()).toRotationMatrix();
  s.step.translation = Eigen::Vector3f(0.01f, -0.005f, 0.02f);
  s.step.gate_sq_m2 = 0.05f * 0.05f;
  s.step.min_facing = halfCos(40.0);
  s.step.sqrt_weight = std::sqrt(static_cast<float>(s.weight));
  const Eigen::Matrix3f rt = s.step.rotation.transpose();
  const auto add = [&](const Eigen::Vector3f& in_reference) {
    s.samples.push(rt * (in_reference - s.step.translation));
  };
  const auto at = [&](int u, int v) {
    const Surfel& p = s.reference[static_cast<std::size_t>(v * kWidth + u)];
    return Eigen::Vector3f(p.x_m, p.y_m, p.z_m);
  };
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> col(40, kWidth - 41);
  std::uniform_int_distribution<int> row(kGrazingRows + 10, kHeight - 41);
  std::uniform_real_distribution<float> off(0.001f, 0.015f);
  std::uniform_int_distribution<int> kind(0, 9);
  for (int i = 0; i < 3001; ++i) {  // not a multiple of the lanes: the padding is exercised
    int u = col(rng);
    const int v = row(rng);
    const int k = kind(rng);
    if (k == 7)
      u = 300 + (u % 10);  // a pixel without a normal
    else if (u >= 295 && u < 315)
      u += 30;  // clear of them
    const Eigen::Vector3f p = at(u, v);
    const float sign = (i % 2 == 0) ? 1.0f : -1.0f;
    if (k == 8) {
      add(p * (1.0f + 0.2f / p.norm()));  // 20 cm behind the wall
    } else if (k == 9) {
      add(-p);  // behind the camera, on the same ray through the image
    } else {
      add(p * (1.0f + sign * off(rng) / p.norm()));
      if (k != 7) ++s.on_the_wall;
    }
  }
  for (int i = 0; i < 40; ++i) {  // outside the image: left, right, above and below
    const float f = 0.01f * static_cast<float>(i);
    add(Eigen::Vector3f(-3.0f - f, 0.0f, 1.5f));
    add(Eigen::Vector3f(3.0f + f, 0.0f, 1.5f));
    add(Eigen::Vector3f(0.0f, -3.0f - f, 1.5f));
    add(Eigen::Vector3f(0.0f, 3.0f + f, 1.5f));
  }
  // Left of the first row and right of the last: were they not refused, their pixel would be
  // before the reference's first surfel and after its last.
  add(Eigen::Vector3f(-3.0f, -0.69f, 1.5f));
  add(Eigen::Vector3f(3.0f, 0.69f, 1.5f));
  for (int i = 0; i < 50; ++i) add(at(100 + i, 5 + i % 20));  // on the rows facing away
  for (int i = 0; i < 60; ++i) {                              // on the grazing rows
    const int u = 100 + 7 * i;
    add(at(u >= 295 && u < 315 ? u + 30 : u, kAwayRows + 3 + i % 14));
    ++s.grazing;
  }
  s.samples.pad();
  return s;
}

void expectClose(const DenseIcpSums& got, const PlainSums& want) {
  EXPECT_EQ(got.associated, want.associated);
  double h_scale = 0.0;
  for (const double v : want.h) h_scale = std::max(h_scale, std::abs(v));
  for (std::size_t e = 0; e < want.h.size(); ++e)
    EXPECT_NEAR(got.h[e], want.h[e], 1e-4 * h_scale) << "h entry " << e;
  for (std::size_t e = 0; e < want.g.size(); ++e)
    EXPECT_NEAR(got.g[e], want.g[e], 1e-5 * want.g_abs[e]) << "g entry " << e;
  EXPECT_NEAR(got.sum_sq, want.sum_sq, 1e-4 * want.sum_sq);
  for (const double v : got.h) EXPECT_TRUE(std::isfinite(v));
  for (const double v : got.g) EXPECT_TRUE(std::isfinite(v));
}

TEST(DenseIcp, SumsEqualTheTermsWrittenPlainly) {
  const Scene s = scene();
  ASSERT_EQ(s.samples.size() % SampleSet::kSampleBlock, 0u);
  const PlainSums want = plainSums(s.samples, s.reference, s.cam, s.step, s.weight);
  // Every sample on the wall, and none of the others.
  ASSERT_EQ(want.associated, s.on_the_wall);
  ASSERT_GT(want.associated, 2000);
  expectClose(denseIcpTerms(s.samples, s.reference, s.cam, s.step), want);
}

TEST(DenseIcp, ANarrowerGateKeepsFewerAndTheSumsFollow) {
  Scene s = scene();
  s.step.gate_sq_m2 = 0.008f * 0.008f;  // between the samples' 1 and 15 mm
  const PlainSums want = plainSums(s.samples, s.reference, s.cam, s.step, s.weight);
  EXPECT_LT(want.associated, s.on_the_wall);
  EXPECT_GT(want.associated, 0);
  expectClose(denseIcpTerms(s.samples, s.reference, s.cam, s.step), want);
}

TEST(DenseIcp, TheViewingAngleLimitDecidesBothWays) {
  Scene s = scene();
  // A limit the wall's steeper parts (far up and down the image) are seen beyond: -n.q / |q|
  // is their cosine, 0.7-1 over the wall.
  s.step.min_facing = 0.9f;
  const PlainSums strict = plainSums(s.samples, s.reference, s.cam, s.step, s.weight);
  EXPECT_LT(strict.associated, s.on_the_wall - 100);
  EXPECT_GT(strict.associated, 100);
  expectClose(denseIcpTerms(s.samples, s.reference, s.cam, s.step), strict);
  // Past 90 degrees (half the cosine is negative): the grazing rows are kept too, the rows
  // facing away still not.
  s.step.min_facing = halfCos(120.0);
  const PlainSums wide = plainSums(s.samples, s.reference, s.cam, s.step, s.weight);
  EXPECT_EQ(wide.associated, s.on_the_wall + s.grazing);
  expectClose(denseIcpTerms(s.samples, s.reference, s.cam, s.step), wide);
}

TEST(DenseIcp, AReferenceOfTheWrongSizeOrUnpaddedSamplesGiveNothing) {
  const Scene s = scene();
  const auto nothing = [](const DenseIcpSums& sums) {
    EXPECT_EQ(sums.associated, 0);
    for (const double v : sums.h) EXPECT_EQ(v, 0.0);
    for (const double v : sums.g) EXPECT_EQ(v, 0.0);
    EXPECT_EQ(sums.sum_sq, 0.0);
  };
  nothing(denseIcpTerms(s.samples, {}, s.cam, s.step));
  std::vector<Surfel> short_reference(s.reference.begin(), s.reference.end() - kWidth);
  nothing(denseIcpTerms(s.samples, short_reference, s.cam, s.step));
  SampleSet unpadded = s.samples;
  unpadded.push(unpadded.size() > 0 ? Eigen::Vector3f(0.0f, 0.0f, 1.5f) : Eigen::Vector3f());
  nothing(denseIcpTerms(unpadded, s.reference, s.cam, s.step));
  SampleSet empty;
  empty.pad();
  nothing(denseIcpTerms(empty, s.reference, s.cam, s.step));
}

}  // namespace
