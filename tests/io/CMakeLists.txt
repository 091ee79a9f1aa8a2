add_executable(test_io test_visitors.cpp test_config.cpp test_trajectory_io.cpp)
target_link_libraries(test_io PRIVATE fcvio::config fcvio::io GTest::gtest_main)
target_compile_definitions(test_io PRIVATE FCVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fcvio_warnings(test_io)
gtest_discover_tests(test_io)

# Not a test: regenerates config/default.yaml from dumpConfig(defaultConfig()).
add_executable(dump_default_config dump_default_config.cpp)
target_link_libraries(dump_default_config PRIVATE fcvio::config fcvio::io)
fcvio_warnings(dump_default_config)
