# Google Benchmark programs; run with `make bench` (not part of the test suite).
add_executable(trotlab_bench bench_dynamics.cpp bench_plant.cpp bench_mpc.cpp bench_footholds.cpp bench_qp.cpp bench_wbc.cpp)
target_link_libraries(trotlab_bench PRIVATE trotlab_lib benchmark::benchmark benchmark::benchmark_main)
