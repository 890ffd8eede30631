# The robot's camera backends behind the camera-source seam (localization/camera_source.hpp):
# GenICam cameras through Aravis, and Aravis's in-process fake camera.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)

apscr_library(cameras SOURCES src/aravis_camera.cpp)
target_link_libraries(apscr_cameras PUBLIC apscr::localization PRIVATE PkgConfig::ARAVIS)
