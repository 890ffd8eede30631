#include "alarm_panel.hpp"

#include "apscr/presenter/alarm_tone.hpp"
#include "apscr/presenter/robot_clock.hpp"
#include "apscr/presenter/shown_names.hpp"
#include "panel_table.hpp"

#include <QAudioDeviceInfo>
#include <QAudioFormat>
#include <QAudioOutput>
#include <QBuffer>
#include <QCoreApplication>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cstdlib>

namespace apscr::app {
namespace {

constexpr int kToneRate = 16000;

QColor rowColour(const presenter::Alarm& a) {
  if (a.state == presenter::AlarmState::Cleared) return {};
  switch (a.condition.priority) {
    case presenter::AlarmPriority::High: return {255, 205, 205};
    case presenter::AlarmPriority::Medium: return {255, 225, 180};
    case presenter::AlarmPriority::Low: return {255, 247, 200};
  }
  return {};
}

QString acknowledgedText(const presenter::Alarm& a) {
  if (!a.acknowledged_utc) return {};
  return QCoreApplication::translate("Alarms", "%1 by %2")
      .arg(QString::fromStdString(presenter::localTimeOfDay(*a.acknowledged_utc, false)),
           QString::fromStdString(a.acknowledged_by));
}

}  // namespace

AlarmPanel::AlarmPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout();
  summary_ = summaryLabel(tr("No alarm"), this);
  summary_->setObjectName("alarm_panel_summary");
  acknowledge_all_ = new QPushButton(tr("Acknowledge all"), this);
  acknowledge_all_->setObjectName("acknowledge_all");
  acknowledge_all_->setMinimumHeight(40);
  top->addWidget(summary_, 1);
  top->addWidget(acknowledge_all_);
  layout->addLayout(top);
  horn_ = new QLabel(this);
  horn_->setObjectName("alarm_tones");
  horn_->setWordWrap(true);
  layout->addWidget(horn_);
  table_ = readOnlyTable(
      this, {tr("Priority"), tr("Alarm"), tr("State"), tr("Raised"), tr("Acknowledged"), ""}, 1);
  table_->setObjectName("alarm_list");
  layout->addWidget(table_, 1);
  connect(acknowledge_all_, &QPushButton::clicked, this,
          [this] { emit acknowledgeAllRequested(); });
}

