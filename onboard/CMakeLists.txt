# The robot program's core: the onboard loop, the localization pipeline, the cameras' worker and
# the wheels' odometry, on the seams only (behaviors::Hardware, the camera sources, the link).
# Nothing here knows the simulator (the dependency rules test checks it).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

apscr_library(onboard SOURCES src/attitude_history.cpp src/camera_worker.cpp src/cpu_budget.cpp src/localization_pipeline.cpp src/onboard_loop.cpp
              src/log.cpp src/robot_system.cpp src/wheel_odometry.cpp)
target_link_libraries(apscr_onboard PUBLIC apscr::behaviors apscr::localization apscr::robot_link
                      PRIVATE ${OpenCV_LIBS} spdlog::spdlog PkgConfig::SYSTEMD)
target_include_directories(apscr_onboard SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
