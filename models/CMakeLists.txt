add_library(trotlab_models STATIC robot_description.cpp kinematics.cpp model.cpp
  forward_kinematics.cpp crba.cpp rnea.cpp composite_inertia.cpp robot_scale.cpp)
target_link_libraries(trotlab_models PUBLIC trotlab_core Ceres::ceres
  PRIVATE urdfdom::urdfdom_model yaml-cpp)
trotlab_uses_simbody(trotlab_models)
