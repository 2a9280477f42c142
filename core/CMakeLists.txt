add_library(trotlab_core STATIC append_log.cpp data_path.cpp
  error.cpp parse.cpp atomic_file.cpp input_file.cpp sha256.cpp json_writer.cpp csv_writer.cpp csv_table.cpp progress.cpp yaml_settings.cpp)
target_include_directories(trotlab_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/trotlab>)
target_link_libraries(trotlab_core PUBLIC Eigen3::Eigen yaml-cpp)

set_source_files_properties(data_path.cpp PROPERTIES COMPILE_DEFINITIONS
  "TROTLAB_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
