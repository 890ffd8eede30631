// The station's targets, measured in its real window (under Xvfb with software OpenGL when
// there is no display), each against a named peer measured in the same run:
//   1. The map with a one-million-point trajectory: frames per second of MapView (the path
//      thinned to half a pixel as it grows; in the follow view to a pixel where it looks)
//      against a plain VTK polyline of every point, the same size of window, same scene size;
//      and the station's own map drawn as often as it can be while the demo runs. Target: at
//      least 30 fps.
//   2. Emergency stop: from the left-button press on the window's button, and from Escape,
//      both through the X server (XTEST: the path a real mouse's takes), to the command leaving
//      the station (its send stamp) and to its arrival at a passive DDS reader of this process;
//      against StationLink::sendCommand called directly (no window) to the same reader. The
//      map is redrawn meanwhile as when following a driving robot. Target: under 5 ms.
//   3. The station with the demo running (apscr-onboard --sim, camera and pose streams, the
//      robot driving): its CPU (this process) and how often its panels refresh. Targets: under
//      50 % of one core, every panel at least 20 times a second.
//   4. An alarm: from the robot's state with a new latched fault arriving (the plant
//      simulator's backfire, heard by a second station's reader in this process) to the
//      window's alarm raised and its tone chosen. Target: within 200 ms.
// JSON lines, then a summary line. Usage: station_bench [--quick]
// On a desktop it moves the pointer to the emergency stop and clicks it: leave the mouse alone
// while it runs, or run it under xvfb-run.
#include "alarm_panel.hpp"
#include "apscr/link/link_monitor.hpp"
#include "apscr/link/station_link.hpp"
#include "apscr/widgets/map_view.hpp"
#include "bench_child.hpp"
#include "estop_watch.hpp"
#include "find_named.hpp"
#include "main_window.hpp"
#include "x_input.hpp"

#include <QVTKOpenGLStereoWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderer.h>
#include <nlohmann/json.hpp>

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QPushButton>
#include <QSurfaceFormat>
#include <QTest>
#include <QTimer>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using apscr::app::ui;
using apscr::core::Pose2;

using apscr::bench::Child;

// Runs the application's own event loop for `ms` (as the station's exec() would).
void processEvents(int ms) {
  QEventLoop loop;
  QTimer::singleShot(ms, &loop, &QEventLoop::quit);
  loop.exec();
}

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// A long session's path: passes back and forth along the 60 m fence with a wobble and the
// localization's jitter, 50 Hz of poses.
std::vector<Eigen::Vector2d> longPath(std::size_t n) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(n);
  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0.0, 0.002);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = 0.005 * static_cast<double>(i);  // metres driven (0.25 m/s at 50 Hz)
    const double lap = std::fmod(s, 120.0);
    const double x = lap < 60.0 ? lap : 120.0 - lap;
    out.emplace_back(x + jitter(rng), -0.55 + 0.02 * std::sin(0.3 * s) + jitter(rng));
  }
  return out;
}

struct MapFigures {
  double fps = 0.0;
  double append_us_per_point = 0.0;
  std::size_t drawn_segments = 0;
};

// Renders `frames` frames, the robot moved by a pixel each so every frame is really drawn.
MapFigures benchMapView(const std::vector<Eigen::Vector2d>& path, int frames,
                        apscr::widgets::MapViewMode mode) {
  apscr::widgets::MapView map(apscr::core::defaultPlantLayout());
  map.setViewMode(mode);
  map.resize(1280, 500);
  map.show();
  (void)QTest::qWaitForWindowExposed(&map);
  processEvents(200);
  map.render();
  MapFigures f;
  const auto t0 = Clock::now();
  for (const Eigen::Vector2d& p : path) map.appendPath(p);
  f.append_us_per_point =
      std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / path.size();
  map.render();
  processEvents(100);
  const auto t1 = Clock::now();
  for (int i = 0; i < frames; ++i) {
    map.setRobotPose({10.0 + 0.1 * i, -0.55, 0.0}, true);
    map.render();
  }
  f.fps = frames / std::chrono::duration<double>(Clock::now() - t1).count();
  f.drawn_segments = map.drawnPathSegmentCount();
  return f;
}

