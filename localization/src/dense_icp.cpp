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

// The step's and the camera's constants in every lane.
struct Lanes {
  v_float32 r00, r01, r02, r10, r11, r12, r20, r21, r22;
  v_float32 tx, ty, tz;
  v_float32 k1, k2, k3, p1, p2, fx, fy, cx, cy;
  v_float32 width, height, floats_per_surfel;
  v_float32 gate_sq_m2, min_facing, sqrt_weight;
  v_float32 zero = cv::vx_setzero_f32();
  v_float32 one = cv::vx_setall_f32(1.0f);
  v_float32 two = cv::vx_setall_f32(2.0f);
  v_float32 half = cv::vx_setall_f32(0.5f);

  Lanes(const IcpCamera& c, const IcpStepParams& s) {
    const auto all = [](float v) { return cv::vx_setall_f32(v); };
    const Eigen::Matrix3f& r = s.rotation;
    r00 = all(r(0, 0)), r01 = all(r(0, 1)), r02 = all(r(0, 2));
    r10 = all(r(1, 0)), r11 = all(r(1, 1)), r12 = all(r(1, 2));
    r20 = all(r(2, 0)), r21 = all(r(2, 1)), r22 = all(r(2, 2));
    tx = all(s.translation.x()), ty = all(s.translation.y()), tz = all(s.translation.z());
    k1 = all(c.k1), k2 = all(c.k2), k3 = all(c.k3), p1 = all(c.p1), p2 = all(c.p2);
    fx = all(c.fx), fy = all(c.fy), cx = all(c.cx), cy = all(c.cy);
    width = all(static_cast<float>(c.width));
    height = all(static_cast<float>(c.height));
    floats_per_surfel = all(static_cast<float>(kFloatsPerSurfel));
    gate_sq_m2 = all(s.gate_sq_m2);
    min_facing = all(s.min_facing);
    sqrt_weight = all(s.sqrt_weight);
  }
};

// A chunk of samples between the two stages: each moved into the reference's frame, whether
// it falls in the image, and its surfel's first float.
constexpr std::size_t kChunk = 64;
static_assert(kChunk % SampleSet::kSampleBlock == 0);
struct Chunk {
  alignas(64) float qx[kChunk];
  alignas(64) float qy[kChunk];
  alignas(64) float qz[kChunk];
  alignas(64) float valid[kChunk];
  alignas(64) int index[kChunk];
};

// Stage 1: where each sample of [begin, begin + count) falls, its surfel's cache line asked for
// at once.
void locate(const SampleSet& samples, std::size_t begin, std::size_t count, const Lanes& k,
            const float* table, Chunk& chunk) {
  for (std::size_t o = 0; o + kLanes <= count; o += kLanes) {
    const std::size_t i = begin + o;
    const v_float32 sx = cv::vx_load(samples.x.data() + i);
    const v_float32 sy = cv::vx_load(samples.y.data() + i);
    const v_float32 sz = cv::vx_load(samples.z.data() + i);
    const v_float32 qx =
        cv::v_muladd(k.r00, sx, cv::v_muladd(k.r01, sy, cv::v_muladd(k.r02, sz, k.tx)));
    const v_float32 qy =
        cv::v_muladd(k.r10, sx, cv::v_muladd(k.r11, sy, cv::v_muladd(k.r12, sz, k.ty)));
    const v_float32 qz =
        cv::v_muladd(k.r20, sx, cv::v_muladd(k.r21, sy, cv::v_muladd(k.r22, sz, k.tz)));
    // Through the distorted model to the pixel it falls in (NaN compares false: never kept).
    v_float32 valid = qz > k.zero;
    const v_float32 inv_z = k.one / qz;
    const v_float32 x = qx * inv_z;
    const v_float32 y = qy * inv_z;
    const v_float32 r2 = cv::v_muladd(x, x, y * y);
    const v_float32 radial =
        cv::v_muladd(r2, cv::v_muladd(r2, cv::v_muladd(r2, k.k3, k.k2), k.k1), k.one);
    const v_float32 xy2 = k.two * x * y;
    const v_float32 xd = x * radial + k.p1 * xy2 + k.p2 * cv::v_muladd(k.two * x, x, r2);
    const v_float32 yd = y * radial + k.p1 * cv::v_muladd(k.two * y, y, r2) + k.p2 * xy2;
    const v_float32 uf = cv::v_muladd(k.fx, xd, k.cx) + k.half;
    const v_float32 vf = cv::v_muladd(k.fy, yd, k.cy) + k.half;
    valid = valid & (uf >= k.zero) & (vf >= k.zero) & (uf < k.width) & (vf < k.height);
    // The surfel's first float (exact in float: the image has fewer than 2^24 pixels); lanes
    // not kept are zeroed first, so no NaN is ever converted to an integer.
    const v_float32 u_kept = cv::v_select(valid, uf, k.zero);
    const v_float32 v_kept = cv::v_select(valid, vf, k.zero);
    const v_float32 first = cv::v_muladd(cv::v_cvt_f32(cv::v_trunc(v_kept)), k.width,
                                         cv::v_cvt_f32(cv::v_trunc(u_kept))) *
                            k.floats_per_surfel;
    cv::v_store_aligned(chunk.index + o, cv::v_round(first));
    for (std::size_t l = 0; l < static_cast<std::size_t>(kLanes); ++l)
      __builtin_prefetch(table + chunk.index[o + l]);
    cv::v_store_aligned(chunk.qx + o, qx);
    cv::v_store_aligned(chunk.qy + o, qy);
    cv::v_store_aligned(chunk.qz + o, qz);
    cv::v_store_aligned(chunk.valid + o, valid);
  }
}

