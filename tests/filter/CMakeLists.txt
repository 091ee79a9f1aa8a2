fcvio_test(test_filter SOURCES test_confidence.cpp test_ransac.cpp test_ukf_linear.cpp test_window_state.cpp
  test_measurement_jacobians.cpp test_filter_inputs.cpp test_filter_synthetic.cpp test_filter_bias.cpp
  test_road_plane.cpp test_road_rescale.cpp test_road_pixel_fit.cpp test_initializer.cpp test_nhc_update.cpp test_init_alignment.cpp
  test_track_history.cpp test_init_settle.cpp test_road_baseline.cpp
  LIBS fcvio::filter fcvio::geometry)
