find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Multimedia DBus Network LinguistTools)
find_package(VTK 9 REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2)

# The station's window as a library, so GUI tests drive the very window operators use.
add_library(apscr_station_app STATIC alarm_panel.cpp alarm_panel.hpp calibration_window.cpp calibration_window.hpp gamepad.cpp gamepad.hpp
            camera_panel.cpp camera_panel.hpp estop_watch.cpp estop_watch.hpp main_window.cpp plots_panel.cpp plots_panel.hpp
            panel_table.cpp panel_table.hpp safety_panel.cpp safety_panel.hpp procedure_panel.cpp procedure_panel.hpp sim_panel.cpp
            sim_panel.hpp torch_panel.cpp torch_panel.hpp main_window.hpp screen_lock.cpp screen_lock.hpp
            translations.cpp translations.hpp)

# The operator's language: resources/translations/*.ts (Qt Linguist; refreshed from the sources
# by scripts/update_translations.sh) compiled by lrelease into .qm files, built into the
# station as a Qt resource (":/i18n/").
set(APSCR_STATION_TS ${PROJECT_SOURCE_DIR}/resources/translations/apscr_station_ko.ts)
qt5_add_translation(APSCR_STATION_QM ${APSCR_STATION_TS})
set(APSCR_TRANSLATIONS_QRC ${CMAKE_CURRENT_BINARY_DIR}/apscr_translations.qrc)
file(CONFIGURE OUTPUT ${APSCR_TRANSLATIONS_QRC}
     CONTENT "<RCC><qresource prefix=\"/i18n\"><file>apscr_station_ko.qm</file></qresource></RCC>\n")
qt5_add_resources(APSCR_TRANSLATIONS_RCC ${APSCR_TRANSLATIONS_QRC})
target_sources(apscr_station_app PRIVATE ${APSCR_STATION_QM} ${APSCR_TRANSLATIONS_RCC})
apscr_target(apscr_station_app)
set_target_properties(apscr_station_app PROPERTIES AUTOMOC ON)
target_include_directories(apscr_station_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
find_package(SDL2 REQUIRED)
# The emergency stop's own watch: X11 with the X Input extension (raw events).
find_package(X11 REQUIRED)
if(NOT X11_Xi_FOUND)
  message(FATAL_ERROR "the station needs libXi (Debian: libxi-dev; scripts/bootstrap.sh installs it)")
endif()
target_link_libraries(apscr_station_app PUBLIC apscr::widgets apscr::robot_link apscr::presenter Qt5::Widgets
                      PRIVATE apscr::localization apscr::behaviors Qt5::Multimedia Qt5::DBus Qt5::Network
                              SDL2::SDL2 X11::X11 X11::Xi)

# Clicks and keys through the X server's test extension, for the GUI tests and station_bench
# (not part of the station).
if(NOT X11_Xtst_FOUND)
  message(FATAL_ERROR "the GUI tests need libXtst (Debian: libxtst-dev; scripts/bootstrap.sh installs it)")
endif()
add_library(apscr_x_input STATIC x_input.cpp x_input.hpp)
apscr_target(apscr_x_input)
target_include_directories(apscr_x_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apscr_x_input PRIVATE X11::X11 X11::Xtst)

add_executable(apscr-station main.cpp)
apscr_target(apscr-station)
target_include_directories(apscr-station PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(apscr-station PRIVATE apscr_station_app CLI11::CLI11 ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS apscr-station MODULES ${VTK_LIBRARIES})
install(TARGETS apscr-station RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT station)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/desktop/apscr-station.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications COMPONENT station)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/desktop/apscr-station.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps COMPONENT station)
