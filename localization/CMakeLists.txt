find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d features2d imgcodecs imgproc)
find_package(yaml-cpp REQUIRED)

apscr_library(localization SOURCES
  src/calibration.cpp
  src/camera_model.cpp
  src/circle_detector.cpp
  src/dense_icp.cpp
  src/ir_detector.cpp
  src/landmark_ids.cpp
  src/landmark_map.cpp
  src/landmark_observer.cpp
  src/mount_alignment.cpp
  src/orb_matcher.cpp
  src/pose_filter.cpp
  src/pose_solver.cpp
  src/rgbd_odometry.cpp
  src/trajectory.cpp
  src/tum_dataset.cpp)
target_link_libraries(apscr_localization PUBLIC apscr::core PRIVATE ${OpenCV_LIBS} yaml-cpp)
target_include_directories(apscr_localization SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
