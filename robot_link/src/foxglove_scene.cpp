// The plant and the robot as Foxglove's scene (see foxglove_channels.hpp). Its own translation
// unit: LineType's enumerators have the names of PointsAnnotationType's.
#include "foxglove_scene.h"
#include "cdr.hpp"
#include "foxglove_channels.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace apscr::link::detail {

namespace {

char* text(const std::string& s) { return const_cast<char*>(s.c_str()); }  // read only

constexpr foxglove_Quaternion kLevel{0.0, 0.0, 0.0, 1.0};

// A box standing on the floor (z from `z0_m` up by `height_m`) over a rectangle.
foxglove_CubePrimitive box(const core::FloorRect& r, double z0_m, double height_m,
                           foxglove_Color color) {
  foxglove_CubePrimitive c{};
  c.pose.position = {(r.min_x_m + r.max_x_m) / 2.0, (r.min_y_m + r.max_y_m) / 2.0,
                     z0_m + height_m / 2.0};
  c.pose.orientation = kLevel;
  c.size = {r.width_m(), r.depth_m(), height_m};
  c.color = color;
  return c;
}

// A sequence over items the caller keeps alive until the encoding.
template <typename T, typename Seq>
void view(Seq& sequence, T* items, std::uint32_t count) {
  sequence = {count, count, items, false};
}

// A straight line through two points (which the caller keeps alive).
foxglove_LinePrimitive segment(std::array<foxglove_Point3, 2>& ends, double thickness_m,
                               foxglove_Color color) {
  foxglove_LinePrimitive line{};
  line.type = foxglove_LINE_STRIP;
  line.pose.orientation = kLevel;
  line.thickness = thickness_m;
  view(line.points, ends.data(), 2);
  line.color = color;
  return line;
}

// The ceiling's landmarks: each plate a thin square at its height and heading (ir3x3 dark red,
// circle4x4 white), its ID below it, turned to the viewer. The caller keeps `plates` and
// `labels` alive until the encoding.
struct LandmarkPrimitives {
  std::vector<foxglove_CubePrimitive> plates;
  std::vector<foxglove_TextPrimitive> ids;
  std::vector<std::string> labels;
};
void landmarkPrimitives(const std::vector<LandmarkPlate>& landmarks, LandmarkPrimitives& out) {
  out.plates.reserve(landmarks.size());
  out.ids.reserve(landmarks.size());
  out.labels.reserve(landmarks.size());
  for (const LandmarkPlate& l : landmarks) {
    foxglove_CubePrimitive plate{};
    plate.pose.position = {l.x_m, l.y_m, l.z_m};
    plate.pose.orientation = {0.0, 0.0, std::sin(l.yaw_rad / 2.0), std::cos(l.yaw_rad / 2.0)};
    plate.size = {l.side_m, l.side_m, 0.01};
    plate.color = l.family == "ir3x3" ? foxglove_Color{0.55, 0.05, 0.05, 1.0}
                                      : foxglove_Color{0.95, 0.95, 0.95, 1.0};
    out.plates.push_back(plate);
    out.labels.push_back("ID " + std::to_string(l.id));
  }
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    foxglove_TextPrimitive id{};
    id.pose.position = {landmarks[i].x_m, landmarks[i].y_m, landmarks[i].z_m - 0.15};
    id.pose.orientation = kLevel;
    id.billboard = true;
    id.font_size = 12.0;
    id.scale_invariant = true;
    id.color = {1.0, 1.0, 1.0, 1.0};
    id.text = text(out.labels[i]);
    out.ids.push_back(id);
  }
}

}  // namespace

