# The station's bench in a directory of its own: OpenCV's package below brings VTK's targets
# into this one without the JsonCpp target they need.
if(APSCR_BUILD_STATION)
  add_subdirectory(station)
endif()


find_package(apriltag REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc aruco)

add_executable(ir_localization_bench ir_localization_bench.cpp)
apscr_target(ir_localization_bench)
target_include_directories(ir_localization_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/localization)
target_link_libraries(ir_localization_bench PRIVATE apscr::sim apriltag::apriltag ${OpenCV_LIBS})

if(APSCR_BUILD_TESTS)
  # The benchmark must keep running; its figures are read by people, not asserted here.
  add_test(NAME ir_localization_bench_runs COMMAND ir_localization_bench --quick)
  set_tests_properties(ir_localization_bench_runs PROPERTIES LABELS bench TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\"bench\":\"ir3x3_speed\",\"frame\":\"1280x960\",\"ok\":true")
endif()

# Landmark integrity under stress: wrong IDs, phantoms and the detection rate, both families.
find_package(nlohmann_json 3 REQUIRED)
add_executable(landmark_integrity_bench landmark_integrity_bench.cpp)
apscr_target(landmark_integrity_bench)
target_include_directories(landmark_integrity_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/localization)
target_link_libraries(landmark_integrity_bench PRIVATE apscr::sim nlohmann_json::nlohmann_json)
if(APSCR_BUILD_TESTS)
  add_test(NAME landmark_integrity_bench_runs COMMAND landmark_integrity_bench --quick)
  set_tests_properties(landmark_integrity_bench_runs PROPERTIES LABELS bench TIMEOUT 300
    PASS_REGULAR_EXPRESSION "\"bench\":\"landmark_integrity\",\"clean_detected\"")
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core rgbd)
add_executable(rgbd_odometry_bench rgbd_odometry_bench.cpp)
apscr_target(rgbd_odometry_bench)
target_include_directories(rgbd_odometry_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(rgbd_odometry_bench PRIVATE
  APSCR_TUM_EXCERPT_DIR="${PROJECT_SOURCE_DIR}/tests/data/tum_rgbd_fr1_rpy_excerpt")
target_link_libraries(rgbd_odometry_bench PRIVATE apscr::localization ${OpenCV_LIBS})
# Open3D's RGB-D odometry as a further peer, in its own source file: its headers and libraries
# reach only this bench (bootstrap installs libopen3d-dev; without it the bench runs without).
find_package(Open3D QUIET)  # (its version file accepts only an exact request)
find_package(OpenMP QUIET COMPONENTS CXX)
if(Open3D_FOUND AND Open3D_VERSION VERSION_GREATER_EQUAL 0.16 AND OpenMP_CXX_FOUND)
  target_sources(rgbd_odometry_bench PRIVATE open3d_peer.cpp)
  target_compile_definitions(rgbd_odometry_bench PRIVATE APSCR_HAVE_OPEN3D=1)
  target_link_libraries(rgbd_odometry_bench PRIVATE Open3D::Open3D OpenMP::OpenMP_CXX)
else()
  message(STATUS "Open3D 0.16 not found: rgbd_odometry_bench runs without its peer")
endif()
if(APSCR_BUILD_TESTS)
  add_test(NAME rgbd_odometry_bench_runs COMMAND rgbd_odometry_bench --quick)
  set_tests_properties(rgbd_odometry_bench_runs PROPERTIES LABELS bench TIMEOUT 300
    PASS_REGULAR_EXPRESSION "\"bench\":\"rgbd_odometry_summary\"")
endif()

# The link's round trips between processes against ddsperf's ping-pong, in the same run.
find_package(nlohmann_json 3 REQUIRED)
add_executable(link_bench link_bench.cpp)
apscr_target(link_bench)
target_compile_definitions(link_bench PRIVATE
  APSCR_LOOPBACK_CONFIG="${PROJECT_SOURCE_DIR}/resources/dds/loopback.xml")
target_link_libraries(link_bench PRIVATE apscr::robot_link nlohmann_json::nlohmann_json)
add_dependencies(link_bench apscr-onboard)
if(APSCR_BUILD_TESTS)
  add_test(NAME link_bench_runs COMMAND link_bench --quick)
  set_tests_properties(link_bench_runs PROPERTIES LABELS bench TIMEOUT 180
    PASS_REGULAR_EXPRESSION "\"bench\":\"link_summary\"")
endif()

# Recording: the recorder's cost against a plain reader, opening and seeking by the index
# against a scan, and recorders killed at random moments.
add_executable(record_bench record_bench.cpp)
apscr_target(record_bench)
target_link_libraries(record_bench PRIVATE apscr::recording nlohmann_json::nlohmann_json)
add_dependencies(record_bench apscr apscr-onboard)
if(APSCR_BUILD_TESTS)
  add_test(NAME record_bench_runs COMMAND record_bench --quick)
  set_tests_properties(record_bench_runs PROPERTIES LABELS bench TIMEOUT 240
    PASS_REGULAR_EXPRESSION "\"bench\":\"record_summary\"")
endif()

# One tick's Modbus I/O against apscr-io-sim: ModbusHardware against a plain libmodbus loop in
# the same run (TCP on loopback), and RTU over a pty beside the computed bus time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BENCH_MODBUS REQUIRED IMPORTED_TARGET libmodbus>=3.1.6)
add_executable(modbus_bench modbus_bench.cpp)
apscr_target(modbus_bench)
target_compile_definitions(modbus_bench PRIVATE APSCR_IO_SIM_EXE="$<TARGET_FILE:apscr-io-sim>")
target_link_libraries(modbus_bench PRIVATE apscr::hardware PkgConfig::BENCH_MODBUS
                      nlohmann_json::nlohmann_json)
add_dependencies(modbus_bench apscr-io-sim)
if(APSCR_BUILD_TESTS)
  add_test(NAME modbus_bench_runs COMMAND modbus_bench --quick)
  set_tests_properties(modbus_bench_runs PROPERTIES LABELS bench TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\"bench\":\"modbus_summary\"")
endif()

# The ceiling camera's capture-to-fix path through Aravis's fake camera (no network).
find_package(nlohmann_json 3 REQUIRED)
add_executable(ceiling_capture_bench ceiling_capture_bench.cpp)
apscr_target(ceiling_capture_bench)
target_link_libraries(ceiling_capture_bench PRIVATE apscr::cameras apscr::onboard apscr::sim
                      nlohmann_json::nlohmann_json)
if(APSCR_BUILD_TESTS)
  add_test(NAME ceiling_capture_bench_runs COMMAND ceiling_capture_bench --quick)
  set_tests_properties(ceiling_capture_bench_runs PROPERTIES LABELS bench TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\"bench\":\"ceiling_capture\".*\"ok\":true")
endif()

# The 60 m localization run on a tilting floor against a level one (the test's harness).
add_executable(tilt_localization_bench tilt_localization_bench.cpp)
apscr_target(tilt_localization_bench)
target_include_directories(tilt_localization_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/onboard)
target_link_libraries(tilt_localization_bench PRIVATE apscr::onboard apscr::sim
                      nlohmann_json::nlohmann_json)
if(APSCR_BUILD_TESTS)
  add_test(NAME tilt_localization_bench_runs COMMAND tilt_localization_bench --quick)
  set_tests_properties(tilt_localization_bench_runs PROPERTIES LABELS bench TIMEOUT 300
    PASS_REGULAR_EXPRESSION "\"bench\":\"tilt_localization\".*\"ok\":true")
endif()

# The papers' results side by side with ours (docs/source_results.md): one program per table.
# 000, section 2.2's operation targets, per thickness, from apscr dry-run.
add_executable(source_operation_bench source_operation_bench.cpp)
apscr_target(source_operation_bench)
target_link_libraries(source_operation_bench PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(source_operation_bench apscr apscr-onboard)
if(APSCR_BUILD_TESTS)
  add_test(NAME source_operation_bench_runs COMMAND source_operation_bench --quick)
  set_tests_properties(source_operation_bench_runs PROPERTIES LABELS bench TIMEOUT 180
    PASS_REGULAR_EXPRESSION "\"bench\":\"source_operation_summary\",\"meeting_targets\":2")
endif()

# 000, section 6 (Figures 16-17): the peak error under 3 cm, per condition, the source's
# centroid-and-azimuth method against our joint solve.
add_executable(source_localization_bench source_localization_bench.cpp)
apscr_target(source_localization_bench)
target_include_directories(source_localization_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/localization)
target_link_libraries(source_localization_bench PRIVATE apscr::sim nlohmann_json::nlohmann_json)
if(APSCR_BUILD_TESTS)
  add_test(NAME source_localization_bench_runs COMMAND source_localization_bench --quick)
  set_tests_properties(source_localization_bench_runs PROPERTIES LABELS bench TIMEOUT 180
    PASS_REGULAR_EXPRESSION "\"bench\":\"source_localization_summary\"")
endif()

# 001, Figure 12: a U-shaped path under circle markers, the source's pixel-size method (Eqs.
# 1-3, averaged over the markers in view) against our joint solve.
add_executable(circle_path_bench circle_path_bench.cpp)
apscr_target(circle_path_bench)
target_include_directories(circle_path_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/localization)
target_link_libraries(circle_path_bench PRIVATE apscr::sim nlohmann_json::nlohmann_json)
if(APSCR_BUILD_TESTS)
  add_test(NAME circle_path_bench_runs COMMAND circle_path_bench --quick)
  set_tests_properties(circle_path_bench_runs PROPERTIES LABELS bench TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\"bench\":\"circle_path_summary\",\"ratio_max_error_source_over_ours\":[0-9]")
endif()

# 001, Figure 13: a closed loop before the forward RGB-D camera, the return-to-start error for
# keyframe thresholds 30, 50, 75, 100 against frame to frame.
add_executable(vo_loop_bench vo_loop_bench.cpp)
apscr_target(vo_loop_bench)
target_link_libraries(vo_loop_bench PRIVATE apscr::sim nlohmann_json::nlohmann_json)
if(APSCR_BUILD_TESTS)
  add_test(NAME vo_loop_bench_runs COMMAND vo_loop_bench --quick)
  set_tests_properties(vo_loop_bench_runs PROPERTIES LABELS bench TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\"bench\":\"vo_loop_summary\",\"best_threshold\":[0-9]+")
endif()
