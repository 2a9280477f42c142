cmake_minimum_required(VERSION 3.22)
# C is enabled because SUNDIALS' CMake config looks for OpenMP (find_dependency).
project(trotlab VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Debian's libSimTKcommon is built WITHOUT NDEBUG and Simbody's class layout depends on
# it (StateImpl.h: code compiled with NDEBUG crashes in realizeTopology). So NDEBUG is
# never defined in this project; Eigen's own run-time checks are switched off with EIGEN_NO_DEBUG instead in optimised builds.
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g")
add_compile_options(-Wall -Wextra -Wpedantic -Wno-deprecated-declarations -UNDEBUG)
if(CMAKE_BUILD_TYPE MATCHES "Release|RelWithDebInfo")
  add_compile_definitions(EIGEN_NO_DEBUG)
endif()

# make tsan: -DTROTLAB_SANITIZE=thread (or address, undefined) instruments every target.
set(TROTLAB_SANITIZE "" CACHE STRING "Sanitizer for all targets: thread, address or undefined")
if(TROTLAB_SANITIZE)
  add_compile_options(-fsanitize=${TROTLAB_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${TROTLAB_SANITIZE})
endif()

include(GNUInstallDirs)
find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED CONFIG)
find_package(urdfdom REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED CONFIG)
find_package(NLopt REQUIRED CONFIG)
find_package(SUNDIALS 6 REQUIRED CONFIG COMPONENTS cvode nvecserial)
find_program(GNUPLOT_EXECUTABLE gnuplot)

# Simbody's exported include directories; its config provides no namespaced target.
add_library(trotlab_simbody INTERFACE)
target_include_directories(trotlab_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_link_libraries(trotlab_simbody INTERFACE ${Simbody_LIBRARIES})

# Simbody 3.7's headers do not compile as C++20 (its index types make the rewritten
# operator== candidates ambiguous), so translation units that include Simbody are C++17.
function(trotlab_uses_simbody target)
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17)
  target_link_libraries(${target} PRIVATE trotlab_simbody)
endfunction()

# One static library per layer; dependencies point one way:
# cli -> analysis -> sim -> control -> {models, qp, terrain} -> core.
add_subdirectory(core)
add_subdirectory(qp)
add_subdirectory(models)
add_subdirectory(terrain)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(tuning)
add_subdirectory(cli)

# The whole code as one library target.
add_library(trotlab_lib INTERFACE)
target_link_libraries(trotlab_lib INTERFACE trotlab_tuning trotlab_analysis trotlab_sim trotlab_control
  trotlab_models trotlab_qp trotlab_terrain trotlab_core)

# Installation: the tool and the files it ships, found relative to the binary
# (<prefix>/share/trotlab, see core/data_path.hpp), and the libraries with their headers
# and a CMake package (find_package(trotlab): target trotlab::trotlab).
install(TARGETS trotlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(TROTLAB_LIBRARIES trotlab_tuning trotlab_analysis trotlab_sim trotlab_control
    trotlab_models trotlab_qp trotlab_terrain trotlab_core trotlab_simbody trotlab_lib)
install(TARGETS ${TROTLAB_LIBRARIES} EXPORT trotlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(layer core qp models terrain control sim analysis tuning)
  install(DIRECTORY ${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/trotlab/${layer}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT trotlabTargets NAMESPACE trotlab:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trotlab)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/trotlabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/trotlabConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trotlab)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/trotlabConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/trotlabConfig.cmake ${PROJECT_BINARY_DIR}/trotlabConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trotlab)
install(FILES models/hyq.urdf models/hyqreal.urdf models/hyq.yaml models/hyqreal.yaml
              models/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/trotlab/models)
install(DIRECTORY plots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/trotlab/plots)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/trotlab/examples
        USE_SOURCE_PERMISSIONS)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
