add_executable(test_runner test_run.cpp test_metrics_records.cpp)
target_link_libraries(test_runner PRIVATE fcvio::runner nlohmann_json::nlohmann_json GTest::gtest_main)
fcvio_warnings(test_runner)
gtest_discover_tests(test_runner)

# The command-line app, run as a child process.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE fcvio::io GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE FCVIO_APP_PATH="$<TARGET_FILE:fcvio>")
add_dependencies(test_cli fcvio)
fcvio_warnings(test_cli)
gtest_discover_tests(test_cli)
