#include "apscr/localization/ir_detector.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace apscr::localization {
namespace {

using SteadyClock = std::chrono::steady_clock;

// The brightest pixel of every other row (a mark is at least two rows tall): a vectorised
// pass over half the frame.
int framePeak(const GrayImageView& image) {
  std::uint8_t peak = 0;
  for (int y = 0; y < image.height; y += 2) {
    const std::uint8_t* row = image.row(y);
    int x = 0;
#if defined(__SSE2__)
    __m128i acc = _mm_setzero_si128();
    for (; x + 16 <= image.width; x += 16) {
      acc = _mm_max_epu8(acc, _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x)));
    }
    alignas(16) std::uint8_t lanes[16];
    _mm_store_si128(reinterpret_cast<__m128i*>(lanes), acc);
    for (const std::uint8_t v : lanes) peak = std::max(peak, v);
#endif
    for (; x < image.width; ++x) peak = std::max(peak, row[x]);
  }
  return peak;
}

// Index of the first pixel at or after `x` that is >= threshold, or `width`.
int nextBright(const std::uint8_t* row, int x, int width, std::uint8_t threshold) {
#if defined(__SSE2__)
  // 16 pixels at a time: max(v, t) == v exactly where v >= t.
  const __m128i t = _mm_set1_epi8(static_cast<char>(threshold));
  for (; x + 16 <= width; x += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
    const int mask = _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_max_epu8(v, t), v));
    if (mask != 0) return x + __builtin_ctz(static_cast<unsigned>(mask));
  }
#endif
  for (; x < width; ++x) {
    if (row[x] >= threshold) return x;
  }
  return width;
}

struct Triple {
  int b, c, a;
  double leg;
  int id_marks = 0;  ///< candidates on its ID lattice points
};

}  // namespace

IrLandmarkDetector::IrLandmarkDetector(const CameraModel& camera, IrDetectorOptions options)
    : camera_(camera), options_(options) {}

int IrLandmarkDetector::find(int i) {
  while (runs_[static_cast<std::size_t>(i)].parent != i) {
    auto& r = runs_[static_cast<std::size_t>(i)];
    r.parent = runs_[static_cast<std::size_t>(r.parent)].parent;  // path halving
    i = r.parent;
  }
  return i;
}

// Step 1. The threshold: fixed, or adapted to the frame from its background and its peak.
void IrLandmarkDetector::chooseThreshold(const GrayImageView& image, IrDetectorResult& out) const {
  if (options_.threshold_mode == IrDetectorOptions::Threshold::Fixed) {
    out.threshold = std::clamp(options_.fixed_threshold, 1, 255);
    out.background = 0;
    return;
  }
  std::array<int, 256> histogram{};
  int samples = 0;
  const int step = std::max(1, options_.auto_sample_step);
  for (int y = step / 2; y < image.height; y += step) {
    const std::uint8_t* row = image.row(y);
    for (int x = step / 2; x < image.width; x += step) {
      ++histogram[row[x]];
      ++samples;
    }
  }
  int background = 0;
  for (int acc = 0; background < 255; ++background) {
    acc += histogram[static_cast<std::size_t>(background)];
    if (2 * acc >= samples) break;
  }
  const int peak = framePeak(image);
  out.background = background;
  if (peak - background < options_.min_contrast) {
    out.threshold = 256;  // nothing is bright enough to be a mark
    return;
  }
  out.threshold = std::clamp(
      background + static_cast<int>(std::lround(options_.auto_fraction * (peak - background))), 1,
      255);
}

// Step 2. Bright runs, row by row; the dark majority of the frame is skipped 16 pixels at a time.
void IrLandmarkDetector::extractRuns(const GrayImageView& image, int threshold) {
  runs_.clear();
  row_start_.assign(static_cast<std::size_t>(image.height) + 1, 0);
  if (threshold > 255) return;
  const auto t = static_cast<std::uint8_t>(threshold);
  for (int y = 0; y < image.height; ++y) {
    row_start_[static_cast<std::size_t>(y)] = static_cast<int>(runs_.size());
    const std::uint8_t* row = image.row(y);
    int x = nextBright(row, 0, image.width, t);
    while (x < image.width) {
      int end = x + 1;
      while (end < image.width && row[end] >= t) ++end;
      runs_.push_back({y, x, end, static_cast<int>(runs_.size())});
      x = nextBright(row, end, image.width, t);
    }
  }
  row_start_[static_cast<std::size_t>(image.height)] = static_cast<int>(runs_.size());
}

