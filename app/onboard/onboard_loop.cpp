#include "onboard_loop.hpp"

#include "apscr/core/plant_layout.hpp"

#include <cstdio>

namespace apscr::app {

OnboardLoop::OnboardLoop(const OnboardOptions& options, link::RobotLink& link,
                         core::ManualClock& plant_clock)
    : options_(options),
      link_(link),
      clock_(plant_clock),
      plant_(core::defaultPlantLayout(), sim::FencePlantOptions{}, options.start_x_m,
             plant_clock.now()),
      procedure_(options.traverse, options.start_x_m),
      ir_camera_(options.camera, options.landmarks),
      detector_(options.camera),
      circle_detector_(options.camera) {}

void OnboardLoop::tick() {
  const core::SteadyTime now = clock_.now();
  const std::int64_t now_ns = core::toNanoseconds(now);

  // Read.
  for (const auto& command : link_.takeCommands()) {
    const core::CommandAck ack = procedure_.handle(command, now);
    if (const core::Status s = link_.sendAck(ack); !s.ok()) {
      std::fprintf(stderr, "apscr-onboard: %s\n", s.message().c_str());
    }
  }
  if (!link_.takeStationHeartbeats().empty()) last_station_heartbeat_ = now;
  const bool connected =
      last_station_heartbeat_ && now - *last_station_heartbeat_ < options_.station_timeout;
  if (connected != station_connected_) {
    station_connected_ = connected;
    std::fprintf(stderr, "apscr-onboard: station link %s\n", connected ? "up" : "down");
  }

  // Update.
  const core::Stamped<double> x = plant_.position();
  plant_.commandSpeed(x.valid ? procedure_.update(x.value, now) : 0.0);

  // Write.
  core::Pose2WithCovariance pose;
  pose.pose = plant_.truePose();
  pose.covariance.diagonal() << 1e-6, 1e-6, 1e-6;  // ground truth of the simulator
  (void)link_.publishPose(pose, now_ns);
  if (options_.camera_every_ticks > 0 &&
      ticks_ % static_cast<std::uint64_t>(options_.camera_every_ticks) == 0) {
    // The simulated camera frame at this tick's true pose; the robot stands level.
    sim::IrRenderOptions render = options_.circle_markers ? sim::standardCeilingRenderOptions()
                                                          : sim::standardIrRenderOptions();
    render.seed = ticks_ + 1;
    const cv::Mat frame = ir_camera_.render(pose.pose, {}, options_.camera_z_m, render);
    const localization::GrayImageView view = sim::grayView(frame);
    localization::PoseSolverOptions solver;
    solver.camera_z_m = options_.camera_z_m;
    if (options_.circle_markers) {
      circle_detector_.detect(view, circle_detections_);
      const auto result =
          localization::localizeLandmarks(localization::observationsOf(circle_detections_),
                                          ir_camera_.map(), ir_camera_.camera(), {}, solver);
      last_fix_ = localization::makeFix(circle_detections_, result, now_ns);
    } else {
      detector_.detect(view, detections_);
      const auto result =
          localization::localizeIr(detections_, ir_camera_.map(), ir_camera_.camera(), {}, solver);
      last_fix_ = localization::makeFix(detections_, result, now_ns);
    }
    (void)link_.publishFix(last_fix_);
  }
  if (ticks_ % static_cast<std::uint64_t>(options_.heartbeat_every_ticks) == 0) {
    (void)link_.publishHeartbeat(now_ns);
  }
  ++ticks_;

  const auto plant_step =
      std::chrono::duration_cast<core::Duration>(std::chrono::duration<double, std::nano>(
          static_cast<double>(core::Duration(options_.tick).count()) * options_.time_scale));
  clock_.advance(plant_step);
  plant_.step(clock_.now());
}

}  // namespace apscr::app