// The peer: the same scene size and window, every point of the path in one VTK polyline.
double benchPlainPolyline(const std::vector<Eigen::Vector2d>& path, int frames) {
  QVTKOpenGLStereoWidget widget;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  widget.setRenderWindow(window);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(static_cast<vtkIdType>(path.size()));
  for (const auto& p : path) lines->InsertCellPoint(points->InsertNextPoint(p.x(), p.y(), 0.04));
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  renderer->AddActor(actor);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetFocalPoint(31.0, 0.6, 0.0);
  camera->SetPosition(31.0, 0.6, 100.0);
  camera->SetParallelScale(27.0);
  widget.resize(1280, 500);
  widget.show();
  (void)QTest::qWaitForWindowExposed(&widget);
  processEvents(200);
  window->Render();  // the first upload
  const auto t0 = Clock::now();
  for (int i = 0; i < frames; ++i) {
    actor->SetPosition(0.01 * i, 0.0, 0.0);
    window->Render();
  }
  return frames / std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Latency {
  double median_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
  int lost = 0;
};

Latency summarise(std::vector<double> ms, int lost) {
  Latency l;
  l.lost = lost;
  if (ms.empty()) return l;
  std::sort(ms.begin(), ms.end());
  l.median_ms = ms[ms.size() / 2];
  l.p99_ms = ms[std::min(ms.size() - 1, static_cast<std::size_t>(0.99 * (ms.size() - 1) + 0.5))];
  l.max_ms = ms.back();
  return l;
}

// A passive reader of the commands on a thread of its own, which stamps each one's arrival:
// the time is the wire's, not the GUI thread's (a click handler still running after its write
// would otherwise be counted).
struct Arrival {
  Clock::time_point at;    // seen by the watching reader
  Clock::time_point sent;  // stamped by the sender before its write
  std::string command_id;  // for the robot's own trace of carrying it out
};

// One stop pressed: when the press began and the command it sent (from the wire).
struct Pressed {
  Clock::time_point t0;
  std::string command_id;
};

// The robot's trace of the stops it carried out (apscr-onboard --stop-trace): by command id,
// the moment its safe outputs were written, on this machine's monotonic clock (the bench's).
std::map<std::string, Clock::time_point> readStopTrace(const std::filesystem::path& path) {
  std::map<std::string, Clock::time_point> done;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const std::size_t space = line.rfind(' ');
    if (space == std::string::npos) continue;
    try {
      done[line.substr(0, space)] =
          Clock::time_point(std::chrono::nanoseconds(std::stoll(line.substr(space + 1))));
    } catch (const std::exception&) {
      // a line cut short by the robot's exit: not a stop carried out
    }
  }
  return done;
}

// From each press to the robot's safe outputs; a stop the robot never carried out is lost.
std::vector<double> toRobot(const std::vector<Pressed>& pressed,
                            const std::map<std::string, Clock::time_point>& done, int& lost) {
  std::vector<double> ms;
  for (const Pressed& p : pressed) {
    const auto it = done.find(p.command_id);
    if (it == done.end()) {
      ++lost;
      continue;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(it->second - p.t0).count());
  }
  return ms;
}

// The I/O board simulator's output lines (apscr-io-sim's standard output, into a file), read
// as they are appended: each change of the outputs with the monotonic moment it was applied.
class BoardLines {
 public:
  explicit BoardLines(std::filesystem::path path) : path_(std::move(path)) {}
  // The newest drive_enable with its moment, after reading what was appended.
  std::optional<std::pair<bool, Clock::time_point>> driveEnable() {
    std::ifstream in(path_);
    in.seekg(offset_);
    std::string line;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // a line not finished yet: read again next time
      offset_ += static_cast<std::streamoff>(line.size() + 1);
      try {
        const nlohmann::json j = nlohmann::json::parse(line);
        last_ = std::make_pair(
            j.at("outputs").at("drive_enable").get<bool>(),
            Clock::time_point(std::chrono::nanoseconds(j.at("monotonic_ns").get<std::int64_t>())));
      } catch (const std::exception&) {
        // not an output line
      }
    }
    return last_;
  }

 private:
  std::filesystem::path path_;
  std::streamoff offset_ = 0;
  std::optional<std::pair<bool, Clock::time_point>> last_;
};

