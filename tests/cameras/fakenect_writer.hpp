#pragma once
// A recording in fakenect's format (libfreenect's playback: INDEX.txt listing
// d-TIME-TIMESTAMP-*.pgm raw 11-bit disparity and r-TIME-TIMESTAMP-*.ppm colour frames), for
// the tests that play it as a Kinect.
#include "apscr/cameras/freenect_camera.hpp"

#include <opencv2/core.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace apscr::cameras {

// Frame pairs into a fakenect directory: depth (metres per pixel, 0: none) as raw disparity,
// colour as RGB, in the order added.
class FakenectWriter {
 public:
  explicit FakenectWriter(const std::filesystem::path& dir)
      : dir_(dir), index_(dir / "INDEX.txt") {}
  /// The frame pair's two files, for again().
  struct Pair {
    std::string depth;
    std::string rgb;
  };
  Pair add(double time_s, const std::vector<double>& depth_m, const cv::Mat& rgb) {
    const std::string stamp = std::to_string(time_s) + "-" + std::to_string(count_++);
    const std::string d = "d-" + stamp + "-depth.pgm";
    std::ofstream dout(dir_ / d, std::ios::binary);
    dout << "P5 640 480 65535\n";
    for (const double z : depth_m) {
      const auto raw = static_cast<std::uint16_t>(kinectMetresToDisparity(z));
      dout.write(reinterpret_cast<const char*>(&raw), sizeof raw);  // the device's own order
    }
    const std::string r = "r-" + stamp + "-rgb.ppm";
    std::ofstream rout(dir_ / r, std::ios::binary);
    rout << "P6 640 480 255\n";
    rout.write(reinterpret_cast<const char*>(rgb.data), 640 * 480 * 3);
    index_ << d << "\n" << r << "\n";
    return {d, r};
  }
  /// A pair written before, played again at `time_s` (hard links under the new time's names:
  /// fakenect takes each frame's time from its file's name).
  void again(double time_s, const Pair& pair) {
    const std::string stamp = std::to_string(time_s) + "-" + std::to_string(count_++);
    const Pair now{"d-" + stamp + "-depth.pgm", "r-" + stamp + "-rgb.ppm"};
    std::filesystem::create_hard_link(dir_ / pair.depth, dir_ / now.depth);
    std::filesystem::create_hard_link(dir_ / pair.rgb, dir_ / now.rgb);
    index_ << now.depth << "\n" << now.rgb << "\n";
  }
  void close() { index_.close(); }

 private:
  std::filesystem::path dir_;
  std::ofstream index_;
  int count_ = 0;
};

}  // namespace apscr::cameras
