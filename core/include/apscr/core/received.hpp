#pragma once

#include "apscr/core/time.hpp"

#include <utility>

namespace apscr::core {

/// A sample as a receiver holds it: the value, and when it arrived on the receiver's clock
/// (the live link's, or a recording's arrival time on the review clock). Every received
/// sample of the link and the review has this one shape.
template <typename T>
struct Received {
  T value;
  SteadyTime received{};
};

}  // namespace apscr::core
