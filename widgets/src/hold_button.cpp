#include "apscr/widgets/hold_button.hpp"

#include <QPainter>

#include <algorithm>
#include <cmath>

namespace apscr::widgets {

HoldButton::HoldButton(const QString& text, QWidget* parent) : QPushButton(text, parent) {}

void HoldButton::setProgress(double progress) {
  progress = std::clamp(progress, 0.0, 1.0);
  if (std::abs(progress - progress_) * width() < 1.0 && (progress == 0.0) == (progress_ == 0.0))
    return;
  progress_ = progress;
  update();
}

void HoldButton::paintEvent(QPaintEvent* event) {
  QPushButton::paintEvent(event);
  if (progress_ <= 0.0) return;
  QPainter p(this);
  const QRect r = rect().adjusted(3, 3, -3, -3);
  p.fillRect(QRect(r.left(), r.top(), static_cast<int>(r.width() * progress_), r.height()),
             QColor(31, 122, 58, progress_ >= 1.0 ? 200 : 120));
}

}  // namespace apscr::widgets
