#include "apscr/behaviors/cut_plan.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace apscr::behaviors {

core::Expected<StripSpec> parseStripSpec(std::string_view text, double start_x_m) {
  StripSpec strip;
  strip.start_x_m = start_x_m;
  char x1 = 0;
  char x2 = 0;
  std::istringstream in{std::string(text)};
  if (!(in >> strip.width_m >> x1 >> strip.length_m >> x2 >> strip.thickness_m) || x1 != 'x' ||
      x2 != 'x' || !in.eof() || strip.width_m < 0.2 || strip.width_m > 3.0 ||
      strip.length_m < 0.5 || strip.length_m > 200.0 || !(strip.thickness_m > 0.0) ||
      strip.thickness_m > 0.5) {
    return core::Status(core::ErrorCode::InvalidArgument,
                        "--strip '" + std::string(text) +
                            "': expected WIDTHxLENGTHxTHICKNESS in metres, e.g. 1.5x60x0.1 "
                            "(width 0.2-3, length 0.5-200, thickness up to 0.5)");
  }
  return strip;
}

core::Expected<CutPlan> planCuts(const StripSpec& strip, const CuttingTables& tables,
                                 const CutPlanOptions& options, double robot_x_m) {
  if (!(strip.length_m > 0.0) || !(strip.width_m > 0.0) || !(strip.thickness_m > 0.0)) {
    return core::Status(core::ErrorCode::InvalidArgument,
                        "the strip needs a positive length, width and thickness");
  }
  if (!(options.crane_capacity_t > 0.0)) {
    return core::Status(core::ErrorCode::InvalidArgument, "the crane capacity must be positive");
  }
  const core::Expected<CuttingParameters> params = tables.lookup(strip.thickness_m);
  if (!params) return params.status();

  CutPlan plan;
  plan.strip_mass_t =
      strip.length_m * strip.width_m * strip.thickness_m * options.steel_density_kg_m3 / 1000.0;
  plan.pieces =
      std::max(1, static_cast<int>(std::ceil(plan.strip_mass_t / options.crane_capacity_t - 1e-9)));
  plan.piece_length_m = strip.length_m / plan.pieces;
  plan.piece_mass_t = plan.strip_mass_t / plan.pieces;
  for (int k = 1; k < plan.pieces; ++k) {
    plan.cut_x_m.push_back(strip.start_x_m + k * plan.piece_length_m);
  }
  plan.cut_duration_s = (strip.width_m + 2.0 * options.edge_margin_m) / params->cut_speed_mps;
  plan.preheat_s = params->preheat_s;
  double travel_m = 0.0;
  double x = robot_x_m;
  for (double cut_x : plan.cut_x_m) {
    travel_m += std::abs(cut_x - x);
    x = cut_x;
  }
  const auto cuts = static_cast<double>(plan.cut_x_m.size());
  plan.estimated_total_s = cuts * (options.setup_s + plan.preheat_s + plan.cut_duration_s) +
                           travel_m / options.travel_speed_mps;
  plan.fits_time_budget = plan.estimated_total_s <= options.time_budget_s;
  if (!plan.fits_time_budget) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "%zu cuts of %.0f s each need about %.0f min in all, more than the %.0f min "
                  "budget; a crane of more than %.1f t would need fewer cuts",
                  plan.cut_x_m.size(), plan.cut_duration_s + plan.preheat_s + options.setup_s,
                  plan.estimated_total_s / 60.0, options.time_budget_s / 60.0,
                  options.crane_capacity_t);
    plan.warning = text;
  }
  return plan;
}

}  // namespace apscr::behaviors
