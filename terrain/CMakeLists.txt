add_library(trotlab_terrain STATIC heightmap.cpp scenario.cpp)
target_include_directories(trotlab_terrain PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trotlab_terrain PUBLIC trotlab_core yaml-cpp)
