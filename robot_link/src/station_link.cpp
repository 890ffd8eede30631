#include "apscr/link/station_link.hpp"
#include "apscr/link/frame_fix_join.hpp"

#include "conversions.hpp"
#include "dds_participant.hpp"
#include "estop_write.hpp"
#include "take.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace apscr::link {
namespace {
bool writerMatched(dds_entity_t writer);
bool robotReadsStops(dds_entity_t estop_writer, dds_entity_t robot_heartbeat_reader);
}  // namespace

namespace {
constexpr auto kHeartbeatPeriod = std::chrono::milliseconds(50);
constexpr auto kTeleopPeriod = std::chrono::milliseconds(50);
constexpr std::size_t kMaxQueuedPoses = 512;
constexpr std::size_t kMaxQueuedAcks = 256;
}  // namespace

struct StationLink::Impl {
  Impl(const LinkConfig& config, const core::Clock& clk) : clock(clk), participant(config) {
    pose_reader = participant.makeReader(detail::Topic::Pose);
    fix_reader = participant.makeReader(detail::Topic::LandmarkFix);
    ack_reader = participant.makeReader(detail::Topic::CommandAck);
    heartbeat_reader = participant.makeReader(detail::Topic::RobotHeartbeat);
    state_reader = participant.makeReader(detail::Topic::RobotState);
    config_reader = participant.makeReader(detail::Topic::StaticConfig);
    event_reader = participant.makeReader(detail::Topic::RobotEvent);
    preview_reader = participant.makeReader(detail::Topic::RgbdPreview);
    health_reader = participant.makeReader(detail::Topic::SensorHealth);
    frame_reader = participant.makeReader(detail::Topic::CameraFrame);
    command_writer = participant.makeWriter(detail::Topic::Command);
    try {
      estop_writer = participant.makeWriter(detail::Topic::EmergencyStop);
    } catch (const LinkError&) {
      // An operator certificate issued before the emergency stop had a topic of its own
      // grants no publish rule for it: the stop goes with the commands, as it did then.
      estop_writer = 0;
    }
    sim_fault_writer = participant.makeWriter(detail::Topic::SimFault);
    heartbeat_writer = participant.makeWriter(detail::Topic::StationHeartbeat);
    teleop_writer = participant.makeWriter(detail::Topic::Teleop);
    ping_writer = participant.makeWriter(detail::Topic::Ping);
    {
      // Pongs are taken and timed on DDS's receive thread the moment they arrive (as ddsperf
      // times its pongs), so a round trip does not include waking the caller.
      dds_listener_t* listener = dds_create_listener(this);
      dds_lset_data_available(listener, &Impl::onPong);
      pong_reader = participant.makeReader(detail::Topic::Pong, listener);
      dds_delete_listener(listener);
    }
    const dds_entity_t pp = participant.participant();
    waitset = detail::checkEntity(dds_create_waitset(pp), "creating waitset");
    wake = detail::checkEntity(dds_create_guardcondition(pp), "creating guard condition");
    for (const dds_entity_t reader :
         {pose_reader, fix_reader, ack_reader, heartbeat_reader, state_reader, frame_reader,
          config_reader, event_reader, preview_reader, health_reader}) {
      const dds_entity_t rc = detail::checkEntity(dds_create_readcondition(reader, DDS_ANY_STATE),
                                                  "creating read condition");
      detail::checkEntity(dds_waitset_attach(waitset, rc, reader), "attaching read condition");
    }
    detail::checkEntity(dds_waitset_attach(waitset, wake, 0), "attaching guard condition");
    thread = std::thread([this] { run(); });
  }

  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  static void onPong(dds_entity_t reader, void* arg) {
    auto* self = static_cast<Impl*>(arg);
    const auto arrived = std::chrono::steady_clock::now();
    bool ours = false;
    // discarded: a failed take leaves the pongs in the reader; the ping's own timeout reports it
    // lost.
    (void)detail::takeEach<apscr_msg_LinkPing, 16>(reader, [&](const apscr_msg_LinkPing& pong) {
      // Pongs to other stations' pings are not ours.
      std::string sender;
      if (!detail::boundedToString(pong.sender, sender) || sender != self->participant.identity()) {
        return;
      }
      std::lock_guard lock(self->pong_mutex);
      self->pong_seq = pong.seq;
      self->pong_seq_atomic.store(pong.seq, std::memory_order_release);
      self->pong_arrived = arrived;
      ours = true;
    });
    if (ours) self->pong_cv.notify_all();
  }

