# apscr::hardware: the robot's I/O board over Modbus (libmodbus): register maps, the robot's
# client (behaviors::Hardware) and the board's own logic and server (for apscr-io-sim).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus>=3.1.6)  # 3.1.6: Debian 12, with the fix of CVE-2022-0367
find_package(yaml-cpp REQUIRED)

apscr_library(hardware SOURCES
  src/register_map.cpp
  src/register_image.cpp
  src/modbus_hardware.cpp
  src/io_board.cpp)
target_link_libraries(apscr_hardware PUBLIC apscr::behaviors PRIVATE PkgConfig::MODBUS yaml-cpp)
