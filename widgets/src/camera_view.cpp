#include "apscr/widgets/camera_view.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>

#include <cmath>

namespace apscr::widgets {
namespace {
QColor landmarkColour(const model::LandmarkOverlay& l) {
  if (l.used) return {40, 220, 90};
  if (l.known) return {255, 176, 0};
  return {235, 50, 50};
}
QPointF at(const model::ImageViewTransform& v, model::FramePoint p) {
  const model::FramePoint w = v.toWidget(p);
  return {w.u, w.v};
}
}  // namespace

CameraView::CameraView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setToolTip(tr("Wheel: zoom · drag: pan · double-click: fit"));
}

void CameraView::setFrame(QImage frame, model::CameraOverlay overlay) {
  const bool resized = frame.size() != frame_.size();
  frame_ = std::move(frame);
  overlay_ = std::move(overlay);
  if (resized) updateSizes();
  // The landmark under the cursor in this frame's overlay (the robot moves, the cursor not).
  if (cursor_) {
    hoverAt(*cursor_);
  } else if (hovered_ && *hovered_ >= overlay_.landmarks.size()) {
    hovered_.reset();
  }
  update();
}

void CameraView::setStale(const QString& banner) {
  if (banner == stale_) return;
  stale_ = banner;
  update();
}

void CameraView::resetView() {
  view_.fit();
  update();
}

void CameraView::updateSizes() {
  view_.setSizes(width(), height(), frame_.isNull() ? 1 : frame_.width(),
                 frame_.isNull() ? 1 : frame_.height());
}

void CameraView::resizeEvent(QResizeEvent*) { updateSizes(); }

void CameraView::drawOverlay(QPainter& p, const model::ImageViewTransform& v) const {
  p.setRenderHint(QPainter::Antialiasing);
  QFont f = p.font();
  f.setBold(true);
  f.setPointSizeF(f.pointSizeF() * 1.2);
  p.setFont(f);
  for (std::size_t i = 0; i < overlay_.landmarks.size(); ++i) {
    const model::LandmarkOverlay& l = overlay_.landmarks[i];
    const QColor c = landmarkColour(l);
    const bool hot = hovered_ && *hovered_ == i;
    // The triple of position marks, joined.
    p.setPen(QPen(c, hot ? 3.0 : 1.5));
    QPainterPath tri;
    tri.moveTo(at(v, l.marks[1]));
    tri.lineTo(at(v, l.marks[0]));
    tri.lineTo(at(v, l.marks[2]));
    p.drawPath(tri);
    for (const model::FramePoint& m : l.marks) p.drawEllipse(at(v, m), 5.0, 5.0);
    // The landmark's axes.
    p.setPen(QPen(QColor(230, 40, 40), 2.0));
    p.drawLine(at(v, l.origin), at(v, l.x_axis));
    p.setPen(QPen(QColor(40, 200, 40), 2.0));
    p.drawLine(at(v, l.origin), at(v, l.y_axis));
    // The ID.
    p.setPen(c);
    const QPointF t = at(v, l.label);
    p.drawText(QRectF(t.x() - 40, t.y() - 12, 80, 24), Qt::AlignCenter, QString::number(l.id));
  }
}

void CameraView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(16, 16, 20));
  if (frame_.isNull()) {
    p.setPen(Qt::lightGray);
    p.drawText(rect(), Qt::AlignCenter, tr("Waiting for the ceiling camera's first frame..."));
    return;
  }
  const model::FramePoint o = view_.toWidget({0.0, 0.0});
  const QRectF target(o.u, o.v, frame_.width() * view_.scale(), frame_.height() * view_.scale());
  p.setRenderHint(QPainter::SmoothPixmapTransform, view_.zoom() < 2.0);
  p.drawImage(target, frame_);
  drawOverlay(p, view_);
  if (!stale_.isEmpty()) {
    p.fillRect(rect(), QColor(60, 60, 60, 150));
    p.setPen(QColor(255, 200, 80));
    QFont f = p.font();
    f.setPointSizeF(f.pointSizeF() * 1.4);
    p.setFont(f);
    p.drawText(rect(), Qt::AlignCenter, stale_);
  }
  if (view_.zoom() > 1.001) {
    p.setPen(Qt::white);
    p.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignTop | Qt::AlignRight,
               QString("%1x").arg(view_.zoom(), 0, 'f', 1));
  }
}

QImage CameraView::renderWithOverlay(int scale) const {
  QImage out(frame_.size() * scale, QImage::Format_RGB32);
  out.fill(Qt::black);
  if (frame_.isNull()) return out;
  model::ImageViewTransform v;
  v.setSizes(out.width(), out.height(), frame_.width(), frame_.height());
  QPainter p(&out);
  p.drawImage(QRectF(0, 0, out.width(), out.height()), frame_);
  drawOverlay(p, v);
  return out;
}

void CameraView::leaveEvent(QEvent*) {
  cursor_.reset();
  if (hovered_) {
    hovered_.reset();
    update();
    emit hoverChanged(std::nullopt);
  }
}

void CameraView::hoverAt(QPointF pos) {
  cursor_ = pos;
  const model::FramePoint f = view_.toImage(pos.x(), pos.y());
  // Eight widget pixels around the cursor, in frame pixels.
  const std::optional<std::size_t> now = model::landmarkAt(overlay_, f, 8.0 / view_.scale());
  if (now != hovered_) {
    hovered_ = now;
    update();
    emit hoverChanged(now);
  }
}

void CameraView::wheelEvent(QWheelEvent* e) {
  const double steps = e->angleDelta().y() / 120.0;
  view_.zoomAt(std::pow(1.25, steps), e->position().x(), e->position().y());
  update();
  e->accept();
}

void CameraView::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton) drag_from_ = e->localPos();
}

void CameraView::mouseMoveEvent(QMouseEvent* e) {
  if (drag_from_ && (e->buttons() & Qt::LeftButton)) {
    const QPointF d = e->localPos() - *drag_from_;
    drag_from_ = e->localPos();
    view_.pan(d.x(), d.y());
    update();
  } else {
    drag_from_.reset();
  }
  hoverAt(e->localPos());
}

void CameraView::mouseDoubleClickEvent(QMouseEvent*) { resetView(); }

}  // namespace apscr::widgets