// Step 3. Runs that touch (8-connectivity) across adjacent rows join one region; each
// region's pixel count, intensity-weighted centroid, second moments and box are summed.
void IrLandmarkDetector::labelRuns(const GrayImageView& image, int background) {
  for (int y = 1; y < image.height; ++y) {
    int p = row_start_[static_cast<std::size_t>(y - 1)];
    const int p_end = row_start_[static_cast<std::size_t>(y)];
    const int c_end = row_start_[static_cast<std::size_t>(y + 1)];
    for (int c = p_end; c < c_end; ++c) {
      const Run& cur = runs_[static_cast<std::size_t>(c)];
      while (p < p_end && runs_[static_cast<std::size_t>(p)].x1 < cur.x0) ++p;
      for (int q = p; q < p_end && runs_[static_cast<std::size_t>(q)].x0 <= cur.x1; ++q) {
        const int ra = find(c);
        const int rb = find(q);
        if (ra != rb) runs_[static_cast<std::size_t>(std::max(ra, rb))].parent = std::min(ra, rb);
      }
    }
  }
  regions_.clear();
  region_of_root_.assign(runs_.size(), -1);
  for (int i = 0; i < static_cast<int>(runs_.size()); ++i) {
    const int root = find(i);
    int& region_index = region_of_root_[static_cast<std::size_t>(root)];
    const Run& run = runs_[static_cast<std::size_t>(i)];
    if (region_index < 0) {
      region_index = static_cast<int>(regions_.size());
      Region fresh;
      fresh.min_x = run.x0;
      fresh.max_x = run.x1 - 1;
      fresh.min_y = fresh.max_y = run.y;
      regions_.push_back(fresh);
    }
    Region& r = regions_[static_cast<std::size_t>(region_index)];
    const std::uint8_t* row = image.row(run.y);
    const double y = run.y;
    for (int x = run.x0; x < run.x1; ++x) {
      const double w = std::max(1, row[x] - background);
      r.weight += w;
      r.wx += w * x;
      r.wy += w * y;
    }
    // Unweighted sums of the run in closed form.
    const double n = run.x1 - run.x0;
    const double sx = 0.5 * n * (run.x0 + run.x1 - 1);
    const double a = run.x0;
    const double b = run.x1 - 1;
    const double sxx = (b * (b + 1) * (2 * b + 1) - (a - 1) * a * (2 * a - 1)) / 6.0;
    r.n += n;
    r.sx += sx;
    r.sy += n * y;
    r.sxx += sxx;
    r.syy += n * y * y;
    r.sxy += sx * y;
    r.min_x = std::min(r.min_x, run.x0);
    r.max_x = std::max(r.max_x, run.x1 - 1);
    r.max_y = std::max(r.max_y, run.y);
  }
}

// Step 4. Mark candidates: regions of a plausible pixel count whose pixels are clustered like
// a disc (elongation of the second moments, fill of the box); undistorted centroids.
void IrLandmarkDetector::keepCandidates(const GrayImageView& image, IrDetectorResult& out) {
  out.regions = static_cast<int>(regions_.size());
  const int m = options_.border_margin_px;
  for (const Region& r : regions_) {
    if (r.n < options_.min_mark_pixels || r.n > options_.max_mark_pixels) continue;
    const double box = static_cast<double>(r.max_x - r.min_x + 1) * (r.max_y - r.min_y + 1);
    if (r.n / box < options_.min_fill) continue;
    const double mx = r.sx / r.n;
    const double my = r.sy / r.n;
    const double cxx = r.sxx / r.n - mx * mx + 1.0 / 12.0;  // + pixel's own extent
    const double cyy = r.syy / r.n - my * my + 1.0 / 12.0;
    const double cxy = r.sxy / r.n - mx * my;
    const double tr = 0.5 * (cxx + cyy);
    const double d = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
    const double elongation = std::sqrt((tr + d) / std::max(1e-9, tr - d));
    if (elongation > options_.max_elongation) continue;
    MarkBlob blob;
    blob.centroid_px = {r.wx / r.weight, r.wy / r.weight};
    blob.normalized = camera_.undistortToNormalized(blob.centroid_px);
    blob.pixels = static_cast<int>(r.n);
    blob.elongation = elongation;
    blob.min_x = r.min_x;
    blob.min_y = r.min_y;
    blob.max_x = r.max_x;
    blob.max_y = r.max_y;
    blob.touches_border =
        r.min_x < m || r.min_y < m || r.max_x >= image.width - m || r.max_y >= image.height - m;
    out.candidates.push_back(blob);
  }
}

