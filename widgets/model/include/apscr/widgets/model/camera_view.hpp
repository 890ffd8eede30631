#pragma once

#include "apscr/core/localization_fix.hpp"
#include "apscr/core/sensor_health.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace apscr::widgets::model {

/// A point in the shown frame's pixels (the link's downscaled frame, not the camera's).
struct FramePoint {
  double u = 0.0;
  double v = 0.0;
};

/// One landmark drawn over the camera image: its position marks, its axes and its ID.
struct LandmarkOverlay {
  int id = 0;
  bool circle_family = false;
  bool used = false;                  ///< used for this frame's pose
  bool known = false;                 ///< in the landmark map the station has
  std::array<FramePoint, 3> marks{};  ///< ir3x3: B, C, A; circle4x4: the three corner discs
  FramePoint origin;                  ///< marks[0]
  FramePoint x_axis;                  ///< end of the x axis (towards marks[1])
  FramePoint y_axis;                  ///< end of the y axis (towards marks[2])
  FramePoint label;                   ///< where the ID is written
};

/// What the camera panel draws over one frame.
struct CameraOverlay {
  std::vector<LandmarkOverlay> landmarks;
  /// The fix belongs to this frame (same capture stamp); false: the newest fix is drawn over
  /// a newer or older frame, and the panel says so.
  bool same_frame = false;
  std::string stages;  ///< "threshold 210 · runs 400 · ... µs · total 1.30 ms" (UTF-8)
  std::string status;  ///< "pose from 2 landmarks, rms 0.31 px" or why there is none
};

/// The overlay of `fix` on a frame shown at `downscale` camera pixels per frame pixel.
/// `known(id)`: the station's landmark map has the ID (null: none known).
[[nodiscard]] CameraOverlay cameraOverlay(const core::LocalizationFix& fix, int downscale,
                                          std::int64_t frame_robot_ns,
                                          const std::function<bool(int)>& known);

/// The landmark whose marks are within `radius` frame pixels of (u, v), nearest first.
[[nodiscard]] std::optional<std::size_t> landmarkAt(const CameraOverlay& overlay, FramePoint at,
                                                    double radius);
/// The inspector's text for one landmark: ID, family, used or not and why, the fix's residual.
[[nodiscard]] std::string inspectText(const LandmarkOverlay& landmark,
                                      const core::LocalizationFix& fix);

/// How good the infrared image is for detection.
enum class IrQualityLevel { Good, Degraded, Poor };
struct IrQualityLimits {
  int saturated_level = 250;     ///< a pixel at or above this is saturated
  double warn_saturated = 0.01;  ///< fraction of the image: degraded
  double poor_saturated = 0.05;  ///< poor
  int warn_background = 90;      ///< median level: degraded (hot steel, lamps)
  int poor_background = 150;     ///< poor
  int min_contrast = 40;         ///< peak over background below this: poor (the detector's)
};
struct IrQuality {
  double saturated_fraction = 0.0;
  int background = 0;  ///< median level
  int peak = 0;        ///< the level the four brightest pixels reach
  IrQualityLevel level = IrQualityLevel::Good;
  std::string text;     ///< "saturated 0.2 % · background 12 · peak 255 · threshold 90"
  std::string warning;  ///< empty when good; else what degrades detection and the likely cause
};
/// The quality strip of one 8-bit frame (row-major, width x height); `fix` adds its threshold
/// and whether landmarks were found.
[[nodiscard]] IrQuality irQuality(const std::uint8_t* pixels, int width, int height,
                                  const core::LocalizationFix* fix,
                                  const IrQualityLimits& limits = {});

/// Zoom and pan of an image in a widget: fit by default, zoom about a point, drag to pan.
class ImageViewTransform {
 public:
  /// The widget's and the image's sizes; keeps zoom and pan (call fit() to reset).
  void setSizes(double widget_w, double widget_h, double image_w, double image_h);
  /// The whole image in the widget, centred, at the largest scale that fits.
  void fit();
  /// Zooms by `factor` keeping the image point under widget point (x, y) in place; the scale
  /// stays between the fit and 16 times the fit.
  void zoomAt(double factor, double x, double y);
  /// Moves the image by (dx, dy) widget pixels, never leaving the widget empty on one side.
  void pan(double dx, double dy);
  [[nodiscard]] FramePoint toImage(double x, double y) const;
  [[nodiscard]] FramePoint toWidget(FramePoint p) const;
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] double zoom() const { return fit_scale_ > 0.0 ? scale_ / fit_scale_ : 1.0; }

 private:
  void clamp();
  double widget_w_ = 1.0, widget_h_ = 1.0, image_w_ = 1.0, image_h_ = 1.0;
  double fit_scale_ = 1.0;
  double scale_ = 1.0;
  double offset_x_ = 0.0, offset_y_ = 0.0;  ///< widget position of image pixel (0, 0)
};

/// One row of the sensors table.
struct SensorRow {
  std::string name;
  std::string state;  ///< "ok", "invalid", ... (as shown: in the operator's language)
  core::SensorState state_id = core::SensorState::NoData;  ///< what `state` says, for logic
  std::string value;                                       ///< "0.400", "on" / "off", "9.8 fps"
  std::string age;                                         ///< "0.01 s" or "-"
  std::uint32_t faults = 0;
  bool bad = false;  ///< not ok: drawn in the warning colour
};
/// The sensors table; booleans read on / off, cameras in frames per second.
[[nodiscard]] std::vector<SensorRow> sensorRows(const core::SensorHealth& health);

/// The forward camera's depth as colours (0xRRGGBB): near warm, far cold, no depth black;
/// `near_m` and `far_m` bound the scale.
[[nodiscard]] std::vector<std::uint32_t> depthColours(const std::vector<std::uint16_t>& depth,
                                                      double metres_per_unit, double near_m,
                                                      double far_m);

}  // namespace apscr::widgets::model
