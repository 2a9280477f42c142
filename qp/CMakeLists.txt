add_library(trotlab_qp STATIC dense_qp.cpp)
target_include_directories(trotlab_qp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trotlab_qp PUBLIC Eigen3::Eigen)
