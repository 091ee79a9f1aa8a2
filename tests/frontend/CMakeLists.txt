# Front-end tests: synthetic images (always) and real recordings (skipped when
# ../shared/data is absent).
add_executable(test_frontend test_bucketing.cpp test_trackers.cpp)
target_link_libraries(test_frontend PRIVATE fcvio::frontend GTest::gtest_main)
fcvio_warnings(test_frontend)
gtest_discover_tests(test_frontend PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_300})

# Real recordings (../shared/data): front-end quality, and runs end to end.
foreach(name test_frontend_real test_frontend_e2e)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fcvio::runner GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    FCVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  fcvio_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_600})
endforeach()
