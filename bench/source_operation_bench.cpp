// The source's operation targets against the dry-run (000_fc2c378f6c45abd1.txt, section 2.2:
// "Robot should finish cutting at a cutting point within 10~15 minutes" and "The maximum time
// of cutting one poor strip must be within 1 hour"), per strip thickness from 10 to 150 mm.
// Each row is one `apscr dry-run` (the simulated robot and the scripted operator as two
// processes on the loopback link), a 1.5 m x 60 m strip, the crane's 20 t.
//
//   source_operation_bench [--thickness-mm T,...] [--operator-delay S] [--quick]
//
// Prints a markdown table (a cut's time from its move to the torch out and the boom parked, the
// torch's time on the steel, the strip's total) and one JSON line per thickness
// ("bench":"source_operation"), then a summary line.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Row {
  int thickness_mm = 0;
  bool completed = false;
  int cuts = 0;
  int pieces = 0;
  double cut_max_s = 0.0;  ///< a cut: from its move to the boom parked
  double cut_mean_s = 0.0;
  double at_point_max_s = 0.0;  ///< a cut at its cutting point: arrived to the boom parked
  double torch_max_s = 0.0;     ///< StartFiring to the end of SetFinishingPosition4Cutting
  double total_s = 0.0;         ///< the strip: the procedure's first phase to its last
  int violations = 0;
  std::string error;
};

// One dry-run's JSON summary on standard output, or the reason there is none.
nlohmann::json dryRun(const std::string& apscr, int thickness_mm, double operator_delay_s) {
  char command[512];
  std::snprintf(command, sizeof command,
                "'%s' dry-run --strip 1.5x60x%.3f --time-scale 1000 --operator-delay %g --quiet",
                apscr.c_str(), thickness_mm / 1000.0, operator_delay_s);
  FILE* pipe = popen(command, "r");
  if (pipe == nullptr) return nlohmann::json{{"error", "cannot start apscr dry-run"}};
  std::string out;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = pclose(pipe);
  nlohmann::json j = nlohmann::json::parse(out, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    return nlohmann::json{
        {"error", "apscr dry-run gave no JSON (status " + std::to_string(status) + ")"}};
  }
  return j;
}

Row summarize(int thickness_mm, const nlohmann::json& j) {
  Row r;
  r.thickness_mm = thickness_mm;
  if (j.contains("error")) {
    r.error = j["error"].get<std::string>();
    return r;
  }
  r.completed = j.value("completed", false);
  // The strip's time: from the procedure's first phase to its last (the dry-run's total_s also
  // counts the plant time before the scripted operator started the procedure).
  double first_start = -1.0;
  double last_end = 0.0;
  r.pieces = j.contains("plan") && j["plan"].is_object() ? j["plan"].value("pieces", 0) : 0;
  r.violations = static_cast<int>(j["violations"].size());
  double sum = 0.0;
  for (const nlohmann::json& cut : j["cuts"]) {
    bool cutting = false;
    for (const nlohmann::json& p : cut["phases"]) {
      const double start = p["start_s"].get<double>();
      if (first_start < 0.0 || start < first_start) first_start = start;
      last_end = std::max(last_end, p["end_s"].get<double>());
      cutting = cutting || p["name"].get<std::string>() == "SettingCuttingParameter";
    }
    if (!cutting) continue;  // the start sequence alone: a strip the crane lifts whole
    ++r.cuts;
    // The first cut's phases begin with the start sequence (the self-check, the alignment,
    // the first measurement): a cut is counted from its own move on.
    double from = -1.0;
    double to = 0.0;
    double torch_from = -1.0;
    double torch_to = 0.0;
    double arrived = -1.0;
    for (const nlohmann::json& p : cut["phases"]) {
      const std::string name = p["name"].get<std::string>();
      if (name == "CheckSensorStatus4Navigation" && from < 0.0) from = p["start_s"].get<double>();
      if (name == "StartFiring" && torch_from < 0.0) torch_from = p["start_s"].get<double>();
      if (name == "MovingNextCuttingPosition") arrived = p["end_s"].get<double>();
      if (name == "SetFinishingPosition4Cutting") torch_to = p["end_s"].get<double>();
      to = std::max(to, p["end_s"].get<double>());
    }
    const double cut_s = from >= 0.0 ? to - from : cut.value("duration_s", 0.0);
    sum += cut_s;
    r.cut_max_s = std::max(r.cut_max_s, cut_s);
    if (torch_from >= 0.0) r.torch_max_s = std::max(r.torch_max_s, torch_to - torch_from);
    if (arrived >= 0.0) r.at_point_max_s = std::max(r.at_point_max_s, to - arrived);
  }
  r.cut_mean_s = r.cuts > 0 ? sum / r.cuts : 0.0;
  r.total_s = first_start >= 0.0 ? last_end - first_start : 0.0;
  return r;
}