void AlarmPanel::show(const presenter::AlarmBook& book, bool may_act) {
  if (book.revision() == shown_revision_ && may_act == shown_may_act_) return;
  shown_revision_ = book.revision();
  shown_may_act_ = may_act;
  const QString signed_out = tr("Sign in to acknowledge or shelve");
  const std::vector<const presenter::Alarm*> alarms = book.list();
  const std::size_t waiting = book.unacknowledged();
  summary_->setText(
      alarms.empty()
          ? tr("No alarm")
          : tr("%1 waiting for acknowledgement · %2 listed").arg(waiting).arg(alarms.size()));
  acknowledge_all_->setEnabled(waiting > 0 && may_act);
  acknowledge_all_->setToolTip(may_act ? QString() : signed_out);
  table_->setRowCount(static_cast<int>(alarms.size()));
  for (int r = 0; r < static_cast<int>(alarms.size()); ++r) {
    const presenter::Alarm& a = *alarms[static_cast<std::size_t>(r)];
    QString state = QString::fromStdString(presenter::shownAlarmState(a.state));
    if (a.shelved_until) {
      state = tr("%1 · shelved by %2").arg(state, QString::fromStdString(a.shelved_by));
    }
    if (a.occurrences > 1) state = tr("%1 · %2 times").arg(state, QString::number(a.occurrences));
    setTableRow(table_, r,
                {QString::fromStdString(presenter::shownAlarmPriority(a.condition.priority)),
                 QString::fromStdString(a.condition.text), state,
                 QString::fromStdString(presenter::localTimeOfDay(a.raised_utc, false)),
                 acknowledgedText(a), QString()},
                rowColour(a));
    QFont font = table_->item(r, 1)->font();
    const bool unacknowledged = a.state == presenter::AlarmState::Unacknowledged ||
                                a.state == presenter::AlarmState::ClearedUnacknowledged;
    font.setBold(unacknowledged);
    for (int c = 0; c < 5; ++c) table_->item(r, c)->setFont(font);
    const QString key = QString::fromStdString(a.condition.key);
    const bool active = a.state == presenter::AlarmState::Unacknowledged ||
                        a.state == presenter::AlarmState::Acknowledged;
    const bool may_shelve = active && !a.condition.safety && !a.shelved_until;
    const std::string signature = a.condition.key + "|" + (unacknowledged ? "a" : "") + "|" +
                                  (may_shelve ? "s" : "") + "|" + (may_act ? "m" : "");
    if (static_cast<std::size_t>(r) < row_actions_.size() &&
        row_actions_[static_cast<std::size_t>(r)] == signature) {
      continue;  // the same buttons: kept
    }
    if (static_cast<std::size_t>(r) >= row_actions_.size()) row_actions_.resize(r + 1);
    row_actions_[static_cast<std::size_t>(r)] = signature;
    QWidget* actions = nullptr;
    if (unacknowledged || may_shelve) {
      actions = new QWidget(table_);
      auto* row = new QHBoxLayout(actions);
      row->setContentsMargins(2, 2, 2, 2);
      if (unacknowledged) {
        auto* ack = new QPushButton(tr("Acknowledge"), actions);
        ack->setObjectName("acknowledge:" + key);
        ack->setEnabled(may_act);
        ack->setToolTip(may_act ? QString() : signed_out);
        connect(ack, &QPushButton::clicked, this, [this, key] { emit acknowledgeRequested(key); });
        row->addWidget(ack);
      }
      if (may_shelve) {
        auto* shelve = new QPushButton(tr("Shelve 10 min"), actions);
        shelve->setObjectName("shelve:" + key);
        shelve->setEnabled(may_act);
        shelve->setToolTip(may_act ? QString() : signed_out);
        connect(shelve, &QPushButton::clicked, this, [this, key] { emit shelveRequested(key); });
        row->addWidget(shelve);
      }
    }
    table_->setCellWidget(r, 5, actions);  // replaces (and deletes) the row's old buttons
  }
  row_actions_.resize(alarms.size());
  table_->resizeColumnToContents(5);
  table_->resizeRowsToContents();
}

void AlarmPanel::setHornStatus(const QString& status) {
  horn_->setText(tr("Alarm tones: %1").arg(status));
}

AlarmHorn::AlarmHorn(bool muted, QObject* parent)
    : QObject(parent), muted_(muted || std::getenv("APSCR_MUTE_ALARMS") != nullptr) {
  if (muted_) {
    status_ = QCoreApplication::translate("Alarms", "muted");
    return;
  }
  QAudioFormat format;
  format.setSampleRate(kToneRate);
  format.setChannelCount(1);
  format.setSampleSize(16);
  format.setCodec("audio/pcm");
  format.setByteOrder(QAudioFormat::LittleEndian);
  format.setSampleType(QAudioFormat::SignedInt);
  const QAudioDeviceInfo device = QAudioDeviceInfo::defaultOutputDevice();
  if (device.isNull() || !device.isFormatSupported(format)) {
    status_ =
        QCoreApplication::translate("Alarms", "no audio output device: alarms are not audible");
    return;
  }
  status_ = device.deviceName();
  output_ = new QAudioOutput(device, format, this);
  buffer_ = new QBuffer(this);
  connect(output_, &QAudioOutput::stateChanged, this, [this](QAudio::State s) {
    if (s == QAudio::IdleState && current_) play();  // the loop again, until acknowledged
  });
}

AlarmHorn::~AlarmHorn() {
  if (output_ != nullptr) output_->stop();
}

void AlarmHorn::sound(std::optional<presenter::AlarmPriority> priority) {
  if (priority == current_) return;
  current_ = priority;
  if (output_ == nullptr) return;
  output_->stop();
  if (current_) play();
}

void AlarmHorn::play() {
  const std::vector<std::int16_t> pcm = presenter::alarmTone(*current_, kToneRate);
  buffer_->close();
  buffer_->setData(reinterpret_cast<const char*>(pcm.data()),
                   static_cast<int>(pcm.size() * sizeof(std::int16_t)));
  buffer_->open(QIODevice::ReadOnly);
  output_->start(buffer_);
}

}  // namespace apscr::app
