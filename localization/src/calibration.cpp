#include "apscr/localization/calibration.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numeric>

namespace apscr::localization {
namespace {

cv::Mat wrap(const GrayImageView& image) {
  // cv::Mat needs a non-const pointer; the detectors below only read it.
  return cv::Mat(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data),
                 static_cast<std::size_t>(image.stride));
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

std::string kindName(TargetKind kind) {
  switch (kind) {
    case TargetKind::Chessboard: return "chessboard";
    case TargetKind::SymmetricCircles: return "circles";
    case TargetKind::AsymmetricCircles: return "acircles";
    case TargetKind::IrDots: return "irdots";
  }
  return "unknown";
}

}  // namespace

std::string TargetSpec::text() const {
  char s[96];
  std::snprintf(s, sizeof s, "%s:%dx%d:%g", kindName(kind).c_str(), cols, rows, spacing_m);
  return s;
}

core::Expected<TargetSpec> parseTargetSpec(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return core::Status(core::ErrorCode::InvalidArgument,
                        "target '" + std::string(text) + "': " + why +
                            " (expected KIND:COLSxROWS:SPACING_M with KIND chessboard, circles, "
                            "acircles or irdots, e.g. chessboard:9x6:0.025)");
  };
  const std::size_t c1 = text.find(':');
  const std::size_t c2 = c1 == std::string_view::npos ? c1 : text.find(':', c1 + 1);
  if (c2 == std::string_view::npos) return bad("malformed");
  TargetSpec spec;
  const std::string_view kind = text.substr(0, c1);
  if (kind == "chessboard") {
    spec.kind = TargetKind::Chessboard;
  } else if (kind == "circles") {
    spec.kind = TargetKind::SymmetricCircles;
  } else if (kind == "acircles") {
    spec.kind = TargetKind::AsymmetricCircles;
  } else if (kind == "irdots") {
    spec.kind = TargetKind::IrDots;
  } else {
    return bad("unknown kind '" + std::string(kind) + "'");
  }
  const std::string_view size = text.substr(c1 + 1, c2 - c1 - 1);
  const std::size_t x = size.find('x');
  if (x == std::string_view::npos) return bad("the size must be COLSxROWS");
  const auto parse_int = [](std::string_view s, int& out) {
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), out);
    return error == std::errc{} && end == s.data() + s.size();
  };
  if (!parse_int(size.substr(0, x), spec.cols) || !parse_int(size.substr(x + 1), spec.rows) ||
      spec.cols < 2 || spec.rows < 2 || spec.cols > 64 || spec.rows > 64) {
    return bad("COLS and ROWS must be whole numbers from 2 to 64");
  }
  const std::string spacing(text.substr(c2 + 1));
  char* end = nullptr;
  spec.spacing_m = std::strtod(spacing.c_str(), &end);
  if (spacing.empty() || end != spacing.c_str() + spacing.size() ||
      !std::isfinite(spec.spacing_m) || spec.spacing_m <= 0.0 || spec.spacing_m > 1.0) {
    return bad("SPACING_M must be a length in metres, above 0 and at most 1");
  }
  if (spec.kind == TargetKind::Chessboard && spec.cols == spec.rows) {
    return bad("a chessboard needs different COLS and ROWS, or its orientation is ambiguous");
  }
  return spec;
}

std::vector<Eigen::Vector3d> targetPoints(const TargetSpec& spec) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(spec.cols * spec.rows));
  for (int r = 0; r < spec.rows; ++r) {
    for (int c = 0; c < spec.cols; ++c) {
      const double x = spec.kind == TargetKind::AsymmetricCircles ? (2 * c + r % 2) * spec.spacing_m
                                                                  : c * spec.spacing_m;
      points.emplace_back(x, r * spec.spacing_m, 0.0);
    }
  }
  return points;
}

// --- The infrared dot plate ------------------------------------------------------------------

