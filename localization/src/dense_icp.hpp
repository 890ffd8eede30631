#pragma once

// The dense point-to-plane terms of the RGB-D odometry's ICP, summed over every sample of the
// current frame in SIMD lanes (OpenCV's universal intrinsics: SSE2 or NEON, or their portable
// emulation). Private to the localization library; tests/localization/dense_icp_test.cpp
// checks it against the same sums written plainly.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace apscr::localization::detail {

/// A reference pixel as the ICP reads it: its point, its unit normal (NaN where it has none)
/// and the depth noise of its reading, in half a cache line (one read per sample: the
/// reference is 32 bytes a pixel, 9.8 MB at 640 x 480).
struct alignas(32) Surfel {
  float x_m = 0.0f;
  float y_m = 0.0f;
  float z_m = 0.0f;
  float nx = std::numeric_limits<float>::quiet_NaN();
  float ny = std::numeric_limits<float>::quiet_NaN();
  float nz = std::numeric_limits<float>::quiet_NaN();
  float sigma_m = 0.0f;  ///< the depth noise of the reading
  float unused = 0.0f;
};
static_assert(sizeof(Surfel) == 32);
// denseIcpTerms reads the fields by their place in a float table.
static_assert(offsetof(Surfel, x_m) == 0 * sizeof(float));
static_assert(offsetof(Surfel, y_m) == 1 * sizeof(float));
static_assert(offsetof(Surfel, z_m) == 2 * sizeof(float));
static_assert(offsetof(Surfel, nx) == 3 * sizeof(float));
static_assert(offsetof(Surfel, ny) == 4 * sizeof(float));
static_assert(offsetof(Surfel, nz) == 5 * sizeof(float));
static_assert(offsetof(Surfel, sigma_m) == 6 * sizeof(float));

/// The current frame's ICP samples (metres, the current camera's frame), one array per
/// coordinate, padded with NaN (never associated) to a multiple of kSampleBlock.
struct SampleSet {
  static constexpr std::size_t kSampleBlock = 8;
  std::vector<float> x;
  std::vector<float> y;
  std::vector<float> z;
  void clear();
  void push(const Eigen::Vector3f& p);
  void pad();  // after the last push
  [[nodiscard]] std::size_t size() const { return x.size(); }
};

/// The reference camera, distorted pinhole (Brown-Conrady k1 k2 p1 p2 k3), in float.
struct IcpCamera {
  float fx = 0, fy = 0, cx = 0, cy = 0, k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  int width = 0;
  int height = 0;
};

/// One Gauss-Newton iteration's association rule and weights.
struct IcpStepParams {
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  ///< ref_from_cur
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();
  float gate_sq_m2 = 0.0f;  ///< squared distance gate
  /// A surface is kept when -n.q >= min_facing |q|: half the cosine of the largest angle
  /// between its normal and the ray (negative beyond 90 degrees).
  float min_facing = 0.0f;
  float sqrt_weight = 1.0f;  ///< sqrt of a dense term's weight against a feature term
};

/// J^T W J (upper triangle, row by row: 21), J^T W r (6), how many samples were associated and
/// the sum of their squared point-to-plane residuals. J = [q x n, n] for the motion's twist
/// (rotation first), W = weight * huber(r / sigma_z at 2) / sigma_z^2.
struct DenseIcpSums {
  std::array<double, 21> h{};
  std::array<double, 6> g{};
  int associated = 0;
  double sum_sq = 0.0;
};

/// Every sample moved by the step's motion, projected into the reference (the pixel it falls
/// in), associated when that pixel has a normal, lies within the gate and faces both cameras.
/// Nothing is associated (all sums zero) unless `reference` has a surfel per pixel of the
/// camera, the samples are padded, and the image has fewer than 2^24 pixels.
[[nodiscard]] DenseIcpSums denseIcpTerms(const SampleSet& samples,
                                         const std::vector<Surfel>& reference,
                                         const IcpCamera& camera, const IcpStepParams& step);

}  // namespace apscr::localization::detail
