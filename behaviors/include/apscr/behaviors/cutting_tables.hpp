#pragma once

#include "apscr/core/status.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace apscr::behaviors {

/// A cutting table file that cannot be used; the message names the file, line and column.
class TableFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One row of the oxygen and LPG insertion table (the source's Table 1, extended to 150 mm).
struct InsertionRow {
  double thickness_min_mm = 0.0;
  double thickness_max_mm = 0.0;
  double oxygen_bar = 0.0;
  double lpg_min_bar = 0.0;
  double lpg_max_bar = 0.0;
  double oxygen_flow_l_per_h = 0.0;
  int tip = 1;  ///< torch tip number, which the tip rotation selects: ours (Table 1 has none)
  /// True where the pressures and the flow are the source's Table 1; false for the rows we
  /// extrapolated. The tip is ours either way.
  bool from_source = true;
};

/// One row of the thickness-to-speed table.
struct SpeedRow {
  double thickness_mm = 0.0;
  double cut_speed_mm_per_min = 0.0;
  double preheat_s = 0.0;
};

/// What the torch is set to for one thickness.
struct CuttingParameters {
  InsertionRow insertion;
  double cut_speed_mps = 0.0;
  double preheat_s = 0.0;
  double lpg_setpoint_bar = 0.0;  ///< the middle of the row's LPG range
};

/// The two cutting tables. Immutable after loading; copied freely.
class CuttingTables {
 public:
  CuttingTables(std::vector<InsertionRow> insertion, std::vector<SpeedRow> speed);
  /// Reads the two CSV files; throws TableFileError naming the file, line and column.
  static CuttingTables read(const std::filesystem::path& insertion_csv,
                            const std::filesystem::path& speed_csv);
  /// The tables shipped in resources/cutting/.
  static CuttingTables standard();

  /// Parameters for a thickness; Refused when no row covers it (above the table's 150 mm).
  [[nodiscard]] core::Expected<CuttingParameters> lookup(double thickness_m) const;
  /// The thickest strip the tables cover, metres.
  [[nodiscard]] double maxThicknessM() const;

  [[nodiscard]] const std::vector<InsertionRow>& insertion() const { return insertion_; }
  [[nodiscard]] const std::vector<SpeedRow>& speed() const { return speed_; }

 private:
  std::vector<InsertionRow> insertion_;
  std::vector<SpeedRow> speed_;
};

/// Parses the insertion table's CSV text; `origin` names it in errors.
[[nodiscard]] std::vector<InsertionRow> parseInsertionTable(const std::string& text,
                                                            const std::string& origin);
/// Parses the speed table's CSV text; `origin` names it in errors.
[[nodiscard]] std::vector<SpeedRow> parseSpeedTable(const std::string& text,
                                                    const std::string& origin);

}  // namespace apscr::behaviors
