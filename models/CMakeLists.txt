add_library(trotlab_models STATIC robot_description.cpp kinematics.cpp model.cpp)
target_link_libraries(trotlab_models PUBLIC trotlab_core Ceres::ceres
  PRIVATE urdfdom::urdfdom_model yaml-cpp)
target_compile_definitions(trotlab_models PRIVATE TROTLAB_MODELS_DIR="${TROTLAB_MODELS_DIR}")
trotlab_uses_simbody(trotlab_models)
