#pragma once

#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/gray_image.hpp"

#include <Eigen/Core>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace apscr::localization {

/// Tuning of the ir3x3 detector. Every constant the detector uses is here.
struct IrDetectorOptions {
  enum class Threshold { Fixed, Auto };
  Threshold threshold_mode = Threshold::Auto;
  int fixed_threshold = 128;  ///< Fixed: pixels at or above are bright
  /// Auto: threshold = background + fraction * (peak - background); the background is the
  /// median of a sparse sample (every `auto_sample_step`-th pixel of every such row), the peak
  /// the brightest pixel of every other row.
  double auto_fraction = 0.3;
  int auto_sample_step = 16;
  int min_contrast = 40;  ///< Auto: below this peak-over-background, the frame holds no mark

  int min_mark_pixels = 3;  ///< Step 4: candidates by pixel count
  int max_mark_pixels = 20000;
  double max_elongation = 3.0;  ///< Step 4: dispersion, sqrt of the second-moment eigenvalue ratio
  double min_fill = 0.45;       ///< Step 4: pixels / bounding-box area (a disc fills pi/4)

  double min_leg_px = 10.0;  ///< Step 5: leg length B-C and B-A, image pixels
  double max_leg_px = 800.0;
  double max_leg_mismatch = 0.10;        ///< Step 5: |BC - BA| / max(BC, BA)
  double max_abs_cos = 0.10;             ///< Step 5: |cos| of the angle at B (0 = right angle)
  double max_position_size_ratio = 1.6;  ///< Step 5: largest / smallest position mark, pixels
  /// Step 5: leg over position-disc diameter (8.9 by design; blur and pixels spread it).
  double min_leg_to_diameter = 5.0;
  double max_leg_to_diameter = 16.0;
  double lattice_tolerance = 0.22;  ///< Step 7: distance to a lattice point, lattice units
  /// Step 7: a position mark may not be smaller than this fraction of the largest ID mark.
  double min_position_to_id_area = 1.3;
  /// Bounds on the work of one frame (glare can make thousands of bright specks): beyond
  /// these the frame is reported overloaded and no landmark is searched.
  int max_candidates = 200;
  int max_triples = 4000;
  int border_margin_px = 2;  ///< a mark closer than this to the border is cut by it
  /// Step 8, the plate read from its pixels. Dark samples lie this far beyond a disc's edge:
  /// the larger of a fraction of the pitch and a number of pixels (an optical blur's reach).
  double plate_clear_margin = 0.2;
  double plate_clear_px = 2.5;
  /// The position marks over the plate's noise (its dark samples' spread): fainter, no ID.
  double plate_min_snr = 8.0;
  /// Anything brighter than this between the marks (of the position marks' brightness over
  /// the plate, or noise sigmas, the larger) makes the ID uncertain.
  double plate_dark_fraction = 0.25;
  double plate_dark_sigmas = 5.0;
  /// An ID cell is dark at or below, lit at or above (the same two measures); between, the
  /// cell is uncertain and so is the ID.
  double cell_absent_fraction = 0.15;
  double cell_absent_sigmas = 4.0;
  double cell_present_fraction = 0.30;
  double cell_present_sigmas = 6.0;
  /// Step 8: a lit ID cell below this many times the lit threshold, or a dark one above this
  /// fraction of the dark threshold, is read weakly: its bit is the one a misread would flip
  /// (IrDetection::weak_bits).
  double weak_present_factor = 1.2;
  double weak_absent_factor = 0.75;
};

/// A bright region kept as a mark candidate (Steps 2-4).
struct MarkBlob {
  Eigen::Vector2d centroid_px;  ///< intensity-weighted, sub-pixel
  Eigen::Vector2d normalized;   ///< centroid undistorted through the camera model
  int pixels = 0;
  double elongation = 1.0;
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;  ///< bounding box, inclusive
  bool touches_border = false;
};

