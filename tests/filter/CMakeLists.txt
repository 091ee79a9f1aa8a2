add_executable(test_filter test_confidence.cpp test_ransac.cpp test_ukf_linear.cpp test_window_state.cpp test_measurement_jacobians.cpp test_filter_inputs.cpp test_filter_synthetic.cpp test_filter_bias.cpp)
target_link_libraries(test_filter PRIVATE fcvio::filter GTest::gtest_main)
fcvio_warnings(test_filter)
gtest_discover_tests(test_filter)
