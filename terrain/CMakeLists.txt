add_library(trotlab_terrain STATIC heightmap.cpp scenario.cpp)
target_include_directories(trotlab_terrain PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/trotlab>)
target_link_libraries(trotlab_terrain PUBLIC trotlab_core yaml-cpp)
