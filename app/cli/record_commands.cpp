// `apscr record`, `apscr info` and `apscr recover`: sessions in MCAP files.
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/core/version.hpp"
#include "apscr/link/session_player.hpp"
#include "apscr/link/session_recorder.hpp"
#include "apscr/recording/mcap_reader.hpp"
#include "camera_file_reader.hpp"
#include "commands.hpp"
#include "link_options.hpp"
#include "progress.hpp"

#include <nlohmann/json.hpp>

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

namespace apscr::cli {
namespace {

using nlohmann::json;
using recording::TimeNs;

constexpr int kExitDamaged = 1;

std::string utcText(TimeNs ns) {
  const auto secs = static_cast<std::time_t>(ns / 1'000'000'000ull);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[64];
  std::snprintf(out, sizeof out, "%s.%03uZ", buf,
                static_cast<unsigned>((ns / 1'000'000ull) % 1000));
  return out;
}

std::string megabytes(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return buf;
}

std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- record ---------------------------------------------------------------------------------

struct RecordOptions {
  LinkToolOptions common;
  std::string output;
  double duration_s = 0.0;
  double split_size_mb = 0.0;
  double split_duration_s = 0.0;
  std::string landmarks;
  int zstd_level = 3;
  bool json = false;
  bool force = false;
  bool no_foxglove = false;
};

/// An output file that is there already is kept unless told otherwise (nothing is lost by a
/// typo); empty when writing may go ahead.
std::string refuseToOverwrite(const std::string& path, bool force) {
  std::error_code ec;
  if (force || !std::filesystem::exists(path, ec)) return {};
  return path + " exists; pass --force to overwrite it";
}

/// With splitting, the numbered files ("run_000.mcap", ...) a recording to `path` would write:
/// the first one that is there already, or empty.
std::string existingSplitFile(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string stem = p.stem().string() + "_";
  const std::string ext = p.has_extension() ? p.extension().string() : ".mcap";
  const std::filesystem::path folder = p.parent_path().empty() ? "." : p.parent_path();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() != stem.size() + 3 + ext.size() || name.rfind(stem, 0) != 0 ||
        name.compare(name.size() - ext.size(), ext.size(), ext) != 0) {
      continue;
    }
    const std::string digits = name.substr(stem.size(), 3);
    if (std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return (p.parent_path() / name).string();
    }
  }
  return {};
}

int runRecord(RecordOptions o) {
  const bool split = o.split_duration_s > 0.0 || o.split_size_mb > 0.0;
  // Split, the recording never writes the name given, only its numbered files.
  std::string why = split ? std::string() : refuseToOverwrite(o.output, o.force);
  if (why.empty() && split && !o.force) {
    if (const std::string there = existingSplitFile(o.output); !there.empty()) {
      why = there + " exists (a split recording numbers its files " +
            std::filesystem::path(o.output).stem().string() +
            "_000, _001, ...); pass --force to overwrite them";
    }
  }
  if (!why.empty()) {
    std::fprintf(stderr, "apscr record: %s\n", why.c_str());
    return kExitBadInput;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (o.common.link.identity.empty()) o.common.link.identity = link::defaultIdentity("record");
  link::RecorderOptions ro;
  ro.path = o.output;
  ro.split_after = std::chrono::seconds(static_cast<long>(o.split_duration_s));
  ro.split_bytes = static_cast<std::uint64_t>(o.split_size_mb * 1e6);
  ro.zstd_level = o.zstd_level;
  ro.overwrite = o.force;
  ro.foxglove_channels = !o.no_foxglove;
  ro.camera_file_reader = app::cameraFileReader();
  ro.landmark_map_reader = app::landmarkMapReader();
  char host[256] = {};
  (void)gethostname(host, sizeof host - 1);
  ro.metadata.push_back(
      {"session",
       {{"recorder", o.common.link.identity},
        {"host", host},
        {"software_version", core::kVersion},
        {"dds_domain", std::to_string(o.common.link.domain_id)},
        {"dds_partition", o.common.link.partition},
        {"started_utc",
         utcText(static_cast<TimeNs>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::system_clock::now().time_since_epoch())
                                         .count()))}}});
  const core::PlantLayout plant = core::defaultPlantLayout();
  const auto num = [](double v) { return json(v).dump(); };
  ro.metadata.push_back(
      {"plant",
       {{"conveyor_m", num(plant.conveyor.min_x_m) + " " + num(plant.conveyor.min_y_m) + " " +
                           num(plant.conveyor.max_x_m) + " " + num(plant.conveyor.max_y_m)},
        {"strip_m", num(plant.strip.min_x_m) + " " + num(plant.strip.min_y_m) + " " +
                        num(plant.strip.max_x_m) + " " + num(plant.strip.max_y_m)},
        {"fence_y_m", num(plant.fence_y_m)},
        {"robot_lane_y_m", num(plant.robot_lane_y_m)},
        {"boom_reach_m", num(plant.boom_reach_m)}}});
  const std::filesystem::path landmarks = o.landmarks.empty()
                                              ? core::findResource("maps/plant_landmarks.yaml")
                                              : std::filesystem::path(o.landmarks);
  if (!landmarks.empty()) {
    if (!std::filesystem::exists(landmarks)) {
      std::fprintf(stderr, "apscr record: --landmarks %s: no such file\n", landmarks.c_str());
      return kExitBadInput;
    }
    ro.metadata.push_back(
        {"landmark_map", {{"file", landmarks.string()}, {"yaml", readText(landmarks)}}});
  }
  try {
    link::SessionRecorder recorder(o.common.link, ro);
    if (core::Status s = recorder.start(); !s.ok()) {
      std::fprintf(stderr, "apscr record: %s\n", s.message().c_str());
      return kExitBadInput;
    }
    const bool tty = isatty(STDERR_FILENO) == 1;
    const auto start = std::chrono::steady_clock::now();
    const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(o.duration_s));
    if (!tty && !o.json)
      std::fprintf(stderr, "apscr record: recording to %s (Ctrl-C to stop)\n", o.output.c_str());
    while (!g_stop.load() && recorder.recording() &&
           (o.duration_s <= 0.0 || std::chrono::steady_clock::now() < end)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (tty) {
        const link::RecorderStats st = recorder.stats();
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (o.duration_s > 0.0) {
          app::showProgress("recording", static_cast<std::size_t>(std::min(t, o.duration_s) * 10),
                            static_cast<std::size_t>(o.duration_s * 10),
                            std::to_string(st.messages) + " messages, " + megabytes(st.bytes));
        } else {
          std::fprintf(stderr, "\rrecording %s: %.1f s, %llu messages, %s   ",
                       st.files.back().c_str(), t, static_cast<unsigned long long>(st.messages),
                       megabytes(st.bytes).c_str());
        }
      }
    }
    const core::Status stopped = recorder.stop();
    const link::RecorderStats st = recorder.stats();
    if (tty) std::fprintf(stderr, "\n");
    json j = {{"files", st.files},
              {"messages", st.messages},
              {"derived_messages", st.derived},
              {"bytes", st.bytes},
              {"topics", st.per_topic}};
    if (st.not_derived > 0) j["not_derived"] = st.not_derived;
    if (!stopped.ok()) j["error"] = stopped.message();
    if (o.json) {
      std::cout << j.dump() << std::endl;
    } else {
      std::printf("recorded %llu messages and %llu for Foxglove (%s) to",
                  static_cast<unsigned long long>(st.messages),
                  static_cast<unsigned long long>(st.derived), megabytes(st.bytes).c_str());
      for (const std::string& f : st.files) std::printf(" %s", f.c_str());
      std::printf("\n");
    }
    if (!stopped.ok()) {
      std::fprintf(stderr, "apscr record: %s\n", stopped.message().c_str());
      return kExitDamaged;
    }
    return kExitOk;
  } catch (const link::LinkError& e) {
    std::fprintf(stderr, "apscr record: %s\n", e.what());
    return kExitBadInput;
  }
}

