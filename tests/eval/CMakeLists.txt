add_executable(test_eval test_metrics.cpp test_kitti_odometry.cpp test_reference_data.cpp)
target_link_libraries(test_eval PRIVATE fcvio::eval fcvio::io GTest::gtest_main)
# The shared reference data, next to the checkout; tests skip when it is absent.
target_compile_definitions(test_eval PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
fcvio_warnings(test_eval)
gtest_discover_tests(test_eval)
