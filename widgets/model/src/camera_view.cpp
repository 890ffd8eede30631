#include "apscr/widgets/model/camera_view.hpp"

#include "apscr/core/text.hpp"
#include "apscr/widgets/model/shown_names.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace apscr::widgets::model {
namespace {

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

bool endsWith(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}

constexpr std::size_t kPeakPixels = 4;
constexpr std::size_t kStages = 6;

/// The detector's stage `i` (of kStages), as the camera panel's strip names it.
std::string stageName(bool circle_family, std::size_t i) {
  if (circle_family) {
    switch (i) {
      case 0: return text::translate("Camera", "binarize");
      case 1: return text::translate("Camera", "morphology");
      case 2: return text::translate("Camera", "edges");
      case 3: return text::translate("Camera", "hough");
      case 4: return text::translate("Camera", "subpixel");
      default: return text::translate("Camera", "decode");
    }
  }
  switch (i) {
    case 0: return text::translate("Camera", "threshold");
    case 1: return text::translate("Camera", "runs");
    case 2: return text::translate("Camera", "labeling");
    case 3: return text::translate("Camera", "candidates");
    case 4: return text::translate("Camera", "triples");
    default: return text::translate("Camera", "decode");
  }
}
}  // namespace

CameraOverlay cameraOverlay(const core::LocalizationFix& fix, int downscale,
                            std::int64_t frame_robot_ns, const std::function<bool(int)>& known) {
  CameraOverlay out;
  out.same_frame = fix.robot_ns == frame_robot_ns;
  const double k = 1.0 / std::max(1, downscale);
  for (const core::SeenLandmark& s : fix.landmarks) {
    LandmarkOverlay o;
    o.id = s.id;
    o.circle_family = s.circle_family;
    o.used = s.used;
    o.known = known ? known(s.id) : false;
    for (std::size_t i = 0; i < 3; ++i) o.marks[i] = {s.marks_px[i].x() * k, s.marks_px[i].y() * k};
    o.origin = o.marks[0];
    // The axes run along the landmark's two sides, drawn 1.5 times as long as the sides.
    const auto along = [&](const FramePoint& to) {
      return FramePoint{o.origin.u + 1.5 * (to.u - o.origin.u),
                        o.origin.v + 1.5 * (to.v - o.origin.v)};
    };
    o.x_axis = along(o.marks[1]);
    o.y_axis = along(o.marks[2]);
    // The ID beside the landmark, away from both axes.
    o.label = {o.origin.u - 0.4 * (o.marks[1].u - o.origin.u + o.marks[2].u - o.origin.u),
               o.origin.v - 0.4 * (o.marks[1].v - o.origin.v + o.marks[2].v - o.origin.v)};
    out.landmarks.push_back(o);
  }
  std::string stages;
  double total = 0.0;
  for (std::size_t i = 0; i < kStages; ++i) {
    if (!stages.empty()) stages += " · ";
    stages += stageName(fix.circle_family, i) + " " + format("%.0f", fix.stage_us[i]);
    total += fix.stage_us[i];
  }
  out.stages = text::arg(
      text::translate("Camera", "%1 µs · total %2"),
      {stages, total < 1000.0 ? format("%.0f µs", total) : format("%.2f ms", total / 1000.0)});
  if (fix.ok) {
    const auto used = std::count_if(fix.landmarks.begin(), fix.landmarks.end(),
                                    [](const core::SeenLandmark& s) { return s.used; });
    const std::string rms = format("%.2f", fix.rms_px);
    out.status = used == 1
                     ? text::arg(text::translate("Camera", "pose from %1 landmark, rms %2 px"),
                                 {std::to_string(used), rms})
                     : text::arg(text::translate("Camera", "pose from %1 landmarks, rms %2 px"),
                                 {std::to_string(used), rms});
  } else {
    out.status =
        text::arg(text::translate("Camera", "no pose: %1"),
                  {fix.error.empty() ? text::translate("Camera", "no landmark found") : fix.error});
  }
  return out;
}