// Stage 2: the terms of a located chunk (its lines have arrived meanwhile) into the lane sums.
void addTerms(const Chunk& chunk, std::size_t count, const Lanes& k, const float* table,
              LaneSums& sums, DenseIcpSums& out, std::size_t& since_flush) {
  for (std::size_t o = 0; o + kLanes <= count; o += kLanes) {
    const v_float32 qx = cv::vx_load_aligned(chunk.qx + o);
    const v_float32 qy = cv::vx_load_aligned(chunk.qy + o);
    const v_float32 qz = cv::vx_load_aligned(chunk.qz + o);
    v_float32 valid = cv::vx_load_aligned(chunk.valid + o);
    const int* index = chunk.index + o;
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
    valid = valid & (cv::v_muladd(dx, dx, cv::v_muladd(dy, dy, dz * dz)) <= k.gate_sq_m2);
    // The surface must face the reference camera at a similar angle from both sides.
    const v_float32 facing = k.zero - cv::v_muladd(nx, qx, cv::v_muladd(ny, qy, nz * qz));
    const v_float32 q_norm = cv::v_sqrt(cv::v_muladd(qx, qx, cv::v_muladd(qy, qy, qz * qz)));
    valid = valid & (facing >= k.min_facing * q_norm);
    const v_float32 res = cv::v_muladd(nx, dx, cv::v_muladd(ny, dy, nz * dz));
    const v_float32 abs_r = cv::v_abs(res);
    const v_float32 two_sigma = k.two * sigma;
    // sqrt(weight * huber / sigma^2), Huber's weight at 2 sigma.
    const v_float32 huber = cv::v_select(abs_r <= two_sigma, k.one,
                                         cv::v_sqrt(two_sigma / cv::v_max(abs_r, two_sigma)));
    const v_float32 sw = k.sqrt_weight * huber / sigma;
    // A term not kept is zero in every entry (its lanes may hold NaN or infinity).
    const std::array<v_float32, 7> row{cv::v_select(valid, sw * (qy * nz - qz * ny), k.zero),
                                       cv::v_select(valid, sw * (qz * nx - qx * nz), k.zero),
                                       cv::v_select(valid, sw * (qx * ny - qy * nx), k.zero),
                                       cv::v_select(valid, sw * nx, k.zero),
                                       cv::v_select(valid, sw * ny, k.zero),
                                       cv::v_select(valid, sw * nz, k.zero),
                                       cv::v_select(valid, sw * res, k.zero)};
    accumulate(row, sums);
    const v_float32 kept_res = cv::v_select(valid, res, k.zero);
    sums.sum_sq = cv::v_muladd(kept_res, kept_res, sums.sum_sq);
    sums.associated = sums.associated - cv::v_reinterpret_as_s32(valid);
    if (++since_flush == kFlushEvery) {
      sums.foldInto(out);
      since_flush = 0;
    }
  }
}

}  // namespace

DenseIcpSums denseIcpTerms(const SampleSet& samples, const std::vector<Surfel>& reference,
                           const IcpCamera& camera, const IcpStepParams& step) {
  DenseIcpSums out;
  const auto pixels = static_cast<std::uint64_t>(std::max(0, camera.width)) *
                      static_cast<std::uint64_t>(std::max(0, camera.height));
  if (pixels == 0 || pixels >= (1ULL << 24) || reference.size() != pixels ||
      samples.size() % SampleSet::kSampleBlock != 0 || samples.y.size() != samples.size() ||
      samples.z.size() != samples.size()) {
    return out;
  }
  const Lanes k(camera, step);
  const float* table = reinterpret_cast<const float*>(reference.data());
  LaneSums sums{};
  sums.zero();
  sums.associated = cv::vx_setzero_s32();
  // In chunks: first where every sample of the chunk falls, with its surfel's cache line asked
  // for at once; then the terms, by when the lines have arrived (waiting for each in turn was
  // most of the ICP's time).
  Chunk chunk;
  std::size_t since_flush = 0;
  for (std::size_t begin = 0; begin < samples.size(); begin += kChunk) {
    const std::size_t count = std::min(kChunk, samples.size() - begin);
    locate(samples, begin, count, k, table, chunk);
    addTerms(chunk, count, k, table, sums, out, since_flush);
  }
  sums.foldInto(out);
  out.associated = cv::v_reduce_sum(sums.associated);
  return out;
}

}  // namespace apscr::localization::detail
