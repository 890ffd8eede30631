#pragma once

#include "apscr/core/robot_status.hpp"

#include <QWidget>

#include <optional>

class QLabel;
class QTableWidget;

namespace apscr::app {

/// The safety panel: every interlock of the supervisor with its state (latched with when and
/// what was seen, or clear), and every command with whether the robot accepts it now and,
/// when not, exactly why.
class SafetyPanel : public QWidget {
  Q_OBJECT

 public:
  explicit SafetyPanel(QWidget* parent = nullptr);
  /// `fresh`: the state is recent; `link_up`: the robot's heartbeat is.
  void show(const std::optional<core::RobotStatus>& state, bool fresh, bool link_up);

 private:
  QLabel* summary_ = nullptr;
  QTableWidget* interlocks_ = nullptr;
  QTableWidget* commands_ = nullptr;
  std::string shown_key_;  ///< what the tables show, to redraw only on a change
};

}  // namespace apscr::app