namespace {

// A landmark's plate as its position marks place it: B, and the map from undistorted,
// pinhole-equivalent pixels (less B) to lattice units.
struct Plate {
  Eigen::Vector2d origin;
  Eigen::Matrix2d to_lattice;
};

bool onPlate(const Plate& plate, const Eigen::Vector2d& q) {
  const Eigen::Vector2d st = plate.to_lattice * (q - plate.origin);
  return st.x() > -0.5 && st.y() > -0.5 && st.x() < 4.5 && st.y() < 4.5;
}

// What Steps 5-8 read of one frame.
struct LandmarkSearch {
  const CameraModel& camera;
  const IrDetectorOptions& options;
  const GrayImageView& image;
  const std::vector<MarkBlob>& cand;      ///< Step 4's candidates
  const std::vector<Eigen::Vector2d>& p;  ///< their undistorted, pinhole-equivalent positions
};

// Undistorted, pinhole-equivalent pixel positions: here the plate is affine.
std::vector<Eigen::Vector2d> pinholePositions(const CameraModel& camera,
                                              const std::vector<MarkBlob>& cand) {
  const int n = static_cast<int>(cand.size());
  std::vector<Eigen::Vector2d> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto& nn = cand[static_cast<std::size_t>(i)].normalized;
    p[static_cast<std::size_t>(i)] = {camera.fx * nn.x() + camera.cx,
                                      camera.fy * nn.y() + camera.cy};
  }
  return p;
}

// Step 5. Right-angle, equal-leg triples about each candidate B, B/C/A by handedness (Step 6).
// False as soon as there are more than options.max_triples: the frame is overloaded.
[[nodiscard]] bool findTriples(const IrDetectorOptions& options,
                               const std::vector<Eigen::Vector2d>& p,
                               std::vector<Triple>& triples) {
  const int n = static_cast<int>(p.size());
  std::vector<int> near;
  const double min2 = options.min_leg_px * options.min_leg_px;
  const double max2 = options.max_leg_px * options.max_leg_px;
  for (int b = 0; b < n; ++b) {
    near.clear();
    for (int k = 0; k < n; ++k) {
      const double d2 =
          (p[static_cast<std::size_t>(k)] - p[static_cast<std::size_t>(b)]).squaredNorm();
      if (k != b && d2 >= min2 && d2 <= max2) near.push_back(k);
    }
    const Eigen::Vector2d pb = p[static_cast<std::size_t>(b)];
    for (const int c : near) {
      const Eigen::Vector2d vc = p[static_cast<std::size_t>(c)] - pb;
      const double lc = vc.norm();
      for (const int a : near) {
        if (a == c) continue;
        const Eigen::Vector2d va = p[static_cast<std::size_t>(a)] - pb;
        // Step 6. Handedness: seen from below, A lies counter-clockwise of C about B in the
        // camera's (x right, y down) image as in the world's (x, y).
        if (vc.x() * va.y() - vc.y() * va.x() <= 0.0) continue;
        const double la = va.norm();
        if (std::abs(lc - la) > options.max_leg_mismatch * std::max(lc, la)) continue;
        if (std::abs(vc.dot(va)) > options.max_abs_cos * lc * la) continue;
        triples.push_back({b, c, a, 0.5 * (lc + la), 0});
      }
    }
    if (static_cast<int>(triples.size()) > options.max_triples) return false;
  }
  return true;
}

// The largest triple on a plate is its position marks; ID marks only form smaller ones.
// And a triple with marks on its ID lattice goes before one without: position marks of two
// landmarks side by side can form a right angle over the dark between them, which would
// read as an ID without discs and take the landmarks' marks for itself.
void rankTriples(const IrDetectorOptions& options, const std::vector<Eigen::Vector2d>& p,
                 std::vector<Triple>& triples) {
  const int n = static_cast<int>(p.size());
  for (Triple& t : triples) {
    const Eigen::Vector2d pb = p[static_cast<std::size_t>(t.b)];
    Eigen::Matrix2d basis;
    basis.col(0) = (p[static_cast<std::size_t>(t.c)] - pb) / 4.0;
    basis.col(1) = (p[static_cast<std::size_t>(t.a)] - pb) / 4.0;
    const Eigen::Matrix2d to_lattice = basis.inverse();
    for (int q = 0; q < n; ++q) {
      if (q == t.b || q == t.c || q == t.a) continue;
      const Eigen::Vector2d st = to_lattice * (p[static_cast<std::size_t>(q)] - pb);
      if (st.x() < 0.5 || st.y() < 0.5 || st.x() > 3.5 || st.y() > 3.5) continue;
      if ((st - st.array().round().matrix()).norm() <= options.lattice_tolerance) ++t.id_marks;
    }
  }
  std::sort(triples.begin(), triples.end(), [](const Triple& x, const Triple& y) {
    return x.id_marks != y.id_marks ? x.id_marks > y.id_marks : x.leg > y.leg;
  });
}

