add_executable(test_eval test_metrics.cpp)
target_link_libraries(test_eval PRIVATE fcvio::eval GTest::gtest_main)
fcvio_warnings(test_eval)
gtest_discover_tests(test_eval)
