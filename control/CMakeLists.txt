add_library(trotlab_control STATIC
  configuration.cpp locomotion_controller.cpp scaled_defaults.cpp
  gait/gait.cpp gait/swing.cpp gait/foot_motion.cpp
  footholds/foothold_planner.cpp footholds/touchdown_recorder.cpp
  footholds/foothold_evaluation.cpp footholds/terrain_awareness.cpp
  trunk/workspace.cpp trunk/trunk_reference.cpp trunk/pd_trunk_controller.cpp trunk/mpc.cpp
  trunk/mpc_trunk_controller.cpp
  distribution/torque_mapper.cpp distribution/mapper_distribution.cpp distribution/wbc.cpp)
target_link_libraries(trotlab_control PUBLIC trotlab_models trotlab_qp trotlab_terrain trotlab_core)
