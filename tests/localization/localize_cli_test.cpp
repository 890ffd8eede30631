// `apscr localize` as a real process on rendered images: its JSON lines and exit codes.
#include "apscr/core/resources.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/landmark_ids.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"
#include "ir_fixtures.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace apscr {
namespace {

namespace fs = std::filesystem;

struct ProcessRun {
  int status = -1;
  std::vector<nlohmann::json> lines;
  std::vector<std::string> other_lines;  // not JSON (help text)
  std::string stderr_text;
};

ProcessRun runApscr(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string command =
      std::string(APSCR_CLI_EXE) + " " +
      (args.rfind("--", 0) == 0 && args.rfind("--no-such", 0) != 0 ? "localize " + args : args) +
      " 2>" + err.string();
  ProcessRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), pipe) != nullptr) out += buf;
  const int raw = pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    auto parsed = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (parsed.is_discarded()) {
      run.other_lines.push_back(line);
    } else {
      run.lines.push_back(std::move(parsed));
    }
  }
  std::ifstream e(err);
  run.stderr_text.assign(std::istreambuf_iterator<char>(e), {});
  return run;
}

class LocalizeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("apscr_localize_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    const localization::CameraModel camera = test::testCamera(0.5);
    localization::writeCameraFile(dir_ / "camera.yml", camera);
    const localization::LandmarkMap map(
        {test::irLandmark(17, 12.0, 3.5, 5.2, core::degToRad(90.0))});
    localization::writeLandmarkMap(dir_ / "map.yaml", map);
    sim::IrCameraRenderer renderer(camera, map);
    cv::imwrite((dir_ / "landmark.png").string(),
                renderer.render(truth_, {}, 1.2, sim::standardIrRenderOptions()));
    cv::imwrite((dir_ / "empty.png").string(),
                renderer.render({30.0, 3.5, 0.0}, {}, 1.2, sim::standardIrRenderOptions()));
    std::ofstream(dir_ / "broken.png") << "not an image";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string files() const {
    return "--camera " + (dir_ / "camera.yml").string() + " --map " + (dir_ / "map.yaml").string() +
           " --camera-z 1.2 ";
  }

  fs::path dir_;
  core::Pose2 truth_{12.07, 3.44, core::degToRad(100.0)};
};

TEST_F(LocalizeCli, PrintsOneJsonLinePerImageInOrder) {
  const ProcessRun run = runApscr(
      files() + (dir_ / "landmark.png").string() + " " + (dir_ / "empty.png").string(), dir_);
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 2u);
  const auto& hit = run.lines[0];
  EXPECT_EQ(hit["image"], (dir_ / "landmark.png").string());
  ASSERT_TRUE(hit["ok"].get<bool>()) << hit.dump();
  EXPECT_NEAR(hit["x"].get<double>(), truth_.x_m, 0.01);
  EXPECT_NEAR(hit["y"].get<double>(), truth_.y_m, 0.01);
  EXPECT_NEAR(hit["yaw_deg"].get<double>(), 100.0, 0.2);
  EXPECT_FALSE(hit.contains("error"));
  ASSERT_EQ(hit["landmarks"].size(), 1u);
  EXPECT_EQ(hit["landmarks"][0]["id"], 17);
  EXPECT_EQ(hit["landmarks"][0]["family"], "ir3x3");
  ASSERT_EQ(hit["landmarks"][0]["marks_px"].size(), 3u);
  EXPECT_EQ(hit["landmarks"][0]["marks_px"][0].size(), 2u);

  const auto& miss = run.lines[1];
  EXPECT_FALSE(miss["ok"].get<bool>());
  EXPECT_EQ(miss["error"], "no landmark in view");
  EXPECT_FALSE(miss.contains("x"));
  EXPECT_FALSE(miss.contains("yaw_deg"));
}

