#pragma once

#include "apscr/core/localization_fix.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/core/robot_status.hpp"
#include "apscr/widgets/model/time_series.hpp"

#include <QWidget>

#include <array>
#include <vector>

namespace apscr::link {
struct TrendSample;
}
namespace apscr::widgets {
class PlotWidget;
}

namespace apscr::app {

/// The plots: torch gap, drive speed (commanded and measured), gas pressures against their
/// setpoints, and the localization (position sigma, landmark-fix residual), over the last
/// minute of the live robot or around the review timeline's position.
class PlotsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PlotsPanel(QWidget* parent = nullptr);

  /// Live samples, `t_s` on the station's clock; a sample older than the last is ignored.
  void addState(const core::RobotStatus& state, double t_s);
  void addPose(const core::Pose2WithCovariance& pose, double t_s);
  void addFix(const core::LocalizationFix& fix, double t_s);
  /// A recording's values (replacing what was shown), `t_s` on the review clock.
  void setTrends(const std::vector<link::TrendSample>& trends);
  void clear();
  /// Shows the `span_s` seconds up to `t_s` in every plot; `utc_offset_s` turns the series'
  /// clock into UTC for the times of day under them.
  void showUpTo(double t_s, double utc_offset_s, double span_s = 60.0);

  [[nodiscard]] const std::vector<widgets::PlotWidget*>& plots() const { return plots_; }
  /// The series, for tests: gap, drive command, drive speed, O2, O2 set, LPG, LPG set, sigma,
  /// fix rms.
  [[nodiscard]] const widgets::model::TimeSeries& series(std::size_t i) const { return series_[i]; }
  static constexpr std::size_t kSeries = 9;

 private:
  void add(const link::TrendSample& sample, double t_s);

  std::array<widgets::model::TimeSeries, kSeries> series_;
  std::vector<widgets::PlotWidget*> plots_;
};

}  // namespace apscr::app