// Step 5. The triple's marks as position marks: of one size, and of a size that fits its legs.
bool positionMarksFit(const IrDetectorOptions& options, const std::vector<MarkBlob>& cand,
                      const Triple& t) {
  // The three position marks are discs of one size.
  const auto [smallest, largest] = std::minmax({cand[static_cast<std::size_t>(t.b)].pixels,
                                                cand[static_cast<std::size_t>(t.c)].pixels,
                                                cand[static_cast<std::size_t>(t.a)].pixels});
  if (largest > options.max_position_size_ratio * smallest) return false;
  // A leg is 4 pitches, a position disc 0.45 pitch across: lamps and glints are far too big.
  const double diameter_px = 2.0 * std::sqrt(smallest / std::numbers::pi);
  return !(t.leg < options.min_leg_to_diameter * diameter_px ||
           t.leg > options.max_leg_to_diameter * diameter_px);
}

// Step 7's reading of the other candidates on a triple's plate.
struct LatticeMarks {
  std::array<int, 9> id_mark;   ///< the candidate on each ID lattice point, by bit; -1: none
  bool off_lattice = false;     ///< a candidate on the plate off the ID lattice points
  int max_id_pixels = 0;        ///< the largest ID mark's pixels; 0: none
  int min_position_pixels = 0;  ///< the smallest position mark's pixels
  int id_guess = 0;             ///< the ID bits of the marks found
};

// Step 7. Every other candidate on the plate must sit on an ID lattice point.
LatticeMarks readLattice(const LandmarkSearch& search, const Triple& t, const Plate& plate) {
  const auto& cand = search.cand;
  const auto& p = search.p;
  const int n = static_cast<int>(p.size());
  const Eigen::Vector2d& pb = plate.origin;
  LatticeMarks marks;
  marks.id_mark.fill(-1);
  for (int q = 0; q < n && !marks.off_lattice; ++q) {
    if (q == t.b || q == t.c || q == t.a) continue;
    const Eigen::Vector2d st = plate.to_lattice * (p[static_cast<std::size_t>(q)] - pb);
    if (!(st.x() > -0.5 && st.y() > -0.5 && st.x() < 4.5 && st.y() < 4.5)) continue;
    const int i = static_cast<int>(std::lround(st.x()));
    const int j = static_cast<int>(std::lround(st.y()));
    if ((st - Eigen::Vector2d(i, j)).norm() > search.options.lattice_tolerance || i < 1 || i > 3 ||
        j < 1 || j > 3) {
      marks.off_lattice = true;
      break;
    }
    int& slot = marks.id_mark[static_cast<std::size_t>(3 * (j - 1) + (i - 1))];
    if (slot >= 0) marks.off_lattice = true;
    slot = q;
  }
  for (const int q : marks.id_mark) {
    if (q >= 0) {
      marks.max_id_pixels = std::max(marks.max_id_pixels, cand[static_cast<std::size_t>(q)].pixels);
    }
  }
  marks.min_position_pixels = std::min({cand[static_cast<std::size_t>(t.b)].pixels,
                                        cand[static_cast<std::size_t>(t.c)].pixels,
                                        cand[static_cast<std::size_t>(t.a)].pixels});
  for (int bit = 0; bit < 9; ++bit) {
    if (marks.id_mark[static_cast<std::size_t>(bit)] >= 0) marks.id_guess |= 1 << bit;
  }
  return marks;
}

// A landmark found whose ID is not certain, with its position marks and the bits read.
void addRejected(IrDetectorResult& out, const Triple& t, int id_guess, std::string reason) {
  const auto& cand = out.candidates;
  IrRejected r;
  r.reason = std::move(reason);
  r.position_px = {cand[static_cast<std::size_t>(t.b)].centroid_px,
                   cand[static_cast<std::size_t>(t.c)].centroid_px,
                   cand[static_cast<std::size_t>(t.a)].centroid_px};
  r.id_guess = id_guess;
  out.rejected.push_back(std::move(r));
}

// Lattice point (u, v) of the plate at B = `pb` with `basis` (undistorted, pinhole-equivalent
// pixels per lattice unit) in the image, through the lens; nullopt when it has no image.
std::optional<Eigen::Vector2d> latticeToImage(const CameraModel& camera, const Eigen::Vector2d& pb,
                                              const Eigen::Matrix2d& basis, double u, double v) {
  const Eigen::Vector2d ideal = pb + basis * Eigen::Vector2d(u, v);
  return camera.project(
      {(ideal.x() - camera.cx) / camera.fx, (ideal.y() - camera.cy) / camera.fy, 1.0});
}

