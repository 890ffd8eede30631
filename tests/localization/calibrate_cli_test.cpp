// apscr calibrate as a process: OpenCV's sample images in, a report and a camera file out,
// which apscr localize then reads; bad input exits 2 naming what is wrong.
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"
#include "ir_fixtures.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace apscr {
namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

Result run(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string command = std::string(APSCR_CLI_EXE) + " " + args + " 2>" + err.string();
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), pipe) != nullptr) r.out += buf;
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream e(err);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

class CalibrateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("apscr-calibrate-" + std::to_string(getpid()));
    fs::create_directories(dir_ / "images");
    const fs::path samples = APSCR_OPENCV_SAMPLES_DIR;
    for (int i = 1; i <= 14; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "left%02d.jpg", i);
      if (fs::exists(samples / name)) fs::copy_file(samples / name, dir_ / "images" / name);
    }
    ASSERT_EQ(std::distance(fs::directory_iterator(dir_ / "images"), fs::directory_iterator{}), 13)
        << "OpenCV's sample images are missing (scripts/bootstrap.sh installs opencv-doc)";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CalibrateCli, ReportsAndWritesACameraFileThatLocalizeReads) {
  const fs::path camera = dir_ / "camera.yml";
  const Result r = run("calibrate --target chessboard:9x6:0.025 -o " + camera.string() + " " +
                           (dir_ / "images").string(),
                       dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* part : {"12 used, 1 rejected", "left02.jpg", "RMS reprojection error", "fx ",
                           "+-", "Coverage", "Camera file written"}) {
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " missing from:\n" << r.out;
  }
  ASSERT_TRUE(fs::exists(camera));
  const Result localize =
      run("localize --camera " + camera.string() + " --map " + std::string(APSCR_SOURCE_DIR) +
              "/resources/maps/plant_landmarks.yaml --camera-z 1.2 " +
              (dir_ / "images" / "left01.jpg").string(),
          dir_);
  EXPECT_EQ(localize.status, 0) << localize.err;  // the camera file is accepted
  EXPECT_NE(localize.out.find("\"ok\":false"), std::string::npos) << localize.out;
}

TEST_F(CalibrateCli, JsonLinesGiveEveryViewAndTheResult) {
  const Result r =
      run("calibrate --json --target chessboard:9x6:0.025 " + (dir_ / "images").string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> parsed;
  for (std::string line; std::getline(lines, line);) parsed.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(parsed.size(), 14u);  // 13 views and the result
  EXPECT_LT(parsed.back()["rms_px"].get<double>(), 0.5);
  EXPECT_NEAR(parsed.back()["fx"].get<double>(), 535.9, 5.4);
  EXPECT_EQ(parsed.back()["views_used"], 12);
}

TEST_F(CalibrateCli, BadInputExits2NamingIt) {
  const Result bad_target = run("calibrate --target chessboard:9x6 " + dir_.string(), dir_);
  EXPECT_EQ(bad_target.status, 2);
  EXPECT_NE(bad_target.err.find("chessboard:9x6"), std::string::npos) << bad_target.err;

  { std::ofstream(dir_ / "images" / "broken.png") << "not an image"; }
  const Result unreadable =
      run("calibrate --target chessboard:9x6:0.025 " + (dir_ / "images").string(), dir_);
  EXPECT_EQ(unreadable.status, 2);
  EXPECT_NE(unreadable.err.find("broken.png: cannot be read"), std::string::npos) << unreadable.err;

  fs::create_directories(dir_ / "blank");
  for (int i = 0; i < 3; ++i) {
    cv::imwrite((dir_ / "blank" / ("b" + std::to_string(i) + ".png")).string(),
                cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  }
  const Result none =
      run("calibrate --target chessboard:9x6:0.025 " + (dir_ / "blank").string(), dir_);
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no chessboard:9x6:0.025 target found in any of the 3"),
            std::string::npos)
      << none.err;
  const Result missing = run("calibrate --target chessboard:9x6:0.025 /no/such/folder", dir_);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("/no/such/folder"), std::string::npos);
}

TEST_F(CalibrateCli, AlignInclinometerMeasuresTheCameraTiltAndStoresItInTheCameraFile) {
  const localization::LandmarkMap map({test::irLandmark(7, 10.0, 3.0, 6.0, 0.3)});
  const localization::CameraModel camera = test::testCamera(0.5);
  const sim::IrCameraRenderer renderer(camera, map);
  const double deg = M_PI / 180.0;
  const localization::Attitude mount{-0.5 * deg, 0.3 * deg};
  std::string frames;
  for (int k = 0; k < 8; ++k) {
    sim::IrRenderOptions options = sim::standardIrRenderOptions();
    options.seed = static_cast<std::uint64_t>(k + 1);
    const fs::path f = dir_ / ("turn" + std::to_string(k) + ".png");
    cv::imwrite(f.string(),
                renderer.render({10.0, 3.0, (-180.0 + 45.0 * k) * deg}, mount, 1.2, options));
    frames += " " + f.string();
  }
  localization::writeCameraFile(dir_ / "camera.yml", camera);
  {
    std::ofstream m(dir_ / "map.yaml");
    m << "landmarks:\n  - id: 7\n    family: ir3x3\n    x: 10.0\n    y: 3.0\n    z: 6.0\n"
         "    yaw_deg: 17.188733853924695\n    pitch: 0.10\n";
  }
  const Result r = run("align-inclinometer --camera " + (dir_ / "camera.yml").string() + " --map " +
                           (dir_ / "map.yaml").string() + " --camera-z 1.2 -o " +
                           (dir_ / "aligned.yml").string() + frames,
                       dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto line = nlohmann::json::parse(r.out);
  EXPECT_NEAR(line["roll_deg"].get<double>(), -0.5, 0.03);
  EXPECT_NEAR(line["pitch_deg"].get<double>(), 0.3, 0.03);
  const localization::CameraModel aligned = localization::readCameraFile(dir_ / "aligned.yml");
  EXPECT_NEAR(aligned.inclinometer_offset_roll_rad, mount.roll_rad, 0.03 * deg);
  EXPECT_DOUBLE_EQ(aligned.fx, camera.fx);  // everything else kept
  const Result narrow = run("align-inclinometer --camera " + (dir_ / "camera.yml").string() +
                                " --map " + (dir_ / "map.yaml").string() + " --camera-z 1.2 " +
                                (dir_ / "turn0.png").string() + " " + (dir_ / "turn1.png").string(),
                            dir_);
  EXPECT_EQ(narrow.status, 2);
  EXPECT_NE(narrow.err.find("fewer than 4 frames"), std::string::npos) << narrow.err;
}

}  // namespace
}  // namespace apscr
