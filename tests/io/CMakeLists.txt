fcvio_test(test_io SOURCES test_visitors.cpp test_config.cpp test_trajectory_io.cpp LIBS fcvio::config fcvio::io
  SOURCE_DIR)

# Not a test: regenerates config/default.yaml from dumpConfig(defaultConfig()).
add_executable(dump_default_config dump_default_config.cpp)
target_link_libraries(dump_default_config PRIVATE fcvio::config fcvio::io)
fcvio_warnings(dump_default_config)