std::vector<Eigen::Vector2d> brightBlobCentres(const GrayImageView& image, int max_blobs) {
  const cv::Mat gray = wrap(image);
  // Step 1. Bright against dark: Otsu's threshold of the whole image.
  cv::Mat mask;
  const double threshold = cv::threshold(gray, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  // Step 2. Label the blobs; keep the dot-like ones.
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const int max_area = image.width * image.height / 50;
  struct Blob {
    Eigen::Vector2d centre;
    int area;
  };
  std::vector<Blob> blobs;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH);
    const int h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    if (area < 4 || area > max_area || w > 3 * h || h > 3 * w) continue;
    // Step 3. Intensity-weighted centre over the blob's pixels: sub-pixel and robust to
    // the blob's ragged edge.
    const int x0 = stats.at<int>(i, cv::CC_STAT_LEFT);
    const int y0 = stats.at<int>(i, cv::CC_STAT_TOP);
    double sw = 0.0, sx = 0.0, sy = 0.0;
    for (int y = y0; y < y0 + h; ++y) {
      const int* lrow = labels.ptr<int>(y);
      const std::uint8_t* grow = gray.ptr<std::uint8_t>(y);
      for (int x = x0; x < x0 + w; ++x) {
        if (lrow[x] != i) continue;
        const double weight = grow[x] - threshold;
        sw += weight;
        sx += weight * x;
        sy += weight * y;
      }
    }
    if (sw <= 0.0) continue;
    blobs.push_back({{sx / sw, sy / sw}, area});
  }
  if (static_cast<int>(blobs.size()) > max_blobs) {
    std::partial_sort(blobs.begin(), blobs.begin() + max_blobs, blobs.end(),
                      [](const Blob& a, const Blob& b) { return a.area > b.area; });
    blobs.resize(static_cast<std::size_t>(max_blobs));
  }
  std::vector<Eigen::Vector2d> centres;
  for (const Blob& b : blobs) centres.push_back(b.centre);
  return centres;
}

std::vector<std::size_t> jarvisHull(const std::vector<Eigen::Vector2d>& p) {
  std::vector<std::size_t> hull;
  if (p.size() < 3) {
    for (std::size_t i = 0; i < p.size(); ++i) hull.push_back(i);
    return hull;
  }
  // The leftmost point (lowest x, then lowest y) is on the hull.
  std::size_t start = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i].x() < p[start].x() || (p[i].x() == p[start].x() && p[i].y() < p[start].y())) {
      start = i;
    }
  }
  std::size_t current = start;
  // Gift wrapping: from each hull point, the next is the one with every other point on the same
  // side; among collinear candidates the farthest, so points along an edge are left out.
  for (std::size_t guard = 0; guard <= p.size(); ++guard) {
    hull.push_back(current);
    std::size_t next = current == 0 ? 1 : 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (i == current) continue;
      const double turn = cross(p[current], p[next], p[i]);
      if (turn < 0.0 || (turn == 0.0 && (p[i] - p[current]).squaredNorm() >
                                            (p[next] - p[current]).squaredNorm())) {
        next = i;
      }
    }
    current = next;
    if (current == start) break;
  }
  return hull;
}

