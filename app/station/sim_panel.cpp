#include "sim_panel.hpp"

#include "panel_table.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace apscr::app {

SimulatorPanel::SimulatorPanel(QWidget* parent) : QWidget(parent) {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(4, 4, 4, 4);
  root->addWidget(summaryLabel(
      tr("Plant simulator: start a fault now. The hazard clears by itself after its duration; "
         "what the robot latched stays until Reset fault."),
      this));
  auto* form = new QFormLayout();
  fault_ = new QComboBox(this);
  fault_->setObjectName("simulator_fault");
  fault_->setMinimumHeight(36);
  form->addRow(tr("Fault"), fault_);
  duration_ = new QDoubleSpinBox(this);
  duration_->setObjectName("simulator_duration");
  duration_->setRange(0.1, 3600.0);
  duration_->setDecimals(1);
  duration_->setValue(10.0);
  duration_->setSuffix(" s");
  duration_->setMinimumHeight(36);
  form->addRow(tr("Lasts"), duration_);
  root->addLayout(form);
  inject_ = new QPushButton(tr("Inject fault"), this);
  inject_->setObjectName("simulator_inject");
  inject_->setMinimumHeight(48);
  inject_->setStyleSheet("font-weight: bold;");
  root->addWidget(inject_);
  answer_ = summaryLabel("", this);
  answer_->setObjectName("simulator_answer");
  root->addWidget(answer_);
  active_ = summaryLabel(tr("Running: none"), this);
  active_->setObjectName("simulator_active");
  root->addWidget(active_);
  root->addStretch(1);
  connect(inject_, &QPushButton::clicked, this,
          [this] { emit injectRequested(fault_->currentText(), duration_->value()); });
}

void SimulatorPanel::setFaults(const std::vector<std::string>& faults) {
  const QString was = fault_->currentText();
  fault_->clear();
  for (const std::string& f : faults) fault_->addItem(QString::fromStdString(f));
  if (const int i = fault_->findText(was); i >= 0) fault_->setCurrentIndex(i);
}

void SimulatorPanel::show(const widgets::model::SimFaultTracker& tracker, std::int64_t robot_now_ns,
                          bool enabled) {
  inject_->setEnabled(enabled && fault_->count() > 0);
  const QString answer = QString::fromStdString(tracker.latestText());
  if (answer_->text() != answer) answer_->setText(answer);
  QStringList running;
  for (const widgets::model::ActiveSimFault& a : tracker.active(robot_now_ns)) {
    running << tr("%1 (%2 s left)")
                   .arg(QString::fromStdString(a.fault), QString::number(a.remaining_s, 'f', 0));
  }
  const QString text =
      running.isEmpty() ? tr("Running: none") : tr("Running: %1").arg(running.join(", "));
  if (active_->text() != text) active_->setText(text);
  active_->setStyleSheet(running.isEmpty() ? "" : "background:#b35900; color:white;");
}

}  // namespace apscr::app