  ~Impl() {
    // discarded: tearing down: the reader is deleted with the participant in any case.
    (void)dds_set_listener(pong_reader, nullptr);
    stop.store(true);
    // discarded: a wake not set only delays the join to the thread's heartbeat period.
    (void)dds_set_guardcondition(wake, true);
    if (thread.joinable()) thread.join();
  }

  // The link thread: waits on the waitset, drains the readers into the mailbox, and publishes
  // the heartbeat and the teleoperation stream on time. Commands do not pass through it.
  void run() {
    auto next_heartbeat = clock.now();
    auto next_teleop = clock.now();
    bool was_held = false;
    while (!stop.load()) {
      const auto now = clock.now();
      if (now >= next_heartbeat) {
        publishHeartbeat(now);
        next_heartbeat = now + kHeartbeatPeriod;
      }
      const auto [input, input_at] = [&] {
        std::lock_guard lock(mutex);
        return std::make_pair(teleop_input, teleop_input_at);
      }();
      // Held only while the caller keeps saying so: a stale input is a release, and it stays
      // released until the caller lets go itself (setTeleop with the deadman off): a window
      // that thaws with the button still down does not start the robot again.
      const bool fresh = now - input_at <= kTeleopInputFresh;
      bool latched = false;
      {
        std::lock_guard lock(mutex);
        if (input.deadman && !fresh && was_held) stale_latched = true;
        latched = stale_latched;  // cleared by setTeleop when the caller lets go
      }
      const bool held = input.deadman && fresh && !latched;
      if (held && (!was_held || now >= next_teleop)) {
        publishTeleop(input, now);
        next_teleop = now + kTeleopPeriod;
      } else if (!held && was_held) {
        publishTeleop(TeleopInput{}, now);  // the explicit stop
        if (input.deadman) ++teleop_stale;  // the window or the poll stopped saying so
      }
      was_held = held;
      // While held, wake in time for the next sample and for the input going stale.
      const auto due = held
                           ? std::min({next_heartbeat, next_teleop,
                                       input_at + kTeleopInputFresh + std::chrono::milliseconds(1)})
                           : next_heartbeat;
      const auto wait = std::clamp<std::chrono::nanoseconds>(
          due - clock.now(), std::chrono::milliseconds(1), kHeartbeatPeriod);
      std::array<dds_attach_t, 7> triggered{};
      // discarded: a timeout or an error alike: the thread drains and writes on every pass.
      (void)dds_waitset_wait(waitset, triggered.data(), triggered.size(), wait.count());
      // Reset the wake-up (Cyclone refuses a null `triggered` and would leave it set: the
      // thread would spin).
      bool woken = false;
      // discarded: only resets the wake-up; a failure leaves it set and the next pass resets it.
      (void)dds_take_guardcondition(wake, &woken);
      drain();
    }
  }

  void publishHeartbeat(core::SteadyTime now) {
    apscr_msg_Heartbeat msg{};
    detail::copyBounded(msg.sender, participant.identity());
    msg.role = apscr_msg_ROLE_STATION;
    msg.seq = ++heartbeat_seq;
    msg.stamp_ns = core::toNanoseconds(now);
    noteWrite(dds_write(heartbeat_writer, &msg), "writing the station's heartbeat");
  }

  // A write of the link thread's: a failure is counted and its reason kept for the station.
  void noteWrite(dds_return_t rc, std::string_view what) {
    if (rc >= 0) return;
    std::lock_guard lock(write_error_mutex);
    last_write_error = detail::fromDds(rc, what).message();
    write_failures.fetch_add(1);  // after the reason: a count read never lacks one
  }

