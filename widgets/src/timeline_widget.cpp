#include "apscr/widgets/timeline_widget.hpp"

#include <QDateTime>
#include <QHelpEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>

#include <algorithm>
#include <cstdlib>

namespace apscr::widgets {
namespace {
constexpr int kMargin = 6;  // px at each end, so the first and last markers can be hit

QColor markerColor(model::MarkerKind kind) {
  switch (kind) {
    case model::MarkerKind::Fault: return {200, 30, 30};
    case model::MarkerKind::Command: return {40, 90, 200};
    case model::MarkerKind::Behavior: return {120, 120, 120};
    case model::MarkerKind::Mode: return {30, 140, 60};
  }
  return Qt::black;
}
}  // namespace

TimelineWidget::TimelineWidget(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(30);
  setMouseTracking(true);
  setCursor(Qt::PointingHandCursor);
  setToolTip(tr("Click or drag to seek"));
}

void TimelineWidget::setTimeline(model::Timeline timeline) {
  timeline_ = std::move(timeline);
  position_ = timeline_.start();
  update();
}

void TimelineWidget::setPosition(std::int64_t t) {
  const bool moved = xOf(t) != xOf(position_);
  position_ = t;
  if (moved) update();
}

double TimelineWidget::fractionAtX(int x) const {
  const int w = std::max(1, width() - 2 * kMargin);
  return static_cast<double>(x - kMargin) / static_cast<double>(w);
}

int TimelineWidget::xOf(std::int64_t t) const {
  const int w = std::max(1, width() - 2 * kMargin);
  return kMargin + static_cast<int>(timeline_.fractionOf(t) * w);
}

void TimelineWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  const int h = height();
  p.fillRect(rect(), palette().window());
  const QRect bar(kMargin, h / 2 - 4, width() - 2 * kMargin, 8);
  p.fillRect(bar, QColor(200, 205, 215));
  p.fillRect(QRect(bar.left(), bar.top(), xOf(position_) - bar.left(), bar.height()),
             QColor(90, 120, 170));
  for (const model::TimelineEvent& e : timeline_.events()) {
    const int x = xOf(e.at_ns);
    const bool fault = e.kind == model::MarkerKind::Fault;
    p.setPen(QPen(markerColor(e.kind), fault ? 3 : 2));
    p.drawLine(x, fault ? 2 : h / 2 - 9, x, fault ? h - 2 : h / 2 + 9);
  }
  const int cx = xOf(position_);
  p.setPen(QPen(Qt::black, 2));
  p.setBrush(Qt::white);
  p.drawRect(cx - 3, 1, 6, h - 3);
}

void TimelineWidget::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton)
    emit seekRequested(timeline_.timeAt(fractionAtX(event->pos().x())));
}

void TimelineWidget::mouseMoveEvent(QMouseEvent* event) {
  if ((event->buttons() & Qt::LeftButton) != 0)
    emit seekRequested(timeline_.timeAt(fractionAtX(event->pos().x())));
}

bool TimelineWidget::event(QEvent* event) {
  if (event->type() == QEvent::ToolTip) {
    const auto* help = static_cast<QHelpEvent*>(event);
    const model::TimelineEvent* nearest = nullptr;
    int best = 5;  // px
    for (const model::TimelineEvent& e : timeline_.events()) {
      const int d = std::abs(xOf(e.at_ns) - help->pos().x());
      if (d <= best) {
        best = d;
        nearest = &e;
      }
    }
    if (nearest != nullptr) {
      QToolTip::showText(help->globalPos(), QString::fromStdString(nearest->text), this);
    } else {
      // The time under the pointer: its local time of day (log times are UTC) and its seconds.
      const std::int64_t t = timeline_.timeAt(fractionAtX(help->pos().x()));
      const QDateTime at = QDateTime::fromMSecsSinceEpoch(t / 1000000).toLocalTime();
      QToolTip::showText(help->globalPos(),
                         at.toString("HH:mm:ss") + QString(".%1").arg(at.time().msec() / 100) +
                             " · " + QString::fromStdString(timeline_.positionText(t)),
                         this);
    }
    return true;
  }
  return QWidget::event(event);
}

}  // namespace apscr::widgets
