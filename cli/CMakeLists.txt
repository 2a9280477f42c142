add_executable(trotlab main.cpp common.cpp cmd_dynamics.cpp cmd_gait.cpp cmd_leg_inertia.cpp cmd_rollout.cpp cmd_study.cpp cmd_footholds.cpp cmd_sweep.cpp cmd_tune.cpp cmd_replay.cpp cmd_qp.cpp cmd_robot.cpp settings_cli.cpp)
target_link_libraries(trotlab PRIVATE trotlab_lib CLI11::CLI11 yaml-cpp)
set_target_properties(trotlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
