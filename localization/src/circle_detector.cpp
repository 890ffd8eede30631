#include "apscr/localization/circle_detector.hpp"

#include <opencv2/imgproc.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace apscr::localization {
namespace {

using SteadyClock = std::chrono::steady_clock;

constexpr std::array<int, 4> kCornerCells = {0, 3, 12, 15};  // (0,0), (3,0), (0,3), (3,3)

bool isCornerCell(int index) {
  return std::find(kCornerCells.begin(), kCornerCells.end(), index) != kCornerCells.end();
}

// Bilinear sample of the image at a sub-pixel position (clamped to the frame).
double sampleAt(const cv::Mat& gray, double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return 0.0;  // broken geometry: refused before
  x = std::clamp(x, 0.0, gray.cols - 1.001);
  y = std::clamp(y, 0.0, gray.rows - 1.001);
  const int x0 = static_cast<int>(x);
  const int y0 = static_cast<int>(y);
  const double fx = x - x0;
  const double fy = y - y0;
  const auto* r0 = gray.ptr<std::uint8_t>(y0);
  const auto* r1 = gray.ptr<std::uint8_t>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
         fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

struct HoughLine {
  double rho;
  double theta;  // [0, pi)
};

// Intersection of two lines x cos t + y sin t = rho.
std::optional<Eigen::Vector2d> intersect(const HoughLine& a, const HoughLine& b) {
  Eigen::Matrix2d m;
  m << std::cos(a.theta), std::sin(a.theta), std::cos(b.theta), std::sin(b.theta);
  if (std::abs(m.determinant()) < 1e-6) return std::nullopt;
  return Eigen::Vector2d(m.inverse() * Eigen::Vector2d(a.rho, b.rho));
}

double angleBetween(double t1, double t2) {  // of two undirected line normals, [0, pi/2]
  double d = std::fmod(std::abs(t1 - t2), std::numbers::pi);
  return std::min(d, std::numbers::pi - d);
}

// Step 5-6. The four sides of a square among a candidate's Hough lines (strongest first), and
// its corners. Lines of one side (the edge of a blurred, small square gives a fan of them) are
// merged: a line joins a side when it is as steep within merge_theta and passes the box's
// centre within a fifth of the box (the opposite side is a whole side away). Of the first
// eight sides, four that are two parallel pairs at right angles, each pair on both sides of
// the centre, are the square. Empty when there is none.
std::vector<cv::Point2f> squareCorners(const std::vector<HoughLine>& lines, const cv::Rect& box,
                                       const CircleDetectorOptions& options) {
  const Eigen::Vector2d centre(box.x + 0.5 * box.width, box.y + 0.5 * box.height);
  const double extent = std::min(box.width, box.height);
  const double merge_theta = options.merge_theta_deg * std::numbers::pi / 180.0;
  const double merge_px = std::max(options.merge_rho_px, 0.2 * extent);
  // A line's signed distance from the centre, with its normal turned into [0, pi) as theta
  // is: two lines of one side have about the same.
  const auto offset = [&](const HoughLine& h) {
    return centre.x() * std::cos(h.theta) + centre.y() * std::sin(h.theta) - h.rho;
  };
  const auto sameSide = [&](const HoughLine& a, const HoughLine& b) {
    const double dt = std::abs(a.theta - b.theta);
    if (dt < merge_theta) return std::abs(offset(a) - offset(b)) < merge_px;
    if (dt > std::numbers::pi - merge_theta) return std::abs(offset(a) + offset(b)) < merge_px;
    return false;
  };
  constexpr std::size_t kMaxSides = 8;
  std::vector<HoughLine> sides;
  for (const HoughLine& h : lines) {
    if (std::none_of(sides.begin(), sides.end(),
                     [&](const HoughLine& o) { return sameSide(h, o); })) {
      sides.push_back(h);
      if (sides.size() == kMaxSides) break;
    }
  }
  const double tol = options.max_right_angle_error_deg * std::numbers::pi / 180.0;
  // Parallel with the centre between them: how far apart (0: not a pair).
  const auto separation = [&](const HoughLine& a, const HoughLine& b) {
    if (angleBetween(a.theta, b.theta) >= tol) return 0.0;
    const double da = offset(a);
    const double db = std::cos(a.theta - b.theta) > 0.0 ? offset(b) : -offset(b);
    return da * db < 0.0 ? std::abs(da - db) : 0.0;
  };
  // The strongest pairs of pairs at right angles whose two pairs are about as far apart
  // (max_side_mismatch): a line along a row of discs that the blur joins to the ceiling makes
  // a narrower rectangle.
  const std::size_t n = sides.size();
  std::array<std::size_t, 4> best{};
  bool found = false;
  for (std::size_t a = 0; a < n && !found; ++a) {
    for (std::size_t b = a + 1; b < n && !found; ++b) {
      const double ab = separation(sides[a], sides[b]);
      if (ab < 0.4 * extent) continue;
      for (std::size_t c = a + 1; c < n && !found; ++c) {
        if (c == b) continue;
        for (std::size_t d = c + 1; d < n && !found; ++d) {
          if (d == b) continue;
          const double cd = separation(sides[c], sides[d]);
          if (cd < 0.4 * extent || std::abs(angleBetween(sides[a].theta, sides[c].theta) -
                                            std::numbers::pi / 2.0) >= tol) {
            continue;
          }
          if (std::abs(ab - cd) / std::max(ab, cd) < options.max_side_mismatch) {
            best = {a, b, c, d};
            found = true;
          }
        }
      }
    }
  }
  if (!found) return {};
  std::vector<cv::Point2f> corners;
  for (const std::size_t p : {best[0], best[1]}) {
    for (const std::size_t q : {best[2], best[3]}) {
      const auto x = intersect(sides[p], sides[q]);
      if (!x) return {};
      corners.emplace_back(static_cast<float>(x->x()), static_cast<float>(x->y()));
    }
  }
  return corners;
}

// A line through normalised points, weighted total least squares: point and unit direction.
bool fitLine(const std::vector<Eigen::Vector2d>& pts, const std::vector<double>& w,
             Eigen::Vector2d& point, Eigen::Vector2d& dir, double& rms) {
  if (pts.size() < 5) return false;
  double sw = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    mean += w[k] * pts[k];
    sw += w[k];
  }
  mean /= sw;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector2d d = pts[k] - mean;
    cov += w[k] * d * d.transpose();
  }
  const double a = cov(0, 0), b = cov(0, 1), c = cov(1, 1);
  const double angle = 0.5 * std::atan2(2.0 * b, a - c);  // principal direction
  point = mean;
  dir = {std::cos(angle), std::sin(angle)};
  double sq = 0.0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector2d d = pts[k] - mean;
    const double across = d.x() * dir.y() - d.y() * dir.x();
    sq += w[k] * across * across;
  }
  rms = std::sqrt(sq / sw);
  return true;
}

