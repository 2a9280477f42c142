add_library(trotlab_analysis STATIC leg_inertia.cpp plot.cpp rollout_report.cpp studies.cpp margin_study.cpp)
target_link_libraries(trotlab_analysis PUBLIC trotlab_sim trotlab_control trotlab_models trotlab_core)
target_compile_definitions(trotlab_analysis PRIVATE TROTLAB_PLOTS_DIR="${TROTLAB_PLOTS_DIR}")
