add_library(trotlab_control STATIC gait.cpp swing.cpp configuration.cpp torque_mapper.cpp mpc.cpp
  locomotion_controller.cpp terrain_awareness.cpp foothold_evaluation.cpp workspace.cpp
  scaled_defaults.cpp)
target_link_libraries(trotlab_control PUBLIC trotlab_models trotlab_qp trotlab_terrain trotlab_core)
