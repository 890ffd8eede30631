apscr_library(behaviors SOURCES
  src/behaviors.cpp
  src/controller.cpp
  src/cut_plan.cpp
  src/cutting_tables.cpp
  src/positioning.cpp
  src/run_record.cpp
  src/safety_supervisor.cpp
  src/sensor_health.cpp)
target_link_libraries(apscr_behaviors PUBLIC apscr::core)