std::optional<std::vector<Eigen::Vector2d>> orderDotGrid(const std::vector<Eigen::Vector2d>& c,
                                                         int cols, int rows, std::string* why) {
  const auto fail = [&](std::string reason) -> std::optional<std::vector<Eigen::Vector2d>> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  const std::size_t n = static_cast<std::size_t>(cols * rows);
  if (c.size() != n) {
    return fail(std::to_string(c.size()) + " bright dots, the plate has " + std::to_string(n));
  }
  // Step 1. The hull (Jarvis' march); its four sharpest vertices are the plate's corners (lens
  // distortion bows the sides, which can add blunt vertices along them).
  const std::vector<std::size_t> hull = jarvisHull(c);
  if (hull.size() < 4) return fail("the dots do not span an area");
  std::vector<std::pair<double, std::size_t>> sharp;
  for (std::size_t k = 0; k < hull.size(); ++k) {
    const Eigen::Vector2d& prev = c[hull[(k + hull.size() - 1) % hull.size()]];
    const Eigen::Vector2d& here = c[hull[k]];
    const Eigen::Vector2d& next = c[hull[(k + 1) % hull.size()]];
    const double cosine = (prev - here).normalized().dot((next - here).normalized());
    sharp.push_back({cosine, k});  // larger cosine = sharper corner
  }
  std::sort(sharp.begin(), sharp.end(), std::greater<>());
  std::vector<std::size_t> corner_k;
  for (int i = 0; i < 4; ++i) corner_k.push_back(sharp[static_cast<std::size_t>(i)].second);
  std::sort(corner_k.begin(), corner_k.end());
  std::array<Eigen::Vector2d, 4> corners;
  for (int i = 0; i < 4; ++i)
    corners[static_cast<std::size_t>(i)] = c[hull[corner_k[static_cast<std::size_t>(i)]]];

  // Step 2. Every labelling of the corners that keeps the plate's handedness (its x axis turns
  // clockwise on screen into its y axis: the camera sees the front); the grid through a
  // homography must put exactly one dot in each cell. Among those, start nearest the origin.
  std::optional<std::vector<Eigen::Vector2d>> best;
  double best_start = 1e300;
  std::string last_problem = "the dots do not form the plate's grid";
  for (int k = 0; k < 4; ++k) {
    for (int d : {1, 3}) {
      const Eigen::Vector2d& o = corners[static_cast<std::size_t>(k)];
      const Eigen::Vector2d& ax = corners[static_cast<std::size_t>((k + d) % 4)];
      const Eigen::Vector2d& ay = corners[static_cast<std::size_t>((k + 4 - d) % 4)];
      if (cross(o, ax, ay) <= 0.0) continue;
      const Eigen::Vector2d& far = corners[static_cast<std::size_t>((k + 2) % 4)];
      const std::vector<cv::Point2f> from = {
          {static_cast<float>(o.x()), static_cast<float>(o.y())},
          {static_cast<float>(ax.x()), static_cast<float>(ax.y())},
          {static_cast<float>(far.x()), static_cast<float>(far.y())},
          {static_cast<float>(ay.x()), static_cast<float>(ay.y())}};
      const std::vector<cv::Point2f> to = {
          {0.f, 0.f},
          {static_cast<float>(cols - 1), 0.f},
          {static_cast<float>(cols - 1), static_cast<float>(rows - 1)},
          {0.f, static_cast<float>(rows - 1)}};
      cv::Mat h = cv::getPerspectiveTransform(from, to);
      std::vector<Eigen::Vector2d> ordered(n);
      bool ok = false;
      // Two passes: the corners' homography, then one fitted to every dot.
      for (int pass = 0; pass < 2; ++pass) {
        std::vector<cv::Point2f> src, dst;
        for (const auto& p : c)
          src.push_back({static_cast<float>(p.x()), static_cast<float>(p.y())});
        cv::perspectiveTransform(src, dst, h);
        std::vector<int> owner(n, -1);
        ok = true;
        for (std::size_t i = 0; i < c.size() && ok; ++i) {
          const int gx = static_cast<int>(std::lround(dst[i].x));
          const int gy = static_cast<int>(std::lround(dst[i].y));
          const double off = std::hypot(dst[i].x - gx, dst[i].y - gy);
          if (gx < 0 || gy < 0 || gx >= cols || gy >= rows || off > 0.35) {
            ok = false;
            last_problem = "a dot is off the plate's grid";
            break;
          }
          const std::size_t cell = static_cast<std::size_t>(gy * cols + gx);
          if (owner[cell] >= 0) {
            ok = false;
            last_problem = "two dots fall in one grid cell";
            break;
          }
          owner[cell] = static_cast<int>(i);
          ordered[cell] = c[i];
        }
        if (!ok) break;
        if (pass == 0) {
          std::vector<cv::Point2f> grid, image;
          for (std::size_t cell = 0; cell < n; ++cell) {
            grid.push_back({static_cast<float>(cell % static_cast<std::size_t>(cols)),
                            static_cast<float>(cell / static_cast<std::size_t>(cols))});
            image.push_back(
                {static_cast<float>(ordered[cell].x()), static_cast<float>(ordered[cell].y())});
          }
          h = cv::findHomography(image, grid);
          if (h.empty()) break;
        }
      }
      if (ok && o.squaredNorm() < best_start) {
        best_start = o.squaredNorm();
        best = std::move(ordered);
      }
    }
  }
  if (!best) return fail(last_problem);
  return best;
}

TargetDetection detectTarget(const GrayImageView& image, const TargetSpec& spec) {
  TargetDetection out;
  if (image.data == nullptr || image.width < 16 || image.height < 16) {
    out.why_not = "the image is empty or too small";
    return out;
  }
  const cv::Mat gray = wrap(image);
  const cv::Size pattern(spec.cols, spec.rows);
  std::vector<cv::Point2f> points;
  switch (spec.kind) {
    case TargetKind::Chessboard: {
      out.found = cv::findChessboardCorners(
          gray, pattern, points, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (out.found) {
        cv::cornerSubPix(
            gray, points, cv::Size(11, 11), cv::Size(-1, -1),
            cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.0001));
      } else {
        out.why_not = "no " + std::to_string(spec.cols) + " x " + std::to_string(spec.rows) +
                      " chessboard found";
      }
      break;
    }
    case TargetKind::SymmetricCircles:
    case TargetKind::AsymmetricCircles: {
      out.found = cv::findCirclesGrid(gray, pattern, points,
                                      spec.kind == TargetKind::SymmetricCircles
                                          ? cv::CALIB_CB_SYMMETRIC_GRID
                                          : cv::CALIB_CB_ASYMMETRIC_GRID);
      if (!out.found) {
        out.why_not = "no " + std::to_string(spec.cols) + " x " + std::to_string(spec.rows) +
                      " circle grid found";
      }
      break;
    }
    case TargetKind::IrDots: {
      const auto ordered =
          orderDotGrid(brightBlobCentres(image), spec.cols, spec.rows, &out.why_not);
      out.found = ordered.has_value();
      if (ordered) out.points_px = *ordered;
      return out;
    }
  }
  for (const auto& p : points) out.points_px.emplace_back(p.x, p.y);
  return out;
}