// A short glint across the middle of the landmark's plate: its ID is not certain, so the landmark
// goes into `rejected` with the reason and its ID only as a guess, never into `landmarks` or the
// pose.
TEST_F(LocalizeCli, ALandmarkWhoseIdIsUncertainIsRejectedWithItsReasonNeverUsed) {
  const localization::CameraModel camera = test::testCamera(0.5);
  const localization::LandmarkMap map({test::irLandmark(17, 12.0, 3.5, 5.2, core::degToRad(90.0))});
  sim::IrCameraRenderer renderer(camera, map);
  cv::Mat frame = renderer.render(truth_, {}, 1.2, sim::standardIrRenderOptions());
  const auto centre = renderer.projectWorld(map.landmarks()[0].centre_w, truth_, {}, 1.2);
  ASSERT_TRUE(centre.has_value());
  cv::line(frame, cv::Point(static_cast<int>(centre->x()) - 10, static_cast<int>(centre->y()) - 6),
           cv::Point(static_cast<int>(centre->x()) + 10, static_cast<int>(centre->y()) + 6),
           cv::Scalar(220), 2, cv::LINE_AA);
  cv::imwrite((dir_ / "streak.png").string(), frame);
  const ProcessRun run = runApscr(
      files() + (dir_ / "streak.png").string() + " " + (dir_ / "landmark.png").string(), dir_);
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 2u);
  const auto& streak = run.lines[0];
  EXPECT_FALSE(streak["ok"].get<bool>()) << streak.dump();
  EXPECT_TRUE(streak["landmarks"].empty()) << streak.dump();
  ASSERT_EQ(streak["rejected"].size(), 1u) << streak.dump();
  EXPECT_EQ(streak["rejected"][0]["family"], "ir3x3");
  EXPECT_FALSE(streak["rejected"][0]["reason"].get<std::string>().empty());
  EXPECT_EQ(streak["rejected"][0]["marks_px"].size(), 3u);
  EXPECT_FALSE(streak["rejected"][0].contains("id"));
  EXPECT_NE(streak["error"].get<std::string>().find("not certain"), std::string::npos)
      << streak.dump();
  // The clean frame: nothing rejected.
  EXPECT_TRUE(run.lines[1]["ok"].get<bool>());
  EXPECT_TRUE(run.lines[1]["rejected"].empty()) << run.lines[1].dump();
}

TEST_F(LocalizeCli, TiltBeyondTheLimitIsReportedPerImage) {
  const ProcessRun run =
      runApscr(files() + "--roll-deg 6 " + (dir_ / "landmark.png").string(), dir_);
  EXPECT_EQ(run.status, 0);
  ASSERT_EQ(run.lines.size(), 1u);
  EXPECT_FALSE(run.lines[0]["ok"].get<bool>());
  EXPECT_NE(run.lines[0]["error"].get<std::string>().find("tilt"), std::string::npos);
}

TEST_F(LocalizeCli, UnreadableImageExits2AndTheOthersAreStillRead) {
  const ProcessRun run = runApscr(
      files() + (dir_ / "broken.png").string() + " " + (dir_ / "landmark.png").string(), dir_);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.stderr_text.find("broken.png"), std::string::npos) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 1u);
  EXPECT_TRUE(run.lines[0]["ok"].get<bool>());
}

TEST_F(LocalizeCli, RefusedMapOrCameraExits2WithTheReason) {
  std::ofstream(dir_ / "bad_map.yaml")
      << "landmarks:\n  - {id: 1, family: ir3x3, x: 1, y: 2, z: 5, yaw_deg: 0}\n";
  ProcessRun run = runApscr("--camera " + (dir_ / "camera.yml").string() + " --map " +
                                (dir_ / "bad_map.yaml").string() + " --camera-z 1.2 " +
                                (dir_ / "landmark.png").string(),
                            dir_);
  EXPECT_EQ(run.status, 2);
  EXPECT_TRUE(run.lines.empty());
  EXPECT_TRUE(run.other_lines.empty());
  EXPECT_NE(run.stderr_text.find("missing field 'pitch'"), std::string::npos) << run.stderr_text;

  std::ofstream(dir_ / "bad_camera.yml") << "%YAML:1.0\n---\nimage_width: 640\n";
  run = runApscr("--camera " + (dir_ / "bad_camera.yml").string() + " --map " +
                     (dir_ / "map.yaml").string() + " --camera-z 1.2 " +
                     (dir_ / "landmark.png").string(),
                 dir_);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.stderr_text.find("image_height"), std::string::npos) << run.stderr_text;
}

TEST_F(LocalizeCli, MixedFamilyMapReadsCircleMarkers) {
  const localization::CameraModel camera = test::testCamera(0.5);
  localization::MapLandmark circle;
  circle.id = 3003;
  circle.family = localization::LandmarkFamily::Circle4x4;
  circle.centre_w = {12.0, 3.5, 5.2};
  circle.yaw_rad = 0.3;
  circle.size_m = 0.3;
  // The same map holds the IR landmark 17 and the circle marker 3003.
  const localization::LandmarkMap map(
      {test::irLandmark(17, 12.0, 3.5, 5.2, core::degToRad(90.0)), circle});
  localization::writeLandmarkMap(dir_ / "mixed.yaml", map);
  sim::IrCameraRenderer renderer(camera, map);
  cv::imwrite((dir_ / "ceiling.png").string(),
              renderer.render(truth_, {}, 1.2, sim::standardCeilingRenderOptions()));
  cv::imwrite((dir_ / "ir.png").string(),
              renderer.render(truth_, {}, 1.2, sim::standardIrRenderOptions()));
  const ProcessRun run = runApscr(
      "--camera " + (dir_ / "camera.yml").string() + " --map " + (dir_ / "mixed.yaml").string() +
          " --camera-z 1.2 " + (dir_ / "ceiling.png").string() + " " + (dir_ / "ir.png").string(),
      dir_);
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_TRUE(run.lines[k]["ok"].get<bool>()) << run.lines[k].dump();
    EXPECT_NEAR(run.lines[k]["x"].get<double>(), truth_.x_m, 0.01);
    ASSERT_EQ(run.lines[k]["landmarks"].size(), 1u);
  }
  EXPECT_EQ(run.lines[0]["landmarks"][0]["family"], "circle4x4");
  EXPECT_EQ(run.lines[0]["landmarks"][0]["id"], 3003);
  EXPECT_EQ(run.lines[0]["landmarks"][0]["marks_px"].size(), 3u);
  EXPECT_EQ(run.lines[1]["landmarks"][0]["family"], "ir3x3");
}

