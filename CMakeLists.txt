cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: VTK 9.1's CMake package looks for MPI's C target.
project(APSCR VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Autonomous poor-strip cutting robot: onboard controller and operator station")

option(APSCR_BUILD_STATION "Build the Qt5/VTK operator station (widgets/, apscr-station)" ON)
option(APSCR_BUILD_TESTS "Build the tests" ON)
# scripts/test.sh turns this off in the ci preset when its sanitizer phase follows: that phase
# builds and runs the unit and integration tests of the Qt-free code under ASan and UBSan, so
# they are compiled and run once, not twice (#25: a cold CI within 25 minutes). The programs
# that phase does not run, or the cases of one it leaves out, stay (tests/CMakeLists.txt:
# PLAIN_ONLY, PLAIN_ONLY_CASES).
option(APSCR_SANITIZER_STAGE_TESTS
       "Build the unit and integration tests that CI's sanitizer stage also runs" ON)
option(APSCR_BUILD_BENCH "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ApscrTarget)

# Every executable lands in <build>/bin, named in the README.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)

if(APSCR_BUILD_TESTS)
  enable_testing()  # before the folders: robot_link/ registers its wire test
endif()
add_subdirectory(core)
add_subdirectory(localization)
add_subdirectory(behaviors)
add_subdirectory(hardware)
add_subdirectory(sim)
add_subdirectory(recording)
add_subdirectory(robot_link)
add_subdirectory(onboard)
add_subdirectory(cameras)
add_subdirectory(widgets)  # its Qt/VTK part only when APSCR_BUILD_STATION
add_subdirectory(presenter)
add_subdirectory(app)

if(APSCR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(APSCR_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(ApscrPackaging)  # last: CPack reads the install rules above
