#include "screen_lock.hpp"

#include <QDBusConnection>
#include <QDBusError>
#include <QFileInfo>
#include <QtGlobal>

namespace apscr::app {

QString logindSessionPath(const QString& id) {
  QString path = QStringLiteral("/org/freedesktop/login1/session/");
  if (id.isEmpty()) return path + QLatin1Char('_');
  const QByteArray bytes = id.toUtf8();
  for (int i = 0; i < bytes.size(); ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (alnum && !(i == 0 && c >= '0' && c <= '9')) {
      path += QLatin1Char(static_cast<char>(c));
    } else {
      path += QStringLiteral("_%1").arg(c, 2, 16, QLatin1Char('0'));
    }
  }
  return path;
}

ScreenLockWatch::ScreenLockWatch(QObject* parent) : QObject(parent) {
  // logind's Lock of this session, from logind's own name on the system bus (only systemd may
  // own it there): a lock without a screensaver (loginctl lock-session, a lid, a policy).
  const QString session = qEnvironmentVariable("XDG_SESSION_ID");
  if (!session.isEmpty()) {
    QDBusConnection system = QDBusConnection::systemBus();
    if (system.isConnected()) {
      watching_ |=
          system.connect("org.freedesktop.login1", logindSessionPath(session),
                         "org.freedesktop.login1.Session", "Lock", this, SLOT(sessionLocked()));
    }
  }
  // Only a bus that is there: without one, libdbus would try to start one by itself.
  const QString runtime = qEnvironmentVariable("XDG_RUNTIME_DIR");
  if (qEnvironmentVariableIsEmpty("DBUS_SESSION_BUS_ADDRESS") &&
      (runtime.isEmpty() || !QFileInfo::exists(runtime + "/bus"))) {
    if (!watching_) why_ = tr("no session bus: a locked screen does not sign the operator out");
    return;
  }
  QDBusConnection bus = QDBusConnection::sessionBus();
  if (!bus.isConnected()) {
    if (!watching_) {
      why_ = tr("the session bus cannot be reached (%1): a locked screen does not sign the "
                "operator out")
                 .arg(bus.lastError().message());
    }
    return;
  }
  // From the screensaver's own name on the bus only (Qt filters on who owns it), so another
  // client cannot sign the operator out by speaking for it.
  const struct {
    const char* service;
    const char* path;
    const char* interface;
  } sources[] = {{"org.freedesktop.ScreenSaver", "/org/freedesktop/ScreenSaver",
                  "org.freedesktop.ScreenSaver"},
                 {"org.freedesktop.ScreenSaver", "/ScreenSaver", "org.freedesktop.ScreenSaver"},
                 {"org.gnome.ScreenSaver", "/org/gnome/ScreenSaver", "org.gnome.ScreenSaver"}};
  for (const auto& s : sources) {
    watching_ |= bus.connect(s.service, s.path, s.interface, "ActiveChanged", this,
                             SLOT(activeChanged(bool)));
  }
  if (!watching_) why_ = tr("the screensaver's signals cannot be watched on the session bus");
}

void ScreenLockWatch::activeChanged(bool active) {
  if (active) emit locked();
}

void ScreenLockWatch::sessionLocked() { emit locked(); }

}  // namespace apscr::app
