# The report module on fabricated run and bench directories, and `fcvio report` as a child process.
fcvio_test(test_report SOURCES test_report.cpp test_confidence_figure.cpp test_road_figure.cpp
  LIBS fcvio::report fcvio::config fcvio::io opencv_imgcodecs INCLUDES ${PROJECT_SOURCE_DIR}/tests/runner)

# Needs an app with the report module; fcvio::report in LIBS says so to fcvio_test.
fcvio_test(test_report_cli SOURCES test_report_cli.cpp LIBS fcvio::config fcvio::io fcvio::report opencv_imgcodecs
  INCLUDES ${PROJECT_SOURCE_DIR}/tests/runner APP TIMEOUT ${FCVIO_TIMEOUT_300})

# The app's progress display.
fcvio_test(test_progress SOURCES test_progress.cpp ${PROJECT_SOURCE_DIR}/apps/progress.cpp LIBS fcvio::runner
  INCLUDES ${PROJECT_SOURCE_DIR}/apps)
