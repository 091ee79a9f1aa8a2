# The streaming facade (odometry/odometry.hpp): faults of a live stream on the
# simulator, and on real recordings (../shared/data, skipped when absent).
fcvio_test(test_odometry SOURCES test_stream_faults.cpp test_stream_start.cpp
  LIBS fcvio::odometry fcvio::runner fcvio::sim fcvio::eval fcvio::config)
fcvio_test(test_odometry_workers SOURCES test_stream_workers.cpp
  LIBS fcvio::odometry fcvio::config opencv_imgproc)
fcvio_test(test_odometry_recording SOURCES test_stream_recording.cpp
  LIBS fcvio::odometry fcvio::runner fcvio::datasets fcvio::config opencv_imgcodecs opencv_imgproc
  SHARED_DATA TIMEOUT ${FCVIO_TIMEOUT_120})