  void publishTeleop(const TeleopInput& input, core::SteadyTime now) {
    core::TeleopCommand command;
    command.sender = participant.identity();
    command.seq = ++teleop_seq;
    command.deadman = input.deadman;
    command.drive_mps = input.drive_mps;
    command.boom_mps = input.boom_mps;
    command.derrick_mps = input.derrick_mps;
    command.sent_ns = core::toNanoseconds(now);
    const apscr_msg_TeleopCommand msg = detail::toWire(command);
    noteWrite(dds_write(teleop_writer, &msg), "writing teleoperation");
  }

  /// The camera frames received, each with its own fix when it came first; with the mutex held.
  std::uint64_t takeFrames() {
    std::uint64_t received = 0;
    // One frame at a time, off the stack (75 kB).
    static thread_local std::unique_ptr<apscr_msg_CameraFrame> buffer =
        std::make_unique<apscr_msg_CameraFrame>();
    void* ptr = buffer.get();
    dds_sample_info_t info{};
    while (dds_take(frame_reader, &ptr, &info, 1, 1) == 1) {
      if (!info.valid_data) continue;
      auto f = detail::frameFromWire(*buffer, clock.now());
      if (!f) {
        ++counters.dropped_bad;
        continue;
      }
      f->fix = frame_fixes.fixOf(f->robot_ns);
      latest_frame = std::move(*f);
      ++received;
    }
    return received;
  }

