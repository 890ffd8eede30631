# presenter: what the station shows, Qt-free: a session source (the live link, or a recording
# under review) turned into one frame per refresh. Built and tested in every preset.
apscr_library(presenter SOURCES
  src/alarm_tone.cpp
  src/alarms.cpp
  src/command_offers.cpp
  src/confirmation_record.cpp
  src/event_log.cpp
  src/landmark_inspector.cpp
  src/live_session.cpp
  src/operator_session.cpp
  src/review_playback.cpp
  src/robot_clock.cpp
  src/shown_names.cpp
  src/station_alarms.cpp
  src/station_commands.cpp
  src/station_presenter.cpp
  src/station_recording.cpp
  src/teleop_driver.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(apscr_presenter PUBLIC apscr::robot_link apscr::widgets_model
                      PRIVATE nlohmann_json::nlohmann_json)