// A lit ID disc dimmed to the edge of lit (a dirty lamp, a glint's shadow) is read, but
// weakly: where the map holds the ID that bit's flip gives, the reading could be either
// landmark, and it is refused and reported; where it does not, it is used.
TEST_F(LocalizeCli, AWeaklyReadBitOneFlipFromAnotherMappedIdIsRejectedNotUsed) {
  const localization::CameraModel camera = test::testCamera(0.5);
  const localization::MapLandmark lm = test::irLandmark(17, 12.0, 3.5, 5.2, core::degToRad(90.0));
  sim::IrCameraRenderer renderer(camera, localization::LandmarkMap({lm}));
  cv::Mat frame = renderer.render(truth_, {}, 1.2, sim::standardIrRenderOptions());
  // ID 17 = bits 0 and 4; bit 4 is lattice point (2, 2). Its disc at 38 % of its brightness
  // over the plate: lit from 30 % of the position marks' brightness, weak below 1.2 times that
  // (36 %), and an ID disc is a little dimmer than a position mark.
  const auto disc = renderer.projectWorld(lm.ir3x3Point(2, 2), truth_, {}, 1.2);
  const auto next = renderer.projectWorld(lm.ir3x3Point(3, 2), truth_, {}, 1.2);
  ASSERT_TRUE(disc && next);
  const double reach = 0.4 * (*next - *disc).norm();
  const double plate =
      frame.at<std::uint8_t>(cv::Point(static_cast<int>(0.5 * (disc->x() + next->x())),
                                       static_cast<int>(0.5 * (disc->y() + next->y()))));
  for (int y = static_cast<int>(disc->y() - reach); y <= static_cast<int>(disc->y() + reach); ++y) {
    for (int x = static_cast<int>(disc->x() - reach); x <= static_cast<int>(disc->x() + reach);
         ++x) {
      auto& p = frame.at<std::uint8_t>(y, x);
      if (std::hypot(x - disc->x(), y - disc->y()) <= reach && p > plate) {
        p = static_cast<std::uint8_t>(plate + 0.38 * (p - plate));
      }
    }
  }
  cv::imwrite((dir_ / "dim.png").string(), frame);
  localization::MapLandmark flipped = test::irLandmark(17 ^ (1 << 4), 40.0, 3.5, 5.2, 0.0);
  localization::writeLandmarkMap(dir_ / "close.yaml", localization::LandmarkMap({lm, flipped}));
  const std::string close = "--camera " + (dir_ / "camera.yml").string() + " --map " +
                            (dir_ / "close.yaml").string() + " --camera-z 1.2 ";
  const ProcessRun run =
      runApscr(close + (dir_ / "dim.png").string() + " " + (dir_ / "landmark.png").string(), dir_);
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 2u);
  const auto& dim = run.lines[0];
  EXPECT_FALSE(dim["ok"].get<bool>()) << dim.dump();
  EXPECT_TRUE(dim["landmarks"].empty()) << dim.dump();
  ASSERT_EQ(dim["rejected"].size(), 1u) << dim.dump();
  EXPECT_EQ(dim["rejected"][0]["id_guess"], 17);
  const std::string reason = dim["rejected"][0]["reason"].get<std::string>();
  EXPECT_NE(reason.find("one flip (bit 4) from mapped ID 1"), std::string::npos) << reason;
  EXPECT_NE(dim["error"].get<std::string>().find("whose ID is certain"), std::string::npos)
      << dim.dump();
  // The same landmark with its disc at full brightness: used beside the close ID.
  EXPECT_TRUE(run.lines[1]["ok"].get<bool>()) << run.lines[1].dump();
  // The dimmed frame with a map that lacks the close ID: read and used.
  const ProcessRun alone = runApscr(files() + (dir_ / "dim.png").string(), dir_);
  ASSERT_EQ(alone.lines.size(), 1u);
  EXPECT_TRUE(alone.lines[0]["ok"].get<bool>()) << alone.lines[0].dump();
  EXPECT_NEAR(alone.lines[0]["x"].get<double>(), truth_.x_m, 0.01);
}

