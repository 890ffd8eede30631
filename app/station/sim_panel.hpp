#pragma once

#include "apscr/widgets/model/sim_control.hpp"

#include <QWidget>

#include <cstdint>
#include <string>
#include <vector>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace apscr::app {

/// The simulator's fault injection (only when the robot is apscr-onboard --sim): pick one of
/// the faults its static configuration lists and how long the hazard lasts, Inject, and see
/// the answer and what still runs. The robot latches what it detects; Reset is the operator's.
class SimulatorPanel : public QWidget {
  Q_OBJECT

 public:
  explicit SimulatorPanel(QWidget* parent = nullptr);
  /// The faults the simulator offers (its StaticConfig.sim_faults).
  void setFaults(const std::vector<std::string>& faults);
  /// Shows the requests' state at `robot_now_ns` (the robot's newest state stamp); `enabled`
  /// false while reviewing or with no link.
  void show(const widgets::model::SimFaultTracker& tracker, std::int64_t robot_now_ns,
            bool enabled);

 signals:
  void injectRequested(const QString& fault, double duration_s);

 private:
  QComboBox* fault_ = nullptr;
  QDoubleSpinBox* duration_ = nullptr;
  QPushButton* inject_ = nullptr;
  QLabel* answer_ = nullptr;
  QLabel* active_ = nullptr;
};

}  // namespace apscr::app