// ---- info -----------------------------------------------------------------------------------

struct InfoOptions {
  std::string file;
  bool json = false;
  bool verify = false;
};

json damageJson(const std::vector<recording::Damage>& damage) {
  json a = json::array();
  for (const auto& d : damage) a.push_back({{"offset", d.offset}, {"what", d.what}});
  return a;
}

int runInfo(const InfoOptions& o) {
  const auto progress = [&](std::uint64_t done, std::uint64_t total) {
    app::showProgress("verifying", static_cast<std::size_t>(done >> 10),
                      static_cast<std::size_t>(total >> 10), megabytes(done));
  };
  auto reader = recording::McapReader::open(
      o.file, o.verify ? recording::OpenMode::Scan : recording::OpenMode::Auto,
      o.verify ? recording::McapReader::Progress(progress) : nullptr);
  if (!reader) {
    std::fprintf(stderr, "apscr info: %s\n", reader.status().message().c_str());
    return kExitBadInput;
  }
  const recording::FileSummary& s = reader->summary();
  std::vector<recording::Damage> damage = s.damage;
  // A scan does not use the summary; whether there is a usable one is the indexed open's say.
  bool indexed = s.indexed;
  if (o.verify) {
    auto quick = recording::McapReader::open(o.file);
    indexed = quick.ok() && quick->summary().indexed;
  }
  const recording::Statistics& st = s.statistics;
  const double span_s = st.message_count > 0
                            ? static_cast<double>(st.message_end_time - st.message_start_time) / 1e9
                            : 0.0;
  std::uint64_t compressed = 0;
  std::uint64_t uncompressed = 0;
  std::string compression;
  for (const auto& c : s.chunks) {
    compressed += c.compressed_size;
    uncompressed += c.uncompressed_size;
    if (compression.empty()) compression = c.compression.empty() ? "none" : c.compression;
  }
  if (o.json) {
    json channels = json::array();
    for (const auto& [id, c] : s.channels) {
      const auto n = st.channel_message_counts.count(id) ? st.channel_message_counts.at(id) : 0;
      const auto schema = s.schemas.find(c.schema_id);
      channels.push_back(
          {{"id", id},
           {"topic", c.topic},
           {"schema", schema == s.schemas.end() ? "" : schema->second.name},
           {"schema_encoding", schema == s.schemas.end() ? "" : schema->second.encoding},
           {"message_encoding", c.message_encoding},
           {"messages", n}});
    }
    json metadata = json::object();
    for (const auto& m : s.metadata) metadata[m.name] = m.values;
    json j = {{"file", o.file},
              {"bytes", s.file_size},
              {"indexed", indexed},
              {"verified", o.verify && s.data_section_verified && damage.empty()},
              {"library", s.library},
              {"profile", s.profile},
              {"messages", st.message_count},
              {"chunks", s.chunks.size()},
              {"compression", compression},
              {"compressed_bytes", compressed},
              {"uncompressed_bytes", uncompressed},
              {"start_ns", st.message_start_time},
              {"end_ns", st.message_end_time},
              {"duration_s", span_s},
              {"channels", channels},
              {"metadata", metadata},
              {"intact_bytes", s.intact_bytes},
              {"damage", damageJson(damage)}};
    std::cout << j.dump() << std::endl;
  } else {
    std::printf("file:        %s (%s, %s)\n", o.file.c_str(), megabytes(s.file_size).c_str(),
                indexed ? "indexed" : "no usable summary: scanned");
    std::printf("library:     %s\n", s.library.c_str());
    if (st.message_count > 0) {
      std::printf("time:        %s .. %s (%.3f s)\n", utcText(st.message_start_time).c_str(),
                  utcText(st.message_end_time).c_str(), span_s);
    }
    std::printf("messages:    %llu in %zu chunks",
                static_cast<unsigned long long>(st.message_count), s.chunks.size());
    if (uncompressed > 0) {
      std::printf(" (%s, %s of %s, %.1fx)", compression.c_str(), megabytes(compressed).c_str(),
                  megabytes(uncompressed).c_str(),
                  static_cast<double>(uncompressed) /
                      static_cast<double>(std::max<std::uint64_t>(compressed, 1)));
    }
    std::printf("\nchannels:\n");
    std::printf("  %3s  %-26s %-28s %9s %9s\n", "id", "topic", "schema", "messages", "rate");
    for (const auto& [id, c] : s.channels) {
      const auto n = st.channel_message_counts.count(id) ? st.channel_message_counts.at(id) : 0;
      const auto schema = s.schemas.find(c.schema_id);
      std::printf("  %3u  %-26s %-28s %9llu %6.1f Hz\n", id, c.topic.c_str(),
                  schema == s.schemas.end() ? "-" : schema->second.name.c_str(),
                  static_cast<unsigned long long>(n),
                  span_s > 0 ? static_cast<double>(n) / span_s : 0.0);
    }
    if (!s.metadata.empty()) std::printf("metadata:\n");
    for (const auto& m : s.metadata) {
      std::string line;
      for (const auto& [k, v] : m.values) {
        const std::string shown = v.find('\n') == std::string::npos && v.size() <= 40
                                      ? v
                                      : "(" + std::to_string(v.size()) + " bytes)";
        line += (line.empty() ? "" : ", ") + k + "=" + shown;
      }
      std::printf("  %s: %s\n", m.name.c_str(), line.c_str());
    }
    if (damage.empty()) {
      std::printf("damage:      none%s\n",
                  o.verify ? " (every chunk's CRC and the data section's CRC checked)"
                           : " found in the summary (--verify checks every CRC)");
    } else {
      std::printf("damage:      intact up to byte %llu of %llu\n",
                  static_cast<unsigned long long>(s.intact_bytes),
                  static_cast<unsigned long long>(s.file_size));
      for (const auto& d : damage)
        std::printf("  at byte %llu: %s\n", static_cast<unsigned long long>(d.offset),
                    d.what.c_str());
      std::printf("  (apscr recover %s -o FIXED.mcap writes what is intact into a valid file)\n",
                  o.file.c_str());
    }
  }
  return damage.empty() ? kExitOk : kExitDamaged;
}

