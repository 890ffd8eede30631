// apscr map: IDs for a plant's landmark map that tolerate a misread bit, and a check of a map.
#include "apscr/localization/landmark_ids.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "commands.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <string>
#include <vector>

namespace apscr::cli {
namespace {

using localization::LandmarkFamily;

struct MapOptions {
  int count = 0;
  std::string family = "ir3x3";
  std::string map_path;  // suggest-ids: the map whose IDs are kept; check: the map
  int min_distance = localization::kRecommendedIdDistance;
};

int suggestIds(const MapOptions& o) {
  const auto family = localization::parseFamily(o.family);
  if (!family) {
    std::cerr << "apscr map suggest-ids: --family " << o.family
              << ": not a landmark family (ir3x3 or circle4x4)\n";
    return kExitBadInput;
  }
  std::vector<int> keep;
  if (!o.map_path.empty()) {
    try {
      const localization::LandmarkMap map = localization::readLandmarkMap(o.map_path);
      for (const auto& l : map.landmarks()) {
        if (l.family == *family) keep.push_back(l.id);
      }
    } catch (const localization::MapFileError& e) {
      std::cerr << "apscr map suggest-ids: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  const localization::IdSuggestion s = localization::suggestIds(*family, o.count, keep);
  if (s.ids.empty()) {
    std::cerr << "apscr map suggest-ids: " << o.family << " has "
              << (1 << localization::idBits(*family)) - 1 << " IDs besides 0; " << o.count
              << " more beside the " << keep.size() << " kept cannot all be told apart\n";
    return kExitBadInput;
  }
  nlohmann::json line{{"family", o.family},
                      {"count", s.ids.size()},
                      {"kept", keep},
                      {"min_distance", s.min_distance},
                      {"ids", s.ids}};
  if (s.min_distance < localization::kRecommendedIdDistance) {
    line["warning"] = "fewer than " + std::to_string(localization::kRecommendedIdDistance) +
                      " bits apart: a misread bit can give another of these IDs";
  }
  std::cout << line.dump() << "\n";
  return kExitOk;
}

int checkMap(const MapOptions& o) {
  localization::LandmarkMap map;
  try {
    map = localization::readLandmarkMap(o.map_path);
  } catch (const localization::MapFileError& e) {
    std::cerr << "apscr map check: " << e.what() << "\n";
    return kExitBadInput;
  }
  const auto conflicts = localization::closeIdPairs(map, o.min_distance);
  int warnings = 0;
  for (const auto& c : conflicts) {
    std::cout << nlohmann::json{{"warning", "close_ids"},
                                {"family", std::string(localization::familyName(c.family))},
                                {"ids", {c.a, c.b}},
                                {"distance", c.distance},
                                {"message", "IDs " + std::to_string(c.a) + " and " +
                                                std::to_string(c.b) + " differ in " +
                                                std::to_string(c.distance) + " bit" +
                                                (c.distance == 1 ? "" : "s") +
                                                ": a misread can turn one into the other"}}
                     .dump()
              << "\n";
    ++warnings;
  }
  for (const auto& l : map.landmarks()) {
    if (l.id != 0) continue;
    std::cout << nlohmann::json{{"warning", "id_zero"},
                                {"family", std::string(localization::familyName(l.family))},
                                {"ids", {0}},
                                {"message", l.family == LandmarkFamily::Ir3x3
                                                ? "ID 0 has no ID marks: three stray bright "
                                                  "spots at a right angle can read as it"
                                                : "ID 0 has only its corner discs: the fewest "
                                                  "marks to lose or fake"}}
                     .dump()
              << "\n";
    ++warnings;
  }
  std::cout << nlohmann::json{{"map", o.map_path},
                              {"landmarks", map.landmarks().size()},
                              {"min_distance", o.min_distance},
                              {"warnings", warnings},
                              {"ok", warnings == 0}}
                   .dump()
            << "\n";
  return warnings == 0 ? kExitOk : kExitWarnings;
}

}  // namespace

void addMapCommand(CLI::App& app, int& exit_code) {
  CLI::App* map = app.add_subcommand(
      "map",
      "Landmark maps whose IDs tolerate a misread bit.\n"
      "A landmark read with one or two bits flipped (a disc lost under a cable, a dot over it)\n"
      "must not read as another landmark of the map: its IDs should differ in at least 3 bits.\n\n"
      "Examples:\n"
      "  apscr map suggest-ids 24 --family ir3x3\n"
      "  apscr map suggest-ids 6 --family circle4x4 --map plant.yaml   # beside those mapped\n"
      "  apscr map check plant.yaml\n"
      "  apscr map check plant.yaml | jq -c 'select(.warning)'");
  map->require_subcommand(1);
  auto options = std::make_shared<MapOptions>();

  CLI::App* suggest = map->add_subcommand(
      "suggest-ids",
      "Propose N IDs with the largest smallest pairwise bit distance the search reaches, as one\n"
      "JSON line (family, ids, min_distance). ID 0 is never proposed.\n"
      "Exit status: 0; 2 for a bad argument or map, or more IDs than the family holds.");
  suggest->add_option("N", options->count, "how many IDs")->required()->check(CLI::PositiveNumber);
  suggest->add_option("--family", options->family, "ir3x3 (9 bits) or circle4x4 (12 bits)")
      ->capture_default_str();
  suggest->add_option("--map", options->map_path,
                      "a map whose IDs of the family are kept: the new ones keep their distance "
                      "from them too");
  suggest->callback([options, &exit_code] { exit_code = suggestIds(*options); });

  CLI::App* check = map->add_subcommand(
      "check",
      "Warn about pairs of a map's IDs of one family fewer than --min-distance bits apart, and\n"
      "about ID 0; one JSON line per warning, then a summary line.\n"
      "Exit status: 0 when there is no warning; 1 with warnings; 2 for a refused map.");
  check->add_option("MAP", options->map_path, "landmark map (YAML)")->required();
  check->add_option("--min-distance", options->min_distance, "bits two IDs must differ in")
      ->capture_default_str()
      ->check(CLI::Range(1, 12));
  check->callback([options, &exit_code] { exit_code = checkMap(*options); });
}

}  // namespace apscr::cli