// A landmark the border cuts could hide ID marks: every lattice point must be in view.
bool plateInView(const LandmarkSearch& search, const Triple& t, const Eigen::Vector2d& pb,
                 const Eigen::Matrix2d& basis, const LatticeMarks& marks) {
  const auto& cand = search.cand;
  const GrayImageView& image = search.image;
  const double radius_px =
      std::sqrt(marks.min_position_pixels / std::numbers::pi) + search.options.border_margin_px;
  bool complete = true;
  for (int j = 0; j <= 4 && complete; ++j) {
    for (int i = 0; i <= 4 && complete; ++i) {
      const auto px = latticeToImage(search.camera, pb, basis, i, j);
      complete = px && px->x() >= radius_px && px->y() >= radius_px &&
                 px->x() <= image.width - 1 - radius_px && px->y() <= image.height - 1 - radius_px;
    }
  }
  for (const int q : {t.b, t.c, t.a})
    complete = complete && !cand[static_cast<std::size_t>(q)].touches_border;
  for (const int q : marks.id_mark)
    complete = complete && (q < 0 || !cand[static_cast<std::size_t>(q)].touches_border);
  return complete;
}

// The blobs and the pixels must agree: a blob on a cell the plate reads as dark is not
// explained.
bool blobsDisagree(const LatticeMarks& marks, int id) {
  bool disagree = false;
  for (int bit = 0; bit < 9; ++bit) {
    disagree =
        disagree || (marks.id_mark[static_cast<std::size_t>(bit)] >= 0 && ((id >> bit) & 1) == 0);
  }
  return disagree;
}

// The landmark read: its position marks, and the ID marks found as blobs (marked `used`).
IrDetection makeDetection(const LandmarkSearch& search, const Triple& t, const LatticeMarks& marks,
                          int id, std::uint32_t weak_bits, std::vector<char>& used) {
  const auto& cand = search.cand;
  IrDetection det;
  det.id = id;
  det.weak_bits = weak_bits;
  det.leg_normalized = t.leg / std::sqrt(search.camera.fx * search.camera.fy);
  const std::array<std::pair<int, Eigen::Vector2i>, 3> position{
      {{t.b, {0, 0}}, {t.c, {4, 0}}, {t.a, {0, 4}}}};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& blob = cand[static_cast<std::size_t>(position[k].first)];
    det.position_px[k] = blob.centroid_px;
    det.marks.push_back(
        {position[k].second.x(), position[k].second.y(), blob.centroid_px, blob.normalized});
  }
  // The ID marks found as blobs lend their sub-pixel centres to the pose (a faint one that
  // only the plate's samples show counts for the ID alone).
  for (int bit = 0; bit < 9; ++bit) {
    const int q = marks.id_mark[static_cast<std::size_t>(bit)];
    if (q < 0 || ((id >> bit) & 1) == 0) continue;
    const auto& blob = cand[static_cast<std::size_t>(q)];
    det.marks.push_back({bit % 3 + 1, bit / 3 + 1, blob.centroid_px, blob.normalized});
    used[static_cast<std::size_t>(q)] = 1;
  }
  return det;
}

}  // namespace

