// Session recording, measured against named peers in the same run:
//  1. the recorder's CPU and file size on the demo's topics at full rate (apscr record),
//     against a plain reader of the same topics that writes nothing (apscr topics), and with
//     the Foxglove channels against the link's alone (apscr record --no-foxglove; target: at
//     most 1.5x the CPU and the file size);
//  2. opening and seeking a one-hour file by its summary and chunk index, against reading the
//     file from the start (a scan), the only way without an index;
//  3. recorders killed with SIGKILL at random moments: every file readable, data lost.
// JSON lines, then a summary line. Usage: record_bench [--quick]
#include "apscr/recording/mcap_reader.hpp"
#include "apscr/recording/mcap_writer.hpp"
#include "bench_child.hpp"

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using apscr::recording::TimeNs;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::uint64_t nowNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

using apscr::bench::Child;

std::vector<std::string> linkArgs(const std::string& partition) {
  return {"--domain", "7", "--partition", partition};
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const fs::path bin = fs::canonical("/proc/self/exe").parent_path();
  const std::string cli = (bin / "apscr").string();
  const std::string onboard_exe = (bin / "apscr-onboard").string();
  const fs::path dir =
      fs::temp_directory_path() / ("apscr_record_bench_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string partition = "record-bench-" + std::to_string(getpid());
  json summary = {{"bench", "record_summary"}};

  // 1. The recorder's cost at the demo's full rates, against a plain reader.
  const int seconds = quick ? 6 : 30;
  const fs::path sample = dir / "sample.mcap";
  {
    Child onboard(concat({onboard_exe, "--sim"}, linkArgs(partition)));
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    Child rec(concat({cli, "record", "-o", sample.string(), "--duration", std::to_string(seconds)},
                     linkArgs(partition)));
    Child peer(concat({cli, "topics", "--duration", std::to_string(seconds)}, linkArgs(partition)));
    // The link's channels alone (as before the Foxglove channels), in the same run.
    const fs::path link_only = dir / "link_only.mcap";
    Child bare(concat({cli, "record", "--no-foxglove", "-o", link_only.string(), "--duration",
                       std::to_string(seconds)},
                      linkArgs(partition)));
    const auto [rec_cpu, rec_ok] = rec.wait();
    const auto [peer_cpu, peer_ok] = peer.wait();
    const auto [bare_cpu, bare_ok] = bare.wait();
    auto r = apscr::recording::McapReader::open(sample.string());
    auto b = apscr::recording::McapReader::open(link_only.string());
    if (!rec_ok || !peer_ok || !bare_ok || !r || !b) {
      std::cerr << "record_bench: the recording run failed\n";
      return 1;
    }
    const auto& s = r->summary();
    const double span_s =
        static_cast<double>(s.statistics.message_end_time - s.statistics.message_start_time) / 1e9;
    const double bytes_per_s = static_cast<double>(s.file_size) / std::max(span_s, 1e-3);
    const double rec_pct = 100.0 * rec_cpu / seconds;
    const double peer_pct = 100.0 * peer_cpu / seconds;
    const json j = {{"bench", "record_cost"},
                    {"seconds", seconds},
                    {"messages", s.statistics.message_count},
                    {"recorder_cpu_pct_of_core", rec_pct},
                    {"plain_reader_cpu_pct_of_core", peer_pct},
                    {"ratio_vs_plain_reader", rec_cpu / std::max(peer_cpu, 1e-6)},
                    {"file_mb_per_hour", bytes_per_s * 3600.0 / 1e6},
                    {"link_only_cpu_pct_of_core", 100.0 * bare_cpu / seconds},
                    {"cpu_vs_link_only", rec_cpu / std::max(bare_cpu, 1e-6)},
                    {"size_vs_link_only", static_cast<double>(s.file_size) /
                                              static_cast<double>(b->summary().file_size)}};
    std::cout << j.dump() << std::endl;
    summary["recorder_cpu_pct_of_core"] = rec_pct;
    summary["recorder_vs_plain_reader"] = j["ratio_vs_plain_reader"];
    summary["file_mb_per_hour"] = j["file_mb_per_hour"];
    summary["foxglove_cpu_vs_link_only"] = j["cpu_vs_link_only"];
    summary["foxglove_size_vs_link_only"] = j["size_vs_link_only"];
  }

  // 2. A long file made of the real messages just recorded, repeated with shifted times.
  const double hours = quick ? 0.1 : 1.0;
  const fs::path big = dir / "hour.mcap";
  {
    auto r = apscr::recording::McapReader::open(sample.string());
    struct Msg {
      std::uint16_t channel;
      TimeNs offset;
      std::vector<std::uint8_t> data;
    };
    std::vector<Msg> msgs;
    const TimeNs t0 = r->summary().statistics.message_start_time;
    (void)r->readAll(
        [&](const apscr::recording::Channel& c, const apscr::recording::MessageView& m) {
          msgs.push_back({c.id, m.log_time - t0, {m.data.begin(), m.data.end()}});
          return true;
        });
    const TimeNs period = r->summary().statistics.message_end_time - t0 + 1;
    auto w = apscr::recording::McapWriter::create(big.string());
    for (const auto& [id, c] : r->summary().channels) {
      const auto& sc = r->summary().schemas.at(c.schema_id);
      (void)id;
      const auto schema = (*w)->addSchema(sc.name, sc.encoding, sc.data);
      (void)(*w)->addChannel(*schema, c.topic, c.message_encoding);
    }
    const TimeNs span = static_cast<TimeNs>(hours * 3600e9);
    const TimeNs start = nowNs();
    std::uint32_t seq = 0;
    const auto t_write = Clock::now();
    for (TimeNs base = 0; base < span; base += period) {
      for (const Msg& m : msgs) {
        if (base + m.offset >= span) break;
        (void)(*w)->write(m.channel, seq++, start + base + m.offset, start + base + m.offset,
                          m.data);
      }
    }
    (void)(*w)->close();
    const double write_s = msSince(t_write) / 1e3;

    std::vector<double> open_ms;
    for (int i = 0; i < 20; ++i) {
      const auto t = Clock::now();
      auto o = apscr::recording::McapReader::open(big.string());
      open_ms.push_back(msSince(t));
      if (!o || !o->summary().indexed) return 1;
    }
    const auto t_scan = Clock::now();
    auto scanned =
        apscr::recording::McapReader::open(big.string(), apscr::recording::OpenMode::Scan);
    const double scan_ms = msSince(t_scan);
    auto reader = apscr::recording::McapReader::open(big.string());
    std::mt19937_64 rng(42);
    std::vector<double> seek_ms;
    for (int i = 0; i < 50; ++i) {
      const TimeNs at = start + rng() % span;
      const auto t = Clock::now();
      int got = 0;
      (void)reader->readMessages(at, ~TimeNs{0},
                                 [&](const auto&, const auto&) { return ++got < 1; });
      seek_ms.push_back(msSince(t));
    }
    const double seek_max = *std::max_element(seek_ms.begin(), seek_ms.end());
    const json j = {{"bench", "mcap_open_seek"},
                    {"hours", hours},
                    {"file_mb", static_cast<double>(fs::file_size(big)) / 1e6},
                    {"chunks", reader->summary().chunks.size()},
                    {"write_mb_per_s", static_cast<double>(fs::file_size(big)) / 1e6 / write_s},
                    {"open_median_ms", median(open_ms)},
                    {"open_by_scan_ms", scan_ms},
                    {"open_ratio_vs_scan", median(open_ms) / scan_ms},
                    {"seek_median_ms", median(seek_ms)},
                    {"seek_max_ms", seek_max}};
    std::cout << j.dump() << std::endl;
    summary["open_median_ms"] = j["open_median_ms"];
    summary["open_ratio_vs_scan"] = j["open_ratio_vs_scan"];
    summary["seek_max_ms"] = seek_max;
    fs::remove(big);
  }

  // 3. Killed recorders.
  {
    const int trials = quick ? 4 : 100;
    Child onboard(concat({onboard_exe, "--sim"}, linkArgs(partition)));
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    std::mt19937 rng(1);
    std::uniform_int_distribution<int> after_ms(700, 2500);
    int readable = 0;
    int empty = 0;
    double worst_lost_s = 0.0;
    for (int t = 0; t < trials; ++t) {
      const fs::path f = dir / ("killed_" + std::to_string(t) + ".mcap");
      Child rec(concat({cli, "record", "-o", f.string()}, linkArgs(partition)));
      std::this_thread::sleep_for(std::chrono::milliseconds(after_ms(rng)));
      rec.killNow();
      const TimeNs killed = nowNs();
      (void)rec.wait();
      auto r = apscr::recording::McapReader::open(f.string());
      if (r) ++readable;
      // Killed before its first chunk was due: the file has its channels and no message yet.
      if (r && r->summary().statistics.message_count == 0) ++empty;
      if (r && r->summary().statistics.message_count > 0) {
        worst_lost_s =
            std::max(worst_lost_s,
                     static_cast<double>(killed - r->summary().statistics.message_end_time) / 1e9);
      }
      fs::remove(f);
    }
    const json j = {{"bench", "record_killed"},
                    {"trials", trials},
                    {"readable", readable},
                    {"killed_before_first_chunk", empty},
                    {"worst_lost_s", worst_lost_s}};
    std::cout << j.dump() << std::endl;
    summary["killed_readable"] = std::to_string(readable) + "/" + std::to_string(trials);
    summary["killed_worst_lost_s"] = worst_lost_s;
    summary["killed_before_first_chunk"] = empty;
  }
  fs::remove_all(dir);
  std::cout << summary.dump() << std::endl;
  return 0;
}
