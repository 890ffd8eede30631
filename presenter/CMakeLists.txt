# presenter: what the station shows, Qt-free: a session source (the live link, or a recording
# under review) turned into one frame per refresh. Built and tested in every preset.
apscr_library(presenter SOURCES
  src/command_offers.cpp
  src/live_session.cpp
  src/review_playback.cpp
  src/station_presenter.cpp
  src/station_recording.cpp
  src/teleop_driver.cpp)
target_link_libraries(apscr_presenter PUBLIC apscr::robot_link apscr::widgets_model)
