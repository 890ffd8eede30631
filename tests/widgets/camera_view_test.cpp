// The camera panel's model: the overlay of a fix on its frame, the inspector under the cursor,
// the IR-quality strip, zoom and pan, the sensors table and the depth colours.
#include "apscr/widgets/model/camera_view.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace apscr::widgets::model {
namespace {

core::LocalizationFix fixWithTwoLandmarks() {
  core::LocalizationFix fix;
  fix.robot_ns = 1000;
  fix.ok = true;
  fix.rms_px = 0.37;
  fix.threshold = 92;
  fix.stage_us = {100, 200, 300, 400, 500, 1500};
  core::SeenLandmark a;
  a.id = 12;
  a.used = true;
  a.marks_px = {Eigen::Vector2d(200, 100), Eigen::Vector2d(240, 100), Eigen::Vector2d(200, 140)};
  core::SeenLandmark b;
  b.id = 400;
  b.used = false;
  b.marks_px = {Eigen::Vector2d(500, 300), Eigen::Vector2d(540, 300), Eigen::Vector2d(500, 340)};
  fix.landmarks = {a, b};
  return fix;
}

TEST(CameraView, TheOverlayScalesMarksToTheShownFrameAndDrawsAxesAlongTheSides) {
  const core::LocalizationFix fix = fixWithTwoLandmarks();
  const CameraOverlay o = cameraOverlay(fix, 2, 1000, [](int id) { return id == 12; });
  ASSERT_EQ(o.landmarks.size(), 2u);
  EXPECT_TRUE(o.same_frame);
  const LandmarkOverlay& l = o.landmarks[0];
  EXPECT_EQ(l.id, 12);
  EXPECT_TRUE(l.used);
  EXPECT_TRUE(l.known);
  EXPECT_FALSE(o.landmarks[1].known);
  // Camera pixels halved: the frame on the link is downscaled by 2.
  EXPECT_DOUBLE_EQ(l.marks[1].u, 120.0);
  EXPECT_DOUBLE_EQ(l.marks[1].v, 50.0);
  EXPECT_DOUBLE_EQ(l.origin.u, 100.0);
  // Axes from B along B->C and B->A, 1.5 times the side; the label away from both.
  EXPECT_DOUBLE_EQ(l.x_axis.u, 130.0);
  EXPECT_DOUBLE_EQ(l.x_axis.v, 50.0);
  EXPECT_DOUBLE_EQ(l.y_axis.v, 80.0);
  EXPECT_LT(l.label.u, l.origin.u);
  EXPECT_LT(l.label.v, l.origin.v);
  EXPECT_EQ(o.stages,
            "threshold 100 · runs 200 · labeling 300 · candidates 400 · triples 500 · "
            "decode 1500 µs · total 3.00 ms");
  EXPECT_EQ(o.status, "pose from 1 landmark, rms 0.37 px");
  // Drawn over another frame: said so.
  EXPECT_FALSE(cameraOverlay(fix, 2, 2000, nullptr).same_frame);
  core::LocalizationFix none;
  none.error = "no landmark in view";
  none.circle_family = true;
  const CameraOverlay n = cameraOverlay(none, 1, 0, nullptr);
  EXPECT_EQ(n.status, "no pose: no landmark in view");
  EXPECT_EQ(n.stages.rfind("binarize ", 0), 0u) << n.stages;
  EXPECT_NE(n.stages.find("total 0 µs"), std::string::npos) << n.stages;
}

TEST(CameraView, TheInspectorFindsTheLandmarkUnderTheCursorAndSaysWhetherItIsKnown) {
  const core::LocalizationFix fix = fixWithTwoLandmarks();
  const CameraOverlay o = cameraOverlay(fix, 2, 1000, [](int id) { return id == 12; });
  // Inside the first landmark's triangle, near the second's marks, and far from both.
  EXPECT_EQ(landmarkAt(o, {105, 55}, 6.0), std::optional<std::size_t>(0));
  EXPECT_EQ(landmarkAt(o, {268, 148}, 6.0), std::optional<std::size_t>(1));
  EXPECT_FALSE(landmarkAt(o, {180, 100}, 6.0).has_value());
  EXPECT_EQ(inspectText(o.landmarks[0], fix),
            "ID 12 (ir3x3): used for the pose; fix residual 0.37 px rms; marks at (100, 50)");
  EXPECT_EQ(inspectText(o.landmarks[1], fix),
            "ID 400 (ir3x3): unknown, not in the landmark map; marks at (250, 150)");
  LandmarkOverlay known_unused = o.landmarks[1];
  known_unused.known = true;
  core::LocalizationFix failed = fix;
  failed.error = "tilt beyond the limit";
  EXPECT_NE(inspectText(known_unused, failed).find("in the map, not used for this pose (tilt"),
            std::string::npos);
}

TEST(CameraView, IrQualityWarnsOnSaturationBrightBackgroundAndLowContrast) {
  const int w = 100, h = 100;
  std::vector<std::uint8_t> img(w * h, 20);
  for (int i = 0; i < 30; ++i) img[static_cast<std::size_t>(i * 7)] = 230;  // marks: 0.3 %
  core::LocalizationFix fix = fixWithTwoLandmarks();
  IrQuality q = irQuality(img.data(), w, h, &fix);
  EXPECT_EQ(q.level, IrQualityLevel::Good) << q.warning;
  EXPECT_EQ(q.background, 20);
  EXPECT_EQ(q.peak, 230);
  EXPECT_TRUE(q.warning.empty());
  EXPECT_EQ(q.text, "saturated 0.0 % · background 20 · peak 230 · threshold 92");

  // Hot steel: 3 % of the image at 255.
  for (int i = 0; i < 300; ++i) img[static_cast<std::size_t>(5000 + i)] = 255;
  q = irQuality(img.data(), w, h, &fix);
  EXPECT_EQ(q.level, IrQualityLevel::Degraded);
  EXPECT_NEAR(q.saturated_fraction, 0.03, 1e-9);
  EXPECT_NE(q.warning.find("3.0 % of the image saturated"), std::string::npos) << q.warning;
  for (int i = 0; i < 600; ++i) img[static_cast<std::size_t>(6000 + i)] = 255;
  EXPECT_EQ(irQuality(img.data(), w, h, &fix).level, IrQualityLevel::Poor);

  // A bright background (lamps) drowns the marks.
  std::vector<std::uint8_t> bright(w * h, 160);
  bright[0] = 255;
  q = irQuality(bright.data(), w, h, nullptr);
  EXPECT_EQ(q.level, IrQualityLevel::Poor);
  EXPECT_NE(q.warning.find("background level 160"), std::string::npos) << q.warning;
  EXPECT_NE(q.warning.find("contrast 0 under the detector's 40"), std::string::npos) << q.warning;

  // A clean, dark image with nothing found: degraded, and why.
  std::vector<std::uint8_t> dark(w * h, 10);
  for (int i = 0; i < 20; ++i) dark[static_cast<std::size_t>(i * 11)] = 200;
  core::LocalizationFix nothing;
  q = irQuality(dark.data(), w, h, &nothing);
  EXPECT_EQ(q.level, IrQualityLevel::Degraded);
  EXPECT_EQ(q.warning, "no landmark detected in this frame");
  EXPECT_EQ(irQuality(nullptr, 0, 0, nullptr).level, IrQualityLevel::Poor);
}

TEST(CameraView, ZoomKeepsThePointUnderTheCursorAndPanStaysOnTheImage) {
  ImageViewTransform t;
  t.setSizes(640, 400, 320, 240);  // fit: height-bound, scale 400/240
  EXPECT_NEAR(t.scale(), 400.0 / 240.0, 1e-12);
  EXPECT_NEAR(t.toWidget({0, 0}).u, (640 - 320 * t.scale()) / 2.0, 1e-9);
  EXPECT_NEAR(t.toWidget({160, 120}).u, 320.0, 1e-9);  // centred
  const FramePoint before = t.toImage(400, 100);
  t.zoomAt(4.0, 400, 100);
  EXPECT_NEAR(t.zoom(), 4.0, 1e-12);
  const FramePoint after = t.toImage(400, 100);
  EXPECT_NEAR(after.u, before.u, 1e-9);
  EXPECT_NEAR(after.v, before.v, 1e-9);
  // Panning far right stops with the image's left edge at the widget's.
  t.pan(10000, 0);
  EXPECT_NEAR(t.toWidget({0, 0}).u, 0.0, 1e-9);
  t.pan(-100000, -100000);
  EXPECT_NEAR(t.toWidget({320, 240}).u, 640.0, 1e-9);
  EXPECT_NEAR(t.toWidget({320, 240}).v, 400.0, 1e-9);
  // Never below the fit, never beyond 16 times it.
  t.zoomAt(0.001, 10, 10);
  EXPECT_NEAR(t.zoom(), 1.0, 1e-12);
  t.zoomAt(1000, 10, 10);
  EXPECT_NEAR(t.zoom(), 16.0, 1e-12);
  // A resized widget keeps the zoom; fit() goes back.
  t.setSizes(800, 600, 320, 240);
  EXPECT_NEAR(t.zoom(), 16.0, 1e-9);
  t.fit();
  EXPECT_NEAR(t.zoom(), 1.0, 1e-12);
}

TEST(CameraView, SensorRowsReadInTheirUnitsAndMarkWhatIsNotOk) {
  core::SensorHealth h;
  h.sensors = {{"flame", core::SensorState::Ok, 1.0, 0.01, 0.05, 0},
               {"torch_gap_m", core::SensorState::Invalid, 0.0123, 0.01, 0.05, 2},
               {"inclinometer_roll_rad", core::SensorState::Ok, 0.01745329, 0.01, 0.05, 0},
               {"oxygen_pressure_bar", core::SensorState::Ok, 4.2, 0.01, 0.05, 0},
               {"drive_speed_mps", core::SensorState::Ok, 0.25, 0.01, 0.05, 0},
               {"ceiling_camera", core::SensorState::Stale, 7.25, 1.5, 1.0, 1},
               {"forward_camera", core::SensorState::NoData, 0.0, -1.0, 1.0, 0}};
  const std::vector<SensorRow> rows = sensorRows(h);
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0].value, "on");
  EXPECT_FALSE(rows[0].bad);
  EXPECT_EQ(rows[1].value, "0.012 m");
  EXPECT_TRUE(rows[1].bad);
  EXPECT_EQ(rows[1].state, "invalid");
  EXPECT_EQ(rows[1].faults, 2u);
  EXPECT_EQ(rows[2].value, "1.00 deg");
  EXPECT_EQ(rows[3].value, "4.20 bar");
  EXPECT_EQ(rows[4].value, "0.250 m/s");
  EXPECT_EQ(rows[5].value, "7.2 fps");
  EXPECT_EQ(rows[5].age, "1.50 s");
  EXPECT_TRUE(rows[5].bad);
  EXPECT_EQ(rows[6].value, "-");
  EXPECT_EQ(rows[6].age, "-");
  EXPECT_EQ(rows[6].state, "no data");
}

TEST(CameraView, DepthColoursRunFromWarmNearToColdFarWithBlackForNoDepth) {
  const std::vector<std::uint16_t> depth = {0, 500, 1500, 2500, 9000};
  const auto c = depthColours(depth, 0.001, 0.5, 2.5);  // millimetres
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0], 0u);
  const auto red = [](std::uint32_t x) { return (x >> 16) & 0xff; };
  const auto blue = [](std::uint32_t x) { return x & 0xff; };
  EXPECT_EQ(red(c[1]), 255u);
  EXPECT_EQ(blue(c[1]), 0u);
  EXPECT_EQ(red(c[3]), 0u);
  EXPECT_EQ(blue(c[3]), 255u);
  EXPECT_EQ(c[4], c[3]);  // beyond the far bound: as far
  EXPECT_GT(red(c[2]), 0u);
  EXPECT_GT(blue(c[2]), 0u);
}

}  // namespace
}  // namespace apscr::widgets::model
