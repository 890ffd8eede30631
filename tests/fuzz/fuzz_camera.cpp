// libFuzzer: the camera file reader on arbitrary text.
#include "apscr/localization/camera_model.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto camera = apscr::localization::parseCameraYaml(text, "fuzz");
    if (!camera.validate().empty()) __builtin_trap();  // an invalid camera must be refused
  } catch (const apscr::localization::CameraFileError&) {
  }
  return 0;
}
