#pragma once
// The robot's camera file (its static configuration's text) read for a recording's Foxglove
// calibration channel: the link knows no camera file format, localization's parser does.

#include "apscr/link/session_recorder.hpp"
#include "apscr/localization/camera_model.hpp"

#include <exception>
#include <optional>
#include <string>

namespace apscr::app {

/// A reader that never throws: a file that does not read, or a camera that is not valid, gives
/// nullopt (the recording then has no calibration messages).
inline link::CameraFileReader cameraFileReader() {
  return [](const std::string& text) -> std::optional<link::CameraIntrinsics> {
    if (text.empty()) return std::nullopt;
    try {
      const localization::CameraModel m =
          localization::parseCameraYaml(text, "the robot's camera file");
      if (!m.validate().empty()) return std::nullopt;
      return link::CameraIntrinsics{static_cast<std::uint32_t>(m.width_px),
                                    static_cast<std::uint32_t>(m.height_px),
                                    m.fx,
                                    m.fy,
                                    m.cx,
                                    m.cy,
                                    {m.distortion.begin(), m.distortion.end()}};
    } catch (const std::exception&) {
      return std::nullopt;
    }
  };
}

}  // namespace apscr::app