std::optional<Eigen::Vector2d> intersectLines(const Eigen::Vector2d& p1, const Eigen::Vector2d& d1,
                                              const Eigen::Vector2d& p2,
                                              const Eigen::Vector2d& d2) {
  Eigen::Matrix2d m;
  m.col(0) = d1;
  m.col(1) = -d2;
  if (std::abs(m.determinant()) < 1e-9) return std::nullopt;
  const Eigen::Vector2d t = m.inverse() * (p2 - p1);
  return p1 + t.x() * d1;
}

}  // namespace

std::array<bool, 16> circle4x4Cells(int id) {
  std::array<bool, 16> cells{};
  cells[0] = cells[3] = cells[12] = true;
  int bit = 0;
  for (int index = 0; index < 16; ++index) {
    if (isCornerCell(index)) continue;
    cells[static_cast<std::size_t>(index)] = ((id >> bit) & 1) != 0;
    ++bit;
  }
  return cells;
}

enum class CellRead { Disc, Black, Uncertain };

// A normalised point in the image, NaN when the lens model has no image of it.
Eigen::Vector2d toPixelOrNan(const CameraModel& camera, const Eigen::Vector2d& n) {
  if (!std::isfinite(n.x()) || !std::isfinite(n.y())) {
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  }
  const auto px = camera.project({n.x(), n.y(), 1.0});
  return px ? *px
            : Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::quiet_NaN());
}

// Step 8. One cell of the square from its pixels, against the black between the discs next to
// it (as ratios: a shadow across the marker dims black and white alike), on nine samples: its
// centre and a ring inside the disc's edge. Black only when none of the nine samples about
// where the centre should be is a disc's white. A disc when that centre is lit and none of the
// nine is black, or, on a marker of a few pixels a cell where a pixel's error in the corners
// puts the ring on the disc's edge, none of nine about the disc's bright core found within a
// quarter of a cell. Anything else (a cable across a disc, a shadow's edge through it) is
// uncertain.
CellRead readCell(const cv::Mat& gray, const Eigen::Vector2d& centre, double cell_px, double black,
                  const CircleDetectorOptions& options) {
  const auto lit = [&](double level) {
    return level > options.min_disc_to_black_ratio * black &&
           level - black > options.min_disc_contrast;
  };
  const auto blackish = [&](double level) {
    return level <= options.max_dark_to_black_ratio * black ||
           level - black <= options.max_dark_contrast;
  };
  if (!std::isfinite(centre.x()) || !std::isfinite(centre.y())) return CellRead::Uncertain;
  const double reach = 0.14 * cell_px;
  const auto ring = [&](const Eigen::Vector2d& at, int& n_lit, int& n_dark) {
    n_lit = n_dark = 0;
    for (int sample = 0; sample < 9; ++sample) {
      const double angle = sample * std::numbers::pi / 4.0;
      const double r = sample == 8 ? 0.0 : reach;
      const double level =
          sampleAt(gray, at.x() + r * std::cos(angle), at.y() + r * std::sin(angle));
      n_lit += lit(level) ? 1 : 0;
      n_dark += blackish(level) ? 1 : 0;
    }
  };
  int n_lit = 0;
  int n_dark = 0;
  ring(centre, n_lit, n_dark);
  if (n_lit == 0) return CellRead::Black;
  if (lit(sampleAt(gray, centre.x(), centre.y())) && n_dark == 0) return CellRead::Disc;
  // The bright core near the centre: the pixels above half-way between black and the
  // brightest, their brightness-weighted centre.
  const double radius = std::max(1.5, 0.25 * cell_px);
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x() - radius)));
  const int x1 = std::min(gray.cols - 1, static_cast<int>(std::ceil(centre.x() + radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y() - radius)));
  const int y1 = std::min(gray.rows - 1, static_cast<int>(std::ceil(centre.y() + radius)));
  const auto inside = [&](int x, int y) {
    return (x - centre.x()) * (x - centre.x()) + (y - centre.y()) * (y - centre.y()) <=
           radius * radius;
  };
  int peak = 0;
  for (int y = y0; y <= y1; ++y) {
    const auto* row = gray.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      if (inside(x, y)) peak = std::max(peak, static_cast<int>(row[x]));
    }
  }
  const double half = 0.5 * (peak + black);
  double w = 0.0;
  double wx = 0.0;
  double wy = 0.0;
  for (int y = y0; y <= y1; ++y) {
    const auto* row = gray.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      if (!inside(x, y) || row[x] <= half) continue;
      w += row[x] - half;
      wx += (row[x] - half) * x;
      wy += (row[x] - half) * y;
    }
  }
  if (w <= 0.0) return CellRead::Uncertain;
  // A blurred disc of a few pixels is brightest at its core and falls off evenly: the ring
  // round the core is compared with the core, not with a fixed ratio to black.
  const Eigen::Vector2d core(wx / w, wy / w);
  const double core_level = sampleAt(gray, core.x(), core.y());
  if (!lit(core_level)) return CellRead::Uncertain;
  const double dark_below = black + options.disc_ring_fraction * (core_level - black);
  for (int sample = 0; sample < 8; ++sample) {
    const double angle = sample * std::numbers::pi / 4.0;
    if (sampleAt(gray, core.x() + reach * std::cos(angle), core.y() + reach * std::sin(angle)) <
        dark_below) {
      return CellRead::Uncertain;
    }
  }
  return CellRead::Disc;
}

