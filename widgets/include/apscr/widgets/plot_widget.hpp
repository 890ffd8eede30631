#pragma once

#include "apscr/widgets/model/time_series.hpp"

#include <QColor>
#include <QString>
#include <QWidget>

#include <optional>
#include <vector>

namespace apscr::widgets {

/// One line of a plot: a series drawn in a colour (dashed: a setpoint).
struct PlotLine {
  const model::TimeSeries* series = nullptr;
  QString name;
  QColor colour;
  bool dashed = false;
  double scale = 1.0;  ///< shown value = value * scale (metres as millimetres)
};

/// A strip chart of a few series over a time window: drawn by pixel columns (each column's
/// minimum and maximum), so any length of history costs the widget's width. The title carries
/// each line's newest value in the window; the y range follows the values.
class PlotWidget : public QWidget {
  Q_OBJECT

 public:
  explicit PlotWidget(QString title, QString unit, double min_span, QWidget* parent = nullptr);
  void setLines(std::vector<PlotLine> lines);
  /// The time window shown, seconds on the series' clock; repaints.
  void setWindow(double t0, double t1);
  /// Times of day under the plot: the series' clock plus `utc_offset_s` is UTC (seconds), shown
  /// as local time at the window's two ends; nullopt: none.
  void setClock(std::optional<double> utc_offset_s);
  /// The window's ends as local times of day ("14:32:05", "14:33:05"); empty without a clock.
  [[nodiscard]] std::pair<QString, QString> timeLabels() const;
  /// A value the y range always includes (0 for speeds), or none.
  void setAnchor(std::optional<double> anchor) { anchor_ = anchor; }
  [[nodiscard]] double windowStart() const { return t0_; }
  [[nodiscard]] double windowEnd() const { return t1_; }
  [[nodiscard]] std::uint64_t paintCount() const { return paints_; }
  /// The title line as drawn ("Torch gap  gap 12.3 mm").
  [[nodiscard]] QString headline() const;
  [[nodiscard]] QSize sizeHint() const override { return {420, 110}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {200, 70}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString title_;
  QString unit_;
  double min_span_;
  std::optional<double> anchor_;
  std::optional<double> utc_offset_s_;
  std::vector<PlotLine> lines_;
  double t0_ = 0.0;
  double t1_ = 1.0;
  std::uint64_t paints_ = 0;
};

}  // namespace apscr::widgets
