add_executable(test_geometry test_so3.cpp test_trifocal.cpp)
target_link_libraries(test_geometry PRIVATE fcvio::geometry GTest::gtest_main)
fcvio_warnings(test_geometry)
gtest_discover_tests(test_geometry)
