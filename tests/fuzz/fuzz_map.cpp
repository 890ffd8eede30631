// libFuzzer: the landmark map reader on arbitrary text. It may refuse (MapFileError), never
// crash, leak or hit undefined behaviour.
#include "apscr/localization/landmark_map.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto map = apscr::localization::parseLandmarkMap(text, "fuzz");
    for (const auto& l : map.landmarks()) {
      if (!std::isfinite(l.centre_w.x()) || l.size_m <= 0.0)
        __builtin_trap();  // refused, must not pass
    }
  } catch (const apscr::localization::MapFileError&) {
  }
  return 0;
}
