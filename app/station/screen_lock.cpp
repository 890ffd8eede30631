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
  // What is not watched is said whatever else is (the operator line's tooltip).
  const auto say = [this](const QString& why) {
    why_ += (why_.isEmpty() ? QString() : QStringLiteral("\n")) + why;
  };
  // logind's Lock of this session, from logind's own name on the system bus (only systemd may
  // own it there): a lock without a screensaver (loginctl lock-session, a lid, a policy).
  const QString session = qEnvironmentVariable("XDG_SESSION_ID");
  if (session.isEmpty()) {
    say(tr("no desktop session (XDG_SESSION_ID): a lock through logind is not noticed"));
  } else if (QDBusConnection system = QDBusConnection::systemBus(); !system.isConnected()) {
    say(tr("no system bus: a lock through logind is not noticed"));
  } else if (!system.connect("org.freedesktop.login1", logindSessionPath(session),
                             "org.freedesktop.login1.Session", "Lock", this,
                             SLOT(sessionLocked()))) {
    say(tr("logind's Lock cannot be watched: a lock through logind is not noticed"));
  } else {
    watching_ = true;
  }
  // Only a bus that is there: without one, libdbus would try to start one by itself.
  const QString runtime = qEnvironmentVariable("XDG_RUNTIME_DIR");
  if (qEnvironmentVariableIsEmpty("DBUS_SESSION_BUS_ADDRESS") &&
      (runtime.isEmpty() || !QFileInfo::exists(runtime + "/bus"))) {
    say(tr("no session bus: the screensaver's lock is not noticed"));
    return;
  }
  QDBusConnection bus = QDBusConnection::sessionBus();
  if (!bus.isConnected()) {
    say(tr("the session bus cannot be reached (%1): the screensaver's lock is not noticed")
            .arg(bus.lastError().message()));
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
  bool screensaver = false;
  for (const auto& s : sources) {
    screensaver |= bus.connect(s.service, s.path, s.interface, "ActiveChanged", this,
                               SLOT(activeChanged(bool)));
  }
  if (!screensaver) say(tr("the screensaver's signals cannot be watched on the session bus"));
  watching_ |= screensaver;
}

void ScreenLockWatch::activeChanged(bool active) {
  if (active) emit locked();
}

void ScreenLockWatch::sessionLocked() { emit locked(); }

}  // namespace apscr::app