// Steps 5-8. Right-angle, equal-leg triples (the source's Eq. 29) on undistorted positions,
// B/C/A by handedness, a lattice check of every other candidate on the plate, and the ID bits.
void IrLandmarkDetector::findLandmarks(const GrayImageView& image, IrDetectorResult& out) {
  const auto t_start = SteadyClock::now();
  const auto& cand = out.candidates;
  const int n = static_cast<int>(cand.size());
  if (n > options_.max_candidates) {
    out.overloaded = true;
    out.times.triples = SteadyClock::now() - t_start;
    return;
  }
  const std::vector<Eigen::Vector2d> p = pinholePositions(camera_, cand);
  std::vector<Triple> triples;
  if (!findTriples(options_, p, triples)) {
    out.overloaded = true;
    out.times.triples = SteadyClock::now() - t_start;
    return;
  }
  rankTriples(options_, p, triples);
  const auto t_triples = SteadyClock::now();
  out.times.triples = t_triples - t_start;

  const LandmarkSearch search{camera_, options_, image, cand, p};
  std::vector<Plate> plates;
  std::vector<char> used(static_cast<std::size_t>(n), 0);
  for (const Triple& t : triples) {
    if (used[static_cast<std::size_t>(t.b)] || used[static_cast<std::size_t>(t.c)] ||
        used[static_cast<std::size_t>(t.a)]) {
      continue;
    }
    const Eigen::Vector2d pb = p[static_cast<std::size_t>(t.b)];
    if (std::any_of(plates.begin(), plates.end(),
                    [&](const Plate& pl) { return onPlate(pl, pb); })) {
      continue;
    }
    if (!positionMarksFit(options_, cand, t)) continue;
    Eigen::Matrix2d basis;
    basis.col(0) = (p[static_cast<std::size_t>(t.c)] - pb) / 4.0;
    basis.col(1) = (p[static_cast<std::size_t>(t.a)] - pb) / 4.0;
    const Plate plate{pb, basis.inverse()};

    // Step 7. Every other candidate on the plate must sit on an ID lattice point.
    const LatticeMarks marks = readLattice(search, t, plate);
    if (!marks.off_lattice && marks.max_id_pixels > 0 &&
        marks.min_position_pixels < options_.min_position_to_id_area * marks.max_id_pixels) {
      // A mark larger than these three: they are not a plate's position marks.
      ++out.inconsistent;
      continue;
    }
    if (marks.off_lattice) {
      // A streak or glint on a plate, or three marks of different landmarks that happen to
      // form a right angle: either way no landmark to read here.
      ++out.inconsistent;
      addRejected(
          out, t, marks.id_guess,
          "a bright blob inside the landmark's outline off its lattice (a streak, a glint)");
      continue;
    }
    // From here on the plate is real: smaller triples on it are its own ID marks, never
    // another landmark, whether or not its ID can be read.
    plates.push_back(plate);
    for (int q = 0; q < n; ++q) {
      if (onPlate(plate, p[static_cast<std::size_t>(q)])) used[static_cast<std::size_t>(q)] = 1;
    }
    if (!plateInView(search, t, pb, basis, marks)) {
      ++out.cut_by_border;
      addRejected(out, t, marks.id_guess, "the image border cuts the landmark's lattice");
      continue;
    }
    // Step 8. The ID as the plate shows it: each lattice cell clearly lit or clearly dark, and
    // dark everywhere between the marks; otherwise the ID is not certain.
    std::string why;
    std::uint32_t weak_bits = 0;
    const int id = readPlate(image, pb, basis, why, weak_bits);
    if (id < 0) {
      addRejected(out, t, marks.id_guess, why);
      continue;
    }
    if (blobsDisagree(marks, id)) {
      addRejected(out, t, marks.id_guess,
                  "a blob on an ID cell that the plate's pixels read as dark");
      continue;
    }
    out.landmarks.push_back(makeDetection(search, t, marks, id, weak_bits, used));
  }
  out.times.decode = SteadyClock::now() - t_triples;
}

namespace {

// Step 8's plate in the image.
struct PlateImage {
  std::array<Eigen::Vector2d, 25> at{};    ///< lattice point (i, j) at 5 * j + i, pixels
  Eigen::Matrix<double, 3, 2> to_lattice;  ///< (x, y, 1) in pixels to lattice units, affine
  int bx0 = 0, by0 = 0, bx1 = 0, by1 = 0;  ///< the outline's box in the frame, inclusive
  double pitch_px = 0.0;
};

// The lattice's 25 points mapped into the image, and back by an affine fit over them; the box
// of the plate's outline. False, saying `why`, when the plate does not project.
bool mapPlate(const CameraModel& camera, const GrayImageView& image, const Eigen::Vector2d& pb,
              const Eigen::Matrix2d& basis, PlateImage& plate, std::string& why) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> atb = Eigen::Matrix<double, 3, 2>::Zero();
  for (int j = 0; j <= 4; ++j) {
    for (int i = 0; i <= 4; ++i) {
      const auto px = latticeToImage(camera, pb, basis, i, j);
      if (!px) {
        why = "the landmark's lattice does not project into the image";
        return false;
      }
      plate.at[static_cast<std::size_t>(5 * j + i)] = *px;
      const Eigen::Vector3d a(px->x(), px->y(), 1.0);
      ata += a * a.transpose();
      atb += a * Eigen::RowVector2d(i, j);
    }
  }
  plate.to_lattice = ata.inverse() * atb;
  double x0 = image.width, y0 = image.height, x1 = -1.0, y1 = -1.0;
  for (const auto& [u, v] : {std::pair{-0.5, -0.5}, {4.5, -0.5}, {4.5, 4.5}, {-0.5, 4.5}}) {
    const auto px = latticeToImage(camera, pb, basis, u, v);
    if (!px) {
      why = "the landmark's outline does not project into the image";
      return false;
    }
    x0 = std::min(x0, px->x());
    y0 = std::min(y0, px->y());
    x1 = std::max(x1, px->x());
    y1 = std::max(y1, px->y());
  }
  plate.bx0 = std::max(0, static_cast<int>(std::floor(x0)));
  plate.by0 = std::max(0, static_cast<int>(std::floor(y0)));
  plate.bx1 = std::min(image.width - 1, static_cast<int>(std::ceil(x1)));
  plate.by1 = std::min(image.height - 1, static_cast<int>(std::ceil(y1)));
  const auto& at = plate.at;
  plate.pitch_px = 0.125 * ((at[4] - at[0]).norm() + (at[20] - at[0]).norm());
  return true;
}

