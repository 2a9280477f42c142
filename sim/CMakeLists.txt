add_library(trotlab_sim STATIC plant.cpp rollout.cpp)
target_link_libraries(trotlab_sim PUBLIC trotlab_control trotlab_models trotlab_core)
trotlab_uses_simbody(trotlab_sim)
