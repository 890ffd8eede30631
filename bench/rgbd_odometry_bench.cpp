// RGB-D odometry on TUM's real freiburg1_rpy frames: ours (each method) against OpenCV's rgbd
// module (RgbdOdometry, ICPOdometry, RgbdICPOdometry, Debian's libopencv-contrib) and, when
// built with it, Open3D 0.16's RGB-D odometry (its colour and hybrid terms, Debian's
// libopen3d-dev) on the same frames in the same run, everything on one thread. Prints one JSON
// line per method (RPE per frame, ATE, time per frame pair) and a summary line with the ratios
// the targets name: RPE translation at most 0.75x and rotation at most 0.95x the best OpenCV
// method's, time at most 0.5x RgbdOdometry's ("ok").
//
// Usage: rgbd_odometry_bench [--tum DIR] [--camera FILE] [--repeat N] [--quick]
//   --quick: our default method against OpenCV's three only (no Open3D, none of our other
//            methods): the run CI makes, a quarter of the full run's time.
#include "apscr/core/resources.hpp"
#include "apscr/localization/rgbd_odometry.hpp"
#include "apscr/localization/trajectory.hpp"
#include "apscr/localization/tum_dataset.hpp"

#if APSCR_HAVE_OPEN3D
#include "open3d_peer.hpp"
#endif

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/rgbd.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

using namespace apscr;
using Clock = std::chrono::steady_clock;

struct Loaded {
  double stamp_s;
  localization::RgbdImages images;
  cv::Mat gray;   // views of images
  cv::Mat depth;  // CV_32F metres
};

struct Outcome {
  std::string name;
  localization::Trajectory trajectory;
  std::vector<double> pair_ms;
  int failed = 0;
  localization::RpeResult rpe;
  localization::AteResult ate;
};

void evaluate(Outcome& o, const localization::Trajectory& gt) {
  o.rpe = localization::evaluateRpe(gt, o.trajectory, 1.0, localization::DeltaUnit::Frames);
  o.ate = localization::evaluateAte(gt, o.trajectory);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

void print(const Outcome& o) {
  std::printf(
      "{\"bench\":\"rgbd_odometry\",\"method\":\"%s\",\"rpe_frame_trans_rmse_m\":%.5f,"
      "\"rpe_frame_rot_rmse_deg\":%.4f,\"ate_rmse_m\":%.5f,\"ms_per_pair_mean\":%.2f,"
      "\"ms_per_pair_median\":%.2f,\"failed\":%d}\n",
      o.name.c_str(), o.rpe.translation_m.rmse, o.rpe.rotation_deg.rmse, o.ate.translation_m.rmse,
      mean(o.pair_ms), median(o.pair_ms), o.failed);
}

Outcome runOurs(const std::vector<Loaded>& frames, const localization::CameraModel& camera,
                localization::OdometryMethod method, localization::FeatureKind kind,
                int keyframe_threshold) {
  localization::RgbdOdometryOptions options;
  options.method = method;
  options.features = kind;
  options.keyframe_min_inliers = keyframe_threshold;
  Outcome o;
  o.name = "apscr " + std::string(localization::odometryMethodName(method)) +
           (method == localization::OdometryMethod::Icp
                ? ""
                : " " + std::string(localization::featureKindName(kind))) +
           " kf" + std::to_string(keyframe_threshold);
  localization::RgbdOdometry odometry(camera, options);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto start = Clock::now();
    const localization::OdometryStep step =
        odometry.track(frames[i].images.grayView(), frames[i].images.depthView());
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (i > 0) o.pair_ms.push_back(ms);
    if (!step.ok && i > 0) ++o.failed;
    o.trajectory.push_back({frames[i].stamp_s, step.world_from_camera});
  }
  return o;
}

enum class CvKind { Rgbd, Icp, RgbdIcp };

