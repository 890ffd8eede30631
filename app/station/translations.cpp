#include "translations.hpp"

#include "apscr/core/text.hpp"

#include <QCoreApplication>
#include <QLibraryInfo>
#include <QTranslator>

#include <memory>
#include <vector>

// The compiled translations are a Qt resource of this static library: the resource's
// initializer must be referenced, or the linker leaves it out.
static void initTranslationResource() { Q_INIT_RESOURCE(apscr_translations); }

namespace apscr::app {
namespace {

QString& current() {
  static QString language = QStringLiteral("en");
  return language;
}

std::vector<std::unique_ptr<QTranslator>>& installed() {
  static std::vector<std::unique_ptr<QTranslator>> translators;
  return translators;
}

// apscr::text's translator: Qt's lookup, or empty for "keep the English source".
std::string qtTranslate(const char* context, const char* source) {
  const QString shown = QCoreApplication::translate(context, source);
  if (shown == QString::fromUtf8(source)) return {};
  return shown.toStdString();
}

}  // namespace

QStringList stationLanguages() { return {QStringLiteral("en"), QStringLiteral("ko")}; }

QString chooseLanguage(const QString& setting, const QStringList& ui_languages) {
  const QString s = setting.trimmed().toLower();
  if (stationLanguages().contains(s)) return s;
  if (!s.isEmpty() && s != QLatin1String("system")) return {};
  for (const QString& l : ui_languages) {
    const QString primary = l.section(QLatin1Char('-'), 0, 0).section(QLatin1Char('_'), 0, 0);
    if (stationLanguages().contains(primary.toLower())) return primary.toLower();
  }
  return QStringLiteral("en");
}

bool installTranslations(QCoreApplication& app, const QString& language) {
  removeTranslations(app);
  if (!stationLanguages().contains(language)) return false;
  if (language == QLatin1String("en")) return true;  // the source texts (current() is "en")
  initTranslationResource();
  auto own = std::make_unique<QTranslator>();
  if (!own->load(QStringLiteral(":/i18n/apscr_station_%1.qm").arg(language))) return false;
  // Qt's own texts (the file dialog, standard buttons), when Debian's qttranslations5-l10n
  // is installed; the station's texts do not depend on them.
  auto qt = std::make_unique<QTranslator>();
  if (qt->load(QStringLiteral("qtbase_%1").arg(language),
               QLibraryInfo::location(QLibraryInfo::TranslationsPath))) {
    app.installTranslator(qt.get());
    installed().push_back(std::move(qt));
  }
  app.installTranslator(own.get());
  installed().push_back(std::move(own));
  text::setTranslator(&qtTranslate);
  current() = language;
  return true;
}

QString installedLanguage() { return current(); }

void removeTranslations(QCoreApplication& app) {
  text::setTranslator(nullptr);
  current() = QStringLiteral("en");
  for (const auto& t : installed()) app.removeTranslator(t.get());
  installed().clear();
}

}  // namespace apscr::app
