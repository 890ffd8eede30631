#include "run_summary.hpp"

#include <map>

namespace apscr::app {
namespace {
double secondsSince(core::SteadyTime start, core::SteadyTime t) {
  return core::toSeconds(t - start);
}
}  // namespace

nlohmann::json runSummary(const behaviors::Controller& controller,
                          const behaviors::RunRecorder& record, core::SteadyTime start,
                          core::SteadyTime now) {
  using nlohmann::json;
  const behaviors::ProcedureData& data = controller.data();
  json out;
  out["completed"] = controller.status() == behaviors::ProcedureStatus::Finished;
  out["status"] = std::string(behaviors::procedureStatusName(controller.status()));
  out["total_s"] = secondsSince(start, now);
  out["strip"] = {{"width_m", data.strip.width_m},
                  {"length_m", data.strip.length_m},
                  {"thickness_m", nullptr},
                  {"measured_thickness_m",
                   data.measured_thickness_m ? json(*data.measured_thickness_m) : json(nullptr)}};
  if (data.plan) {
    const behaviors::CutPlan& p = *data.plan;
    out["plan"] = {{"strip_mass_t", p.strip_mass_t},
                   {"crane_capacity_t", data.plan_options.crane_capacity_t},
                   {"pieces", p.pieces},
                   {"piece_length_m", p.piece_length_m},
                   {"piece_mass_t", p.piece_mass_t},
                   {"cut_x_m", p.cut_x_m},
                   {"cut_duration_s", p.cut_duration_s},
                   {"preheat_s", p.preheat_s},
                   {"estimated_total_s", p.estimated_total_s},
                   {"fits_time_budget", p.fits_time_budget},
                   {"warning", p.warning}};
  } else {
    out["plan"] = nullptr;
  }
  std::map<int, json> cuts;
  for (const behaviors::PhaseRecord& ph : record.phases()) {
    json& cut = cuts[ph.cut];
    const core::SteadyTime end = ph.end == core::SteadyTime::max() ? now : ph.end;
    cut["phases"].push_back({{"name", std::string(behaviors::behaviorName(ph.behavior))},
                             {"start_s", secondsSince(start, ph.start)},
                             {"end_s", secondsSince(start, end)}});
  }
  out["cuts"] = json::array();
  for (auto& [index, cut] : cuts) {
    cut["index"] = index;
    const double first = cut["phases"].front()["start_s"].get<double>();
    const double last = cut["phases"].back()["end_s"].get<double>();
    cut["duration_s"] = last - first;
    cut["done"] = index <= data.cut_index;
    out["cuts"].push_back(cut);
  }
  out["faults"] = json::array();
  for (const behaviors::FaultRecord& f : record.faults()) {
    out["faults"].push_back(
        {{"cause", std::string(behaviors::faultCauseName(f.cause))},
         {"detail", f.detail},
         {"at_s", secondsSince(start, f.latched)},
         {"onset_s", secondsSince(start, f.onset)},
         {"cut", f.cut},
         {"phase", f.phase},
         {"injected", f.injected ? json(*f.injected) : json(nullptr)},
         {"valves_closed_after_ms",
          f.valves_closed_after_ms ? json(*f.valves_closed_after_ms) : json(nullptr)},
         {"motion_stopped_after_ms",
          f.motion_stopped_after_ms ? json(*f.motion_stopped_after_ms) : json(nullptr)}});
  }
  out["injected"] = json::array();
  out["violations"] = nullptr;
  return out;
}

nlohmann::json runSummary(const sim::SimulatedRobot& robot, core::SteadyTime start,
                          core::SteadyTime now) {
  using nlohmann::json;
  json out = runSummary(robot.controller(), robot.record(), start, now);
  out["strip"]["thickness_m"] = robot.plant().options().strip_thickness_m;
  {
    const behaviors::Positioning& p = robot.controller().positioning();
    out["positioning"] = {{"source", std::string(behaviors::positionSourceName(p.source()))},
                          {"fallback", p.fallbackReason()},
                          {"encoder_offset_m", p.encoderOffset()}};
  }
  const auto& kerfs = robot.plant().kerfs();
  for (json& cut : out["cuts"]) {
    const int index = cut["index"].get<int>();
    if (index - 1 < static_cast<int>(kerfs.size())) {
      const sim::Kerf& k = kerfs[static_cast<std::size_t>(index - 1)];
      cut["kerf"] = {{"x_m", k.x_m},
                     {"from_y_m", k.from_y_m},
                     {"to_y_m", k.to_y_m},
                     {"through", k.through(robot.plant().strip())}};
      // Where the plant's truth has it against the plan: what positioning achieved.
      const auto& plan = robot.controller().data().plan;
      if (plan && index >= 1 && static_cast<std::size_t>(index) <= plan->cut_x_m.size()) {
        cut["kerf"]["off_plan_m"] = k.x_m - plan->cut_x_m[static_cast<std::size_t>(index - 1)];
      }
    }
  }
  for (const sim::InjectionRecord& i : robot.injections()) {
    out["injected"].push_back({{"kind", std::string(sim::plantFaultName(i.spec.kind))},
                               {"cut", i.spec.cut},
                               {"phase", std::string(behaviors::behaviorName(i.spec.phase))},
                               {"at_s", secondsSince(start, i.at)}});
  }
  out["violations"] = json::array();
  for (const sim::Violation& v : robot.monitor().violations()) {
    out["violations"].push_back({{"what", v.what}, {"at_s", secondsSince(start, v.at)}});
  }
  return out;
}

}  // namespace apscr::app