// Step 8. Whether the ceiling round a square is clear: the ring's samples in order round it, a
// pixel apart (NaN: another dark component's, not counted). A sample is dark below the middle
// between the square's black and the ceiling's white about it (the median within a cell along
// the ring): a cable is far darker than the ceiling but can be twice the square's black, and
// a shadow's edge across the marker dims the white on one side only.
bool ringClear(const std::vector<double>& ring, double black, double cell_px,
               const CircleDetectorOptions& options) {
  const auto n = static_cast<std::ptrdiff_t>(ring.size());
  // Most of the ring must be ceiling: a ring hidden under other dark components shows nothing.
  const auto counted =
      std::count_if(ring.begin(), ring.end(), [](double v) { return !std::isnan(v); });
  if (2 * counted < n || counted == 0) return false;
  const auto half = static_cast<std::ptrdiff_t>(std::ceil(cell_px));
  // The white about a sample: the median of the window round the middle of its stretch (a
  // quarter of a cell), so that a long ring takes a median per stretch, not per sample.
  const std::ptrdiff_t stretch = std::max<std::ptrdiff_t>(1, half / 4);
  std::vector<double> window;
  for (std::ptrdiff_t start = 0; start < n; start += stretch) {
    const std::ptrdiff_t mid = std::min(n - 1, start + stretch / 2);
    window.clear();
    for (std::ptrdiff_t d = -half; d <= half; ++d) {
      const double w = ring[static_cast<std::size_t>(((mid + d) % n + n) % n)];
      if (!std::isnan(w)) window.push_back(w);
    }
    if (window.empty()) continue;
    std::nth_element(window.begin(),
                     window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2), window.end());
    const double white = window[window.size() / 2];
    if (white < options.min_disc_to_black_ratio * black ||
        white - black < options.min_disc_contrast) {
      return false;  // no white ceiling here at all
    }
    const double dark_below = black + options.ring_dark_fraction * (white - black);
    for (std::ptrdiff_t i = start; i < std::min(n, start + stretch); ++i) {
      const double v = ring[static_cast<std::size_t>(i)];
      if (!std::isnan(v) && v < dark_below) return false;
    }
  }
  return true;
}

int circle4x4Decode(const std::array<bool, 16>& cells) {
  if (!cells[0] || !cells[3] || !cells[12] || cells[15]) return -1;
  int id = 0;
  int bit = 0;
  for (int index = 0; index < 16; ++index) {
    if (isCornerCell(index)) continue;
    if (cells[static_cast<std::size_t>(index)]) id |= 1 << bit;
    ++bit;
  }
  return id;
}

namespace detail {

// The Step 2 and 4 images of a frame, kept between frames for their allocations.
struct CircleFrameImages {
  cv::Mat gray_half, quarter, white_quarter, limit_quarter, limit_half, dark_half;
  cv::Mat eroded, labels, stats, centroids;
};

}  // namespace detail

namespace {

using detail::CircleFrameImages;

// Step 2. Binarisation against the local white: the ceiling's brightness, taken as the
// largest value near each pixel (a max filter on a quarter-size copy), follows vignetting,
// uneven light and shadow edges; a marker pixel reflects less than a fraction of it. The
// frame is binarised at half size (a marker is tens of pixels across); each candidate's
// own mask is taken at full size below, against the same limit.
void binarize(const GrayImageView& image, const cv::Mat& gray, const CircleDetectorOptions& options,
              CircleFrameImages& buf) {
  const int window =
      options.white_window_px > 0 ? options.white_window_px : std::max(16, image.width / 6);
  cv::resize(gray, buf.gray_half, cv::Size((image.width + 1) / 2, (image.height + 1) / 2), 0.0, 0.0,
             cv::INTER_AREA);
  cv::resize(buf.gray_half, buf.quarter, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  const int kw = std::max(3, (window / 4) | 1);
  cv::dilate(buf.quarter, buf.white_quarter,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(kw, kw)));
  buf.white_quarter.convertTo(buf.limit_quarter, CV_8U, options.dark_fraction);
  cv::resize(buf.limit_quarter, buf.limit_half, buf.gray_half.size(), 0.0, 0.0, cv::INTER_LINEAR);
  cv::compare(buf.gray_half, buf.limit_half, buf.dark_half, cv::CMP_LT);
}

// Step 4. Erosion removes specks; labeling keeps large dark components (at half size, where
// a speck of erode_px is already gone or half as large: erode by half). Returns the number of
// labels, the background's 0 included.
int labelDarkComponents(const CircleDetectorOptions& options, CircleFrameImages& buf) {
  const int r = options.erode_px;
  const int half_r = r / 2;
  if (half_r > 0) {
    cv::erode(buf.dark_half, buf.eroded,
              cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * half_r + 1, 2 * half_r + 1)));
  } else {
    buf.eroded = buf.dark_half;
  }
  return cv::connectedComponentsWithStats(buf.eroded, buf.labels, buf.stats, buf.centroids, 8,
                                          CV_32S, cv::CCL_SPAGHETTI);
}

// What Steps 3-8 read of the frame.
struct FrameView {
  const GrayImageView& image;
  const cv::Mat& gray;  ///< the image's pixels, not copied
  const CircleFrameImages& buf;
  const CameraModel& camera;
  const CircleDetectorOptions& options;
};

// A dark component of Step 4.
struct Component {
  int label = 0;
  int area = 0;  ///< in full-size pixels
  cv::Rect half_box;
  cv::Rect box;  ///< full size
};

Component componentOf(const cv::Mat& stats, int k) {
  Component comp;
  comp.label = k;
  comp.area = 4 * stats.at<int>(k, cv::CC_STAT_AREA);  // in full-size pixels
  comp.half_box =
      cv::Rect(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
               stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT));
  const cv::Rect& half_box = comp.half_box;
  comp.box = cv::Rect(2 * half_box.x, 2 * half_box.y, 2 * half_box.width, 2 * half_box.height);
  return comp;
}

// Step 4. A component kept as a candidate: large enough, filling its box, not too elongated.
bool squareLike(const Component& comp, const CircleDetectorOptions& options) {
  const cv::Rect& box = comp.box;
  if (comp.area < options.min_area_px) return false;
  if (static_cast<double>(comp.area) / box.area() < options.min_fill) return false;
  const double aspect = static_cast<double>(std::max(box.width, box.height)) /
                        std::max(1, std::min(box.width, box.height));
  return !(aspect > options.max_aspect);
}

// Step 3's outline of a candidate.
struct CandidateEdges {
  cv::Rect roi;                                  ///< full size, in the frame
  std::vector<std::vector<cv::Point>> contours;  ///< of its own dark pixels, in the roi
  cv::Mat edge;                                  ///< thin edges on its outer boundary, in the roi
};

