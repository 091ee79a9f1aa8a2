fcvio_test(test_eval SOURCES test_metrics.cpp test_kitti_odometry.cpp test_reference_data.cpp
  LIBS fcvio::eval fcvio::io SHARED_DATA)

# `fcvio eval`, run as a child process.
fcvio_test(test_eval_cli SOURCES test_eval_cli.cpp LIBS fcvio::io nlohmann_json::nlohmann_json APP SHARED_DATA)
