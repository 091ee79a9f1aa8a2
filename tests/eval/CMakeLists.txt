add_executable(test_eval test_metrics.cpp test_kitti_odometry.cpp test_reference_data.cpp)
target_link_libraries(test_eval PRIVATE fcvio::eval fcvio::io GTest::gtest_main)
# The shared reference data, next to the checkout; tests skip when it is absent.
target_compile_definitions(test_eval PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
fcvio_warnings(test_eval)
gtest_discover_tests(test_eval)

# `fcvio eval`, run as a child process.
add_executable(test_eval_cli test_eval_cli.cpp)
target_link_libraries(test_eval_cli PRIVATE fcvio::io nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_eval_cli PRIVATE FCVIO_APP_PATH="$<TARGET_FILE:fcvio>"
  FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
add_dependencies(test_eval_cli fcvio)
fcvio_warnings(test_eval_cli)
gtest_discover_tests(test_eval_cli)
