#pragma once

#include <cstddef>
#include <cstdint>

namespace apscr::localization {

/// A read-only view of an 8-bit single-channel image in row-major order (a cv::Mat's data,
/// a camera driver's buffer). The owner keeps the pixels alive while the view is used.
struct GrayImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;  ///< bytes from one row to the next

  [[nodiscard]] const std::uint8_t* row(int y) const { return data + y * stride; }
};

}  // namespace apscr::localization
