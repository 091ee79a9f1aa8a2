fcvio_test(test_runner SOURCES test_run.cpp test_metrics_records.cpp test_self_init.cpp
  LIBS fcvio::runner fcvio::config fcvio::sim nlohmann_json::nlohmann_json)

# The command-line app, run as a child process.
fcvio_test(test_cli SOURCES test_cli.cpp test_cli_calibration.cpp LIBS fcvio::config fcvio::datasets
  nlohmann_json::nlohmann_json APP SHARED_DATA
  TIMEOUT ${FCVIO_TIMEOUT_300})

# Runs on recorded drives (real data under ../shared/data, skipped when absent).
fcvio_test(test_recording SOURCES test_recording.cpp test_recording_self_init.cpp
  LIBS fcvio::runner fcvio::config fcvio::datasets fcvio::sim nlohmann_json::nlohmann_json
  SHARED_DATA SOURCE_DIR TIMEOUT ${FCVIO_TIMEOUT_300})
fcvio_test(test_recording_faults SOURCES test_recording_faults.cpp LIBS fcvio::runner fcvio::config fcvio::datasets
  SHARED_DATA)

# The bench harness of the app, compiled in.
fcvio_test(test_bench SOURCES test_bench.cpp test_soak_regressions.cpp ${FCVIO_APP_BENCH_SOURCES}
  LIBS ${FCVIO_APP_BENCH_LIBS} INCLUDES ${PROJECT_SOURCE_DIR}/apps SHARED_DATA TIMEOUT ${FCVIO_TIMEOUT_300})

# The semi-synthetic feature path (synthetic cases; real OXTS under ../shared/data, skipped when absent).
fcvio_test(test_semi_synthetic_path SOURCES test_semi_synthetic_path.cpp LIBS fcvio::sim fcvio::datasets SHARED_DATA)
fcvio_test(test_motion_repair SOURCES test_motion_repair.cpp LIBS fcvio::sim fcvio::datasets SHARED_DATA)
fcvio_test(test_attitude_lag SOURCES test_attitude_lag.cpp LIBS fcvio::sim fcvio::datasets fcvio::geometry SHARED_DATA)