// Step 3. Sobel edges on the candidate's outer boundary only (its discs' edges are inside).
// False when the candidate has no dark pixels of its own at full size.
bool outerEdges(const FrameView& frame, const Component& comp, CandidateEdges& edges) {
  const CircleFrameImages& buf = frame.buf;
  const GrayImageView& image = frame.image;
  const cv::Mat& gray = frame.gray;
  const CircleDetectorOptions& options = frame.options;
  // The candidate's box, aligned to the half-size grid, and its full-size mask: the dark
  // pixels of its own (upscaled) component.
  const int half_pad = (5 + options.erode_px) / 2;
  const cv::Rect half_roi =
      (comp.half_box + cv::Size(2 * half_pad, 2 * half_pad) - cv::Point(half_pad, half_pad)) &
      cv::Rect(0, 0, buf.labels.cols, buf.labels.rows);
  edges.roi = cv::Rect(2 * half_roi.x, 2 * half_roi.y, 2 * half_roi.width, 2 * half_roi.height) &
              cv::Rect(0, 0, image.width, image.height);
  const cv::Rect& roi = edges.roi;
  cv::Mat own_half = buf.labels(half_roi) == comp.label;
  cv::dilate(own_half, own_half, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  cv::Mat own;
  cv::resize(own_half, own, cv::Size(2 * half_roi.width, 2 * half_roi.height), 0.0, 0.0,
             cv::INTER_NEAREST);
  cv::Mat roi_limit, mask;
  cv::resize(buf.limit_half(half_roi), roi_limit, cv::Size(2 * half_roi.width, 2 * half_roi.height),
             0.0, 0.0, cv::INTER_LINEAR);
  cv::compare(gray(roi), roi_limit(cv::Rect(0, 0, roi.width, roi.height)), mask, cv::CMP_LT);
  mask &= own(cv::Rect(0, 0, roi.width, roi.height));
  cv::findContours(mask, edges.contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (edges.contours.empty()) return false;
  cv::Mat filled = cv::Mat::zeros(mask.size(), CV_8U);
  cv::drawContours(filled, edges.contours, -1, cv::Scalar(255), cv::FILLED);
  cv::Mat outer, inner, band;
  const cv::Mat ring = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
  cv::dilate(filled, outer, ring);
  cv::erode(filled, inner, ring);
  cv::subtract(outer, inner, band);
  // Thin edges from the Sobel derivatives (non-maximum suppression and hysteresis, as Canny
  // does on them), so each side votes for one Hough line.
  cv::Mat gx, gy, thin;
  cv::Sobel(gray(roi), gx, CV_16S, 1, 0, 3);
  cv::Sobel(gray(roi), gy, CV_16S, 0, 1, 3);
  cv::Canny(gx, gy, thin, options.edge_magnitude, 2.0 * options.edge_magnitude, true);
  edges.edge = thin & band;
  return true;
}

// Step 5. Hough lines; Step 6. the square's four sides among them, its corners in the frame.
// `from_outline`: the corners are the outline's rectangle's, the lines not agreeing with it.
std::vector<cv::Point2f> findCorners(const CandidateEdges& edges, const cv::Rect& box,
                                     const CircleDetectorOptions& options, bool& from_outline) {
  const cv::Rect& roi = edges.roi;
  std::vector<cv::Vec2f> raw;
  const int votes =
      std::max(8, static_cast<int>(options.hough_votes_fraction * std::min(box.width, box.height)));
  cv::HoughLines(edges.edge, raw, 1.0, std::numbers::pi / 180.0, votes);
  std::vector<HoughLine> found;
  found.reserve(raw.size());
  for (const auto& l : raw) {
    found.push_back({l[0] + roi.x * std::cos(l[1]) + roi.y * std::sin(l[1]), l[1]});
  }
  std::vector<cv::Point2f> corners = squareCorners(found, box, options);
  // The outline's own rectangle: where the lines miss a side or take a wrong one (a blurred
  // marker of a few pixels whose border discs notch its edges), its corners start Step 7.
  const auto largest = std::max_element(
      edges.contours.begin(), edges.contours.end(),
      [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
  const cv::RotatedRect outline = cv::minAreaRect(*largest);
  const double outline_side = std::sqrt(outline.size.area());
  if (outline.size.width > 0.0F && outline.size.height > 0.0F &&
      std::max(outline.size.width, outline.size.height) <
          (1.0 + options.max_side_mismatch) * std::min(outline.size.width, outline.size.height) &&
      cv::contourArea(*largest) > 0.6 * outline.size.area()) {
    std::array<cv::Point2f, 4> rect;
    outline.points(rect.data());
    for (auto& c : rect) c += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    const bool agree =
        corners.size() == 4 &&
        std::all_of(corners.begin(), corners.end(), [&](const cv::Point2f& c) {
          return std::any_of(rect.begin(), rect.end(), [&](const cv::Point2f& o) {
            return cv::norm(c - o) < std::max(2.0, options.max_corner_disagreement * outline_side);
          });
        });
    if (!agree) {
      corners.assign(rect.begin(), rect.end());
      from_outline = true;
    }
  }
  return corners;
}

// Counter-clockwise in (x right, y down) as the world's x -> y, around the centre.
void sortCorners(std::vector<cv::Point2f>& corners) {
  cv::Point2f mid(0, 0);
  for (const auto& c : corners) mid += c * 0.25f;
  std::sort(corners.begin(), corners.end(), [&](const cv::Point2f& a, const cv::Point2f& b) {
    return std::atan2(a.y - mid.y, a.x - mid.x) < std::atan2(b.y - mid.y, b.x - mid.x);
  });
}

// A corner closer than `m` pixels to the image's border: the marker is cut.
bool cornersCut(const std::vector<cv::Point2f>& corners, const GrayImageView& image, int m) {
  return std::any_of(corners.begin(), corners.end(), [&](const cv::Point2f& c) {
    return c.x < m || c.y < m || c.x > image.width - 1 - m || c.y > image.height - 1 - m;
  });
}

// A side refined from its edge: a point on it and its direction (normalised image
// coordinates), and the edge points' RMS distance from it.
struct SideLine {
  Eigen::Vector2d point;
  Eigen::Vector2d dir;
  double rms = 0.0;
};

// Step 7b for the side from corner `a` to `b` (pixels) of a square about `centre_px`: the
// steepest dark-to-bright step along the outward normal, undistorted, fitted by a line;
// nullopt when too few edge points are found.
std::optional<SideLine> fitSide(const FrameView& frame, const Eigen::Vector2d& a,
                                const Eigen::Vector2d& b, const Eigen::Vector2d& centre_px) {
  const CircleDetectorOptions& options = frame.options;
  const double len = (b - a).norm();
  Eigen::Vector2d nrm(-(b - a).y() / len, (b - a).x() / len);
  if (nrm.dot(0.5 * (a + b) - centre_px) < 0) nrm = -nrm;  // outward
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> weights;
  // The edge is where the brightness rises most steeply; its sub-pixel position is the
  // first moment of the rising gradient around the steepest point (unbiased for a
  // symmetric blur, and free of the plateaus that bilinear sampling gives along rows).
  constexpr double kStep = 0.25;
  constexpr double kMomentHalfWidthPx = 1.5;
  const int search = static_cast<int>(options.edge_search_px / kStep);
  const int half = static_cast<int>(kMomentHalfWidthPx / kStep);
  const int reach = search + half;
  std::vector<double> deriv(static_cast<std::size_t>(2 * reach + 1));
  for (double t = options.edge_end_margin; t <= 1.0 - options.edge_end_margin; t += 1.0 / len) {
    const Eigen::Vector2d p = a + t * (b - a);
    for (int si = -reach; si <= reach; ++si) {
      const Eigen::Vector2d lo = p + (si * kStep - kStep) * nrm;
      const Eigen::Vector2d hi = p + (si * kStep + kStep) * nrm;
      deriv[static_cast<std::size_t>(si + reach)] =
          sampleAt(frame.gray, hi.x(), hi.y()) - sampleAt(frame.gray, lo.x(), lo.y());
    }
    int peak = 0;
    for (int si = -search; si <= search; ++si) {
      if (deriv[static_cast<std::size_t>(si + reach)] >
          deriv[static_cast<std::size_t>(peak + reach)])
        peak = si;
    }
    const double best = deriv[static_cast<std::size_t>(peak + reach)];
    if (best < 4.0 || peak == -search || peak == search) continue;
    double sum = 0.0;
    double moment = 0.0;
    for (int si = peak - half; si <= peak + half; ++si) {
      const double d = deriv[static_cast<std::size_t>(si + reach)];
      if (d <= 0.0) continue;
      sum += d;
      moment += d * si * kStep;
    }
    const Eigen::Vector2d e = p + (moment / sum) * nrm;
    pts.push_back(frame.camera.undistortToNormalized(e));
    weights.push_back(best);
  }
  SideLine line;
  if (!fitLine(pts, weights, line.point, line.dir, line.rms)) return std::nullopt;
  return line;
}

// Step 7's corners, in the order of Step 6's.
struct RefinedCorners {
  std::array<Eigen::Vector2d, 4> subpix_px;   ///< after cornerSubPix (Step 7a), pixels
  std::array<Eigen::Vector2d, 4> normalized;  ///< where the refined sides meet (Step 7b)
};

// Step 7. The corners to sub-pixel precision, then from the sides' own edges. False when the
// square is no marker: a side is not straight, or the outline's rectangle found no edges.
bool refineCorners(const FrameView& frame, std::vector<cv::Point2f>& corners, bool from_outline,
                   RefinedCorners& refined_corners) {
  const CircleDetectorOptions& options = frame.options;
  const CameraModel& camera = frame.camera;
  // Step 7a. Corners to sub-pixel precision by the gradient-orthogonality criterion.
  const int win = options.subpix_window_px;
  cv::cornerSubPix(frame.gray, corners, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 40, 0.001));
  // Step 7b. Each side refined from its own edge: the steepest dark-to-bright step along the
  // outward normal, undistorted, fitted by a line; corners where the lines meet. Lens
  // distortion bends the sides in the image, not in undistorted coordinates.
  std::array<Eigen::Vector2d, 4>& c_px = refined_corners.subpix_px;
  for (std::size_t q = 0; q < 4; ++q) c_px[q] = {corners[q].x, corners[q].y};
  const Eigen::Vector2d centre_px = 0.25 * (c_px[0] + c_px[1] + c_px[2] + c_px[3]);
  std::array<Eigen::Vector2d, 4> line_p, line_d;
  bool refined = true;
  bool ragged = false;
  const double max_edge_rms = options.max_edge_rms_px / std::sqrt(camera.fx * camera.fy);
  for (std::size_t q = 0; q < 4 && refined && !ragged; ++q) {
    const std::optional<SideLine> side = fitSide(frame, c_px[q], c_px[(q + 1) % 4], centre_px);
    refined = side.has_value();
    if (!side) continue;
    line_p[q] = side->point;
    line_d[q] = side->dir;
    // An edge that is no straight line (border discs blurred into the ceiling notch it, a
    // cable along it): its corners would be off by pixels.
    ragged = ragged || side->rms > max_edge_rms;
  }
  if (ragged) return false;
  std::array<Eigen::Vector2d, 4>& cn = refined_corners.normalized;
  for (std::size_t q = 0; q < 4 && refined; ++q) {
    // Corner q lies on side q-1 (ending at it) and side q (starting at it).
    const std::size_t prev = (q + 3) % 4;
    const auto p = intersectLines(line_p[prev], line_d[prev], line_p[q], line_d[q]);
    if (!p)
      refined = false;
    else
      cn[q] = *p;
  }
  // The refined corners must be finite and near where the corners were found: nearly
  // parallel fitted lines meet far away.
  for (std::size_t q = 0; q < 4 && refined; ++q) {
    const Eigen::Vector2d px = toPixelOrNan(camera, cn[q]);
    refined = std::isfinite(px.x()) && std::isfinite(px.y()) &&
              (px - c_px[q]).norm() <= std::max(3.0, 0.25 * (c_px[(q + 1) % 4] - c_px[q]).norm());
  }
  if (!refined) {
    // The outline's rectangle is a start, not a measurement: without its edges, no marker.
    if (from_outline) return false;
    for (std::size_t q = 0; q < 4; ++q) cn[q] = camera.undistortToNormalized(c_px[q]);
  }
  return true;
}

// A normalised point in the image; (-1, -1), outside it, when the lens model has no image of it.
Eigen::Vector2d toPixelOrOutside(const CameraModel& camera, const Eigen::Vector2d& nn) {
  const auto px = camera.project({nn.x(), nn.y(), 1.0});
  return px ? *px : Eigen::Vector2d(-1.0, -1.0);
}

// Cell coordinates (u, v) of a square in the image: through its homography `h` to normalised
// coordinates, then the lens.
Eigen::Vector2d cellToPixel(const CameraModel& camera, const cv::Matx33d& h, double u, double v) {
  const cv::Vec3d w = h * cv::Vec3d(u, v, 1.0);
  return toPixelOrOutside(camera, {w[0] / w[2], w[1] / w[2]});
}

// The homography from cell coordinates of the square turned by `rot` quarters to normalised
// coordinates: its cell corners (0,0), (4,0), (4,4), (0,4) on corners rot, rot + 1, ...
cv::Matx33d turnHomography(const std::array<Eigen::Vector2d, 4>& cn, std::size_t rot) {
  std::array<cv::Point2f, 4> src{cv::Point2f(0, 0), cv::Point2f(4, 0), cv::Point2f(4, 4),
                                 cv::Point2f(0, 4)};
  std::array<cv::Point2f, 4> dst;
  for (std::size_t q = 0; q < 4; ++q) {
    const auto& c = cn[(q + rot) % 4];
    dst[q] = cv::Point2f(static_cast<float>(c.x()), static_cast<float>(c.y()));
  }
  return cv::getPerspectiveTransform(src.data(), dst.data());
}

// The square in one turn, sampled in its cell coordinates.
struct SquareTurn {
  const FrameView& frame;
  cv::Matx33d h;    ///< cell coordinates to normalised coordinates
  double probe_px;  ///< the reach of a probe's samples, pixels

  [[nodiscard]] Eigen::Vector2d mapCell(double u, double v) const {
    return cellToPixel(frame.camera, h, u, v);
  }
  // The mean of five samples: at (u, v) and probe_px away along x and y.
  [[nodiscard]] double probe(double u, double v) const {
    const Eigen::Vector2d p = mapCell(u, v);
    double sum = 0.0;
    for (const auto& o :
         {Eigen::Vector2d(0, 0), Eigen::Vector2d(probe_px, 0), Eigen::Vector2d(-probe_px, 0),
          Eigen::Vector2d(0, probe_px), Eigen::Vector2d(0, -probe_px)}) {
      sum += sampleAt(frame.gray, p.x() + o.x(), p.y() + o.y());
    }
    return sum / 5.0;
  }
};

// The cells of a square in one turn.
struct TurnCells {
  std::array<double, 9> black{};  ///< at the interior lattice points (i, j) at 3 (j-1) + (i-1)
  std::array<bool, 16> cells{};   ///< a disc, cell (i, j) at 4 j + i
  std::array<CellRead, 16> reads{};
  std::string first_uncertain;  ///< the first uncertain cell; empty: none
};

TurnCells readTurnCells(const SquareTurn& turn, double side_px) {
  TurnCells turn_cells;
  // The interior lattice points lie between discs and are always black. Each cell is
  // compared with the black nearest to it, as a ratio: a shadow across the marker dims
  // black and white alike.
  for (int j = 1; j <= 3; ++j) {
    for (int i = 1; i <= 3; ++i)
      turn_cells.black[static_cast<std::size_t>(3 * (j - 1) + (i - 1))] = turn.probe(i, j);
  }
  // Each cell a disc, black, or uncertain (readCell); one uncertain cell makes the ID so.
  const double cell_px = side_px / 4.0;
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      const int bi = std::clamp(i, 1, 3);  // the cell's nearest interior lattice point
      const int bj = std::clamp(j, 1, 3);
      const double local_black =
          turn_cells.black[static_cast<std::size_t>(3 * (bj - 1) + (bi - 1))];
      const auto index = static_cast<std::size_t>(4 * j + i);
      turn_cells.reads[index] = readCell(turn.frame.gray, turn.mapCell(i + 0.5, j + 0.5), cell_px,
                                         local_black, turn.frame.options);
      turn_cells.cells[index] = turn_cells.reads[index] == CellRead::Disc;
      if (turn_cells.reads[index] == CellRead::Uncertain && turn_cells.first_uncertain.empty()) {
        turn_cells.first_uncertain =
            "cell (" + std::to_string(i) + ", " + std::to_string(j) +
            ") is neither clearly a disc nor clearly black (a cable, a shadow's "
            "edge)";
      }
    }
  }
  return turn_cells;
}

// A marker's for certain only with three corner discs and one black corner (in some
// turn): anything else dark and square (a dot, a cable's blob) is no marker, and is not
// reported as an uncertain one.
bool cornersOfMarker(const std::array<CellRead, 16>& reads) {
  int corner_discs = 0;
  int corner_blacks = 0;
  for (const int c : kCornerCells) {
    corner_discs += reads[static_cast<std::size_t>(c)] == CellRead::Disc ? 1 : 0;
    corner_blacks += reads[static_cast<std::size_t>(c)] == CellRead::Black ? 1 : 0;
  }
  return corner_discs == 3 && corner_blacks == 1;
}

// The dark component of Step 4 a pixel is in (0: none).
int componentAt(const cv::Mat& labels, const Eigen::Vector2d& q) {
  const int hx = std::clamp(static_cast<int>(q.x() / 2.0), 0, labels.cols - 1);
  const int hy = std::clamp(static_cast<int>(q.y() / 2.0), 0, labels.rows - 1);
  return labels.at<int>(hy, hx);
}

// The white ceiling all round the square, a pixel apart and round its corners: something
// dark across its border (a cable) could have moved the edges the corners come from, or
// lie over a disc and hide it (ringClear). What belongs to another dark component (a
// landmark beside this one, a cable that passes without touching the square) is not
// across its border. Empty when the ceiling is clear, else why the ID is not certain.
std::string ceilingRoundSquare(const SquareTurn& turn, int label, double side_px,
                               const std::array<double, 9>& black,
                               std::vector<double>& ring_levels) {
  const FrameView& frame = turn.frame;
  const GrayImageView& image = frame.image;
  const cv::Mat& labels = frame.buf.labels;
  double black_mean = 0.0;
  for (const double b : black) black_mean += b / 9.0;
  const double ring_out = frame.options.ring_offset_cells;
  const int per_side = static_cast<int>(std::ceil((4.0 + 2.0 * ring_out) * side_px / 4.0));
  ring_levels.clear();
  for (int side_k = 0; side_k < 4; ++side_k) {
    for (int step = 0; step <= per_side; ++step) {
      const double along = -ring_out + (4.0 + 2.0 * ring_out) * step / per_side;
      const Eigen::Vector2d uv = side_k == 0   ? Eigen::Vector2d(along, -ring_out)
                                 : side_k == 1 ? Eigen::Vector2d(4.0 + ring_out, along)
                                 : side_k == 2 ? Eigen::Vector2d(along, 4.0 + ring_out)
                                               : Eigen::Vector2d(-ring_out, along);
      const Eigen::Vector2d q = turn.mapCell(uv.x(), uv.y());
      if (!(q.x() >= 0 && q.y() >= 0 && q.x() <= image.width - 1 && q.y() <= image.height - 1)) {
        return "the image border cuts the ceiling round the marker";
      }
      // Another landmark beside this one, or a cable that does not touch it, may darken its
      // ring without touching the square.
      ring_levels.push_back(componentAt(labels, q) == 0 || componentAt(labels, q) == label
                                ? sampleAt(frame.gray, q.x(), q.y())
                                : std::numeric_limits<double>::quiet_NaN());
    }
  }
  if (!ringClear(ring_levels, black_mean, side_px / 4.0, frame.options)) {
    return "something dark across the marker's border (a cable, a shadow)";
  }
  return {};
}

// The bits read weakly: a disc whose centre is dim beside the corner discs, a black cell
// with something bright in it (a dot's rim over a hidden disc).
std::uint32_t weakBits(const SquareTurn& turn, const TurnCells& turn_cells) {
  const CircleDetectorOptions& options = turn.frame.options;
  double disc_ref = 0.0;
  for (const auto& [u, v] : {std::pair{0.5, 0.5}, {3.5, 0.5}, {0.5, 3.5}}) {
    disc_ref += turn.probe(u, v) / 3.0;
  }
  std::uint32_t weak_bits = 0;
  int bit = 0;
  for (int index = 0; index < 16; ++index) {
    if (isCornerCell(index)) continue;
    const int i = index % 4;
    const int j = index / 4;
    const double b = turn_cells.black[static_cast<std::size_t>(3 * (std::clamp(j, 1, 3) - 1) +
                                                               (std::clamp(i, 1, 3) - 1))];
    const double span = std::max(1.0, disc_ref - b);
    double level = 0.0;
    if (turn_cells.cells[static_cast<std::size_t>(index)]) {
      level = (turn.probe(i + 0.5, j + 0.5) - b) / span;
      if (level < options.weak_disc_fraction) weak_bits |= 1U << bit;
    } else {
      for (int sample = 0; sample < 9; ++sample) {
        const double angle = sample * std::numbers::pi / 4.0;
        const double reach = sample == 8 ? 0.0 : 0.14;
        const Eigen::Vector2d q =
            turn.mapCell(i + 0.5 + reach * std::cos(angle), j + 0.5 + reach * std::sin(angle));
        level = std::max(level, (sampleAt(turn.frame.gray, q.x(), q.y()) - b) / span);
      }
      if (level > options.weak_black_fraction) weak_bits |= 1U << bit;
    }
    ++bit;
  }
  return weak_bits;
}

// Step 8's reading of a square.
struct SquareRead {
  int id = -1;               ///< -1: no ID
  std::string uncertain;     ///< why the ID is not certain; empty: it is
  std::size_t rotation = 0;  ///< the turn the ID was read in
  cv::Matx33d h;             ///< that turn's cell coordinates to normalised coordinates
  std::uint32_t weak_bits = 0;
};

// Step 8. Orientation from the three corner discs, then the 12 ID bits, sampled at the
// cell centres through the homography of the square (undistorted), of component `label`
// with corners `cn` (normalised).
SquareRead decodeSquare(const FrameView& frame, int label, const std::array<Eigen::Vector2d, 4>& cn,
                        double side_px) {
  const double probe_px = 0.12 * side_px / 4.0;
  SquareRead square;
  std::vector<double> ring_levels;
  for (std::size_t rot = 0; rot < 4 && square.id < 0; ++rot) {
    const SquareTurn turn{frame, turnHomography(cn, rot), probe_px};
    const TurnCells turn_cells = readTurnCells(turn, side_px);
    if (!cornersOfMarker(turn_cells.reads)) break;
    square.uncertain = turn_cells.first_uncertain;
    if (!square.uncertain.empty()) break;
    square.id = circle4x4Decode(turn_cells.cells);
    if (square.id < 0) continue;  // the black corner is not this turn's (3, 3)
    square.uncertain = ceilingRoundSquare(turn, label, side_px, turn_cells.black, ring_levels);
    if (!square.uncertain.empty()) {
      square.id = -1;
      break;
    }
    square.rotation = rot;
    square.h = turn.h;
    square.weak_bits = weakBits(turn, turn_cells);
  }
  return square;
}

// A square that is a marker's for certain but whose ID is not, with its orientation discs
// where the square's corners as found put them.
CircleRejected rejectedMarker(const CameraModel& camera, const std::array<Eigen::Vector2d, 4>& cn,
                              const std::string& uncertain) {
  CircleRejected rejected;
  rejected.reason = uncertain;
  const cv::Matx33d h0 = turnHomography(cn, 0);
  const std::array<Eigen::Vector2d, 3> disc_cells{
      Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(3.5, 0.5), Eigen::Vector2d(0.5, 3.5)};
  for (std::size_t q = 0; q < 3; ++q) {
    rejected.discs_px[q] = cellToPixel(camera, h0, disc_cells[q].x(), disc_cells[q].y());
  }
  return rejected;
}

// Step 8b. Every disc's centre, measured: the brightness-weighted centroid over the black
// around it, in a window of the cell's size at the predicted centre. They add points spread
// over the square to its four corners.
void measureDiscs(const FrameView& frame, const SquareRead& square, double side_px,
                  CircleDetection& det) {
  const GrayImageView& image = frame.image;
  const cv::Mat& gray = frame.gray;
  const auto cells = circle4x4Cells(square.id);
  const double window_px = 0.42 * side_px / 4.0;
  for (int index = 0; index < 16; ++index) {
    if (!cells[static_cast<std::size_t>(index)]) continue;
    const double cu = index % 4 + 0.5;
    const double cv_ = index / 4 + 0.5;
    const Eigen::Vector2d predicted = cellToPixel(frame.camera, square.h, cu, cv_);
    const int x0 = static_cast<int>(std::floor(predicted.x() - window_px));
    const int x1 = static_cast<int>(std::ceil(predicted.x() + window_px));
    const int y0 = static_cast<int>(std::floor(predicted.y() - window_px));
    const int y1 = static_cast<int>(std::ceil(predicted.y() + window_px));
    if (x0 < 0 || y0 < 0 || x1 >= image.width || y1 >= image.height) continue;
    double black = 255.0;  // the darkest of the window's top and bottom rows
    for (int x = x0; x <= x1; ++x) {
      black = std::min({black, static_cast<double>(gray.at<std::uint8_t>(y0, x)),
                        static_cast<double>(gray.at<std::uint8_t>(y1, x))});
    }
    double sw = 0.0, sx = 0.0, sy = 0.0;
    for (int y = y0; y <= y1; ++y) {
      const auto* row = gray.ptr<std::uint8_t>(y);
      for (int x = x0; x <= x1; ++x) {
        if (std::hypot(x - predicted.x(), y - predicted.y()) > window_px) continue;
        const double wgt = std::max(0.0, row[x] - black - 0.5 * frame.options.min_disc_contrast);
        sw += wgt;
        sx += wgt * x;
        sy += wgt * y;
      }
    }
    if (sw <= 0.0) continue;
    const Eigen::Vector2d centroid(sx / sw, sy / sw);
    if ((centroid - predicted).norm() > 0.5 * window_px) continue;  // not this disc
    det.discs.push_back({cu, cv_, centroid, frame.camera.undistortToNormalized(centroid)});
  }
}

// The marker read: its corners in the turn its ID was read in, its discs.
CircleDetection makeDetection(const FrameView& frame, const RefinedCorners& corners,
                              const SquareRead& square, double side_px) {
  const auto& c_px = corners.subpix_px;
  const auto& cn = corners.normalized;
  CircleDetection det;
  det.id = square.id;
  det.weak_bits = square.weak_bits;
  for (std::size_t q = 0; q < 4; ++q) {
    det.corners_normalized[q] = cn[(q + square.rotation) % 4];
    det.corners_px[q] = toPixelOrOutside(frame.camera, det.corners_normalized[q]);
    det.corners_subpix_px[q] = c_px[(q + square.rotation) % 4];
  }
  measureDiscs(frame, square, side_px, det);
  const std::array<Eigen::Vector2d, 3> disc_cells{
      Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(3.5, 0.5), Eigen::Vector2d(0.5, 3.5)};
  for (std::size_t q = 0; q < 3; ++q) {
    det.discs_px[q] = cellToPixel(frame.camera, square.h, disc_cells[q].x(), disc_cells[q].y());
    for (const auto& d : det.discs) {
      if (d.u == disc_cells[q].x() && d.v == disc_cells[q].y()) det.discs_px[q] = d.pixel;
    }
  }
  det.side_px = side_px;
  det.side_normalized = 0.25 * ((cn[1] - cn[0]).norm() + (cn[2] - cn[1]).norm() +
                                (cn[3] - cn[2]).norm() + (cn[0] - cn[3]).norm());
  return det;
}

// Steps 3-8 for dark component `k` of Step 4, each stage timed into out.times.
void detectInComponent(const FrameView& frame, int k, CircleDetectorResult& out) {
  const CircleDetectorOptions& options = frame.options;
  const GrayImageView& image = frame.image;
  const Component comp = componentOf(frame.buf.stats, k);
  if (!squareLike(comp, options)) return;
  ++out.candidates;
  // A square the border cuts has lost a side: its corners cannot all be found.
  const int bm = options.border_margin_px;
  const cv::Rect& box = comp.box;
  if (box.x < bm || box.y < bm || box.x + box.width > image.width - bm ||
      box.y + box.height > image.height - bm) {
    ++out.cut_by_border;
    return;
  }
  const auto s0 = SteadyClock::now();
  // Step 3. Sobel edges on the candidate's outer boundary only (its discs' edges are inside).
  CandidateEdges edges;
  if (!outerEdges(frame, comp, edges)) return;
  const auto s1 = SteadyClock::now();
  out.times.edges += s1 - s0;

  // Step 5. Hough lines; Step 6. the square's four sides among them.
  bool from_outline = false;
  std::vector<cv::Point2f> corners = findCorners(edges, box, options, from_outline);
  const auto s2 = SteadyClock::now();
  out.times.hough += s2 - s1;
  if (corners.size() != 4) {
    ++out.rejected_lines;
    return;
  }
  sortCorners(corners);
  if (cornersCut(corners, image, options.border_margin_px)) {
    ++out.cut_by_border;
    return;
  }
  // Step 7. The corners to sub-pixel precision.
  RefinedCorners refined;
  if (!refineCorners(frame, corners, from_outline, refined)) {
    ++out.rejected_lines;
    return;
  }
  const auto s3 = SteadyClock::now();
  out.times.subpixel += s3 - s2;

  // Step 8. Orientation and ID bits.
  const auto& c_px = refined.subpix_px;
  const double side_px = 0.25 * ((c_px[1] - c_px[0]).norm() + (c_px[2] - c_px[1]).norm() +
                                 (c_px[3] - c_px[2]).norm() + (c_px[0] - c_px[3]).norm());
  const SquareRead square = decodeSquare(frame, k, refined.normalized, side_px);
  out.times.decode += SteadyClock::now() - s3;
  if (!square.uncertain.empty() || square.id < 0) {
    if (square.id < 0 && square.uncertain.empty()) ++out.rejected_code;
    // Reported only where the square is a marker's for certain: its black, its discs.
    if (!square.uncertain.empty()) {
      out.rejected.push_back(rejectedMarker(frame.camera, refined.normalized, square.uncertain));
    }
    return;
  }
  out.markers.push_back(makeDetection(frame, refined, square, side_px));
}

}  // namespace

