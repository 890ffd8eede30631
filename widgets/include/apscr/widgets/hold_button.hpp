#pragma once

#include <QPushButton>

namespace apscr::widgets {

/// A push button that shows how far a hold-to-confirm has got: a bar fills it from the left
/// while it is held (model::HoldToConfirm decides; this only draws).
class HoldButton : public QPushButton {
  Q_OBJECT

 public:
  explicit HoldButton(const QString& text, QWidget* parent = nullptr);
  /// 0..1; repaints when it changed visibly.
  void setProgress(double progress);
  [[nodiscard]] double progress() const { return progress_; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  double progress_ = 0.0;
};

}  // namespace apscr::widgets