Outcome runOpenCv(const std::vector<Loaded>& frames, const localization::CameraModel& camera,
                  CvKind kind) {
  const cv::Mat k =
      (cv::Mat_<float>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Ptr<cv::rgbd::Odometry> odometry;
  Outcome o;
  switch (kind) {
    case CvKind::Rgbd:
      odometry = cv::rgbd::RgbdOdometry::create(k);
      o.name = "opencv RgbdOdometry";
      break;
    case CvKind::Icp:
      odometry = cv::rgbd::ICPOdometry::create(k);
      o.name = "opencv ICPOdometry";
      break;
    case CvKind::RgbdIcp:
      odometry = cv::rgbd::RgbdICPOdometry::create(k);
      o.name = "opencv RgbdICPOdometry";
      break;
  }
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  cv::Ptr<cv::rgbd::OdometryFrame> previous;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto start = Clock::now();
    // The frame's pyramids are built once, as the destination of the next pair (the way
    // OpenCV's own odometry sample keeps its frames).
    cv::Ptr<cv::rgbd::OdometryFrame> current =
        cv::rgbd::OdometryFrame::create(frames[i].gray, frames[i].depth);
    if (previous) {
      cv::Mat rt;
      const bool ok = odometry->compute(current, previous, rt);  // rt = previous_from_current
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      o.pair_ms.push_back(ms);
      if (ok) {
        Eigen::Matrix4d m;
        cv::cv2eigen(rt, m);
        Eigen::Isometry3d motion;
        motion.matrix() = m;
        world_from_camera = world_from_camera * motion;
      } else {
        ++o.failed;
      }
      previous->releasePyramids();
    }
    o.trajectory.push_back({frames[i].stamp_s, world_from_camera});
    previous = current;
  }
  return o;
}

