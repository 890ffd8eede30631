// apscr export: a recorded session turned into what other tools read: the fused trajectory in
// TUM format, the ceiling camera's frames as PNG, a time slice as a new MCAP file.
#include "apscr/link/session_export.hpp"
#include "apscr/recording/mcap_reader.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace apscr::cli {
namespace {

struct ExportOptions {
  std::string input;
  std::string tum;
  std::string frames_dir;
  std::string slice;  ///< "FROM:TO", seconds from the recording's first message
  std::string output;
  bool json = false;
};

struct Slice {
  double from_s = 0.0;
  double to_s = 0.0;
};

/// "FROM:TO" in seconds, both finite, FROM <= TO; nullopt with `why` otherwise.
std::optional<Slice> parseSlice(const std::string& text, std::string& why) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    why = "--slice " + text + ": FROM:TO, seconds from the recording's start (e.g. 10:25)";
    return std::nullopt;
  }
  try {
    std::size_t a = 0;
    std::size_t b = 0;
    Slice s{std::stod(text.substr(0, colon), &a), std::stod(text.substr(colon + 1), &b)};
    if (a != colon || b != text.size() - colon - 1 || !std::isfinite(s.from_s) ||
        !std::isfinite(s.to_s) || s.from_s < 0.0 || s.to_s < s.from_s) {
      why = "--slice " + text + ": FROM and TO are seconds, 0 <= FROM <= TO";
      return std::nullopt;
    }
    return s;
  } catch (const std::exception&) {
    why = "--slice " + text + ": FROM and TO are numbers of seconds";
    return std::nullopt;
  }
}

/// The fused trajectory as TUM lines: "time x y z qx qy qz qw" (the robot's clock in seconds,
/// the plant frame in metres, the heading as a rotation about z).
int writeTum(const recording::McapReader& reader, const ExportOptions& o, nlohmann::json& out) {
  std::error_code ec;
  if (std::filesystem::equivalent(o.tum, o.input, ec)) {
    std::cerr << "apscr export: --tum " << o.tum << " is the recording itself\n";
    return kExitBadInput;
  }
  std::ofstream file(o.tum);
  if (!file) {
    std::cerr << "apscr export: --tum " << o.tum << ": cannot be written\n";
    return kExitBadInput;
  }
  file << "# APSCR fused pose (apscr_pose) of " << o.input << ": robot clock s, x y z m, q\n";
  char line[160];
  const auto count = link::forEachRecordedPose(reader, [&](const link::RecordedPose& p) {
    const double half = p.pose.pose.yaw_rad / 2.0;
    std::snprintf(line, sizeof(line), "%.9f %.6f %.6f 0 0 0 %.9f %.9f\n",
                  static_cast<double>(p.robot_ns) * 1e-9, p.pose.pose.x_m, p.pose.pose.y_m,
                  std::sin(half), std::cos(half));
    file << line;
    return true;
  });
  if (!count.ok()) {
    std::cerr << "apscr export: " << count.status().message() << "\n";
    return 1;
  }
  file.close();
  if (!file) {
    std::cerr << "apscr export: --tum " << o.tum << ": writing failed\n";
    return 1;
  }
  out["tum"] = {{"file", o.tum}, {"poses", count->handed}, {"undecodable", count->undecodable}};
  return kExitOk;
}

/// Each ceiling camera frame as an 8-bit grey PNG named by its robot clock stamp.
int writeFrames(const recording::McapReader& reader, const ExportOptions& o, nlohmann::json& out) {
  std::error_code ec;
  std::filesystem::create_directories(o.frames_dir, ec);
  if (!std::filesystem::is_directory(o.frames_dir, ec)) {
    std::cerr << "apscr export: --frames " << o.frames_dir << ": not a folder we can make\n";
    return kExitBadInput;
  }
  std::uint64_t total = 0;
  const recording::FileSummary& s = reader.summary();
  for (const auto& [id, c] : s.channels) {
    const auto n = s.statistics.channel_message_counts.find(id);
    if (c.topic == "apscr_camera_frame" && n != s.statistics.channel_message_counts.end()) {
      total += n->second;
    }
  }
  std::uint64_t written = 0;
  std::string failed;
  const auto count =
      link::forEachRecordedFrame(reader, [&](const link::FrameSample& f, recording::TimeNs) {
        const cv::Mat image(f.height, f.width, CV_8UC1,
                            const_cast<std::uint8_t*>(f.pixels.data()));  // read only
        const std::filesystem::path path = std::filesystem::path(o.frames_dir) /
                                           ("ceiling-" + std::to_string(f.robot_ns) + ".png");
        if (!cv::imwrite(path.string(), image)) {
          failed = path.string();
          return false;
        }
        ++written;
        app::showProgress("frames", static_cast<std::size_t>(written),
                          static_cast<std::size_t>(std::max(total, written)), path.filename());
        return true;
      });
  if (!count.ok()) {
    std::cerr << "apscr export: " << count.status().message() << "\n";
    return 1;
  }
  if (!failed.empty()) {
    std::cerr << "apscr export: " << failed << ": the PNG could not be written\n";
    return 1;
  }
  out["frames"] = {
      {"folder", o.frames_dir}, {"written", written}, {"undecodable", count->undecodable}};
  return kExitOk;
}

