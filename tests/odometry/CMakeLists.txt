# The streaming facade (odometry/odometry.hpp): faults of a live stream on the simulator.
fcvio_test(test_odometry SOURCES test_stream_faults.cpp
  LIBS fcvio::odometry fcvio::runner fcvio::sim fcvio::eval fcvio::config)
