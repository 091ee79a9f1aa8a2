# Benchmarks (Google Benchmark): speed, not correctness. `make bench` runs them.
add_executable(bench_update bench_update.cpp)
target_include_directories(bench_update PRIVATE ${PROJECT_SOURCE_DIR}/tests/filter)
target_link_libraries(bench_update PRIVATE fcvio::filter fcvio::geometry fcvio::runner fcvio::config
  benchmark::benchmark)
fcvio_warnings(bench_update)

# Image front-ends on real frames against plain OpenCV SIFT (README "Speed").
add_executable(bench_frontend bench_frontend.cpp)
target_link_libraries(bench_frontend PRIVATE fcvio::frontend opencv_features2d opencv_imgcodecs benchmark::benchmark)
target_compile_definitions(bench_frontend PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
fcvio_warnings(bench_frontend)

# Road tracks per frame on real KITTI frames and on the simulator, counted the
# same way (docs/results/road-features.md). Not a Google Benchmark: one table.
add_executable(road_tracks road_tracks.cpp)
target_link_libraries(road_tracks PRIVATE fcvio::runner fcvio::datasets fcvio::sim fcvio::config)
target_compile_definitions(road_tracks PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
fcvio_warnings(road_tracks)

# The streaming facade on a KITTI drive's images: frames/s and addImage-to-result
# latency p50/p99, KLT and SIFT, beside the front-end alone (README "Streaming API").
add_executable(bench_stream bench_stream.cpp)
target_link_libraries(bench_stream PRIVATE fcvio::odometry fcvio::runner fcvio::datasets fcvio::config
  opencv_imgcodecs)
target_compile_definitions(bench_stream PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
fcvio_warnings(bench_stream)

# The road plane's distance at the true state on the simulator, against the
# true distance: bias, scatter, the row's std, NIS (docs/results/road-scale.md).
add_executable(road_truth road_truth.cpp)
target_link_libraries(road_truth PRIVATE fcvio::filter fcvio::runner fcvio::sim fcvio::config)
fcvio_warnings(road_truth)

# The road's normal at the true state on real KITTI frames and the simulator,
# against the IMU's z, and the distance under the slope prior centred on the
# IMU's z or on the normal learned online (docs/results/road-scale.md).
add_executable(road_normal road_normal.cpp)
target_link_libraries(road_normal PRIVATE fcvio::filter fcvio::runner fcvio::datasets fcvio::sim fcvio::config)
target_compile_definitions(road_normal PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
fcvio_warnings(road_normal)

# The moving start's speed from the road over every start-length window of the
# real KITTI drives, against the truth (docs/results/self-initialisation.md).
add_executable(start_road_speed start_road_speed.cpp)
target_link_libraries(start_road_speed PRIVATE fcvio::runner fcvio::datasets fcvio::filter fcvio::config)
target_compile_definitions(start_road_speed PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
fcvio_warnings(start_road_speed)

# What a dense alignment of the road region (OpenCV ECC homography) would
# measure of the camera height on the real drives, against the sparse road
# rows (docs/results/issue14-status.md).
add_executable(road_homography road_homography.cpp)
target_link_libraries(road_homography PRIVATE fcvio::runner fcvio::datasets fcvio::config opencv_video opencv_imgproc opencv_imgcodecs)
target_compile_definitions(road_homography PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
fcvio_warnings(road_homography)