  void drain() {
    std::uint64_t received = 0;
    std::unique_lock lock(mutex);
    // A sample checked by its conversion and kept as the newest with its arrival time; a bad
    // one is dropped and counted. `also` runs for each kept one.
    const auto keepNewest = [&](auto& latest, std::uint64_t* also = nullptr) {
      return [&latest, also, &received, this](const auto& msg) {
        auto value = detail::fromWire(msg);
        if (!value) {
          ++counters.dropped_bad;
          return;
        }
        using Sample = typename std::remove_reference_t<decltype(latest)>::value_type;
        latest = Sample{std::move(*value), clock.now()};
        if (also != nullptr) ++*also;
        ++received;
      };
    };
    // discarded: a failed take leaves the samples in their readers, taken at the next pass (every
    // heartbeat period at most).
    (void)detail::takeEach<apscr_msg_RobotPose>(pose_reader, [&](const apscr_msg_RobotPose& msg) {
      auto pose = detail::fromWire(msg);
      auto health = detail::healthFromWire(msg.health);
      if (!pose || !health) {
        ++counters.dropped_bad;
        return;
      }
      PoseSample sample{*pose, msg.stamp_ns, clock.now(), *health};
      latest_pose = sample;
      poses.push_back(sample);
      if (poses.size() > kMaxQueuedPoses) poses.pop_front();
      ++counters.poses;
      ++received;
    });
    // discarded: as the poses' take above.
    (void)detail::takeEach<apscr_msg_LandmarkFix, 4>(
        fix_reader, [&, keep = keepNewest(latest_fix, &counters.fixes)](const auto& msg) {
          const std::uint64_t before = counters.fixes;
          keep(msg);
          if (counters.fixes == before) return;  // refused by the field checks
          // The frame's own fix: a frame that came first gets it now.
          frame_fixes.addFix(latest_fix->value);
          if (latest_frame && !latest_frame->fix &&
              latest_frame->robot_ns == latest_fix->value.robot_ns)
            latest_frame->fix = latest_fix->value;
        });
    // discarded: as the poses' take above.
    (void)detail::takeEach<apscr_msg_CommandAck>(ack_reader, [&](const apscr_msg_CommandAck& msg) {
      auto ack = detail::fromWire(msg);
      if (!ack) {
        ++counters.dropped_bad;
        return;
      }
      if (ack->sender != participant.origin()) return;  // another station's command
      acks.push_back(std::move(*ack));
      if (acks.size() > kMaxQueuedAcks) acks.pop_front();
      ++counters.acks;
      ++received;
    });
    // discarded: as the poses' take above.
    (void)detail::takeEach<apscr_msg_Heartbeat>(
        heartbeat_reader, [&](const apscr_msg_Heartbeat& msg) {
          HeartbeatSample hb;
          const std::int64_t role = detail::rawEnum(msg.role);
          if (!detail::boundedToString(msg.sender, hb.sender) ||
              (role != apscr_msg_ROLE_ROBOT && role != apscr_msg_ROLE_SIMULATED_ROBOT &&
               role != apscr_msg_ROLE_REPLAY)) {
            ++counters.dropped_bad;
            return;
          }
          hb.simulated = role == apscr_msg_ROLE_SIMULATED_ROBOT;
          hb.replay = role == apscr_msg_ROLE_REPLAY;
          if (role == apscr_msg_ROLE_ROBOT) real_robot_seen = true;
          hb.seq = msg.seq;
          hb.sender_ns = msg.stamp_ns;
          hb.received = clock.now();
          robot_heartbeat = hb;
          ++counters.heartbeats;
          ++received;
        });
    // discarded: as the poses' take above.
    (void)detail::takeEach<apscr_msg_RobotState, 2>(state_reader, keepNewest(latest_state));
    // discarded: as the poses' take above.
    (void)detail::takeEach<apscr_msg_SensorHealth, 1>(health_reader, keepNewest(latest_health));
    // discarded: as the poses' take above.
    (void)detail::takeEach<apscr_msg_RobotEvent, 8>(event_reader,
                                                    [&](const apscr_msg_RobotEvent& msg) {
                                                      auto e = detail::fromWire(msg);
                                                      if (!e) {
                                                        ++counters.dropped_bad;
                                                        return;
                                                      }
                                                      events.push_back(std::move(*e));
                                                      if (events.size() > 200) events.pop_front();
                                                      ++received;
                                                    });
    {
      // 58 kB: off the stack, one at a time.
      static thread_local std::unique_ptr<apscr_msg_RgbdPreview> preview_buffer =
          std::make_unique<apscr_msg_RgbdPreview>();
      void* ptr = preview_buffer.get();
      dds_sample_info_t info{};
      while (dds_take(preview_reader, &ptr, &info, 1, 1) == 1) {
        if (!info.valid_data) continue;
        auto p = detail::previewFromWire(*preview_buffer, clock.now());
        if (!p) {
          ++counters.dropped_bad;
          continue;
        }
        latest_preview = std::move(*p);
        ++received;
      }
    }
    {
      // Rare and about 33 kB: off the stack too.
      static thread_local std::unique_ptr<apscr_msg_StaticConfig> config_buffer =
          std::make_unique<apscr_msg_StaticConfig>();
      void* ptr = config_buffer.get();
      dds_sample_info_t info{};
      while (dds_take(config_reader, &ptr, &info, 1, 1) == 1) {
        if (!info.valid_data) continue;
        auto config = detail::fromWire(*config_buffer);
        if (!config) {
          ++counters.dropped_bad;
          continue;
        }
        static_config = std::move(*config);
        ++received;
      }
    }
    received += takeFrames();
    if (received > 0) {
      update_count += received;
      lock.unlock();
      updated.notify_all();
    }
  }

  const core::Clock& clock;
  detail::Participant participant;
  dds_entity_t pose_reader = 0;
  dds_entity_t fix_reader = 0;
  dds_entity_t ack_reader = 0;
  dds_entity_t heartbeat_reader = 0;
  dds_entity_t state_reader = 0;
  dds_entity_t config_reader = 0;
  dds_entity_t event_reader = 0;
  dds_entity_t preview_reader = 0;
  dds_entity_t health_reader = 0;
  dds_entity_t frame_reader = 0;
  dds_entity_t command_writer = 0;
  dds_entity_t estop_writer = 0;  ///< apscr_emergency_stop: a path no command can block
  dds_entity_t sim_fault_writer = 0;
  dds_entity_t heartbeat_writer = 0;
  dds_entity_t teleop_writer = 0;
  dds_entity_t ping_writer = 0;
  dds_entity_t pong_reader = 0;
  dds_entity_t waitset = 0;
  dds_entity_t wake = 0;

