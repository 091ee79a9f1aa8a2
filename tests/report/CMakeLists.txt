# The report module on fabricated run and bench directories, and `fcvio report` as a child process.
add_executable(test_report test_report.cpp test_confidence_figure.cpp)
target_include_directories(test_report PRIVATE ${PROJECT_SOURCE_DIR}/tests/runner)
target_link_libraries(test_report PRIVATE fcvio::report fcvio::io opencv_imgcodecs GTest::gtest_main)
fcvio_warnings(test_report)
gtest_discover_tests(test_report)

add_executable(test_report_cli test_report_cli.cpp)
target_include_directories(test_report_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/runner)
target_link_libraries(test_report_cli PRIVATE fcvio::report fcvio::io opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(test_report_cli PRIVATE FCVIO_APP_PATH="$<TARGET_FILE:fcvio>")
add_dependencies(test_report_cli fcvio)
fcvio_warnings(test_report_cli)
gtest_discover_tests(test_report_cli PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_300})

# The app's progress display.
add_executable(test_progress test_progress.cpp ${PROJECT_SOURCE_DIR}/apps/progress.cpp)
target_include_directories(test_progress PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(test_progress PRIVATE fcvio::runner GTest::gtest_main)
fcvio_warnings(test_progress)
gtest_discover_tests(test_progress)
