#include "apscr/behaviors/cutting_tables.hpp"

#include "apscr/core/resources.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace apscr::behaviors {
namespace {

/// Rows of a CSV text: comments (#) and blank lines skipped, the header line checked.
struct CsvLine {
  int number = 0;
  std::vector<std::string> cells;
};

std::vector<CsvLine> csvLines(const std::string& text, const std::string& origin,
                              const std::vector<std::string>& header) {
  std::vector<CsvLine> rows;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool seen_header = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    CsvLine row{number, {}};
    std::string cell;
    std::istringstream cells(line);
    while (std::getline(cells, cell, ',')) row.cells.push_back(cell);
    if (!line.empty() && line.back() == ',') row.cells.emplace_back();
    if (!seen_header) {
      if (row.cells != header) {
        std::string want;
        for (const auto& h : header) want += (want.empty() ? "" : ",") + h;
        throw TableFileError(origin + ":" + std::to_string(number) + ": the header must be '" +
                             want + "'");
      }
      seen_header = true;
      continue;
    }
    if (row.cells.size() != header.size()) {
      throw TableFileError(origin + ":" + std::to_string(number) + ": " +
                           std::to_string(row.cells.size()) + " columns, expected " +
                           std::to_string(header.size()));
    }
    rows.push_back(std::move(row));
  }
  if (!seen_header) throw TableFileError(origin + ": no header line");
  if (rows.empty()) throw TableFileError(origin + ": no rows");
  return rows;
}

double number(const CsvLine& row, std::size_t column, const std::vector<std::string>& header,
              const std::string& origin) {
  const std::string& cell = row.cells[column];
  double value = 0.0;
  const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (error != std::errc{} || end != cell.data() + cell.size() || !std::isfinite(value) ||
      value < 0.0) {
    throw TableFileError(origin + ":" + std::to_string(row.number) + ": column " +
                         std::to_string(column + 1) + " (" + header[column] + ") '" + cell +
                         "' is not a non-negative number");
  }
  return value;
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TableFileError(path.string() + ": cannot open the cutting table");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string at(const std::string& origin, int line) { return origin + ":" + std::to_string(line); }

}  // namespace

