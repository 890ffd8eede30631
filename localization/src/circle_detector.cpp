#include "apscr/localization/circle_detector.hpp"

#include <opencv2/imgproc.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace apscr::localization {
namespace {

using SteadyClock = std::chrono::steady_clock;

constexpr std::array<int, 4> kCornerCells = {0, 3, 12, 15};  // (0,0), (3,0), (0,3), (3,3)

bool isCornerCell(int index) {
  return std::find(kCornerCells.begin(), kCornerCells.end(), index) != kCornerCells.end();
}

// Bilinear sample of the image at a sub-pixel position (clamped to the frame).
double sampleAt(const cv::Mat& gray, double x, double y) {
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

// A line through normalised points, weighted total least squares: point and unit direction.
bool fitLine(const std::vector<Eigen::Vector2d>& pts, const std::vector<double>& w,
             Eigen::Vector2d& point, Eigen::Vector2d& dir) {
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

CircleMarkerDetector::CircleMarkerDetector(const CameraModel& camera, CircleDetectorOptions options)
    : camera_(camera), options_(options) {}

void CircleMarkerDetector::detect(const GrayImageView& image, CircleDetectorResult& out) const {
  out = {};
  const cv::Mat gray(image.height, image.width, CV_8U, const_cast<std::uint8_t*>(image.data),
                     static_cast<std::size_t>(image.stride));
  const auto t0 = SteadyClock::now();
  // Step 1 is the caller's: the frame arrives as grayscale.
  // Step 2. Binarisation against the local white: the ceiling's brightness, taken as the
  // largest value near each pixel (a max filter on a quarter-size copy), follows vignetting,
  // uneven light and shadow edges; a marker pixel reflects less than a fraction of it.
  const int window =
      options_.white_window_px > 0 ? options_.white_window_px : std::max(16, image.width / 6);
  cv::Mat small, white_small;
  cv::resize(gray, small, cv::Size(), 0.25, 0.25, cv::INTER_AREA);
  const int kw = std::max(3, (window / 4) | 1);
  cv::dilate(small, white_small, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(kw, kw)));
  cv::Mat limit_small, limit;
  white_small.convertTo(limit_small, CV_8U, options_.dark_fraction);
  cv::resize(limit_small, limit, gray.size(), 0.0, 0.0, cv::INTER_LINEAR);
  cv::Mat dark;
  cv::compare(gray, limit, dark, cv::CMP_LT);
  const auto t1 = SteadyClock::now();
  // Step 4. Erosion removes specks; labeling keeps large dark components. Both run on a
  // half-size copy of the mask (a marker is tens of pixels across); each candidate's own mask
  // is taken at full size below.
  const int r = options_.erode_px;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1));
  cv::Mat dark_half, eroded, labels, stats, centroids;
  cv::resize(dark, dark_half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::threshold(dark_half, dark_half, 127, 255, cv::THRESH_BINARY);
  // At half size a speck of erode_px is already gone or half as large: erode by half.
  const int half_r = r / 2;
  if (half_r > 0) {
    cv::erode(dark_half, eroded,
              cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * half_r + 1, 2 * half_r + 1)));
  } else {
    eroded = dark_half;
  }
  const int n = cv::connectedComponentsWithStats(eroded, labels, stats, centroids, 8, CV_32S);
  const auto t2 = SteadyClock::now();
  out.times.binarize = t1 - t0;
  out.times.morphology = t2 - t1;

  for (int k = 1; k < n; ++k) {
    const int area = 4 * stats.at<int>(k, cv::CC_STAT_AREA);  // in full-size pixels
    const cv::Rect half_box(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                            stats.at<int>(k, cv::CC_STAT_WIDTH),
                            stats.at<int>(k, cv::CC_STAT_HEIGHT));
    const cv::Rect box(2 * half_box.x, 2 * half_box.y, 2 * half_box.width, 2 * half_box.height);
    if (area < options_.min_area_px) continue;
    if (static_cast<double>(area) / box.area() < options_.min_fill) continue;
    const double aspect = static_cast<double>(std::max(box.width, box.height)) /
                          std::max(1, std::min(box.width, box.height));
    if (aspect > options_.max_aspect) continue;
    ++out.candidates;
    // A square the border cuts has lost a side: its corners cannot all be found.
    const int bm = options_.border_margin_px;
    if (box.x < bm || box.y < bm || box.x + box.width > image.width - bm ||
        box.y + box.height > image.height - bm) {
      ++out.cut_by_border;
      continue;
    }
    const auto s0 = SteadyClock::now();
    // Step 3. Sobel edges on the candidate's outer boundary only (its discs' edges are inside).
    // The candidate's box, aligned to the half-size grid, and its full-size mask: the dark
    // pixels of its own (upscaled) component.
    const int half_pad = (5 + r) / 2;
    const cv::Rect half_roi =
        (half_box + cv::Size(2 * half_pad, 2 * half_pad) - cv::Point(half_pad, half_pad)) &
        cv::Rect(0, 0, labels.cols, labels.rows);
    const cv::Rect roi =
        cv::Rect(2 * half_roi.x, 2 * half_roi.y, 2 * half_roi.width, 2 * half_roi.height) &
        cv::Rect(0, 0, image.width, image.height);
    cv::Mat own_half = labels(half_roi) == k;
    cv::dilate(own_half, own_half, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
    cv::Mat own;
    cv::resize(own_half, own, cv::Size(2 * half_roi.width, 2 * half_roi.height), 0.0, 0.0,
               cv::INTER_NEAREST);
    cv::Mat mask = dark(roi) & own(cv::Rect(0, 0, roi.width, roi.height));
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (contours.empty()) continue;
    cv::Mat filled = cv::Mat::zeros(mask.size(), CV_8U);
    cv::drawContours(filled, contours, -1, cv::Scalar(255), cv::FILLED);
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
    cv::Canny(gx, gy, thin, options_.edge_magnitude, 2.0 * options_.edge_magnitude, true);
    const cv::Mat edge = thin & band;
    const auto s1 = SteadyClock::now();
    out.times.edges += s1 - s0;

    // Step 5. Hough lines, near-duplicates merged.
    std::vector<cv::Vec2f> raw;
    const int votes = std::max(
        8, static_cast<int>(options_.hough_votes_fraction * std::min(box.width, box.height)));
    cv::HoughLines(edge, raw, 1.0, std::numbers::pi / 180.0, votes);
    std::vector<HoughLine> lines;
    const double merge_theta = options_.merge_theta_deg * std::numbers::pi / 180.0;
    // Lines are compared where they matter, at the box's centre: the signed distance of the
    // centre from each (a small turn about a far origin moves rho a lot).
    const Eigen::Vector2d box_centre(box.x + 0.5 * box.width, box.y + 0.5 * box.height);
    const auto centreDistance = [&](const HoughLine& h) {
      return box_centre.x() * std::cos(h.theta) + box_centre.y() * std::sin(h.theta) - h.rho;
    };
    for (const auto& l : raw) {
      HoughLine h{l[0] + roi.x * std::cos(l[1]) + roi.y * std::sin(l[1]), l[1]};
      const bool duplicate = std::any_of(lines.begin(), lines.end(), [&](const HoughLine& o) {
        const double dt = std::abs(h.theta - o.theta);
        if (dt < merge_theta) {
          return std::abs(centreDistance(h) - centreDistance(o)) < options_.merge_rho_px;
        }
        if (dt > std::numbers::pi - merge_theta) {
          return std::abs(centreDistance(h) + centreDistance(o)) < options_.merge_rho_px;
        }
        return false;
      });
      if (!duplicate) lines.push_back(h);
      if (lines.size() == 4) break;
    }
    // Step 6. Two pairs of parallel lines at right angles, and their four intersections.
    const double tol = options_.max_right_angle_error_deg * std::numbers::pi / 180.0;
    bool square = lines.size() == 4;
    std::array<int, 4> order{0, 1, 2, 3};
    if (square) {
      int partner = 1;
      for (int q = 2; q < 4; ++q) {
        if (angleBetween(lines[0].theta, lines[static_cast<std::size_t>(q)].theta) <
            angleBetween(lines[0].theta, lines[static_cast<std::size_t>(partner)].theta)) {
          partner = q;
        }
      }
      std::vector<int> rest;
      for (int q = 1; q < 4; ++q) {
        if (q != partner) rest.push_back(q);
      }
      order = {0, partner, rest[0], rest[1]};
      const auto& L = lines;
      square = angleBetween(L[0].theta, L[static_cast<std::size_t>(partner)].theta) < tol &&
               angleBetween(L[static_cast<std::size_t>(rest[0])].theta,
                            L[static_cast<std::size_t>(rest[1])].theta) < tol &&
               std::abs(angleBetween(L[0].theta, L[static_cast<std::size_t>(rest[0])].theta) -
                        std::numbers::pi / 2.0) < tol;
    }
    std::vector<cv::Point2f> corners;
    if (square) {
      for (const int a : {order[0], order[1]}) {
        for (const int b : {order[2], order[3]}) {
          const auto p =
              intersect(lines[static_cast<std::size_t>(a)], lines[static_cast<std::size_t>(b)]);
          if (!p) {
            square = false;
            continue;
          }
          corners.emplace_back(static_cast<float>(p->x()), static_cast<float>(p->y()));
        }
      }
    }
    const auto s2 = SteadyClock::now();
    out.times.hough += s2 - s1;
    if (!square || corners.size() != 4) {
      ++out.rejected_lines;
      continue;
    }
    // Counter-clockwise in (x right, y down) as the world's x -> y, around the centre.
    cv::Point2f mid(0, 0);
    for (const auto& c : corners) mid += c * 0.25f;
    std::sort(corners.begin(), corners.end(), [&](const cv::Point2f& a, const cv::Point2f& b) {
      return std::atan2(a.y - mid.y, a.x - mid.x) < std::atan2(b.y - mid.y, b.x - mid.x);
    });
    const int m = options_.border_margin_px;
    const bool cut = std::any_of(corners.begin(), corners.end(), [&](const cv::Point2f& c) {
      return c.x < m || c.y < m || c.x > image.width - 1 - m || c.y > image.height - 1 - m;
    });
    if (cut) {
      ++out.cut_by_border;
      continue;
    }
    // Step 7a. Corners to sub-pixel precision by the gradient-orthogonality criterion.
    const int win = options_.subpix_window_px;
    cv::cornerSubPix(gray, corners, cv::Size(win, win), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 40, 0.001));
    // Step 7b. Each side refined from its own edge: the steepest dark-to-bright step along the
    // outward normal, undistorted, fitted by a line; corners where the lines meet. Lens
    // distortion bends the sides in the image, not in undistorted coordinates.
    std::array<Eigen::Vector2d, 4> c_px;
    for (std::size_t q = 0; q < 4; ++q) c_px[q] = {corners[q].x, corners[q].y};
    const Eigen::Vector2d centre_px = 0.25 * (c_px[0] + c_px[1] + c_px[2] + c_px[3]);
    std::array<Eigen::Vector2d, 4> line_p, line_d;
    bool refined = true;
    for (std::size_t q = 0; q < 4 && refined; ++q) {
      const Eigen::Vector2d a = c_px[q];
      const Eigen::Vector2d b = c_px[(q + 1) % 4];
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
      const int search = static_cast<int>(options_.edge_search_px / kStep);
      const int half = static_cast<int>(kMomentHalfWidthPx / kStep);
      const int reach = search + half;
      std::vector<double> deriv(static_cast<std::size_t>(2 * reach + 1));
      for (double t = options_.edge_end_margin; t <= 1.0 - options_.edge_end_margin;
           t += 1.0 / len) {
        const Eigen::Vector2d p = a + t * (b - a);
        for (int si = -reach; si <= reach; ++si) {
          const Eigen::Vector2d lo = p + (si * kStep - kStep) * nrm;
          const Eigen::Vector2d hi = p + (si * kStep + kStep) * nrm;
          deriv[static_cast<std::size_t>(si + reach)] =
              sampleAt(gray, hi.x(), hi.y()) - sampleAt(gray, lo.x(), lo.y());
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
        pts.push_back(camera_.undistortToNormalized(e));
        weights.push_back(best);
      }
      refined = fitLine(pts, weights, line_p[q], line_d[q]);
    }
    CircleDetection det;
    for (std::size_t q = 0; q < 4; ++q) det.corners_subpix_px[q] = c_px[q];
    std::array<Eigen::Vector2d, 4> cn;
    for (std::size_t q = 0; q < 4 && refined; ++q) {
      // Corner q lies on side q-1 (ending at it) and side q (starting at it).
      const std::size_t prev = (q + 3) % 4;
      const auto p = intersectLines(line_p[prev], line_d[prev], line_p[q], line_d[q]);
      if (!p)
        refined = false;
      else
        cn[q] = *p;
    }
    if (!refined) {
      for (std::size_t q = 0; q < 4; ++q) cn[q] = camera_.undistortToNormalized(c_px[q]);
    }
    const auto s3 = SteadyClock::now();
    out.times.subpixel += s3 - s2;

    // Step 8. Orientation from the three corner discs, then the 12 ID bits, sampled at the
    // cell centres through the homography of the square (undistorted).
    const auto toPixel = [&](const Eigen::Vector2d& nn) {
      const auto px = camera_.project({nn.x(), nn.y(), 1.0});
      return px ? *px : Eigen::Vector2d(-1.0, -1.0);
    };
    const double side_px = 0.25 * ((c_px[1] - c_px[0]).norm() + (c_px[2] - c_px[1]).norm() +
                                   (c_px[3] - c_px[2]).norm() + (c_px[0] - c_px[3]).norm());
    const double probe_px = 0.12 * side_px / 4.0;
    int decoded = -1;
    std::string uncertain;  ///< why the ID is not certain; empty: it is
    std::size_t rotation = 0;
    cv::Matx33d best_h;
    for (std::size_t rot = 0; rot < 4 && decoded < 0; ++rot) {
      std::array<cv::Point2f, 4> src{cv::Point2f(0, 0), cv::Point2f(4, 0), cv::Point2f(4, 4),
                                     cv::Point2f(0, 4)};
      std::array<cv::Point2f, 4> dst;
      for (std::size_t q = 0; q < 4; ++q) {
        const auto& c = cn[(q + rot) % 4];
        dst[q] = cv::Point2f(static_cast<float>(c.x()), static_cast<float>(c.y()));
      }
      const cv::Matx33d h = cv::getPerspectiveTransform(src.data(), dst.data());
      const auto mapCell = [&](double u, double v) {
        const cv::Vec3d w = h * cv::Vec3d(u, v, 1.0);
        return toPixel({w[0] / w[2], w[1] / w[2]});
      };
      const auto probe = [&](double u, double v) {
        const Eigen::Vector2d p = mapCell(u, v);
        double sum = 0.0;
        for (const auto& o :
             {Eigen::Vector2d(0, 0), Eigen::Vector2d(probe_px, 0), Eigen::Vector2d(-probe_px, 0),
              Eigen::Vector2d(0, probe_px), Eigen::Vector2d(0, -probe_px)}) {
          sum += sampleAt(gray, p.x() + o.x(), p.y() + o.y());
        }
        return sum / 5.0;
      };
      // The interior lattice points lie between discs and are always black. Each cell is
      // compared with the black nearest to it, as a ratio: a shadow across the marker dims
      // black and white alike.
      std::array<double, 9> black{};
      for (int j = 1; j <= 3; ++j) {
        for (int i = 1; i <= 3; ++i)
          black[static_cast<std::size_t>(3 * (j - 1) + (i - 1))] = probe(i, j);
      }
      // A cell is a disc only when its centre is and none of nine samples over the disc (its
      // centre and a ring inside the disc's edge) is black; black only when none of them is a
      // disc's white; anything else (a cable across a disc, a shadow's edge through it) makes
      // the cell and so the ID uncertain.
      const auto lit = [&](double level, double b) {
        return level > options_.min_disc_to_black_ratio * b &&
               level - b > options_.min_disc_contrast;
      };
      const auto blackish = [&](double level, double b) {
        return level <= options_.max_dark_to_black_ratio * b ||
               level - b <= options_.max_dark_contrast;
      };
      std::array<bool, 16> cells{};
      for (int j = 0; j < 4 && uncertain.empty(); ++j) {
        for (int i = 0; i < 4 && uncertain.empty(); ++i) {
          const int bi = std::clamp(i, 1, 3);  // the cell's nearest interior lattice point
          const int bj = std::clamp(j, 1, 3);
          const double local_black = black[static_cast<std::size_t>(3 * (bj - 1) + (bi - 1))];
          int n_lit = 0;
          int n_dark = 0;
          for (int sample = 0; sample < 9; ++sample) {
            const double angle = sample * std::numbers::pi / 4.0;
            const double reach = sample == 8 ? 0.0 : 0.14;
            const Eigen::Vector2d q =
                mapCell(i + 0.5 + reach * std::cos(angle), j + 0.5 + reach * std::sin(angle));
            const double level = sampleAt(gray, q.x(), q.y());
            n_lit += lit(level, local_black) ? 1 : 0;
            n_dark += blackish(level, local_black) ? 1 : 0;
          }
          if (lit(probe(i + 0.5, j + 0.5), local_black) && n_dark == 0) {
            cells[static_cast<std::size_t>(4 * j + i)] = true;
          } else if (n_lit != 0) {
            uncertain = "cell (" + std::to_string(i) + ", " + std::to_string(j) +
                        ") is neither clearly a disc nor clearly black (a cable, a shadow's edge)";
          }
        }
      }
      if (!uncertain.empty()) break;
      // The white ceiling all round the square: something dark across its border (a cable)
      // could have moved the edges the corners come from.
      double black_mean = 0.0;
      for (const double b : black) black_mean += b / 9.0;
      for (int side_k = 0; side_k < 16 && uncertain.empty(); ++side_k) {
        const double along = 0.5 + side_k % 4;
        const double out_by = -options_.ring_offset_cells;
        const Eigen::Vector2d uv = side_k < 4    ? Eigen::Vector2d(along, out_by)
                                   : side_k < 8  ? Eigen::Vector2d(4.0 - out_by, along)
                                   : side_k < 12 ? Eigen::Vector2d(along, 4.0 - out_by)
                                                 : Eigen::Vector2d(out_by, along);
        const Eigen::Vector2d q = mapCell(uv.x(), uv.y());
        if (q.x() < 0 || q.y() < 0 || q.x() > image.width - 1 || q.y() > image.height - 1) {
          uncertain = "the image border cuts the ceiling round the marker";
        } else if (!lit(sampleAt(gray, q.x(), q.y()), black_mean)) {
          uncertain = "something dark across the marker's border (a cable, a shadow)";
        }
      }
      if (!uncertain.empty()) break;
      decoded = circle4x4Decode(cells);
      if (decoded >= 0) {
        rotation = rot;
        best_h = h;
      }
    }
    out.times.decode += SteadyClock::now() - s3;
    if (!uncertain.empty() || decoded < 0) {
      if (decoded < 0 && uncertain.empty()) ++out.rejected_code;
      // Reported only where the square is a marker's for certain: its black, its discs.
      if (!uncertain.empty()) {
        CircleRejected rejected;
        rejected.reason = uncertain;
        const cv::Matx33d h0 = cv::getPerspectiveTransform(
            std::array<cv::Point2f, 4>{cv::Point2f(0, 0), cv::Point2f(4, 0), cv::Point2f(4, 4),
                                       cv::Point2f(0, 4)}
                .data(),
            std::array<cv::Point2f, 4>{
                cv::Point2f(static_cast<float>(cn[0].x()), static_cast<float>(cn[0].y())),
                cv::Point2f(static_cast<float>(cn[1].x()), static_cast<float>(cn[1].y())),
                cv::Point2f(static_cast<float>(cn[2].x()), static_cast<float>(cn[2].y())),
                cv::Point2f(static_cast<float>(cn[3].x()), static_cast<float>(cn[3].y()))}
                .data());
        const std::array<Eigen::Vector2d, 3> disc_cells{
            Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(3.5, 0.5), Eigen::Vector2d(0.5, 3.5)};
        for (std::size_t q = 0; q < 3; ++q) {
          const cv::Vec3d w = h0 * cv::Vec3d(disc_cells[q].x(), disc_cells[q].y(), 1.0);
          rejected.discs_px[q] = toPixel({w[0] / w[2], w[1] / w[2]});
        }
        out.rejected.push_back(std::move(rejected));
      }
      continue;
    }
    det.id = decoded;
    for (std::size_t q = 0; q < 4; ++q) {
      det.corners_normalized[q] = cn[(q + rotation) % 4];
      det.corners_px[q] = toPixel(det.corners_normalized[q]);
      det.corners_subpix_px[q] = c_px[(q + rotation) % 4];
    }
    // Step 8b. Every disc's centre, measured: the brightness-weighted centroid over the black
    // around it, in a window of the cell's size at the predicted centre. They add points spread
    // over the square to its four corners.
    const auto cells = circle4x4Cells(decoded);
    const double window_px = 0.42 * side_px / 4.0;
    const auto predictedCentre = [&](double cu, double cv_) {
      const cv::Vec3d w = best_h * cv::Vec3d(cu, cv_, 1.0);
      return toPixel({w[0] / w[2], w[1] / w[2]});
    };
    for (int index = 0; index < 16; ++index) {
      if (!cells[static_cast<std::size_t>(index)]) continue;
      const double cu = index % 4 + 0.5;
      const double cv_ = index / 4 + 0.5;
      const Eigen::Vector2d predicted = predictedCentre(cu, cv_);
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
          const double wgt = std::max(0.0, row[x] - black - 0.5 * options_.min_disc_contrast);
          sw += wgt;
          sx += wgt * x;
          sy += wgt * y;
        }
      }
      if (sw <= 0.0) continue;
      const Eigen::Vector2d centroid(sx / sw, sy / sw);
      if ((centroid - predicted).norm() > 0.5 * window_px) continue;  // not this disc
      det.discs.push_back({cu, cv_, centroid, camera_.undistortToNormalized(centroid)});
    }
    const std::array<Eigen::Vector2d, 3> disc_cells{
        Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(3.5, 0.5), Eigen::Vector2d(0.5, 3.5)};
    for (std::size_t q = 0; q < 3; ++q) {
      det.discs_px[q] = predictedCentre(disc_cells[q].x(), disc_cells[q].y());
      for (const auto& d : det.discs) {
        if (d.u == disc_cells[q].x() && d.v == disc_cells[q].y()) det.discs_px[q] = d.pixel;
      }
    }
    det.side_px = side_px;
    det.side_normalized = 0.25 * ((cn[1] - cn[0]).norm() + (cn[2] - cn[1]).norm() +
                                  (cn[3] - cn[2]).norm() + (cn[0] - cn[3]).norm());
    out.markers.push_back(det);
  }
}

}  // namespace apscr::localization
