// The localization over the 60 m strip on a floor that tilts the base (the simulator's
// --sim-tilt-deg wave), the inclinometer in every ceiling solve, against the same robot on a
// level floor in the same run (tests/onboard/sixty_metre_run.hpp: the ceiling rendered as the
// base truly tilts, landmarks missing, the forward camera's odometry, the wheels, the filter).
//
//   tilt_localization_bench [--tilt-deg D] [--seeds N] [--quick]
//
// Prints the worst fused position error per condition and seed, the ratio tilted / level, and
// one JSON line ("bench":"tilt_localization").
#include "sixty_metre_run.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  double tilt_deg = 3.0;
  int seeds = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      seeds = 1;
    } else if (a == "--tilt-deg" && i + 1 < argc) {
      tilt_deg = std::stod(argv[++i]);
    } else if (a == "--seeds" && i + 1 < argc) {
      seeds = std::stoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: tilt_localization_bench [--tilt-deg D] [--seeds N] [--quick]\n"
                   "  the 60 m localization run tilted by up to D degrees (inclinometer in the\n"
                   "  solve) against level, each seed of the inclinometer's noise. Example:\n"
                   "  build/ci/bin/tilt_localization_bench --tilt-deg 3 --seeds 5\n");
      return 2;
    }
  }
  using apscr::onboard::test::runSixtyMetres;
  using apscr::onboard::test::SixtyMetreRunOptions;
  struct Condition {
    const char* name;
    double tilt_deg;
    bool inclinometer;
  };
  const Condition conditions[] = {{"level, inclinometer in the solve", 0.0, true},
                                  {"tilted, inclinometer in the solve", tilt_deg, true},
                                  {"tilted, solved as level (no correction)", tilt_deg, false}};
  double worst[3] = {0.0, 0.0, 0.0};
  std::printf("%-42s %6s %12s %8s %8s\n", "condition", "seed", "worst mm", "fixes", "gated");
  for (int c = 0; c < 3; ++c) {
    for (int seed = 1; seed <= seeds; ++seed) {
      SixtyMetreRunOptions o;
      o.tilt_amplitude_rad = conditions[c].tilt_deg * 3.14159265358979323846 / 180.0;
      o.inclinometer = conditions[c].inclinometer;
      o.seed = static_cast<std::uint64_t>(seed);
      const auto r = runSixtyMetres(o);
      worst[c] = std::max(worst[c], r.worst_m);
      std::printf("%-42s %6d %12.1f %8d %8d\n", conditions[c].name, seed, r.worst_m * 1e3,
                  r.fixes_ok, r.fixes_gated);
      std::fflush(stdout);
      if (!conditions[c].inclinometer) break;  // no noise to vary: one run
    }
  }
  const double ratio = worst[0] > 0.0 ? worst[1] / worst[0] : 0.0;
  std::printf(
      "worst over the seeds: level %.1f mm, tilted %.1f mm (%.2fx level; target <= 1.0x), "
      "uncorrected %.1f mm\n",
      worst[0] * 1e3, worst[1] * 1e3, ratio, worst[2] * 1e3);
  const nlohmann::json out{{"bench", "tilt_localization"},
                           {"tilt_deg", tilt_deg},
                           {"seeds", seeds},
                           {"level_worst_mm", worst[0] * 1e3},
                           {"tilted_worst_mm", worst[1] * 1e3},
                           {"uncorrected_worst_mm", worst[2] * 1e3},
                           {"tilted_over_level", ratio},
                           {"ok", worst[0] > 0.0 && worst[1] < 0.05}};
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
