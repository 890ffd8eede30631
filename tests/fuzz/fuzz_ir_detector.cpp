// libFuzzer: the ir3x3 detector and solver on arbitrary frames. The first two bytes choose
// the frame's size; the rest are its pixels (repeated to fill it).
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/pose_solver.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  const int width = 1 + data[0] % 160;
  const int height = 1 + data[1] % 120;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) *
                                   static_cast<std::size_t>(height));
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = data[2 + i % (size - 2)];
  apscr::localization::CameraModel camera;
  camera.width_px = width;
  camera.height_px = height;
  camera.fx = camera.fy = 100.0;
  camera.cx = width / 2.0;
  camera.cy = height / 2.0;
  camera.distortion = {-0.1, 0.01, 0.0, 0.0, 0.0};
  apscr::localization::IrDetectorOptions options;
  options.min_leg_px = 4.0;
  apscr::localization::IrLandmarkDetector detector(camera, options);
  apscr::localization::IrDetectorResult result;
  detector.detect({pixels.data(), width, height, width}, result);
  for (const auto& d : result.landmarks) {
    if (d.id < 0 || d.id > 511) __builtin_trap();
  }
  apscr::localization::LandmarkMap map;
  apscr::localization::PoseSolverOptions so;
  so.camera_z_m = 1.0;
  (void)apscr::localization::localizeIr(result, map, camera, {}, so);
  return 0;
}
