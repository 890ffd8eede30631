# The only folder that finds Cyclone DDS: its imported targets are invisible elsewhere.
find_package(CycloneDDS REQUIRED)

idlc_generate(TARGET apscr_link_idl FILES idl/apscr_link.idl WARNINGS no-implicit-extensibility)

apscr_library(robot_link SOURCES
  src/conversions.cpp
  src/dds_participant.cpp
  src/robot_link.cpp
  src/station_link.cpp)
target_link_libraries(apscr_robot_link PUBLIC apscr::core PRIVATE apscr_link_idl CycloneDDS::ddsc Threads::Threads)
