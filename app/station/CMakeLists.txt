find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets)
find_package(VTK 9 REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2)

# The station's window as a library, so GUI tests drive the very window operators use.
add_library(apscr_station_app STATIC calibration_window.cpp calibration_window.hpp gamepad.cpp gamepad.hpp
            camera_panel.cpp camera_panel.hpp main_window.cpp plots_panel.cpp plots_panel.hpp
            panel_table.cpp panel_table.hpp safety_panel.cpp safety_panel.hpp procedure_panel.cpp procedure_panel.hpp sim_panel.cpp
            sim_panel.hpp torch_panel.cpp torch_panel.hpp main_window.hpp)
apscr_target(apscr_station_app)
set_target_properties(apscr_station_app PROPERTIES AUTOMOC ON)
target_include_directories(apscr_station_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(SDL2 REQUIRED)
target_link_libraries(apscr_station_app PUBLIC apscr::widgets apscr::robot_link Qt5::Widgets
                      PRIVATE apscr::localization apscr::behaviors SDL2::SDL2)

add_executable(apscr-station main.cpp)
apscr_target(apscr-station)
target_include_directories(apscr-station PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(apscr-station PRIVATE apscr_station_app CLI11::CLI11 ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS apscr-station MODULES ${VTK_LIBRARIES})
