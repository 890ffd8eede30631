apscr_library(behaviors SOURCES src/fence_traverse.cpp)
target_link_libraries(apscr_behaviors PUBLIC apscr::core)