// The radius of the disc at lattice point (i, j), in pitches: a position mark's or an ID mark's.
double markRadius(int i, int j) {
  const bool position = (i == 0 || i == 4) && (j == 0 || j == 4) && !(i == 4 && j == 4);
  return position ? 0.225 : 0.15;
}

// Each lattice point's brightest pixel within its disc (and a little more), at full
// resolution: a disc's peak is a pixel or two.
std::array<int, 25> latticePeaks(const GrayImageView& image, const PlateImage& plate) {
  std::array<int, 25> peak{};
  for (int k = 0; k < 25; ++k) {
    const double reach = (markRadius(k % 5, k / 5) + 0.1) * plate.pitch_px + 0.5;
    const Eigen::Vector2d c = plate.at[static_cast<std::size_t>(k)];
    const int px0 = std::max(0, static_cast<int>(std::floor(c.x() - reach)));
    const int px1 = std::min(image.width - 1, static_cast<int>(std::ceil(c.x() + reach)));
    const int py0 = std::max(0, static_cast<int>(std::floor(c.y() - reach)));
    const int py1 = std::min(image.height - 1, static_cast<int>(std::ceil(c.y() + reach)));
    int best = 0;
    for (int y = py0; y <= py1; ++y) {
      const std::uint8_t* row = image.row(y);
      const double dy = y - c.y();
      for (int x = px0; x <= px1; ++x) {
        const double dx = x - c.x();
        if (dx * dx + dy * dy <= reach * reach) best = std::max(best, static_cast<int>(row[x]));
      }
    }
    peak[static_cast<std::size_t>(k)] = best;
  }
  return peak;
}

// The dark plate's samples: their histogram, count and brightest.
struct DarkSamples {
  std::array<int, 256> histogram{};
  int samples = 0;
  int brightest = 0;
};

// The dark plate between the marks, on a grid of a sixth of the pitch (a streak is wider
// than that), `margin` (lattice units) clear of every disc's edge.
DarkSamples sampleDarkPlate(const GrayImageView& image, const PlateImage& plate, double margin) {
  const int step = std::max(1, static_cast<int>(std::lround(plate.pitch_px / 6.0)));
  DarkSamples dark;
  std::array<double, 25> clear2{};
  for (int k = 0; k < 25; ++k) {
    const double c = markRadius(k % 5, k / 5) + margin;
    clear2[static_cast<std::size_t>(k)] = c * c;
  }
  const auto& to_lattice = plate.to_lattice;
  for (int y = plate.by0; y <= plate.by1; y += step) {
    const std::uint8_t* row = image.row(y);
    double s = to_lattice(0, 0) * plate.bx0 + to_lattice(1, 0) * y + to_lattice(2, 0);
    double t = to_lattice(0, 1) * plate.bx0 + to_lattice(1, 1) * y + to_lattice(2, 1);
    const double ds = to_lattice(0, 0) * step;
    const double dt = to_lattice(0, 1) * step;
    for (int x = plate.bx0; x <= plate.bx1; x += step, s += ds, t += dt) {
      if (s < -0.45 || t < -0.45 || s > 4.45 || t > 4.45) continue;
      const int i = std::min(4, static_cast<int>(s + 0.5));
      const int j = std::min(4, static_cast<int>(t + 0.5));
      const double ei = s - i;
      const double ej = t - j;
      if (ei * ei + ej * ej <= clear2[static_cast<std::size_t>(5 * j + i)]) continue;
      const int v = row[x];
      ++dark.histogram[static_cast<std::size_t>(v)];
      dark.brightest = std::max(dark.brightest, v);
      ++dark.samples;
    }
  }
  return dark;
}

int histogramMedian(const std::array<int, 256>& h, int n) {
  int acc = 0;
  for (int v = 0; v < 256; ++v) {
    acc += h[static_cast<std::size_t>(v)];
    if (2 * acc >= n) return v;
  }
  return 255;
}

// The levels an ID cell's peak is read against, over the plate's background.
struct CellLevels {
  int background = 0;
  double absent_max = 0.0;   ///< dark at or below
  double present_min = 0.0;  ///< lit at or above
};

