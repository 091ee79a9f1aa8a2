# Front-end tests: synthetic images (always) and real recordings (skipped when
# ../shared/data is absent).
fcvio_test(test_frontend SOURCES test_bucketing.cpp test_trackers.cpp test_descriptor_matching.cpp
  test_road_corridor.cpp
  LIBS fcvio::frontend opencv_imgproc opencv_calib3d TIMEOUT ${FCVIO_TIMEOUT_300})

# Real recordings (../shared/data): front-end quality, and runs end to end.
fcvio_test(test_frontend_real SOURCES test_frontend_real.cpp LIBS fcvio::runner fcvio::datasets fcvio::geometry
  SHARED_DATA SOURCE_DIR TIMEOUT ${FCVIO_TIMEOUT_600})
fcvio_test(test_frontend_e2e SOURCES test_frontend_e2e.cpp LIBS fcvio::runner fcvio::datasets fcvio::config
  SHARED_DATA SOURCE_DIR TIMEOUT ${FCVIO_TIMEOUT_600})
