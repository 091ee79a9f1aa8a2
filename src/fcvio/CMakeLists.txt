# Modules, in dependency order: core -> geometry -> imu -> filter; sim; io; eval.
add_library(fcvio_core INTERFACE)
add_library(fcvio::core ALIAS fcvio_core)
target_include_directories(fcvio_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fcvio_core INTERFACE Eigen3::Eigen)

fcvio_module(geometry SOURCES geometry/so3.cpp geometry/camera.cpp geometry/trifocal.cpp
  DEPS fcvio::core)
fcvio_module(io SOURCES io/yaml_reader.cpp io/format.cpp io/config_visitors.cpp io/config.cpp io/text_file.cpp io/trajectory_io.cpp DEPS fcvio::core fcvio::geometry yaml-cpp)
fcvio_module(imu SOURCES imu/propagation.cpp DEPS fcvio::geometry)
fcvio_module(eval SOURCES eval/alignment.cpp eval/metrics.cpp eval/kitti_odometry.cpp eval/association.cpp eval/evaluate.cpp DEPS fcvio::core)
fcvio_module(filter SOURCES filter/window_state.cpp filter/window_manifold.cpp filter/unscented.cpp
  filter/trifocal_measurement.cpp filter/nullspace_measurement.cpp filter/feature_measurement.cpp
  filter/confidence.cpp filter/vision_update.cpp filter/standstill_update.cpp filter/three_view_tracks.cpp
  filter/vio_filter.cpp
  DEPS fcvio::imu fcvio::geometry)
fcvio_module(frontend SOURCES frontend/bucketing.cpp frontend/undistort.cpp frontend/tracker_base.cpp
  frontend/lk_flow.cpp frontend/sift_tracker.cpp frontend/klt_tracker.cpp frontend/tracker.cpp
  DEPS fcvio::geometry opencv_core opencv_imgproc opencv_features2d opencv_video opencv_calib3d)
fcvio_module(sim SOURCES sim/trajectory.cpp sim/pose_spline.cpp sim/imu_synth.cpp sim/road_path.cpp sim/scene.cpp sim/traffic.cpp sim/camera_sim.cpp sim/bucketing.cpp sim/simulator.cpp DEPS fcvio::geometry)
fcvio_module(runner SOURCES runner/run.cpp runner/run_recording.cpp runner/image_frames.cpp runner/methods.cpp runner/outputs.cpp DEPS fcvio::filter fcvio::sim fcvio::io fcvio::eval fcvio::datasets fcvio::frontend opencv_imgcodecs nlohmann_json::nlohmann_json)
# The version header is generated from the project version, so the two cannot disagree.
configure_file(runner/version.hpp.in ${PROJECT_BINARY_DIR}/generated/fcvio/runner/version.hpp @ONLY)
target_include_directories(fcvio_runner PUBLIC ${PROJECT_BINARY_DIR}/generated)
# datasets: several readers developed side by side, one file set each.
file(GLOB FCVIO_DATASETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/datasets/*.cpp)
if(FCVIO_DATASETS_SOURCES)
  fcvio_module(datasets SOURCES ${FCVIO_DATASETS_SOURCES} DEPS fcvio::geometry fcvio::io opencv_imgcodecs)
endif()
# report: figures (cairo) and the HTML page of `fcvio report`.
fcvio_module(report SOURCES report/figure.cpp report/figure_draw.cpp report/figure_panel.cpp report/run_data.cpp report/run_figures.cpp
  report/bench_figures.cpp report/confidence_figure.cpp report/html_report.cpp report/report.cpp
  DEPS fcvio::filter fcvio::io fcvio::eval nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc
  PkgConfig::CAIRO)