class WireWatch {
 public:
  explicit WireWatch(const apscr::link::LinkConfig& config)
      : monitor_(config, std::vector<std::string>{"apscr_emergency_stop", "apscr_command"}),
        thread_([this] { run(); }) {}
  ~WireWatch() {
    stop_.store(true);
    thread_.join();
  }
  WireWatch(const WireWatch&) = delete;
  WireWatch& operator=(const WireWatch&) = delete;

  [[nodiscard]] std::uint32_t publishers() const { return publishers_.load(); }
  [[nodiscard]] std::size_t count() const {
    std::lock_guard lock(mutex_);
    return arrivals_.size();
  }
  // The arrival of command number `n` (counted from 0), waited for until `deadline`.
  std::optional<Arrival> arrival(std::size_t n, Clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    if (!arrived_.wait_until(lock, deadline, [&] { return arrivals_.size() > n; })) {
      return std::nullopt;
    }
    return arrivals_[n];
  }
  // The same while the GUI thread runs its event loop: the window must handle the input.
  std::optional<Arrival> arrivalRunningEvents(std::size_t n, Clock::time_point deadline) {
    QTimer timeout;  // wakes the loop at the deadline
    timeout.setSingleShot(true);
    timeout.start(static_cast<int>(
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count() +
        1));
    while (count() <= n && Clock::now() < deadline) {
      QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents);
    }
    return arrival(n, Clock::now());
  }

 private:
  void run() {
    while (!stop_.load()) {
      (void)monitor_.wait(20);  // on a timeout too: the count of publishers changes unasked
      const auto now = Clock::now();
      std::vector<std::string> json;
      monitor_.poll(&json);
      // The stop's own topic (a robot of today has a reader on it, so every station writes
      // its stops there; the commands topic carries them only for an older robot).
      for (const apscr::link::TopicInfo& t : monitor_.topics()) {
        if (t.name == "apscr_emergency_stop") publishers_.store(t.publishers);
      }
      const bool more = !json.empty();
      {
        std::lock_guard lock(mutex_);
        for (const std::string& j : json) {
          // When the sender stamped it, just before its write: the moment it left.
          const nlohmann::json command = nlohmann::json::parse(j);
          const auto sent = command.value("sent_ns", std::int64_t{0});
          arrivals_.push_back({now, Clock::time_point(std::chrono::nanoseconds(sent)),
                               command.value("command_id", std::string())});
        }
      }
      if (more) {
        arrived_.notify_all();
        // Wakes the GUI thread when it waits in its event loop (arrivalRunningEvents).
        QMetaObject::invokeMethod(
            qApp, [] {}, Qt::QueuedConnection);
      }
    }
  }

  apscr::link::LinkMonitor monitor_;
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<Arrival> arrivals_;
  std::atomic<std::uint32_t> publishers_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: started after everything above exists
};

// Times one emergency stop from `send` to its arrival at the watching reader; with
// `run_events`, the GUI thread runs its event loop meanwhile (input through the X server).
template <typename Send>
void timeStop(WireWatch& wire, std::vector<double>& ms, int& lost, bool run_events, Send&& send,
              std::vector<double>* to_write, std::vector<Pressed>& pressed) {
  const std::size_t n = wire.count();
  const auto t0 = Clock::now();
  send();
  const auto deadline = t0 + std::chrono::milliseconds(500);
  if (const auto got =
          run_events ? wire.arrivalRunningEvents(n, deadline) : wire.arrival(n, deadline)) {
    ms.push_back(std::chrono::duration<double, std::milli>(got->at - t0).count());
    pressed.push_back({t0, got->command_id});
    if (to_write != nullptr) {
      to_write->push_back(std::chrono::duration<double, std::milli>(got->sent - t0).count());
    }
  } else {
    ++lost;
  }
}

void printLatency(const std::string& name, const Latency& l, int trials, const std::string& input) {
  std::cout << nlohmann::json{{"bench", name},     {"input", input},           {"count", trials},
                              {"lost", l.lost},    {"median_ms", l.median_ms}, {"p99_ms", l.p99_ms},
                              {"max_ms", l.max_ms}}
                   .dump()
            << std::endl;
}

