add_executable(test_sim
  test_trajectory.cpp
  test_imu_synth.cpp
  test_scene.cpp
  test_bucketing.cpp
  test_simulator.cpp
  test_params.cpp)
target_link_libraries(test_sim PRIVATE fcvio::sim GTest::gtest_main)
fcvio_warnings(test_sim)
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60)
