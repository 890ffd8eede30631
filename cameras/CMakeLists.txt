# The robot's camera backends behind the camera-source seam (localization/camera_source.hpp):
# GenICam cameras through Aravis, Aravis's in-process fake camera, V4L2 devices and video files
# (OpenCV's VideoCapture), folders of images, recordings of full-resolution frames (MCAP); the
# forward RGB-D camera from a TUM sequence or a Kinect (libfreenect).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

apscr_library(cameras SOURCES src/aravis_camera.cpp src/mcap_camera.cpp src/opencv_cameras.cpp
              src/tum_rgbd_camera.cpp src/freenect_camera.cpp)
target_link_libraries(apscr_cameras PUBLIC apscr::localization PRIVATE apscr::robot_link PkgConfig::ARAVIS PkgConfig::FREENECT
                      ${OpenCV_LIBS})
target_include_directories(apscr_cameras SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
