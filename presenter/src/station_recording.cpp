#include "apscr/presenter/station_recording.hpp"

#include "apscr/core/text.hpp"
#include "apscr/recording/retention.hpp"

#include <cstdio>
#include <ctime>
#include <system_error>

namespace apscr::presenter {

namespace {
std::string fmt(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string localClock() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  localtime_r(&now, &tm);
  char text[16];
  std::strftime(text, sizeof text, "%H:%M", &tm);
  return text;
}
}  // namespace

std::string StationRecording::utcStamp() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()) %
                  std::chrono::seconds(1);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%d-%H%M%S", &tm);
  char out[40];
  std::snprintf(out, sizeof out, "%s-%03d", text, static_cast<int>(ms.count()));
  return out;
}

StationRecording::StationRecording(StationRecordingOptions options,
                                   std::function<std::string()> wall_stamp)
    : options_(std::move(options)), wall_stamp_(std::move(wall_stamp)) {
  prune();  // what earlier sessions left beyond the limits goes now
}

StationRecording::~StationRecording() { stop(); }

void StationRecording::prune() {
  if (options_.dir.empty()) return;
  const auto report = recording::pruneRecordings(
      options_.dir,
      {options_.max_bytes, std::chrono::duration_cast<std::chrono::seconds>(options_.max_age)},
      std::filesystem::file_time_type::clock::now(),
      // The file being recorded, or the one just finished: never removed by its own limits.
      file_.empty() ? std::filesystem::path{} : std::filesystem::path(file_));
  if (!report.ok()) {
    folder_text_ = report.status().message();
    return;
  }
  const auto gb = [](std::uint64_t bytes) { return static_cast<double>(bytes) / 1e9; };
  std::string limits;
  if (options_.max_bytes > 0) limits += fmt("%.1f GB", gb(options_.max_bytes));
  if (options_.max_age.count() > 0) {
    limits +=
        (limits.empty() ? "" : ", ") + text::arg(text::translate("Recording", "%1 days"),
                                                 {std::to_string(options_.max_age.count() / 24)});
  }
  std::string text = text::arg(
      text::translate("Recording",
                      "Folder: %1 recordings, %2 GB (kept within %3, oldest removed first)"),
      {std::to_string(report->kept_files), fmt("%.2f", gb(report->kept_bytes)),
       limits.empty() ? text::translate("Recording", "no limit") : limits});
  if (!report->removed.empty()) {
    // Said until something else is removed, so it is not gone before the operator looks.
    std::string names;
    for (const auto& p : report->removed)
      names += (names.empty() ? "" : ", ") + p.filename().string();
    removed_text_ = text::arg(
        text::translate("Recording", "removed %1 (%2 MB): %3 (at %4)"),
        {std::to_string(report->removed.size()),
         fmt("%.1f", static_cast<double>(report->removed_bytes) / 1e6), names, localClock()});
  }
  if (!removed_text_.empty()) text += "; " + removed_text_;
  for (const std::string& f : report->failures)
    text += "; " + text::arg(text::translate("Recording", "cannot remove %1"), {f});
  folder_text_ = text;
}

core::Status StationRecording::start(bool automatic) {
  if (options_.dir.empty()) {
    return {core::ErrorCode::Refused,
            text::translate("Recording",
                            "no recordings folder: start the station with --recordings DIR")};
  }
  if (recorder_ != nullptr) {
    return {core::ErrorCode::Refused,
            text::arg(text::translate("Recording", "a recording runs already: %1"), {file_})};
  }
  error_.clear();
  std::error_code ec;
  std::filesystem::create_directories(options_.dir, ec);
  prune();
  const std::filesystem::path path =
      options_.dir / ((automatic ? "cut-" : "session-") + wall_stamp_() + ".mcap");
  link::RecorderOptions ro;
  ro.path = path.string();
  ro.camera_file_reader = options_.camera_file_reader;
  ro.landmark_map_reader = options_.landmark_map_reader;
  ro.metadata.push_back({"session",
                         {{"station", options_.station},
                          {"started_by", automatic ? "autonomous cut" : "operator"},
                          {"dds_partition", options_.link.partition},
                          {"dds_domain", std::to_string(options_.link.domain_id)}}});
  try {
    link::LinkConfig rc = options_.link;
    rc.identity = options_.station + "-recorder";
    auto recorder = std::make_unique<link::SessionRecorder>(rc, ro);
    if (core::Status s = recorder->start(); !s.ok()) {
      error_ = s.message();
      return s;
    }
    recorder_ = std::move(recorder);
    automatic_ = automatic;
    file_ = path.string();
  } catch (const link::LinkError& e) {
    error_ = e.what();
    return {core::ErrorCode::Unavailable, error_};
  }
  return {};
}

void StationRecording::stop() {
  if (recorder_ == nullptr) return;
  if (core::Status s = recorder_->stop(); !s.ok()) error_ = s.message();
  recorder_.reset();
  automatic_ = false;
  prune();
}

void StationRecording::update(bool automatic_on, std::optional<core::Mode> live_mode,
                              core::SteadyTime now) {
  if (automatic_on) {
    // The live robot's mode, also while a recording is reviewed: a cut that starts is recorded.
    switch (auto_record_.update(live_mode, recorder_ != nullptr, automatic_, now)) {
      case widgets::model::RecordAction::StartAutomatic:
        (void)start(true);
        break;  // error_ says it
      case widgets::model::RecordAction::StopAutomatic: stop(); break;
      case widgets::model::RecordAction::None: break;
    }
  }
  if (recorder_ != nullptr && !recorder_->recording()) stop();  // it failed: error() says why
}

std::string StationRecording::statusText() const {
  std::string text;
  if (!error_.empty()) {
    text = text::arg(text::translate("Recording", "Recording failed: %1"), {error_});
  } else if (recorder_ != nullptr) {
    const link::RecorderStats st = recorder_->stats();
    const std::string name = std::filesystem::path(file_).filename().string();
    const std::string messages = std::to_string(st.messages);
    const std::string megabytes = fmt("%.1f", static_cast<double>(st.bytes) / 1e6);
    text = automatic_
               ? text::arg(text::translate("Recording",
                                           "Recording %1 (autonomous cut): %2 messages, %3 MB"),
                           {name, messages, megabytes})
               : text::arg(text::translate("Recording", "Recording %1: %2 messages, %3 MB"),
                           {name, messages, megabytes});
  } else {
    text = file_.empty()
               ? text::translate("Recording", "Not recording")
               : text::arg(text::translate("Recording", "Not recording; last: %1"), {file_});
  }
  if (!folder_text_.empty()) text += "\n" + folder_text_;
  return text;
}

core::Status StationRecording::note(const std::string& json_object) {
  if (recorder_ == nullptr) return {};
  return recorder_->note(json_object);
}

}  // namespace apscr::presenter