std::vector<InsertionRow> parseInsertionTable(const std::string& text, const std::string& origin) {
  const std::vector<std::string> header = {
      "thickness_min_mm", "thickness_max_mm",    "oxygen_bar", "lpg_min_bar",
      "lpg_max_bar",      "oxygen_flow_l_per_h", "tip",        "source"};
  std::vector<InsertionRow> rows;
  for (const CsvLine& line : csvLines(text, origin, header)) {
    InsertionRow row;
    row.thickness_min_mm = number(line, 0, header, origin);
    row.thickness_max_mm = number(line, 1, header, origin);
    row.oxygen_bar = number(line, 2, header, origin);
    row.lpg_min_bar = number(line, 3, header, origin);
    row.lpg_max_bar = number(line, 4, header, origin);
    row.oxygen_flow_l_per_h = number(line, 5, header, origin);
    row.tip = static_cast<int>(number(line, 6, header, origin));
    if (line.cells[7] != "table1" && line.cells[7] != "apscr-extension") {
      throw TableFileError(at(origin, line.number) +
                           ": column 8 (source) must be 'table1' or "
                           "'apscr-extension', not '" +
                           line.cells[7] + "'");
    }
    row.from_source = line.cells[7] == "table1";
    if (row.thickness_max_mm <= row.thickness_min_mm) {
      throw TableFileError(at(origin, line.number) +
                           ": thickness_max_mm must exceed thickness_min_mm");
    }
    if (row.lpg_max_bar < row.lpg_min_bar) {
      throw TableFileError(at(origin, line.number) + ": lpg_max_bar is below lpg_min_bar");
    }
    if (row.tip < 1 || row.tip > 8) {
      throw TableFileError(at(origin, line.number) + ": tip must be 1..8");
    }
    if (!rows.empty() && row.thickness_min_mm != rows.back().thickness_max_mm) {
      throw TableFileError(at(origin, line.number) + ": thickness_min_mm " + line.cells[0] +
                           " does not continue the previous row's maximum");
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<SpeedRow> parseSpeedTable(const std::string& text, const std::string& origin) {
  const std::vector<std::string> header = {"thickness_mm", "cut_speed_mm_per_min", "preheat_s"};
  std::vector<SpeedRow> rows;
  for (const CsvLine& line : csvLines(text, origin, header)) {
    SpeedRow row{number(line, 0, header, origin), number(line, 1, header, origin),
                 number(line, 2, header, origin)};
    if (row.cut_speed_mm_per_min <= 0.0) {
      throw TableFileError(at(origin, line.number) + ": cut_speed_mm_per_min must be positive");
    }
    if (!rows.empty() && row.thickness_mm <= rows.back().thickness_mm) {
      throw TableFileError(at(origin, line.number) + ": thickness_mm must increase row by row");
    }
    rows.push_back(row);
  }
  return rows;
}

CuttingTables::CuttingTables(std::vector<InsertionRow> insertion, std::vector<SpeedRow> speed)
    : insertion_(std::move(insertion)), speed_(std::move(speed)) {
  if (insertion_.empty() || speed_.empty()) throw TableFileError("a cutting table is empty");
}

CuttingTables CuttingTables::read(const std::filesystem::path& insertion_csv,
                                  const std::filesystem::path& speed_csv) {
  return {parseInsertionTable(readText(insertion_csv), insertion_csv.string()),
          parseSpeedTable(readText(speed_csv), speed_csv.string())};
}

CuttingTables CuttingTables::standard() {
  return read(core::findResource("cutting/insertion_table.csv"),
              core::findResource("cutting/speed_table.csv"));
}

double CuttingTables::maxThicknessM() const {
  return std::min(insertion_.back().thickness_max_mm, speed_.back().thickness_mm) / 1000.0;
}

core::Expected<CuttingParameters> CuttingTables::lookup(double thickness_m) const {
  // The gauge's resolution: a strip measured within half a millimetre above the table's end
  // is cut with the last row.
  constexpr double kGaugeToleranceMm = 0.5;
  double mm = thickness_m * 1000.0;
  const double max_mm = maxThicknessM() * 1000.0;
  if (mm > max_mm && mm <= max_mm + kGaugeToleranceMm) mm = max_mm;
  if (!std::isfinite(mm) || mm < insertion_.front().thickness_min_mm) {
    return core::Status(core::ErrorCode::Refused,
                        "thickness " + std::to_string(mm) + " mm is below the insertion table");
  }
  if (mm > max_mm) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "thickness %.1f mm is above the %.0f mm the torch can cut (the insertion table "
                  "ends there)",
                  mm, max_mm);
    return core::Status(core::ErrorCode::Refused, text);
  }
  CuttingParameters p;
  const auto row = std::find_if(insertion_.begin(), insertion_.end(),
                                [&](const InsertionRow& r) { return mm <= r.thickness_max_mm; });
  p.insertion = *row;
  p.lpg_setpoint_bar = 0.5 * (row->lpg_min_bar + row->lpg_max_bar);
  // Speed and preheat: linear between the rows around the thickness, flat outside them.
  const auto upper = std::find_if(speed_.begin(), speed_.end(),
                                  [&](const SpeedRow& r) { return r.thickness_mm >= mm; });
  double speed_mm_min = 0.0;
  if (upper == speed_.begin()) {
    speed_mm_min = upper->cut_speed_mm_per_min;
    p.preheat_s = upper->preheat_s;
  } else {
    const SpeedRow& a = *(upper - 1);
    const SpeedRow& b = *upper;
    const double f = (mm - a.thickness_mm) / (b.thickness_mm - a.thickness_mm);
    speed_mm_min = a.cut_speed_mm_per_min + f * (b.cut_speed_mm_per_min - a.cut_speed_mm_per_min);
    p.preheat_s = a.preheat_s + f * (b.preheat_s - a.preheat_s);
  }
  p.cut_speed_mps = speed_mm_min / 1000.0 / 60.0;
  return p;
}

}  // namespace apscr::behaviors
