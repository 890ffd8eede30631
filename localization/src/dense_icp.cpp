#include "dense_icp.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <cmath>

namespace apscr::localization::detail {

void SampleSet::clear() {
  x.clear();
  y.clear();
  z.clear();
}

void SampleSet::push(const Eigen::Vector3f& p) {
  x.push_back(p.x());
  y.push_back(p.y());
  z.push_back(p.z());
}

void SampleSet::pad() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  while (x.size() % kSampleBlock != 0) push({nan, nan, nan});
}

namespace {

using cv::v_float32;
using cv::v_int32;

constexpr int kLanes = v_float32::nlanes;
static_assert(SampleSet::kSampleBlock % kLanes == 0);
constexpr int kFloatsPerSurfel = static_cast<int>(sizeof(Surfel) / sizeof(float));
// Lane sums are folded into the double totals this often (float keeps about 7 digits, a block
// of this many terms loses none that matter).
constexpr std::size_t kFlushEvery = 64;

// The 27 products summed per lane: the 21 of J^T W J and the 6 of J^T W r.
struct LaneSums {
  std::array<v_float32, 27> terms;
  v_float32 sum_sq;
  v_int32 associated;  // per lane: a kept lane adds one (its mask is -1, subtracted)
  void zero() {
    for (v_float32& t : terms) t = cv::vx_setzero_f32();
    sum_sq = cv::vx_setzero_f32();
  }
  void foldInto(DenseIcpSums& out) {
    for (std::size_t e = 0; e < 21; ++e) out.h[e] += cv::v_reduce_sum(terms[e]);
    for (std::size_t e = 0; e < 6; ++e) out.g[e] += cv::v_reduce_sum(terms[21 + e]);
    out.sum_sq += cv::v_reduce_sum(sum_sq);
    zero();
  }
};

inline void accumulate(const std::array<v_float32, 7>& row, LaneSums& sums) {
  std::size_t e = 0;
#pragma GCC unroll 6
  for (std::size_t a = 0; a < 6; ++a) {
#pragma GCC unroll 6
    for (std::size_t b = a; b < 6; ++b) {
      sums.terms[e] = cv::v_muladd(row[a], row[b], sums.terms[e]);
      ++e;
    }
  }
#pragma GCC unroll 6
  for (std::size_t a = 0; a < 6; ++a)
    sums.terms[21 + a] = cv::v_muladd(row[a], row[6], sums.terms[21 + a]);
}

}  // namespace

