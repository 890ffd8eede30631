#include "apscr/presenter/alarm_tone.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace apscr::presenter {
namespace {

struct Pattern {
  double hz;
  int pulses;
  double on_s;
  double off_s;
  double loop_s;
};

Pattern patternOf(AlarmPriority p) {
  switch (p) {
    case AlarmPriority::High: return {880.0, 5, 0.12, 0.08, 2.0};
    case AlarmPriority::Medium: return {660.0, 3, 0.2, 0.2, 3.0};
    case AlarmPriority::Low: return {440.0, 2, 0.25, 0.25, 6.0};
  }
  return {440.0, 1, 0.25, 0.25, 6.0};
}

}  // namespace

std::vector<std::int16_t> alarmTone(AlarmPriority priority, int sample_rate) {
  const Pattern p = patternOf(priority);
  const auto rate = static_cast<double>(std::max(sample_rate, 1));
  std::vector<std::int16_t> pcm(static_cast<std::size_t>(p.loop_s * rate), 0);
  const auto on = static_cast<std::size_t>(p.on_s * rate);
  const auto step = static_cast<std::size_t>((p.on_s + p.off_s) * rate);
  const double fade = 0.01 * rate;
  for (int k = 0; k < p.pulses; ++k) {
    const std::size_t start = static_cast<std::size_t>(k) * step;
    for (std::size_t i = 0; i < on && start + i < pcm.size(); ++i) {
      const double t = static_cast<double>(i);
      const double envelope = std::min({1.0, t / fade, (static_cast<double>(on) - t) / fade});
      pcm[start + i] = static_cast<std::int16_t>(
          12000.0 * envelope * std::sin(2.0 * std::numbers::pi * p.hz * t / rate));
    }
  }
  return pcm;
}

}  // namespace apscr::presenter
