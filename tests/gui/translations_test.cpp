// The station's shipped translations: complete against the code (Qt's own lupdate run on the
// sources finds nothing new), every text translated with the same placeholders, and installed
// into the running program (Qt's texts and the Qt-free presenter's alike).
#include "translations.hpp"
#include "apscr/core/text.hpp"

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QXmlStreamReader>
#include <algorithm>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace apscr {
namespace {

struct Message {
  QString context;
  QString source;
  QStringList translations;  // one, or one per plural form
  QString type;              // "", "unfinished", "vanished", "obsolete"
};

std::vector<Message> readTs(const QString& path, QString* error) {
  std::vector<Message> out;
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    *error = path + ": " + file.errorString();
    return out;
  }
  QXmlStreamReader xml(&file);
  QString context;
  while (!xml.atEnd()) {
    xml.readNext();
    if (!xml.isStartElement()) continue;
    if (xml.name() == QLatin1String("name")) {
      context = xml.readElementText();
    } else if (xml.name() == QLatin1String("message")) {
      Message m;
      m.context = context;
      while (!(xml.isEndElement() && xml.name() == QLatin1String("message")) && !xml.atEnd()) {
        xml.readNext();
        if (!xml.isStartElement()) continue;
        if (xml.name() == QLatin1String("source")) {
          m.source = xml.readElementText();
        } else if (xml.name() == QLatin1String("translation")) {
          m.type = xml.attributes().value(QLatin1String("type")).toString();
          const bool numerus = xml.attributes().value(QLatin1String("numerus")) == "yes";
          if (!numerus) {
            m.translations << xml.readElementText();
          } else {
            while (!(xml.isEndElement() && xml.name() == QLatin1String("translation"))) {
              xml.readNext();
              if (xml.isStartElement() && xml.name() == QLatin1String("numerusform"))
                m.translations << xml.readElementText();
            }
          }
        }
      }
      out.push_back(std::move(m));
    }
  }
  if (xml.hasError()) *error = path + ": " + xml.errorString();
  return out;
}

// The placeholders a text carries: Qt's %1..%99 and %n, and any printf-like specifier, sorted.
QStringList placeholders(const QString& text) {
  // (No space flag in the printf form: "% of" is a percent sign before a word.)
  static const QRegularExpression re(
      QStringLiteral("%(?:[0-9]{1,2}|n|L[0-9]|[-+#0]*[0-9]*(?:\\.[0-9]+)?[diouxXeEfFgGsc])"));
  QStringList found;
  for (auto it = re.globalMatch(text); it.hasNext();) found << it.next().captured();
  found.sort();
  return found;
}

TEST(StationTranslations, EveryKoreanTextIsTranslatedWithTheSamePlaceholders) {
  QString error;
  const std::vector<Message> messages = readTs(QStringLiteral(APSCR_KOREAN_TS), &error);
  ASSERT_TRUE(error.isEmpty()) << error.toStdString();
  ASSERT_GT(messages.size(), 200u) << "the station shows far more texts than this";
  for (const Message& m : messages) {
    const std::string where = (m.context + " / \"" + m.source + "\"").toStdString();
    EXPECT_TRUE(m.type.isEmpty()) << where << ": " << m.type.toStdString();
    ASSERT_FALSE(m.translations.isEmpty()) << where;
    for (const QString& t : m.translations) {
      EXPECT_FALSE(t.trimmed().isEmpty()) << where << ": no translation";
      QStringList want = placeholders(m.source);
      QStringList have = placeholders(t);
      if (m.translations.size() > 1) {  // a plural form may spell its number out
        want.removeAll(QStringLiteral("%n"));
        have.removeAll(QStringLiteral("%n"));
      }
      EXPECT_EQ(have, want) << where << " -> \"" << t.toStdString() << "\"";
    }
  }
}

