#pragma once
// The desktop's screen lock, watched on D-Bus: the screensaver's ActiveChanged(true) of
// freedesktop.org (KDE, Xfce, ...) or GNOME on the session bus, and logind's Lock of this
// session (loginctl lock-session, a lock without a screensaver) on the system bus. A station
// whose screen locks signs its operator out: the emergency stop stays live, nothing else is
// offered.

#include <QObject>
#include <QString>

namespace apscr::app {

/// logind's object path of session `id` (sd_bus_path_encode: "2" -> ".../session/_32").
[[nodiscard]] QString logindSessionPath(const QString& id);

class ScreenLockWatch : public QObject {
  Q_OBJECT

 public:
  explicit ScreenLockWatch(QObject* parent = nullptr);
  /// Whether the watch listens to any lock; what it does not notice, and why ("no session
  /// bus: ...", one line each), whatever else it watches.
  [[nodiscard]] bool watching() const { return watching_; }
  [[nodiscard]] const QString& why() const { return why_; }

 signals:
  /// The screen locked.
  void locked();

 private slots:
  void activeChanged(bool active);
  void sessionLocked();

 private:
  bool watching_ = false;
  QString why_;
};

}  // namespace apscr::app