std::vector<std::uint8_t> foxgloveScene(const core::PlantLayout& plant,
                                        const std::vector<LandmarkPlate>& landmarks,
                                        std::uint64_t utc_ns) {
  const FoxgloveTime t = foxgloveTime(utc_ns);
  const foxglove_Time at{t.sec, t.nsec};
  const std::string plant_frame = "plant";
  const std::string robot_frame = "robot";
  const std::string plant_id = "plant";
  const std::string robot_id = "robot";

  // The bay: the conveyor, the strip on it (its nominal 100 mm), the guide fence; the robot's
  // lane as a line.
  const core::FloorRect fence{plant.conveyor.min_x_m, plant.fence_y_m - 0.05,
                              plant.conveyor.max_x_m, plant.fence_y_m};
  std::array<foxglove_CubePrimitive, 3> bay{box(plant.conveyor, 0.0, 0.05, {0.35, 0.35, 0.38, 1.0}),
                                            box(plant.strip, 0.05, 0.10, {0.85, 0.33, 0.10, 1.0}),
                                            box(fence, 0.0, 0.30, {0.95, 0.80, 0.10, 1.0})};
  std::array<foxglove_Point3, 2> lane_points{
      foxglove_Point3{plant.conveyor.min_x_m, plant.robot_lane_y_m, 0.01},
      foxglove_Point3{plant.conveyor.max_x_m, plant.robot_lane_y_m, 0.01}};
  foxglove_LinePrimitive lane = segment(lane_points, 0.02, {0.6, 0.8, 1.0, 1.0});

  // The robot, locked to its frame: its body and its boom from the pivot across the strip.
  const core::FloorRect body_rect{-plant.robot_length_m / 2.0, -plant.robot_width_m / 2.0,
                                  plant.robot_length_m / 2.0, plant.robot_width_m / 2.0};
  std::array<foxglove_CubePrimitive, 1> body{box(body_rect, 0.0, 0.5, {0.2, 0.45, 0.85, 1.0})};
  std::array<foxglove_Point3, 2> boom_points{
      foxglove_Point3{0.0, plant.boom_base_m, 0.6},
      foxglove_Point3{0.0, plant.boom_base_m + plant.boom_reach_m, 0.6}};
  foxglove_LinePrimitive boom = segment(boom_points, 0.08, {0.9, 0.9, 0.9, 1.0});

  LandmarkPrimitives marks;
  landmarkPrimitives(landmarks, marks);
  const std::string landmarks_id = "landmarks";

  std::array<foxglove_SceneEntity, 3> entities{};
  foxglove_SceneEntity& bay_entity = entities[0];
  bay_entity.timestamp = at;
  bay_entity.frame_id = text(plant_frame);
  bay_entity.id = text(plant_id);
  view(bay_entity.cubes, bay.data(), static_cast<std::uint32_t>(bay.size()));
  view(bay_entity.lines, &lane, 1);
  foxglove_SceneEntity& robot_entity = entities[1];
  robot_entity.timestamp = at;
  robot_entity.frame_id = text(robot_frame);
  robot_entity.id = text(robot_id);
  robot_entity.frame_locked = true;
  view(robot_entity.cubes, body.data(), 1);
  view(robot_entity.lines, &boom, 1);
  foxglove_SceneEntity& landmark_entity = entities[2];
  landmark_entity.timestamp = at;
  landmark_entity.frame_id = text(plant_frame);
  landmark_entity.id = text(landmarks_id);
  view(landmark_entity.cubes, marks.plates.data(), static_cast<std::uint32_t>(marks.plates.size()));
  view(landmark_entity.texts, marks.ids.data(), static_cast<std::uint32_t>(marks.ids.size()));
  // (All live forever: their lifetime stays zero. No map read: the landmarks entity is empty,
  // so that a configuration without a map clears the one shown before.)
  foxglove_SceneUpdate update{};
  view(update.entities, entities.data(), static_cast<std::uint32_t>(entities.size()));
  return encodeCdr(foxglove_SceneUpdate_desc, &update);
}

std::vector<std::uint8_t> foxgloveCutPlan(const core::PlantLayout& plant,
                                          const std::vector<double>& cut_x_m,
                                          std::uint64_t utc_ns) {
  const FoxgloveTime t = foxgloveTime(utc_ns);
  const std::string plant_frame = "plant";
  const std::string id = "cut_plan";
  // A red line across the strip at each planned cut, a little above it, and its number beside
  // the strip's far edge.
  const foxglove_Color red{0.95, 0.15, 0.15, 1.0};
  const double z = 0.05 + 0.10 + 0.02;
  std::vector<std::array<foxglove_Point3, 2>> ends(cut_x_m.size());
  std::vector<foxglove_LinePrimitive> lines;
  std::vector<foxglove_TextPrimitive> texts;
  std::vector<std::string> labels;
  lines.reserve(cut_x_m.size());
  texts.reserve(cut_x_m.size());
  labels.reserve(cut_x_m.size());
  for (std::size_t i = 0; i < cut_x_m.size(); ++i) {
    ends[i] = {foxglove_Point3{cut_x_m[i], plant.strip.min_y_m - 0.1, z},
               foxglove_Point3{cut_x_m[i], plant.strip.max_y_m + 0.1, z}};
    lines.push_back(segment(ends[i], 0.03, red));
    labels.push_back("cut " + std::to_string(i + 1));
  }
  for (std::size_t i = 0; i < cut_x_m.size(); ++i) {
    foxglove_TextPrimitive label{};
    label.pose.position = {cut_x_m[i], plant.strip.max_y_m + 0.35, z};
    label.pose.orientation = kLevel;
    label.billboard = true;
    label.font_size = 14.0;
    label.scale_invariant = true;
    label.color = red;
    label.text = text(labels[i]);
    texts.push_back(label);
  }
  foxglove_SceneEntity plan{};
  plan.timestamp = {t.sec, t.nsec};
  plan.frame_id = text(plant_frame);
  plan.id = text(id);  // each plan replaces the one before (an empty one clears it)
  view(plan.lines, lines.data(), static_cast<std::uint32_t>(lines.size()));
  view(plan.texts, texts.data(), static_cast<std::uint32_t>(texts.size()));
  foxglove_SceneUpdate update{};
  view(update.entities, &plan, 1);
  return encodeCdr(foxglove_SceneUpdate_desc, &update);
}

}  // namespace apscr::link::detail
