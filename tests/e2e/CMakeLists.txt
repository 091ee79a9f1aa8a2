add_executable(test_e2e test_e2e.cpp test_e2e_methods.cpp test_e2e_hard.cpp)
target_link_libraries(test_e2e PRIVATE fcvio::runner GTest::gtest_main)
fcvio_warnings(test_e2e)
gtest_discover_tests(test_e2e PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_600})
