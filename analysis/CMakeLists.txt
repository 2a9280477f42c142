add_library(trotlab_analysis STATIC disturbance.cpp leg_inertia.cpp plot.cpp rollout_report.cpp studies.cpp margin_study.cpp
  settings_file.cpp rollout_metrics.cpp batch.cpp spec_reading.cpp sweep.cpp replay.cpp)
target_link_libraries(trotlab_analysis PUBLIC trotlab_sim trotlab_control trotlab_models trotlab_core)
# Provenance: the version and the commit the build came from (refreshed at each configure,
# which `make` runs every time).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty --abbrev=40
                OUTPUT_VARIABLE TROTLAB_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT TROTLAB_GIT_COMMIT)
  set(TROTLAB_GIT_COMMIT "unknown")
endif()
set_source_files_properties(settings_file.cpp PROPERTIES COMPILE_DEFINITIONS
  "TROTLAB_VERSION=\"${PROJECT_VERSION}\";TROTLAB_GIT_COMMIT=\"${TROTLAB_GIT_COMMIT}\"")
