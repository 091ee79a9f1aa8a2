# Modules. Each lists what its files include: PUBLIC what its headers include,
# PRIVATE what only its .cpp files include (see fcvio_module). Eigen comes with
# fcvio::core, whose types are Eigen types.
#   core -> geometry -> imu -> filter; sim; eval; frontend (OpenCV); io (YAML, text files)
#   -> datasets; config (every module's parameters) -> odometry (streaming facade) -> runner -> report (cairo)
# Packages each module needs (with its own and those of the modules it links):
#   core, geometry, imu, filter, sim, eval   Eigen only
#   io, config                               + yaml-cpp
#   frontend                                 + OpenCV (FCVIO_WITH_OPENCV)
#   datasets                                 + OpenCV imgcodecs, to check images (FCVIO_WITH_OPENCV)
#   runner                                   + OpenCV, nlohmann_json (FCVIO_WITH_OPENCV)
#   report                                   + cairo, nlohmann_json, OpenCV (FCVIO_BUILD_REPORT)
#   odometry                                 + OpenCV (FCVIO_WITH_OPENCV)
add_library(fcvio_core INTERFACE)
target_link_libraries(fcvio_core INTERFACE Eigen3::Eigen)
fcvio_export(core)

fcvio_module(geometry SOURCES geometry/so3.cpp geometry/camera.cpp geometry/trifocal.cpp
  PUBLIC Eigen3::Eigen)
fcvio_module(imu SOURCES imu/propagation.cpp PUBLIC fcvio::core PRIVATE fcvio::geometry)
fcvio_module(filter SOURCES filter/window_state.cpp filter/window_manifold.cpp filter/unscented.cpp
  filter/trifocal_measurement.cpp filter/nullspace_measurement.cpp filter/feature_measurement.cpp
  filter/confidence.cpp filter/vision_update.cpp filter/standstill_update.cpp filter/three_view_tracks.cpp filter/track_history.cpp
  filter/road_plane.cpp filter/road_pixel_fit.cpp filter/road_normal.cpp filter/road_update.cpp filter/nhc_update.cpp filter/vio_filter.cpp filter/vio_filter_updates.cpp filter/initializer.cpp filter/road_baseline.cpp filter/init_alignment.cpp filter/init_moving_start.cpp filter/init_settle.cpp filter/road_rescale.cpp
  PUBLIC fcvio::core fcvio::geometry fcvio::imu)
fcvio_module(sim SOURCES sim/trajectory.cpp sim/pose_spline.cpp sim/imu_synth.cpp sim/road_path.cpp sim/road_surface.cpp sim/scene.cpp
  sim/traffic.cpp sim/camera_sim.cpp sim/bucketing.cpp sim/simulator.cpp sim/semi_synthetic_path.cpp sim/motion_repair.cpp sim/attitude_lag.cpp
  PUBLIC fcvio::core fcvio::geometry)
fcvio_module(eval SOURCES eval/alignment.cpp eval/metrics.cpp eval/kitti_odometry.cpp eval/association.cpp
  eval/evaluate.cpp eval/first_pose.cpp PUBLIC fcvio::core)
# The front-end's parameter structs (one header, no OpenCV), for config, which
# sets them without running a tracker.
add_library(fcvio_frontend_params INTERFACE)
fcvio_export(frontend_params)
fcvio_module(io SOURCES io/yaml_reader.cpp io/format.cpp io/config_visitors.cpp io/text_file.cpp
  io/trajectory_io.cpp PUBLIC fcvio::core yaml-cpp)
# config: the top-level Config over every module's parameter structs.
fcvio_module(config SOURCES config/config.cpp
  PUBLIC fcvio::core fcvio::geometry fcvio::imu fcvio::filter fcvio::frontend_params fcvio::sim
  PRIVATE fcvio::io)
# The modules on OpenCV, and those that link them.
if(FCVIO_WITH_OPENCV)
  fcvio_module(frontend SOURCES frontend/bucketing.cpp frontend/undistort.cpp frontend/tracker_base.cpp
    frontend/lk_flow.cpp frontend/road_corridor.cpp frontend/descriptor_matching.cpp frontend/sift_tracker.cpp frontend/klt_tracker.cpp frontend/tracker.cpp
    PUBLIC fcvio::core fcvio::geometry fcvio::frontend_params opencv_core opencv_features2d
    PRIVATE opencv_imgproc opencv_video opencv_calib3d)
  # datasets: several readers developed side by side, one file set each.
  file(GLOB FCVIO_DATASETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/datasets/*.cpp)
  if(FCVIO_DATASETS_SOURCES)
    fcvio_module(datasets SOURCES ${FCVIO_DATASETS_SOURCES} PUBLIC fcvio::core fcvio::geometry
      PRIVATE fcvio::io opencv_imgcodecs)
  endif()
  # odometry: the streaming facade (IMU and frames in, one result a frame out),
  # the one path of library users and of the runner.
  fcvio_module(odometry SOURCES odometry/imu_buffer.cpp odometry/frame_step.cpp odometry/worker_pool.cpp odometry/odometry.cpp
    odometry/odometry_start.cpp
    PUBLIC fcvio::core fcvio::config fcvio::filter fcvio::frontend opencv_core
    PRIVATE fcvio::geometry fcvio::io Threads::Threads)
  fcvio_module(runner SOURCES runner/run.cpp runner/run_odometry.cpp runner/run_recording.cpp runner/image_frames.cpp
    runner/methods.cpp runner/outputs.cpp
    PUBLIC fcvio::core fcvio::config fcvio::datasets fcvio::filter fcvio::frontend fcvio::odometry
    PRIVATE fcvio::eval fcvio::geometry fcvio::imu fcvio::io fcvio::sim nlohmann_json::nlohmann_json opencv_imgcodecs)
  # The version header is generated from the project version, so the two cannot disagree.
  configure_file(runner/version.hpp.in ${PROJECT_BINARY_DIR}/generated/fcvio/runner/version.hpp @ONLY)
  target_include_directories(fcvio_runner PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
endif()
if(FCVIO_BUILD_REPORT)
  # report: figures (cairo) and the HTML page of `fcvio report`.
  fcvio_module(report SOURCES report/figure.cpp report/figure_draw.cpp report/figure_panel.cpp report/run_data.cpp
    report/run_figures.cpp report/bench_figures.cpp report/confidence_figure.cpp report/html_report.cpp
    report/report.cpp
    PUBLIC fcvio::core fcvio::config nlohmann_json::nlohmann_json PkgConfig::CAIRO
    PRIVATE fcvio::eval fcvio::filter fcvio::io opencv_imgcodecs opencv_imgproc)
endif()
