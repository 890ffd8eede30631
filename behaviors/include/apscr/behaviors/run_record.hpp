#pragma once
// What a run did, as the controller saw it: each behavior with its start and end, each latched
// fault with how long the valves and the motion took to stop. Kept by the simulated robot and by
// apscr-onboard on hardware alike, so a dry run through the I/O board's simulator is summarised
// by the same rules as one on the built-in plant.

#include "apscr/behaviors/controller.hpp"
#include "apscr/behaviors/hardware.hpp"
#include "apscr/core/time.hpp"

#include <optional>
#include <string>
#include <vector>

namespace apscr::behaviors {

/// One behavior as it ran, in plant time.
struct PhaseRecord {
  int cut = 0;
  BehaviorId behavior{};
  core::SteadyTime start{};
  core::SteadyTime end{};  ///< SteadyTime::max() while it runs
};

/// One latched fault with what it took to make the robot safe.
struct FaultRecord {
  FaultCause cause{};
  std::string detail;
  core::SteadyTime latched{};
  core::SteadyTime onset{};  ///< the injected fault's start, else the latch time
  int cut = 0;
  std::string phase;                    ///< the behavior running when it latched
  std::optional<std::string> injected;  ///< the injected fault's name, when one caused it
  std::optional<double> valves_closed_after_ms;
  std::optional<double> motion_stopped_after_ms;
};

/// Follows a controller tick by tick (single-threaded).
class RunRecorder {
 public:
  /// A fault was injected at `at`: the next fault latched at or after it is its consequence
  /// (its onset is `at`), unless another fault already claimed it.
  void noteInjection(std::string kind, core::SteadyTime at);
  /// After the controller's tick at `now`: `behavior_before` is the behavior that ran in it,
  /// `output` what was written, `moving` whether anything still moves (the plant's truth in a
  /// simulator; the commanded and measured motion on hardware).
  void observe(const Controller& controller, std::optional<BehaviorId> behavior_before,
               const ActuatorCommand& output, bool moving, core::SteadyTime now);

  [[nodiscard]] const std::vector<PhaseRecord>& phases() const { return phases_; }
  [[nodiscard]] const std::vector<FaultRecord>& faults() const { return faults_; }

 private:
  struct Injection {
    std::string kind;
    core::SteadyTime at{};
  };
  std::vector<PhaseRecord> phases_;
  std::vector<FaultRecord> faults_;
  std::optional<Injection> last_injection_;
  std::size_t history_seen_ = 0;
};

}  // namespace apscr::behaviors