TEST_F(LocalizeCli, MapSuggestIdsGivesIdsThreeBitsApartAsOneJsonLine) {
  const ProcessRun run = runApscr("map suggest-ids 24 --family ir3x3", dir_);
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 1u);
  const auto ids = run.lines[0]["ids"].get<std::vector<int>>();
  ASSERT_EQ(ids.size(), 24u);
  EXPECT_GE(run.lines[0]["min_distance"].get<int>(), 3);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    for (std::size_t j = i + 1; j < ids.size(); ++j)
      EXPECT_GE(localization::hammingDistance(ids[i], ids[j]), 3) << ids[i] << " " << ids[j];
  }
  // Beside a map's IDs: 17 is kept, the new ones keep away from it.
  const ProcessRun beside =
      runApscr("map suggest-ids 5 --family ir3x3 --map " + (dir_ / "map.yaml").string(), dir_);
  ASSERT_EQ(beside.lines.size(), 1u) << beside.stderr_text;
  EXPECT_EQ(beside.lines[0]["kept"], nlohmann::json::array({17}));
  for (const int id : beside.lines[0]["ids"].get<std::vector<int>>())
    EXPECT_GE(localization::hammingDistance(id, 17), 3);
  EXPECT_EQ(runApscr("map suggest-ids 5 --family ir4x4", dir_).status, 2);
  EXPECT_EQ(runApscr("map suggest-ids 600 --family ir3x3", dir_).status, 2);
}

TEST_F(LocalizeCli, MapCheckWarnsAboutIdsLessThanThreeBitsApart) {
  localization::writeLandmarkMap(
      dir_ / "close.yaml", localization::LandmarkMap({test::irLandmark(17, 1.0, 0.0, 5.0, 0.0),
                                                      test::irLandmark(19, 2.0, 0.0, 5.0, 0.0),
                                                      test::irLandmark(300, 3.0, 0.0, 5.0, 0.0)}));
  const ProcessRun bad = runApscr("map check " + (dir_ / "close.yaml").string(), dir_);
  EXPECT_EQ(bad.status, 1) << bad.stderr_text;
  ASSERT_EQ(bad.lines.size(), 2u);
  EXPECT_EQ(bad.lines[0]["warning"], "close_ids");
  EXPECT_EQ(bad.lines[0]["ids"], nlohmann::json::array({17, 19}));
  EXPECT_EQ(bad.lines[0]["distance"], 1);
  EXPECT_FALSE(bad.lines[1]["ok"].get<bool>());
  EXPECT_EQ(bad.lines[1]["warnings"], 1);
  const ProcessRun good = runApscr("map check " + (dir_ / "map.yaml").string(), dir_);
  EXPECT_EQ(good.status, 0);
  ASSERT_EQ(good.lines.size(), 1u);
  EXPECT_TRUE(good.lines[0]["ok"].get<bool>());
  // The plant's own maps keep every pair of IDs 3 bits apart.
  for (const char* shipped : {"maps/plant_landmarks.yaml", "maps/plant_circle_markers.yaml"}) {
    const ProcessRun plant = runApscr("map check " + core::findResource(shipped).string(), dir_);
    EXPECT_EQ(plant.status, 0) << shipped << ": "
                               << (plant.lines.empty() ? "" : plant.lines[0].dump());
  }
  const ProcessRun broken = runApscr("map check " + (dir_ / "broken.png").string(), dir_);
  EXPECT_EQ(broken.status, 2);
  EXPECT_NE(broken.stderr_text.find("broken.png"), std::string::npos) << broken.stderr_text;
}

TEST_F(LocalizeCli, BadArgumentsExit2) {
  EXPECT_EQ(runApscr("localize --camera x.yml", dir_).status, 2);
  EXPECT_EQ(runApscr(files() + "--camera-z high " + (dir_ / "landmark.png").string(), dir_).status,
            2);
  EXPECT_EQ(runApscr("--no-such-flag", dir_).status, 2);
  const ProcessRun help = runApscr("localize --help", dir_);
  EXPECT_EQ(help.status, 0);
  EXPECT_TRUE(help.lines.empty());
  ASSERT_FALSE(help.other_lines.empty());
  EXPECT_NE(help.other_lines[0].find("JSON line per image"), std::string::npos);
}

}  // namespace
}  // namespace apscr
