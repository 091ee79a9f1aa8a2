fcvio_test(test_sim SOURCES test_trajectory.cpp test_imu_synth.cpp test_scene.cpp test_bucketing.cpp
  test_simulator.cpp test_params.cpp LIBS fcvio::sim fcvio::geometry DISCOVERY_TIMEOUT 60)
