# SuiteSparse ships no CMake config or pkg-config file on Debian 12: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod suitesparseconfig amd camd colamd ccolamd)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()

add_library(trotlab_qp STATIC dense_qp.cpp sparse_qp.cpp stage_qp.cpp riccati_qp.cpp qp_file.cpp)
target_include_directories(trotlab_qp PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/trotlab>)
target_include_directories(trotlab_qp SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(trotlab_qp PUBLIC Eigen3::Eigen trotlab_core ${SUITESPARSE_LIBRARIES})
