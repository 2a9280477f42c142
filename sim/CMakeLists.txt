add_library(trotlab_sim STATIC contact_law.cpp plant.cpp simbody_plant.cpp srb_plant.cpp
  rollout.cpp)
target_link_libraries(trotlab_sim PUBLIC trotlab_control trotlab_models trotlab_core
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial)
trotlab_uses_simbody(trotlab_sim)
