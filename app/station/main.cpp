// apscr-station: the operator's desktop station.
#include "apscr/core/version.hpp"
#include "apscr/link/link_config.hpp"
#include "finite_numbers.hpp"
#include "main_window.hpp"
#include "security_options.hpp"
#include "translations.hpp"
#include "version_flag.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <CLI/CLI.hpp>
#include <QApplication>
#include <QLocale>
#include <QPixmap>
#include <QScreen>
#include <QSettings>
#include <QSurfaceFormat>
#include <QTimer>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App cli{
      "apscr-station: the APSCR operator station.\n\n"
      "Examples:\n"
      "  apscr-station                       join the robot on the default loopback link\n"
      "  apscr-station --domain 7            join the robot of DDS domain 7\n"
      "  apscr-station --recordings /data/cuts   every autonomous cut recorded there\n"
      "  apscr-station --recordings-max-gb 50 --recordings-max-days 90\n"
      "  apscr-station --review ~/apscr-recordings/cut-20261215-101500-000.mcap\n"
      "  apscr-station --screenshot s.png --quit-after 8\n"
      "  apscr-station --language ko          the station in Korean (saved for the next start)\n",
      "apscr-station"};
  apscr::app::addVersionFlag(cli, "apscr-station");
  apscr::link::LinkConfig config;
  double quit_after_s = 0.0;
  apscr::app::StationOptions station;
  if (const char* home = std::getenv("HOME")) {
    station.recordings_dir = std::filesystem::path(home) / "apscr-recordings";
  }
  bool no_auto_record = false;
  std::string screenshot;
  cli.add_option("--domain", config.domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  cli.add_option("--partition", config.partition, "DDS partition")->capture_default_str();
  apscr::app::addSecurityOptions(&cli, config);
  cli.add_option(
      "--dds-config", config.dds_config,
      "Cyclone DDS configuration file (default: $CYCLONEDDS_URI, else resources/dds/loopback.xml)");
  cli.add_option("--recordings", station.recordings_dir,
                 "folder for recordings (default ~/apscr-recordings)");
  double max_gb = static_cast<double>(station.recordings_max_bytes) / 1e9;
  int max_days = static_cast<int>(station.recordings_max_age.count() / 24);
  cli.add_option("--recordings-max-gb", max_gb,
                 "the recordings folder's size limit: beyond it the oldest recordings are "
                 "removed (0: no limit)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  cli.add_option("--recordings-max-days", max_days,
                 "recordings older than this are removed (0: kept for ever)")
      ->capture_default_str()
      ->check(CLI::Range(0, 36500));
  cli.add_flag("--no-auto-record", no_auto_record, "do not record every autonomous cut by itself");
  bool no_sign_in = false;
  cli.add_option("--operator", station.operator_name,
                 "sign this operator in at start (else only the emergency stop works until "
                 "someone signs in)");
  cli.add_flag("--no-sign-in", no_sign_in,
               "commands need nobody signed in: the station's identity stands for its "
               "operator (a demonstration, a test bench)");
  bool mute_alarms = false;
  cli.add_flag("--mute-alarms", mute_alarms,
               "no alarm tones (they still flash and wait for acknowledgement); for a desk "
               "without speakers, or a demonstration");
  std::string language;
  cli.add_option("--language", language,
                 "the station's language: en, ko, or system (the desktop's language); kept for "
                 "the next start (default: the last one chosen, else system)")
      ->check(CLI::IsMember({"en", "ko", "system"}));
  cli.add_option("--review", station.review_file, "open this recording for review at start")
      ->check(CLI::ExistingFile);
  cli.add_option("--quit-after", quit_after_s, "quit after this many seconds (0: run until closed)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--screenshot", screenshot,
                 "save a PNG of the window just before --quit-after ends");
  apscr::app::refuseNonFiniteNumbers(cli);
  CLI11_PARSE(cli, argc, argv);
  if (config.identity.empty()) config.identity = apscr::link::defaultIdentity("station");
  station.auto_record = !no_auto_record && !station.recordings_dir.empty();
  station.recordings_max_bytes = static_cast<std::uint64_t>(max_gb * 1e9);
  station.recordings_max_age = std::chrono::hours(24 * max_days);
  station.keep_layout = true;
  station.alarm_tones = !mute_alarms;
  station.require_sign_in = !no_sign_in;

  // VTK's widget needs its surface format before the QApplication exists.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  {
    QSettings settings("APSCR", "apscr-station");
    if (!language.empty()) settings.setValue("language", QString::fromStdString(language));
    const QString chosen = apscr::app::chooseLanguage(
        settings.value("language", "system").toString(), QLocale::system().uiLanguages());
    if (!apscr::app::installTranslations(app, chosen.isEmpty() ? QString("en") : chosen)) {
      std::fprintf(stderr, "apscr-station: the %s translation does not load; English is shown\n",
                   chosen.toStdString().c_str());
    }
  }
  try {
    apscr::app::MainWindow window(config, station);
    window.show();
    if (quit_after_s > 0.0) {
      QTimer::singleShot(static_cast<int>(quit_after_s * 1000.0), &window, [&] {
        // From the X server, so the map's own (OpenGL) window is in the picture too.
        QScreen* screen = window.screen();
        const QPixmap shot = screen != nullptr ? screen->grabWindow(window.winId()) : window.grab();
        if (!screenshot.empty() && !shot.save(QString::fromStdString(screenshot))) {
          std::fprintf(stderr, "apscr-station: cannot write %s\n", screenshot.c_str());
        }
        app.quit();
      });
    }
    return QApplication::exec();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apscr-station: %s\n", e.what());
    return 2;
  }
}
