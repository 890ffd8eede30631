// The SIMD sums of the dense ICP terms against the same sums written plainly, in double, from
// their definition (rgbd_odometry.hpp, localization/README.md "RGB-D odometry").

#include "dense_icp.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace {

using apscr::localization::detail::DenseIcpSums;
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
  c.k1 = 0.01f;  // small: the test's surfels lie on pinhole rays, a pixel or so off
  c.p1 = 0.0005f;
  c.width = kWidth;
  c.height = kHeight;
  return c;
}

// The reference: a sloping wall, every pixel on it. Columns 300-309 have no normal; rows 0-29
// have a normal that faces away from the camera.
std::vector<Surfel> wall(const IcpCamera& c, float depth_k) {
  std::vector<Surfel> out(static_cast<std::size_t>(kWidth * kHeight));
  const Eigen::Vector3f normal = Eigen::Vector3f(0.2f, 0.0f, -1.0f).normalized();  // to camera
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const float rx = (static_cast<float>(u) - c.cx) / c.fx;
      const float ry = (static_cast<float>(v) - c.cy) / c.fy;
      const float z = 1.5f / (1.0f - 0.2f * rx);
      Surfel& s = out[static_cast<std::size_t>(v * kWidth + u)];
      s.px = rx * z;
      s.py = ry * z;
      s.pz = z;
      s.sigma_z = depth_k * z * z;
      if (u >= 300 && u < 310) continue;  // NaN normal
      const Eigen::Vector3f n = v < 30 ? Eigen::Vector3f(0.0f, 0.0f, 1.0f) : normal;
      s.nx = n.x();
      s.ny = n.y();
      s.nz = n.z();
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
    const Eigen::Vector3d d = q - Eigen::Vector3d(s.px, s.py, s.pz);
    if (d.squaredNorm() > p.gate_sq) continue;
    const double facing = -n.dot(q);
    if (facing < 0.0 || facing * facing < p.min_facing_sq * q.squaredNorm()) continue;
    const double res = n.dot(d);
    const double huber = std::abs(res) <= 2.0 * s.sigma_z ? 1.0 : 2.0 * s.sigma_z / std::abs(res);
    const double w = weight * huber / (s.sigma_z * s.sigma_z);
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
  int expected_kept = 0;  // by construction
};

// Samples on the wall (1-15 mm off it along the view ray: kept, some beyond Huber's 2 sigma),
// off it by 20 cm (beyond the gate), behind the camera, outside the image, on pixels without
// a normal and on the rows facing away; seen from a camera moved by `step`.
Scene scene() {
  Scene s;
  s.reference = wall(s.cam, 1.425e-3f);
  s.step.rotation =
      Eigen::AngleAxisf(0.02f, Eigen::Vector3f(0.3f, 1.0f, 0.1f).normalized()).toRotationMatrix();
  s.step.translation = Eigen::Vector3f(0.01f, -0.005f, 0.02f);
  s.step.gate_sq = 0.05f * 0.05f;
  const float facing = std::cos(40.0f * static_cast<float>(M_PI) / 180.0f) * 0.5f;
  s.step.min_facing_sq = facing * facing;
  s.step.sqrt_weight = std::sqrt(static_cast<float>(s.weight));
  const Eigen::Matrix3f rt = s.step.rotation.transpose();
  const auto add = [&](const Eigen::Vector3f& in_reference) {
    s.samples.push(rt * (in_reference - s.step.translation));
  };
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> col(40, kWidth - 41);
  std::uniform_int_distribution<int> row(40, kHeight - 41);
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
    const Surfel& at = s.reference[static_cast<std::size_t>(v * kWidth + u)];
    const Eigen::Vector3f p(at.px, at.py, at.pz);
    const float sign = (i % 2 == 0) ? 1.0f : -1.0f;
    if (k == 8) {
      add(p * (1.0f + 0.2f / p.norm()));  // 20 cm behind the wall
    } else if (k == 9) {
      add(Eigen::Vector3f(p.x(), p.y(), -p.z()));  // behind the camera
    } else {
      add(p * (1.0f + sign * off(rng) / p.norm()));
      if (k != 7) ++s.expected_kept;
    }
  }
  for (int i = 0; i < 40; ++i) {  // outside the image
    add(Eigen::Vector3f(3.0f + 0.01f * static_cast<float>(i), 0.0f, 1.5f));
  }
  for (int i = 0; i < 50; ++i) {  // on the rows facing away
    const Surfel& at = s.reference[static_cast<std::size_t>((5 + i % 20) * kWidth + 100 + i)];
    add(Eigen::Vector3f(at.px, at.py, at.pz));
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
}

TEST(DenseIcp, SumsEqualTheTermsWrittenPlainly) {
  const Scene s = scene();
  ASSERT_EQ(s.samples.size() % SampleSet::kSampleBlock, 0u);
  const PlainSums want = plainSums(s.samples, s.reference, s.cam, s.step, s.weight);
  // Every kept sample of the construction, and none of the others.
  ASSERT_EQ(want.associated, s.expected_kept);
  ASSERT_GT(want.associated, 2000);
  const DenseIcpSums got =
      apscr::localization::detail::denseIcpTerms(s.samples, s.reference, s.cam, s.step);
  expectClose(got, want);
  for (const double v : got.h) EXPECT_TRUE(std::isfinite(v));
}

TEST(DenseIcp, ANarrowerGateKeepsFewerAndTheSumsFollow) {
  Scene s = scene();
  s.step.gate_sq = 0.008f * 0.008f;  // between the samples' 1 and 15 mm
  const PlainSums want = plainSums(s.samples, s.reference, s.cam, s.step, s.weight);
  EXPECT_LT(want.associated, s.expected_kept);
  EXPECT_GT(want.associated, 0);
  expectClose(apscr::localization::detail::denseIcpTerms(s.samples, s.reference, s.cam, s.step),
              want);
}

TEST(DenseIcp, NoReferenceAndNoSamplesGiveNothing) {
  const Scene s = scene();
  const DenseIcpSums none =
      apscr::localization::detail::denseIcpTerms(s.samples, {}, s.cam, s.step);
  EXPECT_EQ(none.associated, 0);
  SampleSet empty;
  empty.pad();
  const DenseIcpSums nothing =
      apscr::localization::detail::denseIcpTerms(empty, s.reference, s.cam, s.step);
  EXPECT_EQ(nothing.associated, 0);
  EXPECT_EQ(nothing.h[0], 0.0);
}

}  // namespace
