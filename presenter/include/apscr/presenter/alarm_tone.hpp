#pragma once

#include "apscr/presenter/alarms.hpp"

#include <cstdint>
#include <vector>

namespace apscr::presenter {

/// One loop of an alarm priority's tone, 16-bit mono PCM at `sample_rate`: each priority its
/// own pitch and rhythm, so an operator knows it without looking (after IEC 60601-1-8's
/// patterns): high, five fast pulses at 880 Hz then a pause (2 s); medium, three slower pulses
/// at 660 Hz (3 s); low, two pulses at 440 Hz (6 s). Each pulse fades in and out over 10 ms,
/// so it does not click.
[[nodiscard]] std::vector<std::int16_t> alarmTone(AlarmPriority priority, int sample_rate);

}  // namespace apscr::presenter
