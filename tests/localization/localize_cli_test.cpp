// `apscr localize` as a real process on rendered images: its JSON lines and exit codes.
#include "apscr/localization/camera_model.hpp"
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
