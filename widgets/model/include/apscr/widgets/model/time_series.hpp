#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace apscr::widgets::model {

/// A value's recent history, seconds and value, in time order; older than the span is dropped.
/// Drawn by columns (minimum and maximum per pixel column), so a long history costs the
/// plot's width, not its length.
class TimeSeries {
 public:
  explicit TimeSeries(double span_s = 600.0) : span_s_(span_s) {}

  /// Appends a sample; one older than the last is refused (false), a non-finite one too.
  bool append(double t_s, double value);
  void clear() { samples_.clear(); }
  [[nodiscard]] std::size_t size() const { return samples_.size(); }
  [[nodiscard]] bool empty() const { return samples_.empty(); }
  [[nodiscard]] std::optional<double> last() const;
  /// The last value at or before `t_s`.
  [[nodiscard]] std::optional<double> at(double t_s) const;

  struct Column {
    double min = 0.0;
    double max = 0.0;
    bool has = false;  ///< a sample falls in this column
  };
  /// The window [t0, t1) cut into `columns` equal columns, each with its samples' range.
  [[nodiscard]] std::vector<Column> columns(double t0, double t1, int columns) const;
  /// The values' range in [t0, t1]; nullopt when no sample is there.
  [[nodiscard]] std::optional<std::pair<double, double>> range(double t0, double t1) const;

 private:
  struct Sample {
    double t;
    double v;
  };
  double span_s_;
  std::deque<Sample> samples_;
};

/// A y axis range for values between lo and hi: a little room above and below, never empty
/// (at least `min_span`, about the middle), and always including `must` when given.
[[nodiscard]] std::pair<double, double> niceRange(double lo, double hi, double min_span,
                                                  std::optional<double> must = std::nullopt);

}  // namespace apscr::widgets::model
