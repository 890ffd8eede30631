apscr_library(sim SOURCES src/fence_plant.cpp)
target_link_libraries(apscr_sim PUBLIC apscr::behaviors apscr::localization)