// The ID from the lattice points' peaks, or -1 with `why`; the bits read weakly in `weak_bits`.
int readIdCells(const IrDetectorOptions& options, const std::array<int, 25>& peak,
                const CellLevels& levels, std::string& why, std::uint32_t& weak_bits) {
  int id = 0;
  for (int j = 0; j <= 4; ++j) {
    for (int i = 0; i <= 4; ++i) {
      const bool position = (i == 0 || i == 4) && (j == 0 || j == 4) && !(i == 4 && j == 4);
      if (position) continue;
      const double v = peak[static_cast<std::size_t>(5 * j + i)] - levels.background;
      const bool id_cell = i >= 1 && i <= 3 && j >= 1 && j <= 3;
      if (!id_cell) {
        if (v > levels.absent_max) {
          why = "a disc at lattice point (" + std::to_string(i) + ", " + std::to_string(j) +
                "), where the landmark has none";
          return -1;
        }
        continue;
      }
      const int bit = 3 * (j - 1) + (i - 1);
      if (v >= levels.present_min) {
        id |= 1 << bit;
        if (v < options.weak_present_factor * levels.present_min) weak_bits |= 1U << bit;
      } else if (v > levels.absent_max) {
        why = "ID cell (" + std::to_string(i) + ", " + std::to_string(j) +
              ") is neither clearly lit nor clearly dark";
        return -1;
      } else if (v > options.weak_absent_factor * levels.absent_max) {
        weak_bits |= 1U << bit;
      }
    }
  }
  return id;
}

}  // namespace

// Step 8. The plate read from its pixels: the lattice's 25 points mapped into the image, and
// back by an affine fit over them (the lens's distortion is smooth over one plate); each pixel
// of the outline is a sample of the lattice point nearest it (within the point's disc) or of
// the dark plate between the marks. The plate's own background and noise come from the dark
// samples, the marks' brightness from the position marks. An ID cell is lit or dark only when
// clearly so; a disc where the landmark has none, or anything bright between the marks (a
// streak, a glint, a blob merged with a mark), makes the ID uncertain.
int IrLandmarkDetector::readPlate(const GrayImageView& image, const Eigen::Vector2d& pb,
                                  const Eigen::Matrix2d& basis, std::string& why,
                                  std::uint32_t& weak_bits) {
  weak_bits = 0;
  PlateImage plate;
  if (!mapPlate(camera_, image, pb, basis, plate, why)) return -1;
  // Between a mark's edge and the dark samples: a fifth of the pitch, and at least the reach
  // of an optical blur.
  const double margin =
      std::max(options_.plate_clear_margin, options_.plate_clear_px / plate.pitch_px);
  const std::array<int, 25> peak = latticePeaks(image, plate);
  // The dark plate between the marks: its level (median), spread (median deviation) and
  // brightest sample.
  const DarkSamples dark = sampleDarkPlate(image, plate, margin);
  if (dark.samples < 24) {
    why = "too few pixels between the marks to tell the plate from a streak";
    return -1;
  }
  const int background = histogramMedian(dark.histogram, dark.samples);
  std::array<int, 256> deviation{};
  for (int v = 0; v < 256; ++v) {
    deviation[static_cast<std::size_t>(std::abs(v - background))] +=
        dark.histogram[static_cast<std::size_t>(v)];
  }
  const double noise = std::max(0.5, 1.4826 * histogramMedian(deviation, dark.samples));
  const double lit = std::min({peak[0], peak[4], peak[20]}) - background;
  if (lit < options_.plate_min_snr * noise) {
    why = "the position marks are too faint over the plate's noise";
    return -1;
  }
  if (dark.brightest - background >
      std::max(options_.plate_dark_fraction * lit, options_.plate_dark_sigmas * noise)) {
    why = "something bright on the plate between its marks (a streak, a glint, a blob)";
    return -1;
  }
  const CellLevels levels{
      background,
      std::max(options_.cell_absent_fraction * lit, options_.cell_absent_sigmas * noise),
      std::max(options_.cell_present_fraction * lit, options_.cell_present_sigmas * noise)};
  return readIdCells(options_, peak, levels, why, weak_bits);
}

void IrLandmarkDetector::detect(const GrayImageView& image, IrDetectorResult& out) {
  out.landmarks.clear();
  out.rejected.clear();
  out.candidates.clear();
  out.regions = 0;
  out.cut_by_border = 0;
  out.inconsistent = 0;
  out.overloaded = false;
  out.times = {};
  const auto t0 = SteadyClock::now();
  chooseThreshold(image, out);
  const auto t1 = SteadyClock::now();
  extractRuns(image, out.threshold);
  const auto t2 = SteadyClock::now();
  labelRuns(image, out.background);
  const auto t3 = SteadyClock::now();
  keepCandidates(image, out);
  const auto t4 = SteadyClock::now();
  out.times.threshold = t1 - t0;
  out.times.runs = t2 - t1;
  out.times.labeling = t3 - t2;
  out.times.candidates = t4 - t3;
  findLandmarks(image, out);
}

}  // namespace apscr::localization
