#pragma once

#include "apscr/core/robot_enums.hpp"
#include "apscr/core/time.hpp"
#include "apscr/link/link_config.hpp"
#include "apscr/link/session_recorder.hpp"
#include "apscr/widgets/model/auto_record.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace apscr::presenter {

struct StationRecordingOptions {
  /// Where recordings go; empty: recording is off.
  std::filesystem::path dir;
  /// What the folder keeps: its recordings' total size and age (0: no limit); beyond them the
  /// oldest are removed, at start and around every recording.
  std::uint64_t max_bytes = 20000000000ULL;
  std::chrono::hours max_age{24 * 30};
  /// The link the recorder joins (its identity gets "-recorder"), and the station's name in
  /// each file's metadata.
  link::LinkConfig link;
  std::string station;
  /// The robot's camera file read, for the recordings' Foxglove calibration channel.
  link::CameraFileReader camera_file_reader;
  /// The robot's landmark map read, for the landmarks of the recordings' Foxglove scene.
  link::LandmarkMapReader landmark_map_reader;
};

/// The station's recordings, one at a time: started by the operator, or by every autonomous
/// cut (from entering autonomous mode until AutoRecord's linger after leaving it), the folder
/// kept within its limits around each. Owns the recorder (its DDS reader and writing thread).
/// Qt-free; called from one thread. The wall clock names the files; the station's clock times
/// the linger.
class StationRecording {
 public:
  /// `wall_stamp` names a file ("20261224-130501-123", UTC); a test may fix it.
  explicit StationRecording(StationRecordingOptions options,
                            std::function<std::string()> wall_stamp = utcStamp);
  ~StationRecording();
  StationRecording(const StationRecording&) = delete;
  StationRecording& operator=(const StationRecording&) = delete;

  /// There is a folder to record into.
  [[nodiscard]] bool enabled() const { return !options_.dir.empty(); }
  /// Starts a recording (a "cut-" file when automatic, else "session-"); a refusal (no folder,
  /// one already running, the recorder could not start) is returned and said by error().
  core::Status start(bool automatic);
  /// Stops the recording (the file gets its summary); nothing when none runs.
  void stop();
  /// Each refresh: with automatic recording on, the live robot's mode (nullopt without a
  /// fresh state) starts and stops cut recordings; a recorder that failed is stopped (error()
  /// says why).
  void update(bool automatic_on, std::optional<core::Mode> live_mode, core::SteadyTime now);
  /// Keeps the folder within its limits (the file being recorded, or the last, stays).
  void prune();

  [[nodiscard]] bool recording() const { return recorder_ != nullptr; }
  /// A line of this station's journal into the recording (SessionRecorder::note); nothing
  /// while not recording. The recorder's refusal, if any.
  [[nodiscard]] core::Status note(const std::string& json_object);
  [[nodiscard]] bool automatic() const { return automatic_; }
  /// The file being recorded, or the last one finished (empty before any).
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& error() const { return error_; }
  /// What the folder holds and what was last removed (empty before the first prune).
  [[nodiscard]] const std::string& folderText() const { return folder_text_; }
  /// One line for the operator: "Recording session-....mcap: 120 messages, 1.2 MB",
  /// "Not recording; last: ...", or "Recording failed: ...".
  [[nodiscard]] std::string statusText() const;

  /// "yyyyMMdd-HHmmss-zzz" of the system clock, in UTC.
  static std::string utcStamp();

 private:
  StationRecordingOptions options_;
  std::function<std::string()> wall_stamp_;
  std::unique_ptr<link::SessionRecorder> recorder_;
  widgets::model::AutoRecord auto_record_;
  bool automatic_ = false;
  std::string file_;
  std::string error_;
  std::string folder_text_;
  std::string removed_text_;  ///< the last removal, said until the next one
};

}  // namespace apscr::presenter