// --- Calibration -------------------------------------------------------------------------------

int CalibrationOptions::cvFlags() const {
  int flags = 0;
  if (fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  if (zero_tangent_distortion) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  if (fix_principal_point) flags |= cv::CALIB_FIX_PRINCIPAL_POINT;
  return flags;
}

core::Expected<CalibrationResult> calibrate(const std::vector<CalibrationView>& views,
                                            const TargetSpec& target, int width_px, int height_px,
                                            const CalibrationOptions& options) {
  CalibrationResult result;
  result.target = target;
  result.flags = options.cvFlags();
  std::vector<const CalibrationView*> used;
  for (const CalibrationView& v : views) {
    if (!v.detection.found) {
      result.rejected.push_back(
          {v.name, v.detection.why_not.empty() ? "no target found" : v.detection.why_not});
    } else if (v.detection.points_px.size() !=
               static_cast<std::size_t>(target.cols * target.rows)) {
      result.rejected.push_back({v.name, "wrong number of target points"});
    } else {
      used.push_back(&v);
    }
  }
  const std::vector<Eigen::Vector3d> model = targetPoints(target);
  std::vector<cv::Point3f> object;
  for (const auto& p : model) {
    object.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                        static_cast<float>(p.z()));
  }
  cv::Mat k, d, std_intrinsics, std_extrinsics, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  for (int round = 0; round < 4; ++round) {
    if (static_cast<int>(used.size()) < options.min_views) {
      return core::Status(core::ErrorCode::Refused,
                          "the target was found in " + std::to_string(used.size()) +
                              " usable view(s); a calibration needs at least " +
                              std::to_string(options.min_views));
    }
    std::vector<std::vector<cv::Point3f>> object_points(used.size(), object);
    std::vector<std::vector<cv::Point2f>> image_points;
    for (const CalibrationView* v : used) {
      std::vector<cv::Point2f> pts;
      for (const auto& p : v->detection.points_px) {
        pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
      }
      image_points.push_back(std::move(pts));
    }
    k = cv::Mat::eye(3, 3, CV_64F);  // with CALIB_FIX_ASPECT_RATIO: fx / fy = 1
    d = cv::Mat::zeros(5, 1, CV_64F);
    result.rms_px = cv::calibrateCamera(
        object_points, image_points, cv::Size(width_px, height_px), k, d, rvecs, tvecs,
        std_intrinsics, std_extrinsics, per_view, result.flags,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, DBL_EPSILON));
    // Views far worse than the rest: drop them and calibrate again.
    std::vector<double> errors;
    for (int i = 0; i < per_view.rows; ++i) errors.push_back(per_view.at<double>(i));
    const double med = median(errors);
    const double limit = std::max(options.outlier_factor * med, options.outlier_floor_px);
    std::vector<const CalibrationView*> kept;
    std::vector<RejectedView> dropped;
    for (std::size_t i = 0; i < used.size(); ++i) {
      if (errors[i] > limit) {
        char why[160];
        std::snprintf(why, sizeof why,
                      "reprojection error %.2f px, above %.1f x the median %.2f px: dropped and "
                      "the calibration rerun",
                      errors[i], options.outlier_factor, med);
        dropped.push_back({used[i]->name, why});
      } else {
        kept.push_back(used[i]);
      }
    }
    if (dropped.empty() || static_cast<int>(kept.size()) < options.min_views) break;
    result.rejected.insert(result.rejected.end(), dropped.begin(), dropped.end());
    used = std::move(kept);
  }

  CameraModel& cam = result.camera;
  cam.width_px = width_px;
  cam.height_px = height_px;
  cam.fx = k.at<double>(0, 0);
  cam.fy = k.at<double>(1, 1);
  cam.cx = k.at<double>(0, 2);
  cam.cy = k.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) cam.distortion[static_cast<std::size_t>(i)] = d.at<double>(i);
  for (int i = 0; i < 9 && i < std_intrinsics.rows; ++i) {
    result.std_dev[static_cast<std::size_t>(i)] = std_intrinsics.at<double>(i);
  }
  // Coverage of the image (8 x 6 cells) and the range of board tilts.
  constexpr int kCellsX = 8;
  constexpr int kCellsY = 6;
  std::array<bool, kCellsX * kCellsY> hit{};
  for (std::size_t i = 0; i < used.size(); ++i) {
    result.used.push_back(used[i]->name);
    result.per_view_rms_px.push_back(per_view.at<double>(static_cast<int>(i)));
    std::array<double, 6> e{};
    for (int j = 0; j < 3; ++j) {
      e[static_cast<std::size_t>(j)] = rvecs[i].at<double>(j);
      e[static_cast<std::size_t>(j + 3)] = tvecs[i].at<double>(j);
    }
    result.extrinsics.push_back(e);
    cv::Mat r;
    cv::Rodrigues(rvecs[i], r);
    result.tilt_deg.push_back(std::acos(std::min(1.0, std::abs(r.at<double>(2, 2)))) * 180.0 /
                              M_PI);
    for (const auto& p : used[i]->detection.points_px) {
      const int cx = std::clamp(static_cast<int>(p.x() * kCellsX / width_px), 0, kCellsX - 1);
      const int cy = std::clamp(static_cast<int>(p.y() * kCellsY / height_px), 0, kCellsY - 1);
      hit[static_cast<std::size_t>(cy * kCellsX + cx)] = true;
    }
  }
  result.coverage =
      static_cast<double>(std::count(hit.begin(), hit.end(), true)) / (kCellsX * kCellsY);
  if (result.coverage < 0.6) {
    char w[200];
    std::snprintf(w, sizeof w,
                  "the views cover %.0f %% of the image: add views with the target near the "
                  "edges and corners, or the distortion is poorly known there",
                  result.coverage * 100.0);
    result.warnings.push_back(w);
  }
  const auto [min_tilt, max_tilt] =
      std::minmax_element(result.tilt_deg.begin(), result.tilt_deg.end());
  if (*max_tilt < 20.0 || *max_tilt - *min_tilt < 15.0) {
    char w[200];
    std::snprintf(w, sizeof w,
                  "the board tilts only %.0f to %.0f deg from the optical axis: add views tilted "
                  "20-45 deg in different directions, or the focal length is poorly known",
                  *min_tilt, *max_tilt);
    result.warnings.push_back(w);
  }
  return result;
}