  std::uint32_t heartbeat_seq = 0;  // link thread only
  std::uint32_t teleop_seq = 0;     // link thread only
  std::mutex ping_mutex;            // one ping at a time; guards ping_seq
  std::uint32_t ping_seq = 0;
  std::mutex pong_mutex;  // guards the newest pong of ours
  std::condition_variable pong_cv;
  std::uint32_t pong_seq = 0;
  std::atomic<std::uint32_t> pong_seq_atomic{0};
  std::chrono::steady_clock::time_point pong_arrived{};

  // One command or simulator request written at a time, in the order of its number (the
  // robot drops a number it has already seen). Guards command_seq.
  std::mutex send_mutex;
  std::uint32_t command_seq = 0;

  std::atomic<std::uint64_t> write_failures{0};
  mutable std::mutex write_error_mutex;  // guards last_write_error
  std::string last_write_error;

  mutable std::mutex mutex;  // guards everything below
  mutable std::condition_variable updated;
  TeleopInput teleop_input;
  core::SteadyTime teleop_input_at{};          // when setTeleop last said so
  std::atomic<std::uint64_t> teleop_stale{0};  // held inputs let go by going stale
  bool stale_latched = false;    // under mutex: let go by staleness, until the caller lets go
  bool real_robot_seen = false;  // under mutex: a ROLE_ROBOT heartbeat arrived once
  std::optional<PoseSample> latest_pose;
  std::optional<core::Received<core::LocalizationFix>> latest_fix;
  std::deque<PoseSample> poses;
  std::deque<core::CommandAck> acks;
  std::optional<HeartbeatSample> robot_heartbeat;
  std::optional<core::Received<core::RobotStatus>> latest_state;
  std::optional<core::StaticConfig> static_config;
  std::deque<core::RobotEvent> events;
  std::optional<RgbdPreviewSample> latest_preview;
  std::optional<core::Received<core::SensorHealth>> latest_health;
  std::optional<FrameSample> latest_frame;
  FrameFixJoin frame_fixes;  ///< the fixes kept for their frames
  LinkCounters counters;
  std::uint64_t update_count = 0;

  std::atomic<bool> stop{false};
  std::thread thread;  // last: started after everything above exists
};

StationLink::StationLink(const LinkConfig& config, const core::Clock& clock)
    : impl_(std::make_unique<Impl>(config, clock)) {}
StationLink::~StationLink() = default;

const core::Clock& StationLink::systemClock() {
  static const core::SystemClock clock;
  return clock;
}

core::OperatorCommand StationLink::sendCommand(core::CommandKind kind, core::Status* written) {
  // Written here, on the caller's thread (Cyclone's writes are thread-safe): waking the link
  // thread for it cost an emergency stop milliseconds whenever the two cores were busy.
  std::lock_guard lock(impl_->send_mutex);
  core::OperatorCommand command;
  command.seq = ++impl_->command_seq;
  command.sender = impl_->participant.identity();
  command.command_id = command.sender + "#" + std::to_string(command.seq);
  command.kind = kind;
  command.sent_ns = core::toNanoseconds(impl_->clock.now());
  const apscr_msg_OperatorCommand msg = detail::toWire(command);
  // The emergency stop on its own topic: a queue full of commands (a flooding sender's)
  // cannot hold it back. A robot from before that topic has no reader on it (and an operator
  // certificate from before grants no writer): then the stop goes with the commands.
  // Only a robot's reader counts: this station's own recorder, `apscr echo` or a bench read the
  // stop's topic too, and a robot too old to read it would otherwise never get the stop.
  const bool own_path = kind == core::CommandKind::EmergencyStop && impl_->estop_writer > 0 &&
                        robotReadsStops(impl_->estop_writer, impl_->heartbeat_reader);
  const auto writeOn = [&](bool on_own_topic) {
    return detail::fromDds(
        dds_write(on_own_topic ? impl_->estop_writer : impl_->command_writer, &msg),
        "writing the command");
  };
  const core::Status status = kind == core::CommandKind::EmergencyStop
                                  ? detail::writeEmergencyStop(own_path, writeOn)
                                  : writeOn(false);
  if (written != nullptr) *written = status;
  return command;
}

