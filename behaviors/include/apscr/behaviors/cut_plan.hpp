#pragma once

#include "apscr/behaviors/cutting_tables.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace apscr::behaviors {

/// The poor strip as the operator describes it (length and width) and the robot measures it
/// (thickness). World frame: the strip runs along +x from start_x_m.
struct StripSpec {
  double start_x_m = 0.0;
  double length_m = 60.0;
  double width_m = 1.5;
  double thickness_m = 0.1;
};

/// Parses the operator's WIDTHxLENGTHxTHICKNESS (metres, "1.5x60x0.1") into a strip at
/// `start_x_m`; InvalidArgument saying what is expected.
[[nodiscard]] core::Expected<StripSpec> parseStripSpec(std::string_view text,
                                                       double start_x_m = 0.0);

/// Settings of the plan.
struct CutPlanOptions {
  double crane_capacity_t = 20.0;  ///< heaviest piece the crane may lift, tonnes
  double steel_density_kg_m3 = 7850.0;
  double time_budget_s = 3600.0;  ///< the source: a whole strip within one hour
  /// Estimates for the time check (the procedure's own figures, not the plant's):
  double travel_speed_mps = 0.25;  ///< between cutting positions
  double setup_s = 90.0;           ///< per cut: alignment, thickness, edge, parameters, ignition
  double edge_margin_m = 0.05;     ///< the torch starts and ends this far beyond the strip
};

/// Where to cut and how long it should take.
struct CutPlan {
  double strip_mass_t = 0.0;
  int pieces = 1;
  double piece_length_m = 0.0;
  double piece_mass_t = 0.0;
  std::vector<double> cut_x_m;  ///< world x of each cut, in driving order
  double cut_duration_s = 0.0;  ///< torch travel across the strip at the table's speed
  double preheat_s = 0.0;
  double estimated_total_s = 0.0;  ///< every cut, setup and travel
  bool fits_time_budget = true;
  std::string warning;  ///< why the strip cannot be finished in time; empty if it can
};

/// Divides the strip into the fewest equal pieces the crane can lift and estimates the time.
/// Refused when the tables have no row for the thickness.
[[nodiscard]] core::Expected<CutPlan> planCuts(const StripSpec& strip, const CuttingTables& tables,
                                               const CutPlanOptions& options, double robot_x_m);

}  // namespace apscr::behaviors