// Qt's own lupdate, run on the sources into a copy of the shipped file, adds nothing and drops
// nothing: every text the code shows is in the file (a new text without a translation fails
// here), and the file holds no text the code no longer has.
TEST(StationTranslations, TheShippedFileHoldsExactlyTheTextsTheCodeShows) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString copy = dir.filePath(QStringLiteral("apscr_station_ko.ts"));
  ASSERT_TRUE(QFile::copy(QStringLiteral(APSCR_KOREAN_TS), copy));
  QProcess lupdate;
  lupdate.setWorkingDirectory(QStringLiteral(APSCR_SOURCE_DIR));
  lupdate.setProcessChannelMode(QProcess::MergedChannels);
  lupdate.start(QStringLiteral(APSCR_LUPDATE), {"-locations",
                                                "none",
                                                "-no-obsolete",
                                                "-source-language",
                                                "en",
                                                "-target-language",
                                                "ko",
                                                "-I",
                                                "app/station",
                                                "-I",
                                                "widgets/include",
                                                "-I",
                                                "widgets/model/include",
                                                "-I",
                                                "presenter/include",
                                                "-I",
                                                "core/include",
                                                "app/station",
                                                "widgets",
                                                "presenter",
                                                "robot_link/src/session_review.cpp",
                                                "core/src",
                                                "-ts",
                                                copy});
  ASSERT_TRUE(lupdate.waitForFinished(120000));
  const QString said = QString::fromLocal8Bit(lupdate.readAll());
  ASSERT_EQ(lupdate.exitCode(), 0) << said.toStdString();
  QString error;
  const std::vector<Message> shipped = readTs(QStringLiteral(APSCR_KOREAN_TS), &error);
  const std::vector<Message> fresh = readTs(copy, &error);
  ASSERT_TRUE(error.isEmpty()) << error.toStdString();
  std::map<std::pair<QString, QString>, int> in_shipped;
  for (const Message& m : shipped) in_shipped[{m.context, m.source}] = 1;
  int missing = 0;
  for (const Message& m : fresh) {
    if (in_shipped.erase({m.context, m.source}) == 0) {
      ++missing;
      ADD_FAILURE() << "not in the shipped translations (run scripts/update_translations.sh and "
                       "translate it): "
                    << m.context.toStdString() << " / \"" << m.source.toStdString() << "\"";
    }
  }
  for (const auto& [key, one] : in_shipped) {
    ADD_FAILURE() << "no longer in the code (run scripts/update_translations.sh): "
                  << key.first.toStdString() << " / \"" << key.second.toStdString() << "\"";
  }
  EXPECT_EQ(missing, 0) << said.toStdString();
}

TEST(StationTranslations, KoreanIsInstalledForQtAndThePresenterAndRemovedAgain) {
  QCoreApplication* app = QCoreApplication::instance();
  ASSERT_TRUE(app::installTranslations(*app, QStringLiteral("ko")));
  // A text of the window's, and one of the Qt-free presenter's, come back in Korean.
  const QString start =
      QCoreApplication::translate("apscr::app::MainWindow", "Start autonomous cut");
  EXPECT_NE(start, QStringLiteral("Start autonomous cut"));
  EXPECT_TRUE(start.contains(QRegularExpression(QStringLiteral("[\\x{AC00}-\\x{D7A3}]"))))
      << start.toStdString();
  const std::string flame = text::translate("Torch", "Flame");
  EXPECT_NE(flame, "Flame");
  app::removeTranslations(*app);
  EXPECT_EQ(QCoreApplication::translate("apscr::app::MainWindow", "Start autonomous cut"),
            QStringLiteral("Start autonomous cut"));
  EXPECT_EQ(text::translate("Torch", "Flame"), "Flame");
  // English is the source: nothing to load, and it always works.
  EXPECT_TRUE(app::installTranslations(*app, QStringLiteral("en")));
  EXPECT_EQ(text::translate("Torch", "Flame"), "Flame");
  // A language the station does not have is refused, and what was installed is gone.
  ASSERT_TRUE(app::installTranslations(*app, QStringLiteral("ko")));
  EXPECT_EQ(app::installedLanguage(), "ko");
  EXPECT_FALSE(app::installTranslations(*app, QStringLiteral("fr")));
  EXPECT_EQ(app::installedLanguage(), "en");
  EXPECT_EQ(text::translate("Torch", "Flame"), "Flame");
  EXPECT_EQ(QCoreApplication::translate("apscr::app::MainWindow", "Start autonomous cut"),
            QStringLiteral("Start autonomous cut"));
}

TEST(StationTranslations, TheLanguageIsTheSettingOrElseTheSystemsFirstThatTheStationHas) {
  EXPECT_EQ(app::chooseLanguage("ko", {"en-US"}), "ko");
  EXPECT_EQ(app::chooseLanguage(" EN ", {"ko-KR"}), "en");
  EXPECT_EQ(app::chooseLanguage("", {"ko-KR", "en-US"}), "ko");
  EXPECT_EQ(app::chooseLanguage("system", {"de-DE", "ko_KR"}), "ko");
  EXPECT_EQ(app::chooseLanguage("", {"de-DE", "fr-FR"}), "en");
  EXPECT_EQ(app::chooseLanguage("", {}), "en");
  EXPECT_EQ(app::chooseLanguage("klingon", {"ko-KR"}), "") << "a setting not understood";
}

}  // namespace
}  // namespace apscr

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QCoreApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
