#include "apscr/widgets/plot_widget.hpp"

#include <QDateTime>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace apscr::widgets {

PlotWidget::PlotWidget(QString title, QString unit, double min_span, QWidget* parent)
    : QWidget(parent), title_(std::move(title)), unit_(std::move(unit)), min_span_(min_span) {}

void PlotWidget::setLines(std::vector<PlotLine> lines) {
  lines_ = std::move(lines);
  update();
}

void PlotWidget::setWindow(double t0, double t1) {
  t1 = std::max(t1, t0 + 1e-3);
  if (t0 == t0_ && t1 == t1_) return;  // a paused review: nothing to redraw
  t0_ = t0;
  t1_ = t1;
  update();
}

void PlotWidget::setClock(std::optional<double> utc_offset_s) {
  if (utc_offset_s.has_value() != utc_offset_s_.has_value() ||
      (utc_offset_s && std::abs(*utc_offset_s - *utc_offset_s_) >= 0.5)) {
    utc_offset_s_ = utc_offset_s;  // a change under half a second would not show
    update();
  }
}

std::pair<QString, QString> PlotWidget::timeLabels() const {
  if (!utc_offset_s_) return {};
  const auto at = [this](double t) {
    return QDateTime::fromMSecsSinceEpoch(
               static_cast<qint64>(std::llround((t + *utc_offset_s_) * 1e3)))
        .toLocalTime()
        .toString("HH:mm:ss");
  };
  return {at(t0_), at(t1_)};
}

QString PlotWidget::headline() const {
  QString s = title_;
  for (const PlotLine& l : lines_) {
    const std::optional<double> v = l.series != nullptr ? l.series->at(t1_) : std::nullopt;
    s += QString("   %1 %2").arg(l.name, v ? QString::number(*v * l.scale, 'f', 2) : "-");
  }
  return s + "  " + unit_;
}

void PlotWidget::paintEvent(QPaintEvent*) {
  ++paints_;
  QPainter p(this);
  p.fillRect(rect(), QColor(24, 26, 32));
  const QRect plot = rect().adjusted(46, 20, -6, utc_offset_s_ ? -16 : -4);
  if (utc_offset_s_) {  // the window's ends on the local clock, under the plot
    const auto [from, to] = timeLabels();
    p.setPen(QColor(160, 160, 160));
    const QRect under(plot.left(), plot.bottom() + 2, plot.width(), 14);
    p.drawText(under, Qt::AlignLeft | Qt::AlignVCenter, from);
    p.drawText(under, Qt::AlignRight | Qt::AlignVCenter, to);
  }
  p.setPen(QColor(220, 220, 220));
  p.drawText(rect().adjusted(6, 2, -6, 0), Qt::AlignLeft | Qt::AlignTop, headline());
  if (plot.width() < 10 || plot.height() < 10) return;

  // The y range of every line in the window.
  std::optional<std::pair<double, double>> range;
  for (const PlotLine& l : lines_) {
    if (l.series == nullptr) continue;
    if (const auto r = l.series->range(t0_, t1_)) {
      const double lo = r->first * l.scale;
      const double hi = r->second * l.scale;
      range = range ? std::make_pair(std::min(range->first, lo), std::max(range->second, hi))
                    : std::make_pair(lo, hi);
    }
  }
  if (!range) {
    p.setPen(Qt::gray);
    p.drawText(plot, Qt::AlignCenter, tr("no data in this window"));
    return;
  }
  const auto [lo, hi] = model::niceRange(range->first, range->second, min_span_, anchor_);
  const auto y_of = [&](double v) { return plot.bottom() - (v - lo) / (hi - lo) * plot.height(); };
  p.setPen(QColor(70, 74, 84));
  p.drawRect(plot);
  p.setPen(QColor(160, 160, 160));
  for (const double v : {lo, (lo + hi) / 2.0, hi}) {
    p.drawText(QRectF(0, y_of(v) - 8, 42, 16), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(v, 'g', 3));
  }
  p.setRenderHint(QPainter::Antialiasing);
  for (const PlotLine& l : lines_) {
    if (l.series == nullptr) continue;
    QPen pen(l.colour, 1.6);
    if (l.dashed) pen.setStyle(Qt::DashLine);
    p.setPen(pen);
    const auto cols = l.series->columns(t0_, t1_, plot.width());
    QPainterPath path;
    bool started = false;
    for (int x = 0; x < static_cast<int>(cols.size()); ++x) {
      const auto& c = cols[static_cast<std::size_t>(x)];
      if (!c.has) continue;
      const double px = plot.left() + x;
      const double y_min = y_of(c.min * l.scale);
      const double y_max = y_of(c.max * l.scale);
      if (!started) {
        path.moveTo(px, y_min);
        started = true;
      } else {
        path.lineTo(px, y_min);
      }
      if (y_max != y_min) path.lineTo(px, y_max);
    }
    p.drawPath(path);
  }
}

}  // namespace apscr::widgets