StationLink::WriteFailures StationLink::writeFailures() const {
  WriteFailures f;
  f.count = impl_->write_failures.load();
  std::lock_guard lock(impl_->write_error_mutex);
  f.last = impl_->last_write_error;
  return f;
}

core::SimFaultRequest StationLink::injectSimFault(const std::string& fault, double duration_s,
                                                  core::Status* written) {
  std::lock_guard lock(impl_->send_mutex);
  core::SimFaultRequest request;
  request.seq = ++impl_->command_seq;
  request.sender = impl_->participant.identity();
  request.command_id = request.sender + "#" + std::to_string(request.seq);
  request.fault = fault;
  request.duration_s = duration_s;
  request.sent_ns = core::toNanoseconds(impl_->clock.now());
  const apscr_msg_SimFault msg = detail::toWire(request);
  const core::Status status =
      detail::fromDds(dds_write(impl_->sim_fault_writer, &msg), "writing the simulator request");
  if (written != nullptr) *written = status;
  return request;
}

void StationLink::setTeleop(const TeleopInput& input) {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->teleop_input = input;
    impl_->teleop_input_at = impl_->clock.now();
    if (!input.deadman) impl_->stale_latched = false;
  }
  // discarded: a wake not set delays the teleoperation sample to the thread's next pass, bounded by
  // kHeartbeatPeriod.
  (void)dds_set_guardcondition(impl_->wake, true);
}

TeleopInput StationLink::teleop() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->teleop_input;
}

std::optional<std::chrono::nanoseconds> StationLink::ping(std::chrono::milliseconds timeout) {
  std::lock_guard ping_lock(impl_->ping_mutex);
  apscr_msg_LinkPing msg{};
  detail::copyBounded(msg.sender, impl_->participant.identity());
  msg.seq = ++impl_->ping_seq;
  // The round trip is measured on the system's steady clock: a ping is about the network,
  // not plant time.
  const auto start = std::chrono::steady_clock::now();
  msg.sent_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(start.time_since_epoch()).count();
  {
    std::lock_guard lock(impl_->mutex);
    ++impl_->counters.pings;
  }
  if (dds_write(impl_->ping_writer, &msg) < 0) return std::nullopt;
  // Polled for up to a millisecond before blocking: a round trip of tens of microseconds
  // would otherwise include the idle CPU's wake-up (ddsperf sends its next ping from the
  // receive thread and so never sleeps in between). The answer is timed on arrival either way.
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(1)) {
    if (impl_->pong_seq_atomic.load(std::memory_order_acquire) == msg.seq) break;
  }
  std::unique_lock lock(impl_->pong_mutex);
  // A late answer to an earlier ping carries an older seq and does not count.
  if (!impl_->pong_cv.wait_until(lock, start + timeout,
                                 [&] { return impl_->pong_seq == msg.seq; })) {
    return std::nullopt;
  }
  return impl_->pong_arrived - start;
}

namespace {
bool writerMatched(dds_entity_t writer) {
  dds_publication_matched_status_t st{};
  return dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK && st.current_count > 0;
}

/// The participant keys of the endpoints `entity` has matched (its readers for a writer, its
/// writers for a reader).
std::vector<dds_guid_t> matchedParticipants(dds_entity_t entity, bool writer) {
  std::array<dds_instance_handle_t, 64> handles{};
  const dds_return_t n = writer
                             ? dds_get_matched_subscriptions(entity, handles.data(), handles.size())
                             : dds_get_matched_publications(entity, handles.data(), handles.size());
  std::vector<dds_guid_t> keys;
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, static_cast<dds_return_t>(handles.size()));
       ++i) {
    const dds_instance_handle_t h = handles[static_cast<std::size_t>(i)];
    dds_builtintopic_endpoint_t* e = writer ? dds_get_matched_subscription_data(entity, h)
                                            : dds_get_matched_publication_data(entity, h);
    if (e == nullptr) continue;  // it left between the two calls
    keys.push_back(e->participant_key);
    dds_builtintopic_free_endpoint(e);
  }
  return keys;
}