// 4. The emergency stop to the I/O board: the robot on apscr-io-sim over Modbus TCP on
// loopback (as on a real robot, its board simulated), the window's stop clicked through the X
// server while the board drives the drive's enable, timed to the moment the board applied it
// off. Before each press a second station resets the stop; the board enables the drive again
// (a reset never starts motion: enabled, nothing moves).
Latency benchBoardStop(int presses, const std::filesystem::path& bin, int domain) {
  const std::string tag = std::to_string(getpid());
  const std::filesystem::path board_out =
      std::filesystem::temp_directory_path() / ("station-bench-board-" + tag + ".jsonl");
  const int port = 20000 + static_cast<int>(getpid() % 20000);
  Child board({(bin / "apscr-io-sim").string(), "--tcp", "127.0.0.1:" + std::to_string(port)},
              board_out.string());
  BoardLines lines(board_out);
  QElapsedTimer wait;
  wait.start();
  while (wait.elapsed() < 10000 && !lines.driveEnable()) processEvents(20);  // serving
  apscr::link::LinkConfig config;
  config.domain_id = domain;
  config.partition = "station-bench-board-" + tag;
  config.identity = "station-bench-board";
  Child robot({(bin / "apscr-onboard").string(), "--hardware",
               "modbus-tcp:127.0.0.1:" + std::to_string(port), "--board-is-simulated", "--insecure",
               "--domain", std::to_string(domain), "--partition", config.partition});
  Latency result;
  {
    apscr::app::MainWindow window(config);
    window.resize(1600, 900);
    window.show();
    (void)QTest::qWaitForWindowExposed(&window);
    apscr::link::LinkConfig resetter_config = config;
    resetter_config.identity = "station-bench-resetter";
    apscr::link::StationLink resetter(resetter_config);
    std::string why;
    const std::unique_ptr<apscr::testing::XInput> x = apscr::testing::XInput::open("", why);
    const auto enabled = [&] {
      const auto d = lines.driveEnable();
      return d && d->first;
    };
    while (wait.elapsed() < 40000 &&
           !(enabled() && ui<QPushButton>(window, "start")->isEnabled())) {
      processEvents(20);
    }
    if (!x || !enabled()) {
      std::fprintf(stderr, "station_bench: the board's stop not measured: %s\n",
                   !x ? why.c_str() : "the board never enabled the drive");
      std::filesystem::remove(board_out);
      result.lost = presses;
      return result;
    }
    QPushButton* estop = ui<QPushButton>(window, "emergency_stop");
    std::vector<double> ms;
    int lost = 0;
    for (int i = 0; i < presses; ++i) {
      QElapsedTimer reset;
      reset.start();
      qint64 last_reset = -1000;
      while (!enabled() && reset.elapsed() < 5000) {
        if (reset.elapsed() - last_reset >= 500) {
          (void)resetter.sendCommand(apscr::core::CommandKind::Reset);
          last_reset = reset.elapsed();
        }
        processEvents(5);
      }
      if (!enabled()) {
        ++lost;
        continue;
      }
      const QPoint at = estop->mapToGlobal(estop->rect().center());
      x->moveTo(at.x(), at.y());
      processEvents(10);
      const auto t0 = Clock::now();
      x->button(true);
      std::optional<Clock::time_point> off;
      while (!off && Clock::now() - t0 < std::chrono::milliseconds(500)) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 1);
        if (const auto d = lines.driveEnable(); d && !d->first && d->second >= t0) off = d->second;
      }
      x->button(false);
      if (off) {
        ms.push_back(std::chrono::duration<double, std::milli>(*off - t0).count());
      } else {
        ++lost;
      }
      processEvents(10);
    }
    result = summarise(ms, lost);
  }
  std::filesystem::remove(board_out);
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  bool help = false;
  int board_presses = 0;
  std::string bad;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--help" || a == "-h") {
      help = true;
    } else if (a == "--board-presses" && i + 1 < argc) {
      try {
        board_presses = std::stoi(argv[++i]);
      } catch (const std::exception&) {
        board_presses = -1;
      }
      if (board_presses < 0 || board_presses > 100000)
        bad = std::string("--board-presses ") + argv[i];
    } else {
      bad = a;
    }
  }
  if (help || !bad.empty()) {
    if (!bad.empty()) std::cerr << "station_bench: unknown or bad argument '" << bad << "'\n";
    (help ? std::cout : std::cerr)
        << "station_bench: the station's targets in its real window, each against a peer\n"
           "measured in the same run (map fps with a million-point path vs a plain VTK\n"
           "polyline; e-stop click and Escape to the wire and to the robot's safe outputs vs a\n"
           "direct call; CPU and panel rates with the demo running). Prints JSON lines, then a\n"
           "summary line. It clicks the e-stop through the X server: run it under Xvfb, or\n"
           "leave the mouse.\n"
           "Usage: station_bench [--quick] [--board-presses N]\n"
           "  --quick             fewer frames and presses (30 instead of 300: 20 s, not 70)\n"
           "  --board-presses N   also N presses with the robot on apscr-io-sim (Modbus TCP on\n"
           "                      loopback), each timed to the board's drive enable going off\n"
           "Examples:\n"
           "  xvfb-run -a -s \"-screen 0 1920x1080x24\" build/ci/bin/station_bench\n"
           "  xvfb-run -a -s \"-screen 0 1920x1080x24\" build/ci/bin/station_bench --board-presses "
           "300\n"
           "  build/ci/bin/station_bench --quick | grep estop\n";
    return help ? 0 : 2;
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLStereoWidget::defaultFormat());
  setenv("APSCR_MUTE_ALARMS", "1", 1);  // a bench measures; it does not sound
  QApplication app(argc, argv);
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe");
  const std::string onboard = (exe.parent_path() / "apscr-onboard").string();
  const int domain = 190 + static_cast<int>(getpid() % 30);

  // 1. The map with a million-point trajectory.
  const std::vector<Eigen::Vector2d> path = longPath(1'000'000);
  const int frames = quick ? 15 : 60;
  const MapFigures ours = benchMapView(path, frames, apscr::widgets::MapViewMode::TopDown);
  const MapFigures follow = benchMapView(path, frames, apscr::widgets::MapViewMode::Follow);
  const double plain_fps = benchPlainPolyline(path, quick ? 5 : 20);
  std::cout << nlohmann::json{{"bench", "map_million_points"},
                              {"points", path.size()},
                              {"drawn_segments", ours.drawn_segments},
                              {"fps", ours.fps},
                              {"append_us_per_point", ours.append_us_per_point},
                              {"peer", "vtk_polyline_every_point"},
                              {"peer_fps", plain_fps},
                              {"ratio", ours.fps / plain_fps},
                              {"follow_view_fps", follow.fps},
                              {"follow_view_drawn_segments", follow.drawn_segments}}
                   .dump()
            << std::endl;

  // 2 and 3: the station's window against a real simulated robot.
  apscr::link::LinkConfig config;
  config.domain_id = domain;
  config.partition = "station-bench-" + std::to_string(getpid());
  config.identity = "station-bench";
  // The robot writes down the moment each stop's safe outputs were written: the far end of
  // the emergency stop's path, from the operator's click to the robot's actuators.
  const std::filesystem::path stop_trace =
      std::filesystem::temp_directory_path() /
      ("station-bench-stops-" + std::to_string(getpid()) + ".txt");
  std::filesystem::remove(stop_trace);
  Child robot({onboard, "--sim", "--domain", std::to_string(domain), "--partition",
               config.partition, "--speed-mps", "0.3", "--stop-trace", stop_trace.string()});
  std::optional<WireWatch> wire;
  double cpu_pct = 0.0;
  double refresh_hz = 0.0;
  double in_station_fps = 0.0;
  Latency window_stop;
  Latency key_stop;
  Latency click_write;  // the input to the station's write: the command leaving the station
  Latency key_write;
  Latency direct_stop;
  Latency click_robot;  // the input to the robot's safe outputs
  Latency key_robot;
  Latency call_robot;
  Latency alarm_latency;  // the robot's state with a new fault arriving to the alarm raised
  int alarm_lost = 0;
  std::string input;
  const int trials = quick ? 30 : 300;
  {
    apscr::app::MainWindow window(config);
    window.resize(1600, 900);
    window.show();
    (void)QTest::qWaitForWindowExposed(&window);
    QElapsedTimer wait;
    wait.start();
    while (wait.elapsed() < 20000 && !ui<QPushButton>(window, "start")->isEnabled())
      processEvents(50);
    if (!ui<QPushButton>(window, "start")->isEnabled()) {
      std::fprintf(stderr, "station_bench: the robot did not come up\n");
      return 1;
    }
    // Driving: start; the robot moves to its first cut by itself.
    QTest::mouseClick(ui<QPushButton>(window, "start"), Qt::LeftButton);
    while (wait.elapsed() < 40000 &&
           !(window.robotState() && window.robotState()->drive_speed_mps > 0.05)) {
      processEvents(50);
    }
    processEvents(1000);
    const double seconds = quick ? 5.0 : 20.0;
    const double cpu0 = cpuSeconds();
    const std::uint64_t refreshes0 = window.refreshCount();
    const auto t0 = Clock::now();
    processEvents(static_cast<int>(seconds * 1000));
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    cpu_pct = 100.0 * (cpuSeconds() - cpu0) / wall;
    refresh_hz = static_cast<double>(window.refreshCount() - refreshes0) / wall;
    std::cout << nlohmann::json{{"bench", "station_demo_load"},
                                {"seconds", wall},
                                {"cpu_percent_of_one_core", cpu_pct},
                                {"panel_refresh_hz", refresh_hz},
                                {"robot_moving", window.robotState() &&
                                                     window.robotState()->drive_speed_mps > 0.05}}
                     .dump()
              << std::endl;

    // The station's own map with a million-point path, drawn as often as it can be while the
    // demo runs on (the window's refresh, the robot and the simulator share the two cores):
    // each turn handles the window's events, moves the robot two pixels and draws.
    {
      apscr::widgets::MapView* map = ui<apscr::widgets::MapView>(window, "map");
      for (const Eigen::Vector2d& p : path) map->appendPath(p);
      processEvents(200);
      const int renders0 = map->renderCount();
      const auto t1 = Clock::now();
      for (int i = 0; Clock::now() - t1 < std::chrono::seconds(quick ? 2 : 5); ++i) {
        QCoreApplication::processEvents();
        map->setRobotPose({i % 2 == 0 ? 20.0 : 20.1, -0.55, 0.0}, true);
        map->render();
      }
      in_station_fps = (map->renderCount() - renders0) /
                       std::chrono::duration<double>(Clock::now() - t1).count();
      std::cout << nlohmann::json{{"bench", "map_million_points_in_station_under_demo"},
                                  {"points", path.size()},
                                  {"drawn_segments", map->drawnPathSegmentCount()},
                                  {"fps", in_station_fps}}
                       .dump()
                << std::endl;
    }

    // The emergency stop clicked on the window, against the same command sent by a second
    // station's direct call, alternately, under the same load (the window and the robot
    // running). The reader that sees them on the wire joins only now: it is no part of the
    // station's load.
    apscr::link::LinkConfig direct_config = config;
    direct_config.identity = "station-bench-direct";
    apscr::link::StationLink direct(direct_config);
    wire.emplace(config);
    while (wait.elapsed() < 60000 && (wire->publishers() < 2 || !direct.commandsMatched()))
      processEvents(50);
    processEvents(500);
    // The window as while following a driving robot (the robot is stopped after the first
    // emergency stop): its map redrawn at every refresh, so an input often comes in the
    // middle of a render, as it would.
    QTimer moving;
    int step = 0;
    QObject::connect(&moving, &QTimer::timeout, [&] {
      ui<apscr::widgets::MapView>(window, "map")
          ->setRobotPose({++step % 2 == 0 ? 20.0 : 20.1, -0.55, 0.0}, true);
    });
    moving.start(30);
    std::string why;
    const std::unique_ptr<apscr::testing::XInput> x = apscr::testing::XInput::open("", why);
    if (!x) std::fprintf(stderr, "station_bench: %s: the clicks go through QTest\n", why.c_str());
    QPushButton* estop = ui<QPushButton>(window, "emergency_stop");
    std::vector<double> clicked;
    std::vector<double> keyed;
    std::vector<double> clicked_write;  // from the input to the station's write
    std::vector<double> keyed_write;
    std::vector<double> called;
    std::vector<Pressed> clicks;  // each press and its command, for the robot's trace
    std::vector<Pressed> keys;
    std::vector<Pressed> calls;
    int clicked_lost = 0;
    int keyed_lost = 0;
    int called_lost = 0;
    const std::size_t wire_before = wire->count();
    for (int i = 0; i < trials; ++i) {
      if (x) {
        const QPoint at = estop->mapToGlobal(estop->rect().center());
        x->moveTo(at.x(), at.y());
        processEvents(10);
        timeStop(
            *wire, clicked, clicked_lost, true, [&] { x->button(true); }, &clicked_write, clicks);
        x->button(false);
        processEvents(10);
        timeStop(
            *wire, keyed, keyed_lost, true, [&] { x->escape(true); }, &keyed_write, keys);
        x->escape(false);
      } else {
        timeStop(
            *wire, clicked, clicked_lost, false, [&] { QTest::mouseClick(estop, Qt::LeftButton); },
            &clicked_write, clicks);
      }
      processEvents(10);
      timeStop(
          *wire, called, called_lost, false,
          [&] { (void)direct.sendCommand(apscr::core::CommandKind::EmergencyStop); }, nullptr,
          calls);
      processEvents(10);
    }
    moving.stop();
    // Each press must send one stop, not one from the window and one from its watch.
    processEvents(500);
    const std::size_t expected = clicked.size() + keyed.size() + called.size();
    std::cout << nlohmann::json{{"bench", "estop_one_command_per_press"},
                                {"sent", expected},
                                {"on_the_wire", wire->count() - wire_before},
                                {"watch", window.estopWatch() != nullptr
                                              ? "x-input"
                                              : window.estopWatchMissing()},
                                {"watch_presses", window.estopWatch() != nullptr
                                                      ? window.estopWatch()->presses()
                                                      : 0}}
                     .dump()
              << std::endl;
    input = x ? "xtest" : "qtest";
    window_stop = summarise(clicked, clicked_lost);
    key_stop = summarise(keyed, keyed_lost);
    click_write = summarise(clicked_write, 0);
    key_write = summarise(keyed_write, 0);
    direct_stop = summarise(called, called_lost);
    // The robot's end: its trace, read once every stop had time to arrive.
    const auto done = readStopTrace(stop_trace);
    int click_robot_lost = 0;
    int key_robot_lost = 0;
    int call_robot_lost = 0;
    click_robot = summarise(toRobot(clicks, done, click_robot_lost), click_robot_lost);
    key_robot = summarise(toRobot(keys, done, key_robot_lost), key_robot_lost);
    call_robot = summarise(toRobot(calls, done, call_robot_lost), call_robot_lost);

    // 4. An alarm: from the robot's state with a new latched fault arriving (at a second
    // station's reader in this process, which hears the same samples) to the window's alarm
    // raised, listed and sounding. The plant simulator trips the backfire arrestor; the other
    // station resets between trials, and the window's operator acknowledges.
    apscr::link::LinkConfig watch_config = config;
    watch_config.identity = "station-bench-watch";
    apscr::link::StationLink watcher(watch_config);
    processEvents(500);
    const auto backfire =
        [](const std::optional<apscr::core::Received<apscr::core::RobotStatus>>& st) {
          return st &&
                 std::any_of(st->value.faults.begin(), st->value.faults.end(), [](const auto& f) {
                   return f.cause == apscr::core::FaultCause::Backfire;
                 });
        };
    std::vector<double> alarm_ms;
    const int alarm_trials = quick ? 3 : 10;
    for (int i = 0; i < alarm_trials; ++i) {
      // The last backfire reset (again every half second: one while its hazard lasts is
      // refused) and its alarm acknowledged, so this one raises a new alarm.
      QElapsedTimer clear;
      clear.start();
      std::int64_t reset_at = -1000;
      while (clear.elapsed() < 10000 && (backfire(watcher.latestState()) ||
                                         window.alarms().find("fault:backfire") != nullptr)) {
        if (clear.elapsed() - reset_at >= 500) {
          (void)direct.sendCommand(apscr::core::CommandKind::Reset);
          reset_at = clear.elapsed();
        }
        if (window.alarms().unacknowledged() > 0)
          QTest::mouseClick(ui<QPushButton>(window, "acknowledge_all"), Qt::LeftButton);
        processEvents(20);
      }
      (void)direct.injectSimFault("backfire", 0.2);
      std::optional<Clock::time_point> arrived;
      std::optional<Clock::time_point> alarmed;
      QElapsedTimer trial;
      trial.start();
      while (trial.elapsed() < 5000 && !alarmed) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 1);
        if (!arrived) {
          if (const auto st = watcher.latestState(); backfire(st)) arrived = st->received;
        }
        const apscr::presenter::Alarm* a = window.alarms().find("fault:backfire");
        if (a != nullptr && a->state == apscr::presenter::AlarmState::Unacknowledged &&
            window.alarmHorn().sounding() == apscr::presenter::AlarmPriority::High) {
          alarmed = Clock::now();
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (arrived && alarmed) {
        alarm_ms.push_back(std::chrono::duration<double, std::milli>(*alarmed - *arrived).count());
      }
    }
    alarm_latency = summarise(alarm_ms, alarm_trials - static_cast<int>(alarm_ms.size()));
    alarm_lost = alarm_latency.lost;
  }
  std::filesystem::remove(stop_trace);
  printLatency("estop_click_to_write", click_write, trials, input);
  printLatency("estop_click_to_wire", window_stop, trials, input);
  if (input == "xtest") {
    printLatency("estop_escape_key_to_write", key_write, trials, input);
    printLatency("estop_escape_key_to_wire", key_stop, trials, input);
  }
  printLatency("estop_call_to_wire", direct_stop, trials, "direct call");
  printLatency("estop_click_to_robot_outputs_safe", click_robot, trials, input);
  if (input == "xtest")
    printLatency("estop_escape_key_to_robot_outputs_safe", key_robot, trials, input);
  printLatency("estop_call_to_robot_outputs_safe", call_robot, trials, "direct call");
  printLatency("alarm_state_arrival_to_alarm_raised", alarm_latency, quick ? 3 : 10,
               "plant simulator's backfire");
  Latency board_stop;
  if (board_presses > 0) {
    board_stop = benchBoardStop(board_presses, exe.parent_path(), domain + 1);
    printLatency("estop_click_to_board_drive_disabled", board_stop, board_presses, input);
  }
  std::cout << nlohmann::json{{"bench", "station_summary"},
                              {"map_fps_million_points", ours.fps},
                              {"map_fps_ratio_vs_plain_polyline", ours.fps / plain_fps},
                              {"map_follow_view_fps", follow.fps},
                              {"map_fps_in_station_under_demo", in_station_fps},
                              {"map_target_fps", 30},
                              {"cpu_percent_of_one_core", cpu_pct},
                              {"cpu_target_percent", 50},
                              {"panel_refresh_hz", refresh_hz},
                              {"panel_target_hz", 20},
                              {"estop_click_to_write_p99_ms", click_write.p99_ms},
                              {"estop_click_to_wire_p99_ms", window_stop.p99_ms},
                              {"estop_escape_key_to_wire_p99_ms", key_stop.p99_ms},
                              {"estop_ratio_click_vs_call_median",
                               direct_stop.median_ms > 0
                                   ? window_stop.median_ms / direct_stop.median_ms
                                   : 0.0},
                              {"estop_target_ms", 5},
                              {"estop_click_to_robot_outputs_safe_p99_ms", click_robot.p99_ms},
                              {"estop_escape_key_to_robot_outputs_safe_p99_ms", key_robot.p99_ms},
                              {"estop_call_to_robot_outputs_safe_p99_ms", call_robot.p99_ms},
                              {"estop_robot_target_p99_ms", 15},
                              {"estop_click_to_board_drive_disabled_p99_ms",
                               board_presses > 0 ? nlohmann::json(board_stop.p99_ms)
                                                 : nlohmann::json(nullptr)},
                              {"estop_board_target_p99_ms", 25},
                              {"alarm_raised_after_state_max_ms", alarm_latency.max_ms},
                              {"alarm_target_ms", 200}}
                   .dump()
            << std::endl;
  // A stop that never reached the wire or the robot's outputs is a failure, not a figure.
  const int lost = window_stop.lost + key_stop.lost + direct_stop.lost + click_robot.lost +
                   key_robot.lost + call_robot.lost + board_stop.lost;
  if (alarm_lost > 0) {
    std::fprintf(stderr, "station_bench: %d of the backfires raised no alarm in 5 s\n", alarm_lost);
    return 1;
  }
  if (lost > 0) {
    std::fprintf(stderr,
                 "station_bench: %d emergency stops were lost on their way (see \"lost\")\n", lost);
    return 1;
  }
  return 0;
}
