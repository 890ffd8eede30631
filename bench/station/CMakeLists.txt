# The station's targets in its real window (Xvfb when there is no display): the map with a
# million-point path against a plain polyline, the emergency stop's click to the wire against
# a direct call, and CPU and panel refresh with the demo running.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Test)
find_package(VTK 9 REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2)
find_package(nlohmann_json 3 REQUIRED)
add_executable(station_bench station_bench.cpp)
apscr_target(station_bench)
target_include_directories(station_bench PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(station_bench PRIVATE apscr_station_app Qt5::Test nlohmann_json::nlohmann_json
                      apscr_x_input ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS station_bench MODULES ${VTK_LIBRARIES})
add_dependencies(station_bench apscr-onboard apscr-io-sim)
if(APSCR_BUILD_TESTS)
  add_test(NAME station_bench_runs COMMAND ${PROJECT_SOURCE_DIR}/tests/gui/with_display.sh
           $<TARGET_FILE:station_bench> --quick --board-presses 10)
  # (Also `gui`: run with the window tests, before scripts/test.sh starts the sanitizer build.)
  set_tests_properties(station_bench_runs PROPERTIES LABELS "bench;gui" TIMEOUT 240
    PASS_REGULAR_EXPRESSION "\"bench\":\"station_summary\""
    FAIL_REGULAR_EXPRESSION "emergency stops were lost;raised no alarm")
endif()
