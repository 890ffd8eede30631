find_package(CLI11 REQUIRED)

add_executable(apscr-onboard onboard/main.cpp onboard/onboard_loop.cpp)
apscr_target(apscr-onboard)
target_include_directories(apscr-onboard PRIVATE onboard)
target_link_libraries(apscr-onboard PRIVATE apscr::behaviors apscr::sim apscr::robot_link CLI11::CLI11)

add_executable(apscr cli/main.cpp)
apscr_target(apscr)
target_link_libraries(apscr PRIVATE apscr::core CLI11::CLI11)

if(APSCR_BUILD_STATION)
  add_subdirectory(station)
endif()