/// One decoded landmark (Steps 5-8).
struct IrDetection {
  int id = 0;
  /// ID bits whose cells were read, but weakly (Step 8): a map ID one of these flips away is
  /// not trusted from this reading.
  std::uint32_t weak_bits = 0;
  /// B, C, A: the position marks, image pixels.
  std::array<Eigen::Vector2d, 3> position_px;
  /// Every mark of the landmark (position and ID marks) with its lattice point (i, j).
  struct Mark {
    int i = 0;
    int j = 0;
    Eigen::Vector2d pixel;
    Eigen::Vector2d normalized;
  };
  std::vector<Mark> marks;
  double leg_normalized = 0.0;  ///< mean of |BC| and |BA|, normalised image units
};

/// A landmark found whose ID is not certain: reported with the reason, never used for a pose
/// (shared/spec/localization-contract.md, `rejected`).
struct IrRejected {
  std::string reason;
  std::array<Eigen::Vector2d, 3> position_px;  ///< B, C, A
  int id_guess = -1;                           ///< the bits as they were read; -1: none
};

/// Per-stage durations of one frame, as AprilTag's time profile.
struct IrStageTimes {
  std::chrono::nanoseconds threshold{0};   ///< Step 1
  std::chrono::nanoseconds runs{0};        ///< Step 2: bright runs, row by row
  std::chrono::nanoseconds labeling{0};    ///< Step 3: runs joined into regions, moments
  std::chrono::nanoseconds candidates{0};  ///< Step 4: count and dispersion, undistortion
  std::chrono::nanoseconds triples{0};     ///< Step 5-6: right-angle equal-leg triples, B/A/C
  std::chrono::nanoseconds decode{0};      ///< Step 7-8: ID bits in the landmark's lattice
  [[nodiscard]] std::chrono::nanoseconds total() const {
    return threshold + runs + labeling + candidates + triples + decode;
  }
};

struct IrDetectorResult {
  std::vector<IrDetection> landmarks;
  std::vector<IrRejected> rejected;  ///< landmarks found whose ID is not certain
  std::vector<MarkBlob> candidates;
  int threshold = 0;        ///< the threshold used on this frame
  int background = 0;       ///< Auto: the background level found
  int regions = 0;          ///< bright regions labelled
  int cut_by_border = 0;    ///< landmarks found but left out because the border cuts them
  int inconsistent = 0;     ///< triples refused by the lattice check
  bool overloaded = false;  ///< too many candidates or triples: the frame was not searched
  IrStageTimes times;
};

/// The detector of the infrared ceiling landmark (000_fc2c378f6c45abd1.txt section 4.4).
/// Reusable: keeps its buffers between frames; one instance per thread.
class IrLandmarkDetector {
 public:
  IrLandmarkDetector(const CameraModel& camera, IrDetectorOptions options = {});

  /// Detects every complete landmark in `image`; `out` is overwritten.
  void detect(const GrayImageView& image, IrDetectorResult& out);

  [[nodiscard]] const IrDetectorOptions& options() const { return options_; }

 private:
  struct Run {
    int y;
    int x0;
    int x1;  // exclusive
    int parent;
  };
  struct Region {
    double weight = 0, wx = 0, wy = 0;  // intensity-weighted
    double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    int min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  };

  int find(int i);
  void chooseThreshold(const GrayImageView& image, IrDetectorResult& out) const;
  void extractRuns(const GrayImageView& image, int threshold);
  void labelRuns(const GrayImageView& image, int background);
  void keepCandidates(const GrayImageView& image, IrDetectorResult& out);
  void findLandmarks(const GrayImageView& image, IrDetectorResult& out);
  /// Step 8: the ID the plate's pixels show, or -1 with `why` when it is not certain.
  int readPlate(const GrayImageView& image, const Eigen::Vector2d& pb, const Eigen::Matrix2d& basis,
                std::string& why, std::uint32_t& weak_bits);

  CameraModel camera_;
  IrDetectorOptions options_;
  std::vector<Run> runs_;
  std::vector<int> row_start_;
  std::vector<Region> regions_;
  std::vector<int> region_of_root_;
};

}  // namespace apscr::localization