void writeCalibrationFile(const std::filesystem::path& path, const CalibrationResult& r) {
  cv::FileStorage fs(path.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!fs.isOpened()) throw CameraFileError(path.string() + ": cannot be written");
  const std::time_t now = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof when, "%c", std::localtime(&now));
  fs << "calibration_time" << when;
  fs << "nframes" << static_cast<int>(r.used.size());
  fs << "image_width" << r.camera.width_px << "image_height" << r.camera.height_px;
  fs << "board_width" << r.target.cols << "board_height" << r.target.rows;
  fs << "square_size" << r.target.spacing_m;
  fs << "target" << r.target.text();
  if (r.flags & cv::CALIB_FIX_ASPECT_RATIO) fs << "aspectRatio" << r.camera.fx / r.camera.fy;
  fs << "flags" << r.flags;
  const cv::Mat k =
      (cv::Mat_<double>(3, 3) << r.camera.fx, 0, r.camera.cx, 0, r.camera.fy, r.camera.cy, 0, 0, 1);
  fs << "camera_matrix" << k;
  cv::Mat d(5, 1, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = r.camera.distortion[static_cast<std::size_t>(i)];
  fs << "distortion_coefficients" << d;
  cv::Mat std_dev(9, 1, CV_64F);
  for (int i = 0; i < 9; ++i) std_dev.at<double>(i) = r.std_dev[static_cast<std::size_t>(i)];
  fs << "intrinsic_std_deviations" << std_dev;  // fx fy cx cy k1 k2 p1 p2 k3
  fs << "avg_reprojection_error" << r.rms_px;
  cv::Mat per_view(static_cast<int>(r.per_view_rms_px.size()), 1, CV_32F);
  for (int i = 0; i < per_view.rows; ++i) {
    per_view.at<float>(i) = static_cast<float>(r.per_view_rms_px[static_cast<std::size_t>(i)]);
  }
  fs << "per_view_reprojection_errors" << per_view;
  cv::Mat extrinsics(static_cast<int>(r.extrinsics.size()), 6, CV_64F);
  for (int i = 0; i < extrinsics.rows; ++i) {
    for (int j = 0; j < 6; ++j) {
      extrinsics.at<double>(i, j) =
          r.extrinsics[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    }
  }
  fs << "extrinsic_parameters" << extrinsics;
  fs << "views"
     << "[";
  for (const auto& name : r.used) fs << name;
  fs << "]";
}

}  // namespace apscr::localization