#if APSCR_HAVE_OPEN3D
Outcome runOpen3d(const std::vector<Loaded>& frames, const localization::CameraModel& camera,
                  bench::Open3dTerm term) {
  std::vector<bench::PeerFrame> peer;
  for (const Loaded& l : frames) {
    peer.push_back({l.images.gray.data(), l.images.depth.data(), l.images.width, l.images.height,
                    l.images.metres_per_unit});
  }
  const bench::PeerRun run =
      bench::runOpen3dOdometry(peer, camera.fx, camera.fy, camera.cx, camera.cy, term);
  Outcome o;
  o.name =
      term == bench::Open3dTerm::Color ? "open3d RGBDOdometry color" : "open3d RGBDOdometry hybrid";
  o.pair_ms = run.pair_ms;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  o.trajectory.push_back({frames.front().stamp_s, world_from_camera});
  for (std::size_t i = 0; i < run.previous_from_current.size(); ++i) {
    if (run.previous_from_current[i]) {
      Eigen::Isometry3d motion;
      motion.matrix() = *run.previous_from_current[i];
      world_from_camera = world_from_camera * motion;
    } else {
      ++o.failed;
    }
    o.trajectory.push_back({frames[i + 1].stamp_s, world_from_camera});
  }
  return o;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  std::string tum = APSCR_TUM_EXCERPT_DIR;
  std::string camera_path = core::findResource("cameras/tum_freiburg1.yml").string();
  int repeat = 1;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--tum") && i + 1 < argc)
      tum = argv[++i];
    else if (!std::strcmp(argv[i], "--camera") && i + 1 < argc)
      camera_path = argv[++i];
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else {
      std::fprintf(
          stderr,
          "usage: rgbd_odometry_bench [--tum DIR] [--camera FILE] [--repeat N] [--quick]\n");
      return 2;
    }
  }
  cv::setNumThreads(1);  // every method on one thread
  const localization::TumSequence sequence = localization::readTumSequence(tum);
  const localization::CameraModel camera = localization::readCameraFile(camera_path);
  std::vector<Loaded> frames;
  for (const localization::TumFrame& f : sequence.frames) {
    frames.push_back({f.rgb_stamp_s, localization::loadTumFrame(f), {}, {}});
  }
  // The OpenCV views, once the frames no longer move.
  for (Loaded& l : frames) {
    l.gray = cv::Mat(l.images.height, l.images.width, CV_8UC1, l.images.gray.data());
    const cv::Mat raw(l.images.height, l.images.width, CV_16UC1, l.images.depth.data());
    raw.convertTo(l.depth, CV_32F, l.images.metres_per_unit);
    l.depth.setTo(std::numeric_limits<float>::quiet_NaN(), raw == 0);
  }
  std::printf(
      "{\"bench\":\"rgbd_odometry\",\"sequence\":\"%s\",\"frames\":%zu,\"camera\":\"%s\","
      "\"threads\":1}\n",
      tum.c_str(), frames.size(), camera_path.c_str());
  std::vector<Outcome> ours;
  std::vector<Outcome> theirs;
  for (int r = 0; r < repeat; ++r) {
    using M = localization::OdometryMethod;
    using F = localization::FeatureKind;
    // The default first: the summary compares it.
    std::vector<Outcome> round_ours{runOurs(frames, camera, M::FeaturesIcp, F::Orb, 50)};
    if (!quick) {
      round_ours.push_back(runOurs(frames, camera, M::Features, F::Orb, 50));
      round_ours.push_back(runOurs(frames, camera, M::FeaturesIcp, F::Sift, 50));
      round_ours.push_back(runOurs(frames, camera, M::FeaturesIcp, F::Orb, 0));
      round_ours.push_back(runOurs(frames, camera, M::Icp, F::Orb, 0));
    }
    std::vector<Outcome> round_theirs{runOpenCv(frames, camera, CvKind::Rgbd),
                                      runOpenCv(frames, camera, CvKind::Icp),
                                      runOpenCv(frames, camera, CvKind::RgbdIcp)};
#if APSCR_HAVE_OPEN3D
    if (!quick) {
      round_theirs.push_back(runOpen3d(frames, camera, bench::Open3dTerm::Color));
      round_theirs.push_back(runOpen3d(frames, camera, bench::Open3dTerm::Hybrid));
    }
#endif
    for (std::size_t i = 0; i < round_ours.size(); ++i) {
      if (r == 0)
        ours.push_back(round_ours[i]);
      else
        ours[i].pair_ms.insert(ours[i].pair_ms.end(), round_ours[i].pair_ms.begin(),
                               round_ours[i].pair_ms.end());
    }
    for (std::size_t i = 0; i < round_theirs.size(); ++i) {
      if (r == 0)
        theirs.push_back(round_theirs[i]);
      else
        theirs[i].pair_ms.insert(theirs[i].pair_ms.end(), round_theirs[i].pair_ms.begin(),
                                 round_theirs[i].pair_ms.end());
    }
  }
  for (Outcome& o : ours) evaluate(o, sequence.groundtruth), print(o);
  for (Outcome& o : theirs) evaluate(o, sequence.groundtruth), print(o);
  // Our default (features-icp, ORB, keyframes at 50) against the best of OpenCV's three in
  // each measure, and against RgbdOdometry's time.
  const Outcome& best = ours.front();
  double their_trans = 1e9;
  double their_rot = 1e9;
  for (const Outcome& o : theirs) {
    if (o.name.rfind("opencv ", 0) != 0) continue;
    their_trans = std::min(their_trans, o.rpe.translation_m.rmse);
    their_rot = std::min(their_rot, o.rpe.rotation_deg.rmse);
  }
  const double time_ratio = mean(best.pair_ms) / mean(theirs.front().pair_ms);
  const bool ok = best.rpe.translation_m.rmse <= 0.75 * their_trans &&
                  best.rpe.rotation_deg.rmse <= 0.95 * their_rot && time_ratio <= 0.5 &&
                  best.failed == 0;
  std::printf(
      "{\"bench\":\"rgbd_odometry_summary\",\"ours\":\"%s\",\"rpe_trans_vs_best_opencv\":%.3f,"
      "\"rpe_rot_vs_best_opencv\":%.3f,\"time_vs_RgbdOdometry\":%.3f,\"ok\":%s}\n",
      best.name.c_str(), best.rpe.translation_m.rmse / their_trans,
      best.rpe.rotation_deg.rmse / their_rot, time_ratio, ok ? "true" : "false");
  return 0;
}
