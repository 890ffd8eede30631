#pragma once

#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/gray_image.hpp"

#include <Eigen/Core>

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace apscr::localization {

/// Which of the 16 cells of a circle4x4 marker hold a disc, cell (i, j) at index 4 * j + i:
/// (0,0), (3,0), (0,3) always, (3,3) never, the other 12 from the ID's bits (contract).
[[nodiscard]] std::array<bool, 16> circle4x4Cells(int id);
/// The ID of a cell pattern, or -1 when the orientation corners are not as the contract says.
[[nodiscard]] int circle4x4Decode(const std::array<bool, 16>& cells);

/// Tuning of the circle4x4 detector. Every constant the detector uses is here.
struct CircleDetectorOptions {
  int white_window_px = 0;     ///< Step 2: window of the local white level; 0: a sixth of the width
  double dark_fraction = 0.5;  ///< Step 2: darker than this fraction of the local white is marker
  int erode_px = 1;            ///< Step 4: erosion radius that removes specks
  int min_area_px = 120;       ///< Step 4: smallest dark component kept
  double min_fill = 0.25;      ///< Step 4: component pixels / box area
  double max_aspect = 3.0;     ///< Step 4: box aspect ratio
  double edge_magnitude = 30;  ///< Step 3: Sobel magnitude of an edge pixel
  double hough_votes_fraction = 0.35;  ///< Step 5: votes needed, fraction of the box's side
  /// Step 5: Hough lines this close (at the box's centre: this, or a fifth of the box if more)
  /// and this steep are one side.
  double merge_rho_px = 4.0;
  double merge_theta_deg = 10.0;
  double max_right_angle_error_deg = 12.0;  ///< Step 6: pairs parallel, pairs at 90 deg
  /// Step 6: the two pairs of sides this far apart at most, as a fraction of the wider.
  double max_side_mismatch = 0.2;
  /// Step 6: a corner of the lines farther than this (fraction of the side) from every corner
  /// of the outline's rectangle: the lines are not the square's, the rectangle's corners start
  /// Step 7.
  double max_corner_disagreement = 0.15;
  int subpix_window_px = 3;       ///< Step 7: cornerSubPix half window
  double edge_search_px = 2.0;    ///< Step 7: edge refinement searches this far along the normal
  double edge_end_margin = 0.12;  ///< Step 7: fraction of a side left out at each corner
  /// Step 7: a side whose edge points scatter about their line by more than this (RMS, pixels)
  /// is not straight (border discs blurred into the ceiling, a cable along it): no marker.
  double max_edge_rms_px = 0.7;
  double min_disc_to_black_ratio = 2.0;  ///< Step 8: a disc is this much brighter than black
  double min_disc_contrast = 15.0;       ///< Step 8: and brighter by at least this much
  /// Step 8: a sample is black at or below this ratio to the black nearby, or within this
  /// much of it; between black and a disc, a cell is uncertain.
  double max_dark_to_black_ratio = 1.4;
  double max_dark_contrast = 8.0;
  /// Step 8: a disc found off its cell's centre (a small, blurred marker) is one when its core
  /// is lit and a ring inside its edge stays above this fraction of the way from black to it.
  double disc_ring_fraction = 0.5;
  /// Step 8: an ID disc whose centre is below this fraction of the way from black to the
  /// corner discs, or a black cell with a sample above this one, is read weakly
  /// (CircleDetection::weak_bits).
  double weak_disc_fraction = 0.5;
  double weak_black_fraction = 0.15;
  /// Step 8: the white ceiling is checked this far outside the square, in cells.
  double ring_offset_cells = 0.5;
  /// Step 8: a sample of that ring darker than this fraction of the way from the square's black
  /// to the ceiling's white about it (the median within a cell along the ring) is something
  /// dark across the border.
  double ring_dark_fraction = 0.35;
  int border_margin_px = 3;  ///< a corner closer to the border: the marker is cut
};

/// One decoded marker.
struct CircleDetection {
  int id = 0;
  /// ID bits whose cells were read, but weakly (Step 8): a map ID one of these flips away is
  /// not trusted from this reading.
  std::uint32_t weak_bits = 0;
  /// The square's corners, image pixels, in the marker's frame: corner at cell-corner (0,0),
  /// (4,0), (4,4), (0,4).
  std::array<Eigen::Vector2d, 4> corners_px;
  std::array<Eigen::Vector2d, 4> corners_normalized;  ///< undistorted
  std::array<Eigen::Vector2d, 4> corners_subpix_px;   ///< after cornerSubPix alone (Step 7a)
  /// Centres of the orientation discs (0,0), (3,0), (0,3), image pixels.
  std::array<Eigen::Vector2d, 3> discs_px{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                          Eigen::Vector2d::Zero()};
  /// Every disc found, with its cell centre in plate units (i + 0.5, j + 0.5).
  struct Disc {
    double u = 0.0;
    double v = 0.0;
    Eigen::Vector2d pixel;
    Eigen::Vector2d normalized;
  };
  std::vector<Disc> discs;
  double side_normalized = 0.0;  ///< mean side length, normalised image units
  double side_px = 0.0;
};

/// A marker found whose ID is not certain: reported with the reason, never used for a pose.
struct CircleRejected {
  std::string reason;
  std::array<Eigen::Vector2d, 3> discs_px;  ///< the orientation discs (0,0), (3,0), (0,3)
  int id_guess = -1;                        ///< the bits as they were read; -1: none
};

struct CircleStageTimes {
  std::chrono::nanoseconds binarize{0};    ///< Step 2
  std::chrono::nanoseconds morphology{0};  ///< Step 4: erosion and labeling
  std::chrono::nanoseconds edges{0};       ///< Step 3: Sobel in each candidate's box
  std::chrono::nanoseconds hough{0};       ///< Steps 5-6: lines, merging, 0/90 test, corners
  std::chrono::nanoseconds subpixel{0};    ///< Step 7: corners to sub-pixel precision
  std::chrono::nanoseconds decode{0};      ///< Step 8: orientation and ID bits
  [[nodiscard]] std::chrono::nanoseconds total() const {
    return binarize + morphology + edges + hough + subpixel + decode;
  }
};

struct CircleDetectorResult {
  std::vector<CircleDetection> markers;
  std::vector<CircleRejected> rejected;  ///< markers found whose ID is not certain
  int candidates = 0;                    ///< dark components kept after Step 4
  int rejected_lines = 0;                ///< candidates whose lines were not two pairs at 0/90 deg
  int rejected_code = 0;  ///< squares whose orientation discs were not as the contract says
  int cut_by_border = 0;
  CircleStageTimes times;
};

/// The detector of the circle4x4 ceiling marker (001_ebc308bbc40e22a7.txt section II-B).
class CircleMarkerDetector {
 public:
  CircleMarkerDetector(const CameraModel& camera, CircleDetectorOptions options = {});
  ~CircleMarkerDetector();
  CircleMarkerDetector(CircleMarkerDetector&&) noexcept;
  CircleMarkerDetector& operator=(CircleMarkerDetector&&) noexcept;
  /// Keeps its buffers between frames (one frame at a time per detector).
  void detect(const GrayImageView& image, CircleDetectorResult& out);
  [[nodiscard]] const CircleDetectorOptions& options() const { return options_; }

 private:
  CameraModel camera_;
  CircleDetectorOptions options_;
  struct Buffers;  // Step 2 and 4 images, kept between frames (OpenCV stays out of here)
  std::unique_ptr<Buffers> buffers_;
};

}  // namespace apscr::localization
