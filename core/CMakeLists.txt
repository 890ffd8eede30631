find_package(Eigen3 3.4 REQUIRED NO_MODULE)

configure_file(include/apscr/core/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/apscr/core/version.hpp @ONLY)

apscr_library(core SOURCES src/commands.cpp src/cpu_use.cpp src/resources.cpp src/robot_events.cpp
              src/sensor_health.cpp src/robot_enums.cpp src/text.cpp)
target_compile_definitions(apscr_core PRIVATE APSCR_SOURCE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources")
target_include_directories(apscr_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(apscr_core PUBLIC Eigen3::Eigen)
