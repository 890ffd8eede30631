#pragma once

#include "apscr/localization/calibration.hpp"

#include <QImage>
#include <QWidget>

#include <atomic>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

class QLabel;
class QLineEdit;
class QListWidget;
class QPushButton;
class QTimer;

namespace apscr::link {
class StationLink;
}

namespace apscr::app {

/// Per-view error bars with the outlier threshold, and the image's coverage grid.
class CalibrationPlots : public QWidget {
 public:
  explicit CalibrationPlots(QWidget* parent = nullptr);
  void setResult(const std::optional<localization::CalibrationResult>& result,
                 std::vector<std::array<int, 48>> per_view_cells);
  [[nodiscard]] QSize sizeHint() const override { return {480, 160}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::optional<localization::CalibrationResult> result_;
  std::array<int, 48> cells_{};  ///< 8 x 6 cells: target points seen in each, every view
};

/// The station's calibration view: images from a folder or frames grabbed from the robot's
/// live camera topic, the detected target drawn over each, the coverage of the image, the
/// per-view errors, and the camera file saved. Detection and calibration run on a worker
/// thread; a timer brings their results to the widgets, so the window never freezes.
class CalibrationWindow : public QWidget {
 public:
  /// `link` may be null (no live frames); it must outlive the window.
  explicit CalibrationWindow(link::StationLink* link, QWidget* parent = nullptr);
  ~CalibrationWindow() override;

  /// Adds every image of a folder (name order) and detects the target in each.
  void loadFolder(const QString& folder);
  /// Adds the newest frame of the live camera topic.
  void grabLiveFrame();
  /// Calibrates from the views found so far (on the worker).
  void startCalibration();
  /// Writes the camera file; false with the reason in the status line.
  bool saveTo(const QString& path);

  // What the engineer sees, for GUI tests.
  [[nodiscard]] bool busy() const { return job_.valid(); }
  [[nodiscard]] const std::optional<localization::CalibrationResult>& result() const {
    return result_;
  }
  [[nodiscard]] int viewCount() const { return static_cast<int>(views_.size()); }
  [[nodiscard]] std::uint64_t ticks() const { return ticks_; }

 private:
  struct View {
    std::string name;
    QImage image;  ///< 8-bit grayscale
    localization::TargetDetection detection;
    int downscale = 1;  ///< camera pixels per image pixel (live frames come downscaled)
  };
  struct JobResult {
    std::vector<View> views;
    std::optional<localization::CalibrationResult> result;
    std::string error;
  };
  void onTick();
  void onSelect();
  void runJob(std::function<JobResult(std::atomic<int>&)> job, QString what);
  [[nodiscard]] std::optional<localization::TargetSpec> target();
  void refreshList();

  link::StationLink* link_;
  QLineEdit* target_edit_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* image_ = nullptr;
  QListWidget* list_ = nullptr;
  QPushButton* calibrate_ = nullptr;
  QPushButton* save_ = nullptr;
  CalibrationPlots* plots_ = nullptr;
  QTimer* timer_ = nullptr;
  std::vector<View> views_;
  std::optional<localization::CalibrationResult> result_;
  std::future<JobResult> job_;
  std::atomic<int> progress_{0};
  int progress_total_ = 0;
  QString job_what_;
  std::uint64_t ticks_ = 0;
};

}  // namespace apscr::app
