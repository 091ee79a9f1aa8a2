add_executable(test_runner test_run.cpp test_metrics_records.cpp)
target_link_libraries(test_runner PRIVATE fcvio::runner nlohmann_json::nlohmann_json GTest::gtest_main)
fcvio_warnings(test_runner)
gtest_discover_tests(test_runner)

# The command-line app, run as a child process.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE fcvio::io nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE FCVIO_APP_PATH="$<TARGET_FILE:fcvio>"
  FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
add_dependencies(test_cli fcvio)
fcvio_warnings(test_cli)
gtest_discover_tests(test_cli PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_300})

# Runs on recorded drives (real data under ../shared/data, skipped when absent).
add_executable(test_recording test_recording.cpp)
target_link_libraries(test_recording PRIVATE fcvio::runner nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_recording PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  FCVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fcvio_warnings(test_recording)
gtest_discover_tests(test_recording PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_300})

# The bench harness of the app, compiled in.
add_executable(test_bench test_bench.cpp test_soak_regressions.cpp ${PROJECT_SOURCE_DIR}/apps/bench.cpp
  ${PROJECT_SOURCE_DIR}/apps/bench_tasks.cpp ${PROJECT_SOURCE_DIR}/apps/bench_resume.cpp
  ${PROJECT_SOURCE_DIR}/apps/bench_sim.cpp
  ${PROJECT_SOURCE_DIR}/apps/run_dataset.cpp ${PROJECT_SOURCE_DIR}/apps/progress.cpp)
target_include_directories(test_bench PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(test_bench PRIVATE fcvio::runner nlohmann_json::nlohmann_json CLI11::CLI11
  GTest::gtest_main)
target_compile_definitions(test_bench PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
fcvio_warnings(test_bench)
gtest_discover_tests(test_bench PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_300})
