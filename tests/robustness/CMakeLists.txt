# Robustness: the bad-input corpus (tests/data/bad) run through the fcvio CLI.
add_executable(test_bad_inputs test_bad_inputs.cpp bad_input_cases.cpp)
target_link_libraries(test_bad_inputs PRIVATE GTest::gtest_main)
target_compile_definitions(test_bad_inputs PRIVATE FCVIO_APP_PATH="$<TARGET_FILE:fcvio>"
  FCVIO_BAD_INPUTS="${PROJECT_SOURCE_DIR}/tests/data/bad")
add_dependencies(test_bad_inputs fcvio)
fcvio_warnings(test_bad_inputs)
gtest_discover_tests(test_bad_inputs PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_120})

# `fcvio bench --resume` and the simulated (hard-conditions) bench, the bench compiled in.
add_executable(test_bench_resume test_bench_resume.cpp ${PROJECT_SOURCE_DIR}/apps/bench.cpp
  ${PROJECT_SOURCE_DIR}/apps/bench_tasks.cpp ${PROJECT_SOURCE_DIR}/apps/bench_resume.cpp
  ${PROJECT_SOURCE_DIR}/apps/bench_sim.cpp
  ${PROJECT_SOURCE_DIR}/apps/run_dataset.cpp ${PROJECT_SOURCE_DIR}/apps/progress.cpp)
target_include_directories(test_bench_resume PRIVATE ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/tests/runner)
target_link_libraries(test_bench_resume PRIVATE fcvio::runner nlohmann_json::nlohmann_json CLI11::CLI11
  GTest::gtest_main)
target_compile_definitions(test_bench_resume PRIVATE FCVIO_APP_PATH="$<TARGET_FILE:fcvio>")
add_dependencies(test_bench_resume fcvio)
fcvio_warnings(test_bench_resume)
gtest_discover_tests(test_bench_resume PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_300})
