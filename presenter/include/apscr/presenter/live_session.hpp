#pragma once

#include "apscr/presenter/session_source.hpp"

#include <optional>

namespace apscr::link {
class StationLink;
}

namespace apscr::presenter {

/// The live robot as the station's link receives it.
class LiveSession final : public SessionSource {
 public:
  /// `link` must outlive this.
  explicit LiveSession(const link::StationLink& link) : link_(link) {}
  /// The newest of each stream; the frame's pixels (75 kB) are copied only when a newer frame
  /// arrived since the last call.
  [[nodiscard]] SessionFrame take(core::SteadyTime live_now) override;

 private:
  const link::StationLink& link_;
  std::optional<link::FrameSample> frame_;
};

}  // namespace apscr::presenter
