add_library(trotlab_tuning STATIC tuner.cpp tune.cpp)
target_link_libraries(trotlab_tuning PUBLIC trotlab_analysis NLopt::nlopt)
