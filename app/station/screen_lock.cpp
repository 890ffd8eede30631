#include "screen_lock.hpp"

#include <QDBusConnection>
#include <QDBusError>
#include <QFileInfo>
#include <QtGlobal>

namespace apscr::app {

ScreenLockWatch::ScreenLockWatch(QObject* parent) : QObject(parent) {
  // Only a bus that is there: without one, libdbus would try to start one by itself.
  const QString runtime = qEnvironmentVariable("XDG_RUNTIME_DIR");
  if (qEnvironmentVariableIsEmpty("DBUS_SESSION_BUS_ADDRESS") &&
      (runtime.isEmpty() || !QFileInfo::exists(runtime + "/bus"))) {
    why_ = tr("no session bus: a locked screen does not sign the operator out");
    return;
  }
  QDBusConnection bus = QDBusConnection::sessionBus();
  if (!bus.isConnected()) {
    why_ = tr("the session bus cannot be reached (%1): a locked screen does not sign the operator "
              "out")
               .arg(bus.lastError().message());
    return;
  }
  // Any sender: the screensaver is whichever the desktop runs.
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

}  // namespace apscr::app
