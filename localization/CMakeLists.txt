find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d imgproc)

apscr_library(localization SOURCES src/camera_model.cpp)
target_link_libraries(apscr_localization PUBLIC apscr::core PRIVATE ${OpenCV_LIBS})
target_include_directories(apscr_localization SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