std::optional<std::size_t> landmarkAt(const CameraOverlay& overlay, FramePoint at, double radius) {
  std::optional<std::size_t> best;
  double best_d = radius;
  for (std::size_t i = 0; i < overlay.landmarks.size(); ++i) {
    const LandmarkOverlay& l = overlay.landmarks[i];
    // Inside the triangle of its marks counts as on it; else the distance to the nearest mark.
    const auto cross = [](FramePoint a, FramePoint b, FramePoint p) {
      return (b.u - a.u) * (p.v - a.v) - (b.v - a.v) * (p.u - a.u);
    };
    const double c0 = cross(l.marks[0], l.marks[1], at);
    const double c1 = cross(l.marks[1], l.marks[2], at);
    const double c2 = cross(l.marks[2], l.marks[0], at);
    double d = ((c0 >= 0 && c1 >= 0 && c2 >= 0) || (c0 <= 0 && c1 <= 0 && c2 <= 0)) ? 0.0 : radius;
    for (const FramePoint& m : l.marks) d = std::min(d, std::hypot(m.u - at.u, m.v - at.v));
    if (d < best_d || (d == 0.0 && !best)) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

std::string inspectText(const LandmarkOverlay& l, const core::LocalizationFix& fix) {
  const std::string id = std::to_string(l.id);
  const char* const family = l.circle_family ? "circle4x4" : "ir3x3";  // detector names
  const std::string u = format("%.0f", l.marks[0].u);
  const std::string v = format("%.0f", l.marks[0].v);
  if (l.used) {
    return text::arg(
        text::translate("Camera",
                        "ID %1 (%2): used for the pose; fix residual %3 px rms; marks at (%4, %5)"),
        {id, family, format("%.2f", fix.rms_px), u, v});
  }
  if (!l.known) {
    return text::arg(
        text::translate("Camera",
                        "ID %1 (%2): unknown, not in the landmark map; marks at (%3, %4)"),
        {id, family, u, v});
  }
  if (fix.error.empty()) {
    return text::arg(
        text::translate("Camera",
                        "ID %1 (%2): in the map, not used for this pose; marks at (%3, %4)"),
        {id, family, u, v});
  }
  return text::arg(
      text::translate("Camera",
                      "ID %1 (%2): in the map, not used for this pose (%3); marks at (%4, %5)"),
      {id, family, fix.error, u, v});
}

IrQuality irQuality(const std::uint8_t* pixels, int width, int height,
                    const core::LocalizationFix* fix, const IrQualityLimits& limits) {
  IrQuality q;
  const std::size_t n = width > 0 && height > 0 ? static_cast<std::size_t>(width) * height : 0;
  if (pixels == nullptr || n == 0) {
    q.level = IrQualityLevel::Poor;
    q.warning = text::translate("Camera", "no image");
    return q;
  }
  std::array<std::size_t, 256> hist{};
  for (std::size_t i = 0; i < n; ++i) ++hist[pixels[i]];
  const auto level_at = [&](double fraction) {
    const auto target = static_cast<std::size_t>(fraction * static_cast<double>(n - 1));
    std::size_t seen = 0;
    for (int v = 0; v < 256; ++v) {
      seen += hist[static_cast<std::size_t>(v)];
      if (seen > target) return v;
    }
    return 255;
  };
  std::size_t saturated = 0;
  for (int v = limits.saturated_level; v < 256; ++v) saturated += hist[static_cast<std::size_t>(v)];
  q.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(n);
  q.background = level_at(0.5);
  // The peak: the level the brightest few pixels reach (a mark's dot is a few pixels in the
  // downscaled frame; one hot pixel alone is not a peak).
  {
    std::size_t brighter = 0;
    q.peak = 0;
    for (int v = 255; v >= 0; --v) {
      brighter += hist[static_cast<std::size_t>(v)];
      if (brighter >= kPeakPixels) {
        q.peak = v;
        break;
      }
    }
  }
  const std::string saturated_text = format("%.1f %%", 100.0 * q.saturated_fraction);
  q.text = fix != nullptr
               ? text::arg(text::translate("Camera",
                                           "saturated %1 · background %2 · peak %3 · "
                                           "threshold %4"),
                           {saturated_text, std::to_string(q.background), std::to_string(q.peak),
                            std::to_string(fix->threshold)})
               : text::arg(text::translate("Camera", "saturated %1 · background %2 · peak %3"),
                           {saturated_text, std::to_string(q.background), std::to_string(q.peak)});

  std::vector<std::string> why;
  const auto worse = [&](IrQualityLevel l, std::string what) {
    q.level = std::max(q.level, l);
    why.push_back(std::move(what));
  };
  if (q.saturated_fraction >= limits.poor_saturated) {
    worse(IrQualityLevel::Poor,
          text::arg(
              text::translate("Camera", "%1 of the image saturated (hot steel or a lamp in view?)"),
              {saturated_text}));
  } else if (q.saturated_fraction >= limits.warn_saturated) {
    worse(IrQualityLevel::Degraded,
          text::arg(
              text::translate("Camera", "%1 of the image saturated (hot steel or a lamp in view?)"),
              {saturated_text}));
  }
  if (q.background >= limits.poor_background) {
    worse(
        IrQualityLevel::Poor,
        text::arg(text::translate(
                      "Camera",
                      "background level %1: marks drown in it (hot steel below, lamps, daylight?)"),
                  {std::to_string(q.background)}));
  } else if (q.background >= limits.warn_background) {
    worse(IrQualityLevel::Degraded,
          text::arg(text::translate("Camera", "background level %1 is high (hot steel, lamps?)"),
                    {std::to_string(q.background)}));
  }
  if (q.peak - q.background < limits.min_contrast) {
    worse(IrQualityLevel::Poor,
          text::arg(text::translate("Camera",
                                    "contrast %1 under the detector's %2: no mark can be found (IR "
                                    "projector off or lens dirty?)"),
                    {std::to_string(q.peak - q.background), std::to_string(limits.min_contrast)}));
  }
  if (fix != nullptr && !fix->ok && fix->landmarks.empty() && q.level == IrQualityLevel::Good) {
    worse(IrQualityLevel::Degraded,
          text::translate("Camera", "no landmark detected in this frame"));
  }
  for (std::size_t i = 0; i < why.size(); ++i) q.warning += (i ? "; " : "") + why[i];
  return q;
}

void ImageViewTransform::setSizes(double widget_w, double widget_h, double image_w,
                                  double image_h) {
  const double old_zoom = zoom();
  const FramePoint centre = toImage(widget_w_ / 2.0, widget_h_ / 2.0);
  const bool first = image_w_ == 1.0 && image_h_ == 1.0 && scale_ == 1.0;
  widget_w_ = std::max(1.0, widget_w);
  widget_h_ = std::max(1.0, widget_h);
  image_w_ = std::max(1.0, image_w);
  image_h_ = std::max(1.0, image_h);
  fit_scale_ = std::min(widget_w_ / image_w_, widget_h_ / image_h_);
  if (first || old_zoom <= 1.0) {
    fit();
    return;
  }
  // Keep the zoom and the image point at the centre.
  scale_ = fit_scale_ * old_zoom;
  offset_x_ = widget_w_ / 2.0 - centre.u * scale_;
  offset_y_ = widget_h_ / 2.0 - centre.v * scale_;
  clamp();
}

void ImageViewTransform::fit() {
  scale_ = fit_scale_;
  offset_x_ = (widget_w_ - image_w_ * scale_) / 2.0;
  offset_y_ = (widget_h_ - image_h_ * scale_) / 2.0;
}

void ImageViewTransform::zoomAt(double factor, double x, double y) {
  const FramePoint p = toImage(x, y);
  scale_ = std::clamp(scale_ * factor, fit_scale_, 16.0 * fit_scale_);
  offset_x_ = x - p.u * scale_;
  offset_y_ = y - p.v * scale_;
  clamp();
}

void ImageViewTransform::pan(double dx, double dy) {
  offset_x_ += dx;
  offset_y_ += dy;
  clamp();
}

void ImageViewTransform::clamp() {
  // Along each axis: an image smaller than the widget stays centred, a larger one covers it.
  const auto axis = [](double& offset, double widget, double extent) {
    if (extent <= widget) {
      offset = (widget - extent) / 2.0;
    } else {
      offset = std::clamp(offset, widget - extent, 0.0);
    }
  };
  axis(offset_x_, widget_w_, image_w_ * scale_);
  axis(offset_y_, widget_h_, image_h_ * scale_);
}

FramePoint ImageViewTransform::toImage(double x, double y) const {
  return {(x - offset_x_) / scale_, (y - offset_y_) / scale_};
}

FramePoint ImageViewTransform::toWidget(FramePoint p) const {
  return {offset_x_ + p.u * scale_, offset_y_ + p.v * scale_};
}

std::vector<SensorRow> sensorRows(const core::SensorHealth& health) {
  std::vector<SensorRow> rows;
  rows.reserve(health.sensors.size());
  for (const core::SensorStatus& s : health.sensors) {
    SensorRow r;
    r.name = s.name;
    r.state = shownSensorState(s.state);
    r.state_id = s.state;
    r.faults = s.faults;
    r.bad = s.state != core::SensorState::Ok;
    const std::string_view n = s.name;
    if (s.state == core::SensorState::NoData) {
      r.value = "-";
    } else if (endsWith(n, "_camera")) {
      r.value = format("%.1f fps", s.value);
    } else if (endsWith(n, "_mps")) {
      r.value = format("%.3f m/s", s.value);
    } else if (endsWith(n, "_m")) {
      r.value = format("%.3f m", s.value);
    } else if (endsWith(n, "_rad")) {
      r.value = format("%.2f deg", s.value * 180.0 / 3.14159265358979323846);
    } else if (endsWith(n, "_bar")) {
      r.value = format("%.2f bar", s.value);
    } else {
      r.value =
          s.value != 0.0 ? text::translate("Sensors", "on") : text::translate("Sensors", "off");
    }
    r.age = s.age_s < 0.0 ? "-" : format("%.2f s", s.age_s);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<std::uint32_t> depthColours(const std::vector<std::uint16_t>& depth,
                                        double metres_per_unit, double near_m, double far_m) {
  std::vector<std::uint32_t> out(depth.size(), 0);
  const double span = std::max(1e-6, far_m - near_m);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (depth[i] == 0) continue;
    const double t = std::clamp((depth[i] * metres_per_unit - near_m) / span, 0.0, 1.0);
    // Near red-yellow, far blue: a short ramp red -> yellow -> cyan -> blue.
    const double r = std::clamp(1.5 - 2.0 * t, 0.0, 1.0);
    const double g = std::clamp(t < 0.5 ? 0.3 + 1.4 * t : 2.0 - 2.0 * t, 0.0, 1.0);
    const double b = std::clamp(2.0 * t - 0.4, 0.0, 1.0);
    const auto c = [](double x) { return static_cast<std::uint32_t>(std::lround(255.0 * x)); };
    out[i] = (c(r) << 16) | (c(g) << 8) | c(b);
  }
  return out;
}

}  // namespace apscr::widgets::model