std::vector<int> parseList(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> thicknesses = {10, 30, 50, 70, 100, 125, 150};
  double operator_delay_s = 5.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      thicknesses = {20, 150};
    } else if (a == "--thickness-mm" && i + 1 < argc) {
      thicknesses = parseList(argv[++i]);
    } else if (a == "--operator-delay" && i + 1 < argc) {
      operator_delay_s = std::stod(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: source_operation_bench [--thickness-mm T,...] [--operator-delay S] "
                   "[--quick]\n  e.g. source_operation_bench --thickness-mm 10,150\n");
      return a == "--help" ? 0 : 2;
    }
  }
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe");
  const std::string apscr = (exe.parent_path() / "apscr").string();

  std::vector<Row> rows;
  for (const int t : thicknesses) {
    rows.push_back(summarize(t, dryRun(apscr, t, operator_delay_s)));
    std::fprintf(stderr, "source_operation_bench: %d mm done\n", t);
  }
  std::printf(
      "| thickness | cuts | pieces | a cut with its move, mean / max (min) | at the cutting "
      "point, max (min) | StartFiring to the boom parked, max (min) | strip (min) | source: a cut "
      "within 10-15 min, "
      "a strip within 60 min |\n"
      "|---|---|---|---|---|---|---|---|\n");
  int met = 0;
  double worst_cut_s = 0.0;
  double worst_total_s = 0.0;
  for (const Row& r : rows) {
    if (!r.error.empty()) {
      std::printf("| %d mm | - | - | - | - | - | - | %s |\n", r.thickness_mm, r.error.c_str());
      continue;
    }
    const bool ok =
        r.completed && r.violations == 0 && r.at_point_max_s <= 15 * 60.0 && r.total_s <= 60 * 60.0;
    met += ok ? 1 : 0;
    worst_cut_s = std::max(worst_cut_s, r.cut_max_s);
    worst_total_s = std::max(worst_total_s, r.total_s);
    std::printf("| %d mm | %d | %d | %.1f / %.1f | %.1f | %.1f | %.1f | %s |\n", r.thickness_mm,
                r.cuts, r.pieces, r.cut_mean_s / 60.0, r.cut_max_s / 60.0, r.at_point_max_s / 60.0,
                r.torch_max_s / 60.0, r.total_s / 60.0,
                !r.completed       ? "not completed"
                : r.violations > 0 ? "invariant violated"
                : ok               ? "met"
                                   : "missed");
  }
  std::printf("\n");
  for (const Row& r : rows) {
    if (!r.error.empty()) continue;
    std::printf("%s\n", nlohmann::json{{"bench", "source_operation"},
                                       {"thickness_mm", r.thickness_mm},
                                       {"completed", r.completed},
                                       {"cuts", r.cuts},
                                       {"pieces", r.pieces},
                                       {"cut_mean_s", r.cut_mean_s},
                                       {"cut_max_s", r.cut_max_s},
                                       {"at_point_max_s", r.at_point_max_s},
                                       {"torch_max_s", r.torch_max_s},
                                       {"strip_total_s", r.total_s},
                                       {"violations", r.violations}}
                            .dump()
                            .c_str());
  }
  std::printf("%s\n", nlohmann::json{{"bench", "source_operation_summary"},
                                     {"thicknesses", thicknesses.size()},
                                     {"meeting_targets", met},
                                     {"worst_cut_s", worst_cut_s},
                                     {"worst_strip_s", worst_total_s}}
                          .dump()
                          .c_str());
  return 0;
}
