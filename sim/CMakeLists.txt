find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)

apscr_library(sim SOURCES src/cutting_plant.cpp src/ir_camera_renderer.cpp src/rgbd_renderer.cpp src/simulated_cameras.cpp src/simulated_robot.cpp
              src/target_renderer.cpp)
target_link_libraries(apscr_sim PUBLIC apscr::behaviors apscr::localization ${OpenCV_LIBS})
target_include_directories(apscr_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
