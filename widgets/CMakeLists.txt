# widgets/model: Qt-free view models, built (and tested) in every preset.
apscr_library(widgets_model SOURCES
  model/src/auto_record.cpp
  model/src/camera_view.cpp
  model/src/command_tracker.cpp
  model/src/event_filter.cpp
  model/src/hold_to_confirm.cpp
  model/src/link_health.cpp
  model/src/localization_view.cpp
  model/src/plant_scene.cpp
  model/src/procedure_view.cpp
  model/src/shown_names.cpp
  model/src/sim_control.cpp
  model/src/teleop_view.cpp
  model/src/time_series.cpp
  model/src/timeline.cpp
  model/src/torch_view.cpp)
target_include_directories(apscr_widgets_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/model/include)
target_link_libraries(apscr_widgets_model PUBLIC apscr::core)

if(NOT APSCR_BUILD_STATION)
  return()
endif()

# The only folders that find Qt and VTK are this one and app/station.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets)
find_package(VTK 9 REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 RenderingCore RenderingFreeType CommonCore
             InteractionStyle)

apscr_library(widgets SOURCES
  include/apscr/widgets/camera_view.hpp
  include/apscr/widgets/hold_button.hpp
  include/apscr/widgets/map_view.hpp
  include/apscr/widgets/plot_widget.hpp
  include/apscr/widgets/timeline_widget.hpp
  src/camera_view.cpp
  src/hold_button.cpp
  src/map_view.cpp
  src/plot_widget.cpp
  src/timeline_widget.cpp)
set_target_properties(apscr_widgets PROPERTIES AUTOMOC ON)
target_link_libraries(apscr_widgets PUBLIC apscr::widgets_model Qt5::Widgets PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS apscr_widgets MODULES ${VTK_LIBRARIES})
