#pragma once

#include "apscr/widgets/model/camera_view.hpp"

#include <QImage>
#include <QWidget>

#include <optional>

namespace apscr::widgets {

/// The ceiling camera's image with the detections drawn over it: each landmark's position
/// marks, its axes (x red, y green) and its ID (green: used for the pose, amber: in the map
/// but not used, red: unknown). Wheel zooms about the cursor, drag pans, double-click fits;
/// the landmark under the cursor is reported for the inspector. Greyed with "stale" when the
/// frame is old.
class CameraView : public QWidget {
  Q_OBJECT

 public:
  explicit CameraView(QWidget* parent = nullptr);

  /// The frame (8-bit grey) and what to draw over it; repaints.
  void setFrame(QImage frame, model::CameraOverlay overlay);
  /// Stale: drawn greyed with a banner saying how old it is (empty: fresh).
  void setStale(const QString& banner);
  [[nodiscard]] const QImage& frame() const { return frame_; }
  [[nodiscard]] const model::CameraOverlay& overlay() const { return overlay_; }
  [[nodiscard]] const model::ImageViewTransform& view() const { return view_; }
  /// The landmark under the cursor (index into overlay().landmarks), if any.
  [[nodiscard]] std::optional<std::size_t> hovered() const { return hovered_; }
  /// What is shown, overlay included, at the frame's own size times `scale`.
  [[nodiscard]] QImage renderWithOverlay(int scale = 2) const;
  /// Inspects the landmark at widget point `p` as if the cursor were there (tests, keyboard).
  void hoverAt(QPointF p);
  void resetView();
  [[nodiscard]] QSize sizeHint() const override { return {480, 360}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {240, 180}; }

 signals:
  /// The landmark under the cursor changed (nullopt: none).
  void hoverChanged(std::optional<std::size_t> landmark);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void drawOverlay(class QPainter& p, const model::ImageViewTransform& view) const;
  void updateSizes();

  QImage frame_;
  model::CameraOverlay overlay_;
  model::ImageViewTransform view_;
  QString stale_;
  std::optional<std::size_t> hovered_;
  std::optional<QPointF> drag_from_;
  std::optional<QPointF> cursor_;  ///< where the mouse is over the view (hover kept per frame)
};

}  // namespace apscr::widgets
