// Landmark integrity under stress: frames of the simulator's ceiling renderer with thin bright
// streaks and glints crossing the landmarks at every angle (dark cables on the white ceiling),
// lamps, small distractor discs, landmarks cut by every image edge, a second landmark close
// by, blur, noise and tilt to the limit; for each family, every landmark the detector reports
// is matched against where the renderer put the landmarks.
//
//   landmark_integrity_bench [--frames N] [--family ir3x3|circle4x4|both] [--seed S] [--quick]
//
// A reported landmark that is no landmark is a phantom; one that is a landmark under another
// ID is a wrong ID. The detection rate counts the landmarks that are fully in view (every
// lattice point or corner inside the image) and that no distractor touches (the frame
// rendered without its distractors is the same on the plate). Prints a table and one JSON
// line per family ("bench":"landmark_integrity").
#include "integrity_stress.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  int frames = 10000;
  std::string family = "both";
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      frames = 300;
    } else if (a == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else if (a == "--family" && i + 1 < argc) {
      family = argv[++i];
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr,
                   "usage: landmark_integrity_bench [--frames N] [--family ir3x3|circle4x4|both]\n"
                   "                                [--seed S] [--quick]\n"
                   "  stress frames per family; counts wrong IDs, phantoms and the detection\n"
                   "  rate of fully visible landmarks no distractor touches. Example:\n"
                   "  build/ci/bin/landmark_integrity_bench --frames 10000 --family ir3x3\n");
      return 2;
    }
  }
  using apscr::test::IntegrityTally;
  using apscr::test::runIntegrityStress;
  bool all_ok = true;
  for (const bool circle : {false, true}) {
    if (family != "both" && family != (circle ? "circle4x4" : "ir3x3")) continue;
    const IntegrityTally t = runIntegrityStress(circle, frames, seed, true);
    const double rate = t.clean_visible > 0 ? static_cast<double>(t.clean_detected) /
                                                  static_cast<double>(t.clean_visible)
                                            : 0.0;
    const bool ok = t.wrong_id == 0 && t.phantom == 0 && t.shown_id == t.shown_id_within_2_flips &&
                    rate >= 0.995;
    all_ok = all_ok && ok;
    std::printf(
        "%-9s frames %6d  landmarks in view %6d  reported %6d  wrong IDs %d  phantoms %d  "
        "other IDs the frame shows %d (within 2 flips %d, only weak bits flipped %d)  "
        "right IDs with a weak bit %d  "
        "rejected as uncertain %d  fully visible and untouched %d, detected %d (%.2f %%), "
        "mark error median %.2f px, max %.2f px, over 1 px %d and over 2 px %d of %d\n",
        circle ? "circle4x4" : "ir3x3", t.frames, t.in_view, t.reported, t.wrong_id, t.phantom,
        t.shown_id, t.shown_id_within_2_flips, t.shown_id_flips_weak, t.correct_with_weak_bit,
        t.rejected, t.clean_visible, t.clean_detected, 100.0 * rate, t.mark_error_median_px,
        t.mark_error_max_px, t.marks_over_1px, t.marks_over_2px, t.marks_measured);
    for (const auto& [reason, n] : t.rejected_by_reason) {
      std::printf("  rejected: %6d  %s\n", n, reason.c_str());
    }
    for (const auto& [reason, n] : t.missed_by_reason) {
      std::printf("  missed:   %6d  %s\n", n, reason.c_str());
    }
    for (const std::string& e : t.examples) std::printf("  %s\n", e.c_str());
    const nlohmann::json out{{"bench", "landmark_integrity"},
                             {"family", circle ? "circle4x4" : "ir3x3"},
                             {"frames", t.frames},
                             {"reported", t.reported},
                             {"wrong_id", t.wrong_id},
                             {"phantom", t.phantom},
                             {"shown_id", t.shown_id},
                             {"shown_id_within_2_flips", t.shown_id_within_2_flips},
                             {"shown_id_flips_weak", t.shown_id_flips_weak},
                             {"correct_with_weak_bit", t.correct_with_weak_bit},
                             {"rejected", t.rejected},
                             {"clean_visible", t.clean_visible},
                             {"clean_detected", t.clean_detected},
                             {"detection_rate", rate},
                             {"mark_error_median_px", t.mark_error_median_px},
                             {"mark_error_max_px", t.mark_error_max_px},
                             {"marks_over_1px", t.marks_over_1px},
                             {"marks_over_2px", t.marks_over_2px},
                             {"marks_measured", t.marks_measured},
                             {"ok", ok}};
    std::printf("%s\n", out.dump().c_str());
    std::fflush(stdout);
  }
  return all_ok ? 0 : 1;
}
