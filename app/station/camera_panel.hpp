#pragma once

#include "apscr/core/localization_fix.hpp"
#include "apscr/core/received.hpp"
#include "apscr/core/sensor_health.hpp"
#include "apscr/core/time.hpp"
#include "apscr/link/samples.hpp"

#include <QWidget>

#include <optional>
#include <set>
#include <utility>

class QLabel;
class QPushButton;
class QTableWidget;

namespace apscr::widgets {
class CameraView;
}

namespace apscr::app {

/// The camera panel: the ceiling camera's image with every detection drawn over it, the
/// inspector for the landmark under the cursor, the detector's per-stage times, the IR-quality
/// strip, zoom / pan / save frame, and the forward RGB-D camera's preview (grey and depth).
class CameraPanel : public QWidget {
  Q_OBJECT

 public:
  explicit CameraPanel(QWidget* parent = nullptr);

  /// What the panel shows now (from the live link or a recording), at `now` on that clock.
  /// Images are rebuilt only when a newer frame or preview arrives.
  void show(const std::optional<link::FrameSample>& frame,
            const std::optional<core::Received<core::LocalizationFix>>& fix,
            const std::optional<link::RgbdPreviewSample>& preview, core::SteadyTime now,
            const std::set<int>& known_ids);
  /// Writes the frame shown as `path` (a PNG, the link's grey pixels) and the frame with the
  /// detections drawn as `<path without .png>-overlay.png`; false (the reason in the status
  /// line) when there is no frame or a file cannot be written.
  bool saveFrame(const QString& path);
  /// The robot's stamp of the frame shown (-1 before any), the one saveFrame writes.
  [[nodiscard]] std::int64_t frameStamp() const { return frame_ns_; }
  /// Where Save frame... proposes to save (a folder; empty: the working directory).
  void setSaveFolder(const QString& folder) { save_folder_ = folder; }

 private:
  void showInspector();

  widgets::CameraView* view_ = nullptr;
  QLabel* quality_ = nullptr;
  QLabel* stages_ = nullptr;
  QLabel* inspector_ = nullptr;
  QLabel* preview_ = nullptr;
  QLabel* preview_caption_ = nullptr;
  QPushButton* save_ = nullptr;
  QString save_folder_;
  std::int64_t frame_ns_ = -1;    ///< the frame shown
  std::int64_t fix_ns_ = -1;      ///< the fix drawn over it
  std::int64_t preview_ns_ = -1;  ///< the preview shown
  std::size_t known_count_ = 0;   ///< the map the overlay was made with
  core::LocalizationFix fix_;     ///< the fix drawn, for the inspector
};

/// The sensors panel: every sensor of the robot with its state, reading, age and how often it
/// went bad; the ones not ok first in colour; greyed when the health itself is old.
class SensorsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit SensorsPanel(QWidget* parent = nullptr);
  void show(const std::optional<core::Received<core::SensorHealth>>& health, core::SteadyTime now);

 private:
  QLabel* summary_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* cpu_ = nullptr;  ///< the robot's CPU by subsystem, from the same sample
  std::int64_t shown_ns_ = -1;
};

}  // namespace apscr::app