DenseIcpSums denseIcpTerms(const SampleSet& samples, const std::vector<Surfel>& reference,
                           const IcpCamera& camera, const IcpStepParams& step) {
  DenseIcpSums out;
  if (reference.empty()) return out;
  const Eigen::Matrix3f& r = step.rotation;
  const Eigen::Vector3f& t = step.translation;
  const v_float32 r00 = cv::vx_setall_f32(r(0, 0)), r01 = cv::vx_setall_f32(r(0, 1)),
                  r02 = cv::vx_setall_f32(r(0, 2)), r10 = cv::vx_setall_f32(r(1, 0)),
                  r11 = cv::vx_setall_f32(r(1, 1)), r12 = cv::vx_setall_f32(r(1, 2)),
                  r20 = cv::vx_setall_f32(r(2, 0)), r21 = cv::vx_setall_f32(r(2, 1)),
                  r22 = cv::vx_setall_f32(r(2, 2));
  const v_float32 tx = cv::vx_setall_f32(t.x()), ty = cv::vx_setall_f32(t.y()),
                  tz = cv::vx_setall_f32(t.z());
  const v_float32 zero = cv::vx_setzero_f32();
  const v_float32 one = cv::vx_setall_f32(1.0f);
  const v_float32 two = cv::vx_setall_f32(2.0f);
  const v_float32 half = cv::vx_setall_f32(0.5f);
  const v_float32 k1 = cv::vx_setall_f32(camera.k1), k2 = cv::vx_setall_f32(camera.k2),
                  k3 = cv::vx_setall_f32(camera.k3), p1 = cv::vx_setall_f32(camera.p1),
                  p2 = cv::vx_setall_f32(camera.p2);
  const v_float32 fx = cv::vx_setall_f32(camera.fx), fy = cv::vx_setall_f32(camera.fy),
                  cx = cv::vx_setall_f32(camera.cx), cy = cv::vx_setall_f32(camera.cy);
  const v_float32 width = cv::vx_setall_f32(static_cast<float>(camera.width));
  const v_float32 height = cv::vx_setall_f32(static_cast<float>(camera.height));
  const v_float32 floats_per_surfel = cv::vx_setall_f32(static_cast<float>(kFloatsPerSurfel));
  const v_float32 gate_sq = cv::vx_setall_f32(step.gate_sq);
  const v_float32 min_facing_sq = cv::vx_setall_f32(step.min_facing_sq);
  const v_float32 sqrt_weight = cv::vx_setall_f32(step.sqrt_weight);
  const float* table = reinterpret_cast<const float*>(reference.data());

  LaneSums sums{};
  sums.zero();
  sums.associated = cv::vx_setzero_s32();
  // In chunks: first where every sample of the chunk falls, with its surfel's cache line asked
  // for at once; then the terms, by when the lines have arrived (the surfels are megabytes,
  // and waiting for each in turn was most of the time).
  constexpr std::size_t kChunk = 64;
  static_assert(kChunk % SampleSet::kSampleBlock == 0);
  alignas(64) float chunk_qx[kChunk];
  alignas(64) float chunk_qy[kChunk];
  alignas(64) float chunk_qz[kChunk];
  alignas(64) float chunk_valid[kChunk];
  alignas(64) int chunk_index[kChunk];
  std::size_t since_flush = 0;
  for (std::size_t begin = 0; begin < samples.size(); begin += kChunk) {
    const std::size_t count = std::min(kChunk, samples.size() - begin);
    for (std::size_t o = 0; o + kLanes <= count; o += kLanes) {
      const std::size_t i = begin + o;
      const v_float32 sx = cv::vx_load(samples.x.data() + i);
      const v_float32 sy = cv::vx_load(samples.y.data() + i);
      const v_float32 sz = cv::vx_load(samples.z.data() + i);
      // The sample in the reference frame.
      const v_float32 qx = cv::v_muladd(r00, sx, cv::v_muladd(r01, sy, cv::v_muladd(r02, sz, tx)));
      const v_float32 qy = cv::v_muladd(r10, sx, cv::v_muladd(r11, sy, cv::v_muladd(r12, sz, ty)));
      const v_float32 qz = cv::v_muladd(r20, sx, cv::v_muladd(r21, sy, cv::v_muladd(r22, sz, tz)));
      // Through the distorted model to the pixel it falls in (NaN compares false: never kept).
      v_float32 valid = qz > zero;
      const v_float32 inv_z = one / qz;
      const v_float32 x = qx * inv_z;
      const v_float32 y = qy * inv_z;
      const v_float32 r2 = cv::v_muladd(x, x, y * y);
      const v_float32 radial =
          cv::v_muladd(r2, cv::v_muladd(r2, cv::v_muladd(r2, k3, k2), k1), one);
      const v_float32 xy2 = two * x * y;
      const v_float32 xd = x * radial + p1 * xy2 + p2 * cv::v_muladd(two * x, x, r2);
      const v_float32 yd = y * radial + p1 * cv::v_muladd(two * y, y, r2) + p2 * xy2;
      const v_float32 uf = cv::v_muladd(fx, xd, cx) + half;
      const v_float32 vf = cv::v_muladd(fy, yd, cy) + half;
      valid = valid & (uf >= zero) & (vf >= zero) & (uf < width) & (vf < height);
      // Its surfel's first float (exact in float: the image has far fewer than 2^24 pixels).
      const v_float32 first =
          cv::v_muladd(cv::v_cvt_f32(cv::v_trunc(vf)), width, cv::v_cvt_f32(cv::v_trunc(uf))) *
          floats_per_surfel;
      cv::v_store_aligned(chunk_index + o, cv::v_select(cv::v_reinterpret_as_s32(valid),
                                                        cv::v_round(first), cv::vx_setzero_s32()));
      for (std::size_t l = 0; l < static_cast<std::size_t>(kLanes); ++l)
        __builtin_prefetch(table + chunk_index[o + l]);
      cv::v_store_aligned(chunk_qx + o, qx);
      cv::v_store_aligned(chunk_qy + o, qy);
      cv::v_store_aligned(chunk_qz + o, qz);
      cv::v_store_aligned(chunk_valid + o, valid);
    }
    for (std::size_t o = 0; o + kLanes <= count; o += kLanes) {
      const v_float32 qx = cv::vx_load_aligned(chunk_qx + o);
      const v_float32 qy = cv::vx_load_aligned(chunk_qy + o);
      const v_float32 qz = cv::vx_load_aligned(chunk_qz + o);
      v_float32 valid = cv::vx_load_aligned(chunk_valid + o);
      const int* index = chunk_index + o;
      const v_float32 px = cv::vx_lut(table + 0, index);
      const v_float32 py = cv::vx_lut(table + 1, index);
      const v_float32 pz = cv::vx_lut(table + 2, index);
      const v_float32 nx = cv::vx_lut(table + 3, index);
      const v_float32 ny = cv::vx_lut(table + 4, index);
      const v_float32 nz = cv::vx_lut(table + 5, index);
      const v_float32 sigma = cv::vx_lut(table + 6, index);
      valid = valid & (nx == nx);
      const v_float32 dx = qx - px;
      const v_float32 dy = qy - py;
      const v_float32 dz = qz - pz;
      valid = valid & (cv::v_muladd(dx, dx, cv::v_muladd(dy, dy, dz * dz)) <= gate_sq);
      // The surface must face the reference camera at a similar angle from both sides.
      const v_float32 facing = zero - cv::v_muladd(nx, qx, cv::v_muladd(ny, qy, nz * qz));
      const v_float32 q_sq = cv::v_muladd(qx, qx, cv::v_muladd(qy, qy, qz * qz));
      valid = valid & (facing >= zero) & (facing * facing >= min_facing_sq * q_sq);
      const v_float32 res = cv::v_muladd(nx, dx, cv::v_muladd(ny, dy, nz * dz));
      const v_float32 abs_r = cv::v_abs(res);
      const v_float32 two_sigma = two * sigma;
      // sqrt(weight * huber / sigma^2), Huber's weight at 2 sigma.
      const v_float32 huber = cv::v_select(abs_r <= two_sigma, one,
                                           cv::v_sqrt(two_sigma / cv::v_max(abs_r, two_sigma)));
      const v_float32 sw = sqrt_weight * huber / sigma;
      // A term not kept is zero in every entry (its lanes may hold NaN or infinity).
      const std::array<v_float32, 7> row{cv::v_select(valid, sw * (qy * nz - qz * ny), zero),
                                         cv::v_select(valid, sw * (qz * nx - qx * nz), zero),
                                         cv::v_select(valid, sw * (qx * ny - qy * nx), zero),
                                         cv::v_select(valid, sw * nx, zero),
                                         cv::v_select(valid, sw * ny, zero),
                                         cv::v_select(valid, sw * nz, zero),
                                         cv::v_select(valid, sw * res, zero)};
      accumulate(row, sums);
      const v_float32 kept_res = cv::v_select(valid, res, zero);
      sums.sum_sq = cv::v_muladd(kept_res, kept_res, sums.sum_sq);
      sums.associated = sums.associated - cv::v_reinterpret_as_s32(valid);
      if (++since_flush == kFlushEvery) {
        sums.foldInto(out);
        since_flush = 0;
      }
    }
  }
  sums.foldInto(out);
  out.associated = cv::v_reduce_sum(sums.associated);
  return out;
}

}  // namespace apscr::localization::detail
