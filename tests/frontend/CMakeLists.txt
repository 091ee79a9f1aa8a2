# Front-end tests: synthetic images (always) and real recordings (skipped when
# ../shared/data is absent).
add_executable(test_frontend test_bucketing.cpp test_trackers.cpp)
target_link_libraries(test_frontend PRIVATE fcvio::frontend GTest::gtest_main)
fcvio_warnings(test_frontend)
gtest_discover_tests(test_frontend PROPERTIES TIMEOUT 300)