/// The messages between FROM and TO into a new MCAP file.
int writeSlice(const recording::McapReader& reader, const ExportOptions& o, const Slice& slice,
               nlohmann::json& out) {
  const recording::Statistics& stats = reader.summary().statistics;
  const recording::TimeNs start = stats.message_start_time;
  const auto at = [start](double s) {
    return start + static_cast<recording::TimeNs>(std::llround(s * 1e9));
  };
  if (stats.message_count == 0 || at(slice.from_s) > stats.message_end_time) {
    std::cerr << "apscr export: --slice " << o.slice << ": nothing in it, the recording's messages "
              << "span " << static_cast<double>(stats.message_end_time - start) * 1e-9 << " s\n";
    return kExitBadInput;
  }
  recording::RecoverReport report;
  const core::Status st = recording::copySlice(
      o.input, o.output, at(slice.from_s), at(slice.to_s), &report,
      [](double f) { app::showProgress("slice", static_cast<std::size_t>(f * 100.0), 100, ""); });
  if (!st.ok()) {
    std::cerr << "apscr export: " << st.message() << "\n";
    return st.code() == core::ErrorCode::InvalidArgument ? kExitBadInput : 1;
  }
  app::showProgress("slice", 100, 100, "");
  nlohmann::json damage = nlohmann::json::array();
  for (const recording::Damage& d : report.damage) damage.push_back(d.what);
  out["slice"] = {{"file", o.output},
                  {"from_s", slice.from_s},
                  {"to_s", slice.to_s},
                  {"messages", report.messages},
                  {"channels", report.channels},
                  {"damage", std::move(damage)}};
  return kExitOk;
}

int runExport(const ExportOptions& o) {
  std::string why;
  std::optional<Slice> slice;
  if (!o.slice.empty()) {
    slice = parseSlice(o.slice, why);
    if (!slice) {
      std::cerr << "apscr export: " << why << "\n";
      return kExitBadInput;
    }
    if (o.output.empty()) {
      std::cerr << "apscr export: --slice needs -o OUT.mcap\n";
      return kExitBadInput;
    }
  }
  if (o.tum.empty() && o.frames_dir.empty() && !slice) {
    std::cerr << "apscr export: nothing to export: give --tum, --frames or --slice (see --help)\n";
    return kExitBadInput;
  }
  auto reader = recording::McapReader::open(o.input);
  if (!reader.ok()) {
    std::cerr << "apscr export: " << reader.status().message() << "\n";
    return kExitBadInput;
  }
  nlohmann::json out = {{"recording", o.input}};
  for (const recording::Damage& d : reader->summary().damage) {
    std::cerr << "apscr export: " << o.input << ": " << d.what << " (what is intact is exported)\n";
  }
  if (!o.tum.empty()) {
    if (const int rc = writeTum(*reader, o, out); rc != kExitOk) return rc;
  }
  if (!o.frames_dir.empty()) {
    if (const int rc = writeFrames(*reader, o, out); rc != kExitOk) return rc;
  }
  if (slice) {
    if (const int rc = writeSlice(*reader, o, *slice, out); rc != kExitOk) return rc;
  }
  if (o.json) {
    std::cout << out.dump() << "\n";
  } else {
    if (out.contains("tum")) {
      std::cout << "trajectory: " << out["tum"]["poses"] << " poses in " << o.tum << "\n";
    }
    if (out.contains("frames")) {
      std::cout << "frames:     " << out["frames"]["written"] << " PNG in " << o.frames_dir << "\n";
    }
    if (out.contains("slice")) {
      std::cout << "slice:      " << out["slice"]["messages"] << " messages in " << o.output
                << "\n";
    }
  }
  return kExitOk;
}

}  // namespace

void addExportCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Turns a recorded session into what other tools read: the fused trajectory in TUM format\n"
      "(for apscr evaluate and the TUM tools), the ceiling camera's frames as PNG (as the link\n"
      "carried them), and a time slice as a new, indexed MCAP file written as our recordings are\n"
      "(every schema, channel and metadata record kept). A damaged file is said so and what is\n"
      "intact is exported. A progress bar on a terminal; --json for one summary line.\n\n"
      "Examples:\n"
      "  apscr export cut.mcap --tum fused.txt\n"
      "  apscr export cut.mcap --frames frames/\n"
      "  apscr export cut.mcap --slice 120:180 -o preheat.mcap\n"
      "  apscr export cut.mcap --tum fused.txt --frames frames/ --json | jq .frames.written\n");
  cmd->add_option("recording", options->input, "the MCAP file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--tum", options->tum,
                  "write the fused trajectory (apscr_pose) here, TUM format");
  cmd->add_option("--frames", options->frames_dir,
                  "write the ceiling camera's frames (apscr_camera_frame) here as PNG");
  cmd->add_option("--slice", options->slice,
                  "FROM:TO seconds from the recording's first message: those messages into -o");
  cmd->add_option("-o,--output", options->output, "the slice's MCAP file");
  cmd->add_flag("--json", options->json, "one JSON line saying what was written");
  cmd->callback([options, &exit_code] { exit_code = runExport(*options); });
}

}  // namespace apscr::cli
