find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(apscr-onboard onboard/main.cpp onboard/onboard_loop.cpp onboard/camera_worker.cpp onboard/localization_pipeline.cpp
               onboard/robot_system.cpp onboard/run_summary.cpp)
apscr_target(apscr-onboard)
target_include_directories(apscr-onboard PRIVATE onboard common)
target_link_libraries(apscr-onboard PRIVATE apscr::behaviors apscr::hardware apscr::sim apscr::robot_link
                      CLI11::CLI11 nlohmann_json::nlohmann_json)

# The robot's I/O board, simulated, on the real protocol (Modbus TCP or RTU on a pty).
add_executable(apscr-io-sim io_sim/main.cpp)
apscr_target(apscr-io-sim)
target_include_directories(apscr-io-sim PRIVATE common)
target_link_libraries(apscr-io-sim PRIVATE apscr::hardware apscr::sim CLI11::CLI11
                      nlohmann_json::nlohmann_json util)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
add_executable(apscr cli/main.cpp cli/align_command.cpp cli/calibrate_command.cpp cli/localize_command.cpp
               cli/odometry_command.cpp
               cli/dry_run_command.cpp
               cli/operator_command.cpp
               cli/link_commands.cpp
               cli/record_commands.cpp)
apscr_target(apscr)
target_include_directories(apscr PRIVATE cli common)
target_include_directories(apscr SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(apscr PRIVATE apscr::localization apscr::sim apscr::robot_link CLI11::CLI11
                      nlohmann_json::nlohmann_json
                      ${OpenCV_LIBS})

if(APSCR_BUILD_STATION)
  add_subdirectory(station)
endif()
