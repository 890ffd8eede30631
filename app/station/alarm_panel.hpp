#pragma once

#include "apscr/presenter/alarms.hpp"

#include <QObject>
#include <QString>
#include <QWidget>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

class QAudioOutput;
class QBuffer;
class QLabel;
class QPushButton;
class QTableWidget;

namespace apscr::app {

/// The alarm list (a dock of its own): those waiting for acknowledgement first, then the
/// acknowledged active ones, then the cleared history; each row with its priority, text,
/// state, when it was raised and who acknowledged it. An alarm waiting for acknowledgement has
/// its own "Acknowledge" button (one action, named "acknowledge:<key>"); an active non-safety
/// alarm a "Shelve 10 min" button; "Acknowledge all" on top.
class AlarmPanel : public QWidget {
  Q_OBJECT

 public:
  explicit AlarmPanel(QWidget* parent = nullptr);
  /// Redraws when the book changed since the last call. `may_act`: someone is signed in (or
  /// need not be) to acknowledge and shelve; otherwise the buttons are disabled.
  void show(const presenter::AlarmBook& book, bool may_act);
  /// What the alarm tones do here (AlarmHorn::status).
  void setHornStatus(const QString& status);

 signals:
  void acknowledgeRequested(const QString& key);
  void acknowledgeAllRequested();
  void shelveRequested(const QString& key);

 private:
  QLabel* summary_ = nullptr;
  QPushButton* acknowledge_all_ = nullptr;
  QTableWidget* table_ = nullptr;
  std::uint64_t shown_revision_ = ~0ULL;
  bool shown_may_act_ = false;
  /// Each row's buttons as drawn ("key|ack|shelve|may act"): a row whose buttons did not
  /// change keeps them, so a redraw between a press and its release does not lose the click.
  std::vector<std::string> row_actions_;
  QLabel* horn_ = nullptr;  ///< whether the tones sound here (muted, no device, ...)
};

/// The alarm tones: the pattern of the highest priority waiting for acknowledgement, looped
/// until none waits (presenter::alarmTone, on the default audio output through Qt Multimedia).
/// Muted (nothing opened) when asked, or when APSCR_MUTE_ALARMS is set (the tests).
class AlarmHorn : public QObject {
 public:
  explicit AlarmHorn(bool muted, QObject* parent = nullptr);
  ~AlarmHorn() override;
  AlarmHorn(const AlarmHorn&) = delete;
  AlarmHorn& operator=(const AlarmHorn&) = delete;
  /// What sounds now (nullopt: silence); called each refresh.
  void sound(std::optional<presenter::AlarmPriority> priority);
  /// What the horn sounds (or would, muted).
  [[nodiscard]] std::optional<presenter::AlarmPriority> sounding() const { return current_; }
  [[nodiscard]] bool muted() const { return muted_; }
  /// "muted", "no audio output device", or the device's name.
  [[nodiscard]] const QString& status() const { return status_; }

 private:
  void play();

  bool muted_;
  QString status_;
  std::optional<presenter::AlarmPriority> current_;
  QAudioOutput* output_ = nullptr;
  QBuffer* buffer_ = nullptr;
};

}  // namespace apscr::app
