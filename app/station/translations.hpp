#pragma once

#include <QString>
#include <QStringList>

class QCoreApplication;
class QTranslator;

namespace apscr::app {

/// The languages the station ships ("en", the source, and "ko").
[[nodiscard]] QStringList stationLanguages();

/// The language to show for `setting` ("en", "ko", or "" / "system" for the system locale's
/// first language the station has, else English). Refuses (an empty string) any other setting.
[[nodiscard]] QString chooseLanguage(const QString& setting, const QStringList& ui_languages);

/// The station's texts in `language` ("en" or "ko"): its own translations (built from
/// resources/translations/ with the program) and Qt's for Qt's own dialogs, installed into
/// `app`, and the Qt-free presenter's texts routed through them (apscr::text). Call before the
/// window is built and before any other thread starts. Returns false, with nothing installed,
/// for a language the station does not have or a translation that does not load.
bool installTranslations(QCoreApplication& app, const QString& language);

/// The language installTranslations last installed ("en" before any).
[[nodiscard]] QString installedLanguage();

/// Removes what installTranslations put in (the GUI tests switch languages in one process).
void removeTranslations(QCoreApplication& app);

}  // namespace apscr::app
