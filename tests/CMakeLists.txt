add_executable(trotlab_tests test_dynamics.cpp test_gait.cpp test_models.cpp test_qp.cpp
  test_plant.cpp test_rollout.cpp test_mpc.cpp test_terrain.cpp test_footholds.cpp test_sparse_qp.cpp
  test_output_files.cpp test_input_files.cpp test_parallel.cpp test_fuzz.cpp test_batch.cpp test_sweep.cpp test_tune.cpp
  test_settings.cpp test_riccati_qp.cpp test_srb_plant.cpp test_wbc.cpp)
target_compile_definitions(trotlab_tests PRIVATE TROTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(trotlab_tests PRIVATE trotlab_lib GTest::gtest GTest::gtest_main)
trotlab_uses_simbody(trotlab_tests)
include(GoogleTest)
gtest_discover_tests(trotlab_tests DISCOVERY_TIMEOUT 60)

# End-to-end checks of the command line (tests/cli_test.sh): smoke runs, determinism of the
# output files, and bad input (exit 2, one error line, nothing written).
add_test(NAME cli_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:trotlab>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_test_tmp ${PROJECT_SOURCE_DIR}/models)
set_tests_properties(cli_test PROPERTIES TIMEOUT 400)

# End-to-end checks of trotlab sweep (tests/sweep_test.sh): --jobs independence, replay,
# resume after SIGKILL/SIGTERM, shards and merge, kept runs, bad specs.
add_test(NAME sweep_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:trotlab>
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_test_tmp)
set_tests_properties(sweep_test PROPERTIES TIMEOUT 400)

# Scale-out (tests/scaleout_test.sh): a private single-node Slurm cluster runs the array +
# merge jobs of examples/slurm/, and the README's GNU parallel one-liner; both equal the
# single-process sweep. Skipped (77) without Slurm, munge, GNU parallel or root.
add_test(NAME scaleout_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scaleout_test.sh $<TARGET_FILE:trotlab>
          ${CMAKE_CURRENT_BINARY_DIR}/scaleout_test_tmp ${PROJECT_SOURCE_DIR})
set_tests_properties(scaleout_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# URDF quadrupeds as published (tests/robots_test.sh): three generated test robots load,
# stand and trot at their Froude-scaled speeds on defaults only.
add_test(NAME robots_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robots_test.sh $<TARGET_FILE:trotlab>
          ${CMAKE_CURRENT_BINARY_DIR}/robots_test_tmp ${PROJECT_SOURCE_DIR})
set_tests_properties(robots_test PROPERTIES TIMEOUT 300)

# End-to-end checks of trotlab tune (tests/tune_test.sh): outputs, best.yaml replay, resume
# after SIGKILL, --max-evals, bad specs.
add_test(NAME tune_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tune_test.sh $<TARGET_FILE:trotlab>
          ${CMAKE_CURRENT_BINARY_DIR}/tune_test_tmp)
set_tests_properties(tune_test PROPERTIES TIMEOUT 300)

# The installed tool (tests/install_test.sh): cmake --install into a temporary prefix; the
# installed binary finds its models, plots and examples there.
add_test(NAME install_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/install_test_tmp)
set_tests_properties(install_test PROPERTIES TIMEOUT 240)

# The README's commands (tests/readme_test.sh): every ```sh block of README.md runs as
# written from a fresh clone, in order, made short with --set (or fewer runs); nothing is
# written into the source tree. The set-up and install commands are skipped (listed).
add_test(NAME readme_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.sh $<TARGET_FILE:trotlab>
          ${CMAKE_CURRENT_BINARY_DIR}/readme_test_tmp ${PROJECT_SOURCE_DIR})
set_tests_properties(readme_test PROPERTIES TIMEOUT 300)

# The 3D replay in a real browser (tests/replay_test.sh): headless Chromium loads the
# self-contained page with no JavaScript error and the robot moves between two screenshots.
add_test(NAME replay_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh $<TARGET_FILE:trotlab>
          ${CMAKE_CURRENT_BINARY_DIR}/replay_test_tmp ${PROJECT_SOURCE_DIR})
set_tests_properties(replay_test PROPERTIES TIMEOUT 300)

# trotlab qp solve on exported QPs (tests/qp_test.sh): the solvers agree, bad files refused.
add_test(NAME qp_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/qp_test.sh $<TARGET_FILE:trotlab>
          ${CMAKE_CURRENT_BINARY_DIR}/qp_test_tmp)
set_tests_properties(qp_test PROPERTIES TIMEOUT 200)