/// Whether a participant that publishes the robot's heartbeat (a robot) reads the stop's own
/// topic: then the stop goes there, where no queue of commands can hold it back; otherwise
/// with the commands, which every robot reads.
bool robotReadsStops(dds_entity_t estop_writer, dds_entity_t robot_heartbeat_reader) {
  if (!writerMatched(estop_writer)) return false;
  const std::vector<dds_guid_t> robots = matchedParticipants(robot_heartbeat_reader, false);
  for (const dds_guid_t& reader : matchedParticipants(estop_writer, true)) {
    for (const dds_guid_t& robot : robots) {
      if (std::memcmp(reader.v, robot.v, sizeof(reader.v)) == 0) return true;
    }
  }
  return false;
}
bool readerMatched(dds_entity_t reader) {
  dds_subscription_matched_status_t st{};
  return dds_get_subscription_matched_status(reader, &st) == DDS_RETCODE_OK && st.current_count > 0;
}
}  // namespace

bool StationLink::commandsMatched() const {
  return writerMatched(impl_->command_writer) && readerMatched(impl_->ack_reader) &&
         (impl_->estop_writer == 0 || writerMatched(impl_->estop_writer));
}

bool StationLink::simFaultsMatched() const {
  return writerMatched(impl_->sim_fault_writer) && readerMatched(impl_->ack_reader);
}

bool StationLink::pingMatched() const {
  return writerMatched(impl_->ping_writer) && readerMatched(impl_->pong_reader);
}

std::optional<PoseSample> StationLink::latestPose() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->latest_pose;
}

const core::Clock& StationLink::clock() const { return impl_->clock; }

std::optional<core::Received<core::LocalizationFix>> StationLink::latestFix() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->latest_fix;
}

std::optional<core::Received<core::RobotStatus>> StationLink::latestState() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->latest_state;
}

std::optional<core::Received<core::SensorHealth>> StationLink::latestSensorHealth() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->latest_health;
}

std::vector<core::RobotEvent> StationLink::takeEvents() {
  std::lock_guard lock(impl_->mutex);
  std::vector<core::RobotEvent> out(impl_->events.begin(), impl_->events.end());
  impl_->events.clear();
  return out;
}

std::optional<RgbdPreviewSample> StationLink::latestRgbdPreview() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->latest_preview;
}

std::optional<core::StaticConfig> StationLink::staticConfig() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->static_config;
}

std::optional<FrameSample> StationLink::latestFrame() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->latest_frame;
}

std::optional<core::SteadyTime> StationLink::lastFrameArrival() const {
  std::lock_guard lock(impl_->mutex);
  if (!impl_->latest_frame) return std::nullopt;
  return impl_->latest_frame->received;
}

std::vector<PoseSample> StationLink::takePoses() {
  std::lock_guard lock(impl_->mutex);
  std::vector<PoseSample> out(impl_->poses.begin(), impl_->poses.end());
  impl_->poses.clear();
  return out;
}

std::vector<core::CommandAck> StationLink::takeAcks() {
  std::lock_guard lock(impl_->mutex);
  std::vector<core::CommandAck> out(impl_->acks.begin(), impl_->acks.end());
  impl_->acks.clear();
  return out;
}

std::optional<HeartbeatSample> StationLink::lastRobotHeartbeat() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->robot_heartbeat;
}

LinkCounters StationLink::counters() const {
  std::lock_guard lock(impl_->mutex);
  LinkCounters c = impl_->counters;
  c.teleop_stale = impl_->teleop_stale.load();
  return c;
}

const std::string& StationLink::identity() const { return impl_->participant.identity(); }
const std::string& StationLink::origin() const { return impl_->participant.origin(); }

bool StationLink::realRobotSeen() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->real_robot_seen;
}

std::uint64_t StationLink::updateCount() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->update_count;
}

bool StationLink::waitForUpdate(std::uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(impl_->mutex);
  return impl_->updated.wait_for(lock, timeout, [&] { return impl_->update_count > seen; });
}

}  // namespace apscr::link