struct CircleMarkerDetector::Buffers {
  detail::CircleFrameImages images;
};

CircleMarkerDetector::CircleMarkerDetector(const CameraModel& camera, CircleDetectorOptions options)
    : camera_(camera), options_(options), buffers_(std::make_unique<Buffers>()) {}
CircleMarkerDetector::~CircleMarkerDetector() = default;
CircleMarkerDetector::CircleMarkerDetector(CircleMarkerDetector&&) noexcept = default;
CircleMarkerDetector& CircleMarkerDetector::operator=(CircleMarkerDetector&&) noexcept = default;

void CircleMarkerDetector::detect(const GrayImageView& image, CircleDetectorResult& out) {
  out = {};
  const cv::Mat gray(image.height, image.width, CV_8U, const_cast<std::uint8_t*>(image.data),
                     static_cast<std::size_t>(image.stride));
  detail::CircleFrameImages& buf = buffers_->images;
  const auto t0 = SteadyClock::now();
  // Step 1 is the caller's: the frame arrives as grayscale.
  // Step 2. Binarisation against the local white.
  binarize(image, gray, options_, buf);
  const auto t1 = SteadyClock::now();
  // Step 4. Erosion and labeling of the dark components.
  const int n = labelDarkComponents(options_, buf);
  const auto t2 = SteadyClock::now();
  out.times.binarize = t1 - t0;
  out.times.morphology = t2 - t1;

  // Steps 3 and 5-8, per candidate.
  const FrameView frame{image, gray, buf, camera_, options_};
  for (int k = 1; k < n; ++k) detectInComponent(frame, k, out);
}

}  // namespace apscr::localization
