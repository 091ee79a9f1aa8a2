add_executable(test_imu test_propagation.cpp)
target_link_libraries(test_imu PRIVATE fcvio::imu GTest::gtest_main)
fcvio_warnings(test_imu)
gtest_discover_tests(test_imu)
