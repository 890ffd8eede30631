#include "safety_panel.hpp"

#include "panel_table.hpp"

#include "apscr/behaviors/safety_supervisor.hpp"
#include "apscr/core/commands.hpp"
#include "apscr/widgets/model/procedure_view.hpp"
#include "apscr/widgets/model/shown_names.hpp"

#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace apscr::app {

SafetyPanel::SafetyPanel(QWidget* parent) : QWidget(parent) {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(4, 4, 4, 4);
  summary_ = summaryLabel(tr("Safety: waiting for the robot's state"), this);
  summary_->setObjectName("safety_summary");
  root->addWidget(summary_);
  root->addWidget(new QLabel(tr("Interlocks (the safety supervisor's rules)"), this));
  interlocks_ = readOnlyTable(this, {tr("Interlock"), tr("State")}, 1);
  interlocks_->setObjectName("safety_interlocks");
  interlocks_->setRowCount(behaviors::kFaultCauseCount);
  root->addWidget(interlocks_, 3);
  root->addWidget(new QLabel(tr("Commands: accepted now, or why not"), this));
  commands_ = readOnlyTable(this, {tr("Command"), tr("Now")}, 1);
  commands_->setObjectName("safety_commands");
  commands_->setRowCount(core::kCommandKindCount);
  root->addWidget(commands_, 2);
}

void SafetyPanel::show(const std::optional<core::RobotStatus>& state, bool fresh, bool link_up) {
  std::string key = std::string(fresh ? "f" : "s") + (link_up ? "u" : "d");
  if (state) {
    for (const core::FaultReport& f : state->faults)
      key += "|" + std::to_string(core::toWire(f.cause)) + "|" + f.detail;
    for (const std::string& b : state->command_blockers) key += "|" + b;
    key += "|" + std::to_string(core::toWire(state->mode));
  }
  if (key == shown_key_) return;
  shown_key_ = key;
  const QColor red(240, 160, 160), green(190, 235, 195), grey;

  int latched = 0;
  for (int i = 0; i < behaviors::kFaultCauseCount; ++i) {
    const std::string name = widgets::model::shownFaultCause(static_cast<core::FaultCause>(i));
    const core::FaultReport* f = nullptr;
    if (state) {
      for (const core::FaultReport& r : state->faults) {
        if (core::toWire(r.cause) == i) f = &r;
      }
    }
    if (f != nullptr) ++latched;
    setTableRow(interlocks_, i,
                {QString::fromStdString(name),
                 f != nullptr ? tr("LATCHED at %1 s: %2")
                                    .arg(static_cast<double>(f->at_ns) / 1e9, 0, 'f', 1)
                                    .arg(QString::fromStdString(f->detail))
                 : state ? tr("clear")
                         : QString("-")},
                f != nullptr ? red : grey);
  }
  for (int k = 0; k < core::kCommandKindCount; ++k) {
    const auto kind = static_cast<core::CommandKind>(k);
    const widgets::model::CommandOffer offer =
        widgets::model::commandOffer(state, fresh, link_up, kind);
    // The emergency stop is never refused: whatever the state, it goes out.
    const bool estop = kind == core::CommandKind::EmergencyStop;
    setTableRow(commands_, k,
                {QString::fromStdString(widgets::model::shownCommandKind(kind)),
                 estop || offer.enabled ? tr("accepted") : QString::fromStdString(offer.why)},
                estop || offer.enabled ? green : grey);
  }
  commands_->resizeRowsToContents();
  interlocks_->resizeRowsToContents();
  if (!state) {
    summary_->setText(tr("Safety: waiting for the robot's state"));
    summary_->setStyleSheet("");
  } else if (latched == 0) {
    summary_->setText(fresh ? tr("Safe: every interlock clear")
                            : tr("Safe: every interlock clear (stale)"));
    summary_->setStyleSheet(fresh ? "background:#1f7a3a; color:white;" : "color:gray;");
  } else {
    summary_->setText(
        latched == 1
            ? tr("FAULT: %1 interlock latched; Reset fault once the cause is gone").arg(latched)
            : tr("FAULT: %1 interlocks latched; Reset fault once the cause is gone").arg(latched));
    summary_->setStyleSheet("background:#a11d1d; color:white;");
  }
}

}  // namespace apscr::app
