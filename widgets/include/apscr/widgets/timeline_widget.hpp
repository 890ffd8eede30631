#pragma once

#include "apscr/widgets/model/timeline.hpp"

#include <QWidget>

namespace apscr::widgets {

/// The review timeline: a bar over the recording's span with a marker per event (faults red,
/// commands blue, behavior changes grey, mode changes green) and the playback cursor. A click
/// or a drag asks to seek there; the marker under the mouse shows its text as a tooltip.
class TimelineWidget : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineWidget(QWidget* parent = nullptr);

  void setTimeline(model::Timeline timeline);
  [[nodiscard]] const model::Timeline& timeline() const { return timeline_; }
  /// Moves the cursor (log time); repaints only when it moved by a pixel.
  void setPosition(std::int64_t t);
  [[nodiscard]] std::int64_t position() const { return position_; }
  [[nodiscard]] QSize sizeHint() const override { return {600, 36}; }

 signals:
  /// The operator clicked or dragged to `t` (log time).
  void seekRequested(std::int64_t t);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  bool event(QEvent* event) override;

 private:
  [[nodiscard]] double fractionAtX(int x) const;
  [[nodiscard]] int xOf(std::int64_t t) const;

  model::Timeline timeline_;
  std::int64_t position_ = 0;
};

}  // namespace apscr::widgets
