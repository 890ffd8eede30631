#include "plots_panel.hpp"

#include "apscr/link/session_review.hpp"
#include "apscr/widgets/plot_widget.hpp"

#include <QCoreApplication>
#include <QVBoxLayout>

#include <cmath>

namespace apscr::app {
namespace {
enum Series : std::size_t { Gap, DriveCmd, DriveSpeed, O2, O2Set, Lpg, LpgSet, Sigma, FixRms };
constexpr double kSpanS = 4.0 * 3600.0;  // an autonomous cut is under an hour
}  // namespace

PlotsPanel::PlotsPanel(QWidget* parent) : QWidget(parent) {
  for (auto& s : series_) s = widgets::model::TimeSeries(kSpanS);
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(4, 4, 4, 4);
  root->setSpacing(4);
  const auto add = [&](const QString& title, const QString& unit, double min_span,
                       std::vector<widgets::PlotLine> lines, std::optional<double> anchor) {
    auto* w = new widgets::PlotWidget(title, unit, min_span, this);
    w->setLines(std::move(lines));
    w->setAnchor(anchor);
    root->addWidget(w, 1);
    plots_.push_back(w);
  };
  const QColor amber(255, 176, 0), cyan(80, 200, 255), green(90, 220, 120), grey(190, 190, 190);
  add(QCoreApplication::translate("Plots", "Torch gap"), "mm", 5.0,
      {{&series_[Gap], QCoreApplication::translate("Plots", "gap"), amber, false, 1000.0}},
      std::nullopt);
  add(QCoreApplication::translate("Plots", "Speed"), "m/s", 0.05,
      {{&series_[DriveCmd], QCoreApplication::translate("Plots", "command"), grey, true, 1.0},
       {&series_[DriveSpeed], QCoreApplication::translate("Plots", "measured"), cyan, false, 1.0}},
      0.0);
  add(QCoreApplication::translate("Plots", "Pressures"), "bar", 0.5,
      {{&series_[O2], "O2", cyan, false, 1.0},
       {&series_[O2Set], QCoreApplication::translate("Plots", "O2 set"), cyan, true, 1.0},
       {&series_[Lpg], "LPG", amber, false, 1.0},
       {&series_[LpgSet], QCoreApplication::translate("Plots", "LPG set"), amber, true, 1.0}},
      0.0);
  add(QCoreApplication::translate("Plots", "Localization"), "mm / px", 2.0,
      {{&series_[Sigma], QCoreApplication::translate("Plots", "sigma mm"), green, false, 1000.0},
       {&series_[FixRms], QCoreApplication::translate("Plots", "fix rms px"), grey, false, 1.0}},
      0.0);
}

void PlotsPanel::addState(const core::RobotStatus& st, double t_s) {
  link::TrendSample s;
  s.torch_gap_m = st.torch_gap_m;
  s.drive_command_mps = st.drive_command_mps;
  s.drive_speed_mps = st.drive_speed_mps;
  s.oxygen_bar = st.oxygen_bar;
  s.oxygen_setpoint_bar = st.oxygen_setpoint_bar;
  s.lpg_bar = st.lpg_bar;
  s.lpg_setpoint_bar = st.lpg_setpoint_bar;
  add(s, t_s);  // the pose and fix come on their own (sigma and rms left at -1: not added)
}

void PlotsPanel::add(const link::TrendSample& s, double t) {
  (void)series_[Gap].append(t, s.torch_gap_m);
  (void)series_[DriveCmd].append(t, s.drive_command_mps);
  (void)series_[DriveSpeed].append(t, s.drive_speed_mps);
  (void)series_[O2].append(t, s.oxygen_bar);
  (void)series_[O2Set].append(t, s.oxygen_setpoint_bar);
  (void)series_[Lpg].append(t, s.lpg_bar);
  (void)series_[LpgSet].append(t, s.lpg_setpoint_bar);
  if (s.position_sigma_m >= 0.0) (void)series_[Sigma].append(t, s.position_sigma_m);
  if (s.fix_rms_px >= 0.0) (void)series_[FixRms].append(t, s.fix_rms_px);
}

void PlotsPanel::addPose(const core::Pose2WithCovariance& pose, double t_s) {
  (void)series_[Sigma].append(t_s, pose.positionSigma());
}

void PlotsPanel::addFix(const core::LocalizationFix& fix, double t_s) {
  if (fix.ok) (void)series_[FixRms].append(t_s, fix.rms_px);
}

void PlotsPanel::setTrends(const std::vector<link::TrendSample>& trends) {
  clear();
  for (const link::TrendSample& s : trends) add(s, static_cast<double>(s.at) / 1e9);
}

void PlotsPanel::clear() {
  for (auto& s : series_) s.clear();
}

void PlotsPanel::showUpTo(double t_s, double utc_offset_s, double span_s) {
  for (widgets::PlotWidget* p : plots_) p->setWindow(t_s - span_s, t_s);
  for (widgets::PlotWidget* p : plots_) p->setClock(utc_offset_s);
}

}  // namespace apscr::app