// ---- recover --------------------------------------------------------------------------------

struct RecoverOptions {
  std::string input;
  std::string output;
  bool json = false;
  bool force = false;
};

int runRecover(const RecoverOptions& o) {
  if (const std::string why = refuseToOverwrite(o.output, o.force); !why.empty()) {
    std::fprintf(stderr, "apscr recover: %s\n", why.c_str());
    return kExitBadInput;
  }
  recording::RecoverReport report;
  const core::Status s =
      recording::recover(o.input, o.output, &report, [](std::uint64_t done, std::uint64_t total) {
        app::showProgress("reading", static_cast<std::size_t>(done >> 10),
                          static_cast<std::size_t>(total >> 10), megabytes(done));
      });
  if (!s.ok()) {
    std::fprintf(stderr, "apscr recover: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  if (o.json) {
    std::cout << json{{"input", o.input},
                      {"output", o.output},
                      {"messages", report.messages},
                      {"channels", report.channels},
                      {"damage", damageJson(report.damage)}}
                     .dump()
              << std::endl;
  } else {
    std::printf("wrote %llu messages on %llu channels to %s\n",
                static_cast<unsigned long long>(report.messages),
                static_cast<unsigned long long>(report.channels), o.output.c_str());
    if (report.damage.empty()) std::printf("the input had no damage\n");
    for (const auto& d : report.damage) std::printf("left out: %s\n", d.what.c_str());
  }
  return kExitOk;
}

// ---- replay ---------------------------------------------------------------------------------

struct ReplayOptions {
  LinkToolOptions common;
  std::string file;
  link::PlayerOptions player;
  double start_s = 0.0;  ///< --start, into player.start
  bool json = false;
  bool force = false;
};

/// Raw keys from a terminal on standard input for as long as it lives.
class RawKeys {
 public:
  RawKeys() {
    if (isatty(STDIN_FILENO) != 1 || tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~RawKeys() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  RawKeys(const RawKeys&) = delete;
  RawKeys& operator=(const RawKeys&) = delete;
  [[nodiscard]] bool active() const { return active_; }
  /// The next key pressed within `timeout_ms`, or 0.
  char next(int timeout_ms) const {
    if (!active_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
      return 0;
    }
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return 0;
    char c = 0;
    return ::read(STDIN_FILENO, &c, 1) == 1 ? c : 0;
  }

 private:
  termios saved_{};
  bool active_ = false;
};

int runReplay(ReplayOptions o) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  // What the recording's robot said would reach a live robot's stations as if it were true.
  if (o.common.link.partition == link::LinkConfig{}.partition && !o.force) {
    std::fprintf(stderr,
                 "apscr replay: refusing to replay onto '%s', the live robots' partition: "
                 "stations there would take the recording for the robot. Use another "
                 "--partition (default apscr-replay), or --force\n",
                 o.common.link.partition.c_str());
    return kExitBadInput;
  }
  if (o.common.link.identity.empty()) o.common.link.identity = link::defaultIdentity("replay");
  o.player.refuse_live_robot = !o.force;
  if (!std::isfinite(o.start_s) || o.start_s < 0.0 || o.start_s > 1e9) {
    std::fprintf(stderr, "apscr replay: --start %g is not a number of seconds from 0 to 1e9\n",
                 o.start_s);
    return kExitBadInput;
  }
  o.player.start = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(o.start_s));
  auto player = link::SessionPlayer::open(o.common.link, o.file, o.player);
  if (!player) {
    std::fprintf(stderr, "apscr replay: %s\n", player.status().message().c_str());
    return kExitBadInput;
  }
  link::SessionPlayer& p = **player;
  std::string withheld;
  for (const std::string& t : p.withheldTopics()) withheld += " " + t;
  if (!o.json) {
    std::fprintf(stderr, "apscr replay: %s onto partition '%s' at %.2gx%s\n", o.file.c_str(),
                 o.common.link.partition.c_str(), o.player.rate, o.player.loop ? ", looped" : "");
    if (!withheld.empty())
      std::fprintf(stderr, "  never replayed (station to robot):%s\n", withheld.c_str());
  }
  core::Status result;
  std::thread runner([&] {
    result = p.run(g_stop);
    g_stop.store(true);
  });
  {
    const RawKeys keys;
    const bool tty = isatty(STDERR_FILENO) == 1;
    if (keys.active() && tty)
      std::fprintf(stderr, "  keys: space pause/resume, s step, + faster, - slower, q quit\n");
    while (!g_stop.load()) {
      const char k = keys.next(200);
      const link::PlayerProgress pr = p.progress();
      if (k == ' ') p.setPaused(!pr.paused);
      if (k == 's') {
        if (!pr.paused) p.setPaused(true);
        p.step();
      }
      if (k == '+') p.setRate(pr.rate * 2.0);
      if (k == '-') p.setRate(pr.rate / 2.0);
      if (k == 'q') g_stop.store(true);
      if (tty) {
        const double at =
            pr.position > pr.start ? static_cast<double>(pr.position - pr.start) / 1e9 : 0.0;
        const double span = static_cast<double>(pr.end - pr.start) / 1e9;
        app::showProgress(pr.paused ? "paused   " : "replaying", static_cast<std::size_t>(at * 10),
                          static_cast<std::size_t>(span * 10) + 1,
                          std::to_string(pr.published) + " messages, " +
                              std::to_string(pr.rate).substr(0, 4) + "x");
      }
    }
  }
  runner.join();
  const link::PlayerProgress pr = p.progress();
  if (isatty(STDERR_FILENO) == 1) std::fprintf(stderr, "\n");
  json j = {{"file", o.file},
            {"published", pr.published},
            {"topics", pr.per_topic},
            {"withheld", p.withheldTopics()}};
  if (!result.ok()) j["error"] = result.message();
  if (o.json) {
    std::cout << j.dump() << std::endl;
  } else {
    std::printf("replayed %llu messages\n", static_cast<unsigned long long>(pr.published));
  }
  if (!result.ok()) {
    std::fprintf(stderr, "apscr replay: %s\n", result.message().c_str());
    return result.code() == core::ErrorCode::Refused ? kExitBadInput : kExitDamaged;
  }
  return kExitOk;
}

}  // namespace

void addReplayCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ReplayOptions>();
  options->common.link.partition = "apscr-replay";
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Publishes a recording back onto DDS with its original timing, so a station or a tool sees\n"
      "the session as it was. Only what the robot sent is replayed (pose, fixes, camera, state,\n"
      "heartbeats, acknowledgements): recorded commands and teleoperation never are. The default\n"
      "partition is apscr-replay, away from a live robot's. Seeks by the file's index.\n"
      "On a terminal: space pauses and resumes, s steps one message, + and - change the rate.\n\n"
      "Examples:\n"
      "  apscr replay cut.mcap\n"
      "  apscr replay cut.mcap --rate 4 --start 120 --loop\n"
      "  apscr-station --partition apscr-replay   # in another terminal: watch it\n");
  cmd->add_option("file", options->file, "the MCAP file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--rate", options->player.rate, "speed: 2 plays twice as fast")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  cmd->add_option("--start", options->start_s, "seconds from the recording's start")
      ->check(CLI::Range(0.0, 1e9));  // finite, and whole nanoseconds fit
  cmd->add_flag("--loop", options->player.loop, "start again at the end");
  cmd->add_flag("--paused", options->player.start_paused, "start paused (space or s to go on)");
  cmd->add_option("--topic", options->player.topics, "replay only this topic (repeatable)");
  cmd->add_flag("--json", options->json, "print the result as one JSON line");
  cmd->add_flag("--force", options->force,
                "replay onto the live partition (apscr), or one where a live robot's heartbeat "
                "is heard, all the same");
  addLinkOptions(cmd, options->common);
  cmd->callback([options, &exit_code] { exit_code = runReplay(*options); });
}

void addRecordCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand(
      "record",
      "Records every topic of the link, as the bytes DDS carried, into an MCAP file (zstd chunks,\n"
      "indexed; opens in Foxglove and `apscr info`), with channels derived for Foxglove's panels\n"
      "(/ceiling/image and its calibration and annotations, /forward/image and its depth,\n"
      "/robot/pose, /tf, /robot/log, /plant/scene with the landmarks, /plant/cut_plan; open\n"
      "the file with resources/foxglove/apscr_session.json). Sends nothing. A chunk is written at\n"
      "least every half second: a recorder killed at any moment loses less than a second.\n\n"
      "Examples:\n"
      "  apscr record -o cut.mcap --duration 60\n"
      "  apscr record -o shift.mcap --split-duration 3600      # shift_000.mcap, shift_001.mcap, "
      "...\n"
      "  apscr record -o run.mcap --json | jq .messages\n");
  cmd->add_option("-o,--output", options->output, "the MCAP file to write (never an existing one)")
      ->required();
  cmd->add_flag("--force", options->force, "overwrite the output file if it exists");
  cmd->add_flag("--no-foxglove", options->no_foxglove,
                "only the link's channels, not the ones derived for Foxglove's panels");
  cmd->add_option("--duration", options->duration_s, "seconds to record (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--split-size", options->split_size_mb,
                  "start a new file past this many MB (0: never)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--split-duration", options->split_duration_s,
                  "start a new file after this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option(
      "--landmarks", options->landmarks,
      "landmark map stored in the file's metadata (default resources/maps/plant_landmarks.yaml)");
  cmd->add_option("--zstd-level", options->zstd_level, "zstd level, 0 for none")
      ->check(CLI::Range(0, 19))
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "print the result as one JSON line");
  addLinkOptions(cmd, options->common);
  cmd->callback([options, &exit_code] { exit_code = runRecord(*options); });
}

void addInfoCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Describes an MCAP file: channels with their schemas, message counts and rates, time range,\n"
      "metadata, and any damage (what is intact, where it stops). Reads the summary only, unless\n"
      "--verify. Exit status: 0 intact, 1 damaged (still described), 2 not readable.\n\n"
      "Examples:\n"
      "  apscr info cut.mcap\n"
      "  apscr info cut.mcap --verify          # checks every chunk's CRC\n"
      "  apscr info cut.mcap --json | jq '.channels[] | {topic, messages}'\n");
  cmd->add_option("file", options->file, "the MCAP file")->required();
  cmd->add_flag("--json", options->json, "one JSON object");
  cmd->add_flag("--verify", options->verify,
                "read every record and check every CRC (progress bar)");
  cmd->callback([options, &exit_code] { exit_code = runInfo(*options); });
}

void addRecoverCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RecoverOptions>();
  CLI::App* cmd = app.add_subcommand(
      "recover",
      "Writes a valid, indexed MCAP file of everything intact in a truncated or damaged one (a\n"
      "recorder that was killed, a disk that failed): schemas, channels, metadata and every\n"
      "message of every chunk whose CRC holds.\n\n"
      "Examples:\n"
      "  apscr recover crashed.mcap -o fixed.mcap\n"
      "  apscr recover crashed.mcap -o fixed.mcap --json\n");
  cmd->add_option("input", options->input, "the damaged MCAP file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", options->output, "the file to write")->required();
  cmd->add_flag("--json", options->json, "one JSON object");
  cmd->add_flag("--force", options->force, "overwrite the output file if it exists");
  cmd->callback([options, &exit_code] { exit_code = runRecover(*options); });
}

}  // namespace apscr::cli
