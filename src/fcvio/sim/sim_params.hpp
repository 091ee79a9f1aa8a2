#pragma once
// Parameters of the street-driving simulator (fcvio::sim). Plain structs with
// in-class defaults; the defaults ARE the built-in demo drive (demoSimParams()).
// Every struct has a describe() listing its fields once, walked by the config
// reader and writer (io/config_visitors.hpp); keys = field names.
//
// Random streams: every noise source has its own seed (and its own
// std::mt19937_64), so changing one source keeps every other output identical.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace fcvio::sim {

// ---- Trajectory ----------------------------------------------------------------

/// One analytic piece of a planar drive. The car drives along +x of its IMU
/// frame (x forward, y left, z up); the speed is continuous across segments.
struct SimSegmentParams {
  std::string kind = "straight";  ///< straight | turn | speed_change | stop
  double duration_s = 5.0;  ///< straight, speed_change, stop: duration, s (a turn's follows from angle and radius)
  double angle_deg = 90.0;  ///< turn: signed heading change, deg (+ = left, - = right)
  double radius_m = 25.0;   ///< turn: radius of the constant-rate part, m (yaw rate = speed / radius)
  double target_speed_mps = 0.0;  ///< speed_change: speed at the end (minimum-jerk profile), m/s
};

template <class V>
void describe(V& v, SimSegmentParams& p) {
  v.choice("kind", p.kind, {"straight", "turn", "speed_change", "stop"}, "segment kind");
  v.field("duration_s", p.duration_s, 0.0, 3600.0, "duration of straight / speed_change / stop, s");
  v.field("angle_deg", p.angle_deg, -360.0, 360.0, "turn: signed heading change, deg, + = left");
  v.field("radius_m", p.radius_m, 1.0, 10000.0, "turn: radius of the constant-rate arc, m");
  v.field("target_speed_mps", p.target_speed_mps, 0.0, 60.0, "speed_change: final speed, m/s");
}

inline SimSegmentParams makeSegment(const std::string& kind, double duration_s, double angle_deg = 0.0,
                                    double radius_m = 25.0, double target_speed_mps = 0.0) {
  SimSegmentParams s;
  s.kind = kind;
  s.duration_s = duration_s;
  s.angle_deg = angle_deg;
  s.radius_m = radius_m;
  s.target_speed_mps = target_speed_mps;
  return s;
}

/// The demo drive: about 60 s and 500 m, starting at 8 m/s: straight, left turn,
/// accelerate to 12 m/s, straight, brake to a stop, stand 5 s, accelerate,
/// right turn, straight.
inline std::vector<SimSegmentParams> demoSegments() {
  return {makeSegment("straight", 8.0),
          makeSegment("turn", 0.0, 90.0, 25.0),
          makeSegment("speed_change", 4.0, 0.0, 25.0, 12.0),
          makeSegment("straight", 10.0),
          makeSegment("speed_change", 6.0, 0.0, 25.0, 0.0),
          makeSegment("stop", 5.0),
          makeSegment("speed_change", 5.0, 0.0, 25.0, 10.0),
          makeSegment("turn", 0.0, -90.0, 25.0),
          makeSegment("straight", 12.0)};
}

/// The car body on its suspension, relative to the road-following reference
/// pose (which drives the path, pitched with the road's slope and rolled with
/// its cross slope under the path). Rotations are about the IMU origin, heave
/// along world z; the IMU and camera ride on the body, the road does not move.
/// Pitch and roll follow the acceleration through a first-order lag:
///   pitch' = (-k_p a_long - pitch) / tau,  roll' = (k_r a_lat - roll) / tau,
/// a_long = d(speed)/dt, a_lat = speed * yaw rate (+ = left), so the nose dips
/// under braking (+ pitch about y) and the body rolls outward in a turn (left
/// turn: right side down, + roll about x). Heave is a sum of three sines along
/// the path (it stands still when the car does), amplitudes 0.5, 0.3, 0.2 of
/// the bound, wavelengths and phases from a sub-stream of the trajectory seed.
/// Defaults: a passenger car (pitch about 0.5 deg and roll 0.3-0.6 deg per
/// m/s^2, suspension lag 0.2-0.5 s, heave of a few cm). All gains 0 = a rigid body.
struct SimBodyParams {
  double pitch_gain_deg_per_mps2 = 0.5;  ///< body pitch per m/s^2 of longitudinal deceleration, deg (nose down braking)
  double roll_gain_deg_per_mps2 = 0.45;  ///< body roll per m/s^2 of lateral acceleration, deg (outward in a turn)
  double time_constant_s = 0.3;          ///< first-order lag of pitch and roll behind the acceleration, s
  double heave_amplitude_m = 0.025;      ///< suspension heave bound: |heave| <= this, m (0 = none)
  double heave_wavelength_min_m = 10.0;  ///< shortest heave wavelength along the path, m
  double heave_wavelength_max_m = 40.0;  ///< longest heave wavelength along the path, m
};

template <class V>
void describe(V& v, SimBodyParams& p) {
  v.field("pitch_gain_deg_per_mps2", p.pitch_gain_deg_per_mps2, 0.0, 10.0,
          "body pitch per m/s^2 of deceleration, deg (nose down when braking)");
  v.field("roll_gain_deg_per_mps2", p.roll_gain_deg_per_mps2, 0.0, 10.0,
          "body roll per m/s^2 of lateral acceleration, deg (outward in a turn)");
  v.field("time_constant_s", p.time_constant_s, 0.01, 10.0, "first-order lag of body pitch and roll, s");
  v.field("heave_amplitude_m", p.heave_amplitude_m, 0.0, 1.0, "suspension heave bound, m (0 = none)");
  v.field("heave_wavelength_min_m", p.heave_wavelength_min_m, 0.5, 1000.0, "shortest heave wavelength, m");
  v.field("heave_wavelength_max_m", p.heave_wavelength_max_m, 0.5, 1000.0, "longest heave wavelength, m");
}

/// A rigid body: no pitch, roll or heave relative to the road (the world before body motion existed).
inline SimBodyParams rigidBody() {
  SimBodyParams b;
  b.pitch_gain_deg_per_mps2 = 0.0;
  b.roll_gain_deg_per_mps2 = 0.0;
  b.heave_amplitude_m = 0.0;
  return b;
}

struct SimTrajectoryParams {
  double initial_speed_mps = 8.0;                                ///< speed at t0, m/s (0 = start at rest)
  double initial_yaw_deg = 0.0;                                  ///< heading at t0, deg from world +x toward +y
  Eigen::Vector3d initial_position_w = Eigen::Vector3d::Zero();  ///< IMU position at t0 in the world, m
  double turn_ramp_s = 1.0;                ///< cosine ramp of the yaw rate at each end of a turn, s (0 = rate steps)
  double undulation_amplitude_m = 0.4;     ///< road height undulation amplitude, m (0 = flat); pitch follows the slope
  double undulation_wavelength_m = 120.0;  ///< undulation wavelength along the path, m
  std::uint64_t seed = 1;                  ///< trajectory stream (undulation phase; heave from a sub-stream)
  std::vector<SimSegmentParams> segments = demoSegments();  ///< the drive, in order
  SimBodyParams body;                                       ///< the body on its suspension
};

template <class V>
void describe(V& v, SimTrajectoryParams& p) {
  v.field("initial_speed_mps", p.initial_speed_mps, 0.0, 60.0, "speed at t0, m/s");
  v.field("initial_yaw_deg", p.initial_yaw_deg, -360.0, 360.0, "heading at t0, deg from world +x to +y");
  v.field("initial_position_w", p.initial_position_w, "IMU position at t0 in the world, m");
  v.field("turn_ramp_s", p.turn_ramp_s, 0.0, 10.0, "cosine ramp of the yaw rate at each end of a turn, s");
  v.field("undulation_amplitude_m", p.undulation_amplitude_m, 0.0, 10.0, "road height undulation amplitude, m");
  v.field("undulation_wavelength_m", p.undulation_wavelength_m, 1.0, 10000.0,
          "undulation wavelength along the path, m");
  v.field("seed", p.seed, "seed of the trajectory stream (undulation phase)");
  v.list("segments", p.segments, "trajectory segments, in order");
  v.section("body", p.body, "body pitch, roll and heave on the suspension");
}

// ---- IMU -----------------------------------------------------------------------

/// IMU synthesis. White noise is given PER SAMPLE (as the paper adds it to the
/// 10 Hz oxts data), independent of the rate.
struct SimImuParams {
  double rate_hz = 100.0;                ///< IMU sample rate, Hz (samples at t0 + k / rate, exactly periodic in ns)
  bool noise = true;                     ///< add white noise
  double accel_noise_sigma_mps2 = 0.25;  ///< accelerometer white noise, std per sample and axis, m/s^2
  double gyro_noise_sigma_dps = 0.26;    ///< gyro white noise, std per sample and axis, DEG/s (converted to rad/s)
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();  ///< constant initial accelerometer bias, m/s^2
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();  ///< constant initial gyro bias, rad/s
  bool bias_walk = false;                                     ///< enable the bias random walk
  double accel_bias_walk_density = 1e-3;                      ///< accel bias random walk, m/s^3/sqrt(Hz)
  double gyro_bias_walk_density = 1e-5;                       ///< gyro bias random walk, rad/s^2/sqrt(Hz)
  double gravity_mps2 = 9.81;                                 ///< gravity magnitude; g_w = (0, 0, -gravity)
  std::uint64_t seed = 3;                                     ///< IMU white-noise stream
  std::uint64_t bias_seed = 4;                                ///< bias random-walk stream
};

template <class V>
void describe(V& v, SimImuParams& p) {
  v.field("rate_hz", p.rate_hz, 10.0, 1000.0, "IMU sample rate, Hz");
  v.field("noise", p.noise, "add white IMU noise");
  v.field("accel_noise_sigma_mps2", p.accel_noise_sigma_mps2, 0.0, 100.0, "accel white noise std per sample, m/s^2");
  v.field("gyro_noise_sigma_dps", p.gyro_noise_sigma_dps, 0.0, 100.0, "gyro white noise std per sample, deg/s");
  v.field("accel_bias_mps2", p.accel_bias_mps2, "constant initial accel bias, m/s^2");
  v.field("gyro_bias_radps", p.gyro_bias_radps, "constant initial gyro bias, rad/s");
  v.field("bias_walk", p.bias_walk, "enable the bias random walk");
  v.field("accel_bias_walk_density", p.accel_bias_walk_density, 0.0, 1.0, "accel bias walk, m/s^3/sqrt(Hz)");
  v.field("gyro_bias_walk_density", p.gyro_bias_walk_density, 0.0, 1.0, "gyro bias walk, rad/s^2/sqrt(Hz)");
  v.field("gravity_mps2", p.gravity_mps2, 9.0, 10.5, "gravity magnitude, m/s^2");
  v.field("seed", p.seed, "seed of the IMU-noise stream");
  v.field("bias_seed", p.bias_seed, "seed of the bias-walk stream");
}

// ---- Scene ---------------------------------------------------------------------

/// Static street scene generated along the driven path (the road centre line).
struct SimSceneParams {
  std::uint64_t seed = 2;                ///< scene stream
  double ground_below_path_m = 0.93;     ///< road surface below the trajectory (IMU height above the road), m
  double path_extension_m = 120.0;       ///< scenery continues this far beyond both ends of the path, m
  double facade_offset_min_m = 4.0;      ///< nearest facade distance from the road centre line, m
  double facade_offset_max_m = 20.0;     ///< farthest facade distance from the road centre line, m
  double facade_height_min_m = 4.0;      ///< lowest building, m (points span 0..height)
  double facade_height_max_m = 12.0;     ///< highest building, m
  double facade_length_min_m = 8.0;      ///< shortest building along the street, m
  double facade_length_max_m = 30.0;     ///< longest building along the street, m
  double facade_gap_max_m = 8.0;         ///< gap between buildings, uniform in [0, max], m
  double facade_density_per_m2 = 0.6;    ///< facade points per m^2
  bool trees = true;                     ///< trees (trunk + crown)
  double tree_spacing_m = 15.0;          ///< mean tree spacing per side, m
  bool poles = true;                     ///< poles
  double pole_spacing_m = 30.0;          ///< mean pole spacing per side, m
  double roadside_offset_min_m = 3.8;    ///< trees and poles: nearest offset from the centre line, m
  double roadside_offset_max_m = 5.5;    ///< trees and poles: farthest offset, m
  bool parked_cars = true;               ///< parked cars on the right side
  double parked_car_offset_m = 3.0;      ///< parked cars: offset of their centre, right of the centre line, m
  double parked_car_probability = 0.35;  ///< probability that a 6.5 m slot holds a parked car
  int points_per_parked_car = 30;        ///< points on each parked car's box
  bool ground = true;                    ///< ground points (road texture, markings)
  double ground_half_width_m = 12.0;     ///< ground points within this distance of the centre line, m
  double ground_density_per_m2 =
      0.04;  ///< ground points per m^2 (0.04: as many road tracks as KITTI, docs/results/road-features.md)
  bool far_structures = true;         ///< large structures ahead of the path
  double far_spacing_m = 20.0;        ///< one far structure per this much path, m
  double far_distance_min_m = 40.0;   ///< nearest far structure ahead of its anchor, m
  double far_distance_max_m = 200.0;  ///< farthest far structure ahead of its anchor, m
  double far_lateral_max_m = 60.0;    ///< lateral offset of far structures, uniform in [-max, max], m
  double far_size_min_m = 10.0;       ///< smallest far structure width / height, m
  double far_size_max_m = 40.0;       ///< largest far structure width / height, m
  double far_density_per_m2 = 0.08;   ///< far structure points per m^2
  double far_min_clearance_m = 20.0;  ///< far points closer than this to the path are dropped, m
  double min_clearance_m = 2.5;       ///< non-ground points closer than this to the path are dropped, m
  // Road cross-section (fcvio::sim::RoadSurface). Lateral = left of the path.
  double road_camber = 0.02;  ///< cross slope: the road falls this much per m from its crown to both sides
  double road_crown_offset_m =
      1.5;                      ///< the crown (road centre line) this far left of the path, m (the ego lane is right)
  double kerb_offset_m = 3.8;   ///< kerbs this far left and right of the path, m
  double kerb_height_m = 0.13;  ///< sidewalk above the road edge, m (0 = no kerb: flat beyond it)
  double kerb_points_per_m = 0.3;  ///< points on each kerb face per m of kerb
};

template <class V>
void describe(V& v, SimSceneParams& p) {
  v.field("seed", p.seed, "seed of the scene stream");
  v.field("ground_below_path_m", p.ground_below_path_m, 0.0, 10.0, "road surface below the trajectory, m");
  v.field("path_extension_m", p.path_extension_m, 0.0, 1000.0, "scenery beyond both path ends, m");
  v.field("facade_offset_min_m", p.facade_offset_min_m, 0.5, 100.0, "nearest facade offset from the centre line, m");
  v.field("facade_offset_max_m", p.facade_offset_max_m, 0.5, 100.0, "farthest facade offset, m");
  v.field("facade_height_min_m", p.facade_height_min_m, 0.5, 100.0, "lowest building, m");
  v.field("facade_height_max_m", p.facade_height_max_m, 0.5, 100.0, "highest building, m");
  v.field("facade_length_min_m", p.facade_length_min_m, 1.0, 500.0, "shortest building, m");
  v.field("facade_length_max_m", p.facade_length_max_m, 1.0, 500.0, "longest building, m");
  v.field("facade_gap_max_m", p.facade_gap_max_m, 0.0, 500.0, "largest gap between buildings, m");
  v.field("facade_density_per_m2", p.facade_density_per_m2, 0.0, 20.0, "facade points per m^2");
  v.field("trees", p.trees, "generate trees");
  v.field("tree_spacing_m", p.tree_spacing_m, 1.0, 1000.0, "mean tree spacing per side, m");
  v.field("poles", p.poles, "generate poles");
  v.field("pole_spacing_m", p.pole_spacing_m, 1.0, 1000.0, "mean pole spacing per side, m");
  v.field("roadside_offset_min_m", p.roadside_offset_min_m, 0.5, 100.0, "trees/poles nearest offset, m");
  v.field("roadside_offset_max_m", p.roadside_offset_max_m, 0.5, 100.0, "trees/poles farthest offset, m");
  v.field("parked_cars", p.parked_cars, "generate parked cars (right side)");
  v.field("parked_car_offset_m", p.parked_car_offset_m, 0.5, 100.0, "parked car centre offset to the right, m");
  v.field("parked_car_probability", p.parked_car_probability, 0.0, 1.0, "probability of a car per 6.5 m slot");
  v.field("points_per_parked_car", p.points_per_parked_car, 0, 1000, "points per parked car");
  v.field("ground", p.ground, "generate ground points");
  v.field("ground_half_width_m", p.ground_half_width_m, 0.0, 100.0, "ground points half width, m");
  v.field("ground_density_per_m2", p.ground_density_per_m2, 0.0, 20.0, "ground points per m^2");
  v.field("far_structures", p.far_structures, "generate far structures ahead");
  v.field("far_spacing_m", p.far_spacing_m, 1.0, 1000.0, "path length per far structure, m");
  v.field("far_distance_min_m", p.far_distance_min_m, 0.0, 2000.0, "nearest far structure ahead, m");
  v.field("far_distance_max_m", p.far_distance_max_m, 0.0, 2000.0, "farthest far structure ahead, m");
  v.field("far_lateral_max_m", p.far_lateral_max_m, 0.0, 1000.0, "far structure lateral offset bound, m");
  v.field("far_size_min_m", p.far_size_min_m, 0.1, 500.0, "smallest far structure side, m");
  v.field("far_size_max_m", p.far_size_max_m, 0.1, 500.0, "largest far structure side, m");
  v.field("far_density_per_m2", p.far_density_per_m2, 0.0, 20.0, "far structure points per m^2");
  v.field("far_min_clearance_m", p.far_min_clearance_m, 0.0, 500.0, "far points this close to the path are dropped, m");
  v.field("min_clearance_m", p.min_clearance_m, 0.0, 50.0, "non-ground points this close to the path are dropped, m");
  v.field("road_camber", p.road_camber, 0.0, 0.2, "road cross slope from the crown to both sides (0.02 = 2 %)");
  v.field("road_crown_offset_m", p.road_crown_offset_m, -50.0, 50.0, "road crown left of the path, m");
  v.field("kerb_offset_m", p.kerb_offset_m, 0.1, 100.0, "kerbs left and right of the path, m");
  v.field("kerb_height_m", p.kerb_height_m, 0.0, 1.0, "sidewalk height above the road edge, m (0 = none)");
  v.field("kerb_points_per_m", p.kerb_points_per_m, 0.0, 100.0, "points per m on each kerb face");
}

/// The road's rise per m to the LEFT directly under the path: +camber when
/// the crown is left of the path (the ego lane falls to the right), -camber
/// when it is right, 0 on the crown. The body sits rolled on it.
inline double roadCrossSlopeAtPath(const SimSceneParams& s) {
  if (s.road_crown_offset_m > 0.0) return s.road_camber;
  if (s.road_crown_offset_m < 0.0) return -s.road_camber;
  return 0.0;
}

// ---- Moving cars ---------------------------------------------------------------

/// Other cars on the same road: ahead in the ego lane and oncoming on the left lane.
struct SimTrafficParams {
  bool enabled = true;                  ///< generate moving cars
  int ahead_count = 2;                  ///< cars ahead, same direction, ego lane
  double ahead_speed_mps = 9.0;         ///< their speed, m/s (they never come closer than ahead_min_gap_m)
  double ahead_start_min_m = 15.0;      ///< nearest start distance ahead of the ego, m
  double ahead_start_max_m = 60.0;      ///< farthest start distance ahead of the ego, m
  double ahead_min_gap_m = 8.0;         ///< a car ahead keeps at least this gap (centre to ego IMU), m
  int oncoming_count = 6;               ///< oncoming cars, meeting the ego at random times
  double oncoming_speed_mps = 10.0;     ///< their speed, m/s
  double oncoming_lane_offset_m = 3.0;  ///< oncoming lane centre, left of the path, m
  int points_per_car = 40;              ///< points on each moving car's box
  Eigen::Vector3d car_size_m = Eigen::Vector3d(4.2, 1.8, 1.5);  ///< box length, width, height, m
  std::uint64_t seed = 7;                                       ///< traffic stream
};

template <class V>
void describe(V& v, SimTrafficParams& p) {
  v.field("enabled", p.enabled, "generate moving cars");
  v.field("ahead_count", p.ahead_count, 0, 100, "cars ahead in the ego lane");
  v.field("ahead_speed_mps", p.ahead_speed_mps, 0.0, 60.0, "speed of the cars ahead, m/s");
  v.field("ahead_start_min_m", p.ahead_start_min_m, 0.0, 1000.0, "nearest start distance ahead, m");
  v.field("ahead_start_max_m", p.ahead_start_max_m, 0.0, 1000.0, "farthest start distance ahead, m");
  v.field("ahead_min_gap_m", p.ahead_min_gap_m, 0.0, 1000.0, "least gap of a car ahead, m");
  v.field("oncoming_count", p.oncoming_count, 0, 100, "oncoming cars");
  v.field("oncoming_speed_mps", p.oncoming_speed_mps, 0.0, 60.0, "speed of the oncoming cars, m/s");
  v.field("oncoming_lane_offset_m", p.oncoming_lane_offset_m, 0.0, 50.0, "oncoming lane offset to the left, m");
  v.field("points_per_car", p.points_per_car, 1, 1000, "points per moving car");
  v.field("car_size_m", p.car_size_m, "car box length, width, height, m");
  v.field("seed", p.seed, "seed of the traffic stream");
}

// ---- Camera, outliers, bucketing ----------------------------------------------

/// Camera timing, visibility and pixel noise. Intrinsics and T_i_c are inputs of simulate().
struct SimCameraParams {
  double rate_hz = 10.0;              ///< frame rate, Hz (frames at t0 + k / rate)
  double min_depth_m = 0.5;           ///< nearest visible depth (camera z), m
  double max_depth_m = 80.0;          ///< farthest visible depth (camera z), m
  double border_px = 2.0;             ///< true pixels must lie this far inside the image, px
  bool pixel_noise = true;            ///< add Gaussian pixel noise
  double pixel_noise_sigma_px = 1.0;  ///< pixel noise std per axis and frame, px
  std::uint64_t seed = 5;             ///< pixel-noise stream
};

template <class V>
void describe(V& v, SimCameraParams& p) {
  v.field("rate_hz", p.rate_hz, 1.0, 100.0, "camera frame rate, Hz");
  v.field("min_depth_m", p.min_depth_m, 0.01, 1000.0, "nearest visible depth, m");
  v.field("max_depth_m", p.max_depth_m, 0.01, 10000.0, "farthest visible depth, m");
  v.field("border_px", p.border_px, 0.0, 100.0, "true pixels lie this far inside the image, px");
  v.field("pixel_noise", p.pixel_noise, "add Gaussian pixel noise");
  v.field("pixel_noise_sigma_px", p.pixel_noise_sigma_px, 0.0, 100.0, "pixel noise std per axis, px");
  v.field("seed", p.seed, "seed of the pixel-noise stream");
}

/// Gross mismatches. A new track is an outlier with probability `fraction`; an
/// outlier keeps its track id (so it reaches the filter as a three-view track)
/// but every frame its pixel is replaced by a wrong one.
struct SimOutlierParams {
  bool enabled = true;     ///< generate outlier tracks
  double fraction = 0.10;  ///< probability that a new track is an outlier
  std::string mode =
      "offset";  ///< offset: true pixel + a fresh random offset each frame; uniform: uniform in the image
  double min_offset_px = 15.0;  ///< offset mode: smallest offset, px
  double max_offset_px = 60.0;  ///< offset mode: largest offset, px
  std::uint64_t seed = 6;       ///< outlier stream
};

template <class V>
void describe(V& v, SimOutlierParams& p) {
  v.field("enabled", p.enabled, "generate outlier tracks");
  v.field("fraction", p.fraction, 0.0, 1.0, "probability that a new track is an outlier");
  v.choice("mode", p.mode, {"offset", "uniform"}, "how an outlier's pixel is drawn");
  v.field("min_offset_px", p.min_offset_px, 0.0, 10000.0, "offset mode: smallest offset, px");
  v.field("max_offset_px", p.max_offset_px, 0.0, 10000.0, "offset mode: largest offset, px");
  v.field("seed", p.seed, "seed of the outlier stream");
}

/// The simulated front-end's road quota (as frontend.road_quota): extra tracks
/// in the road band, marked road_only, for the road measurement only. Its own
/// track book, ids, tie-break, noise and outlier streams, so the bucketed 100
/// stay what they are with it on or off.
struct SimRoadQuotaParams {
  int features = 40;                ///< road-band features a frame beyond max_features; 0 = off
  double min_below_axis_deg = 2.5;  ///< band: at least this far below the optical axis
  double max_lateral_ratio = 2.5;   ///< band: a level road's point within this many camera heights to the side
  int max_per_cell = 4;             ///< on a grid twice as fine as the bucketing's
};

template <class V>
void describe(V& v, SimRoadQuotaParams& p) {
  v.field("features", p.features, 0, 100000,
          "road-band features a frame beyond max_features, for the road measurement only; 0 = off");
  v.field("min_below_axis_deg", p.min_below_axis_deg, 0.0, 89.0, "road band: at least this far below the axis, deg");
  v.field("max_lateral_ratio", p.max_lateral_ratio, 0.0, 100.0,
          "road band: a level road's point within this many camera heights left or right");
  v.field("max_per_cell", p.max_per_cell, 1, 100000, "most road-quota features per cell of a grid twice as fine");
}

/// The simulated road corridor (as frontend.road_corridor): a detector tuned
/// to the road's own weak texture, straight ahead of the car. It sees the
/// asphalt texture below (points on the roadway that the ordinary features
/// do not see) and every scene or traffic point in the corridor (a car ahead,
/// a kerb in a bend), with its own track book, ids, tie-break, noise and
/// outlier streams, marked road_only: the report stays what it is.
struct SimRoadCorridorParams {
  int features = 60;                ///< corridor tracks a frame; 0 = off
  double min_below_axis_deg = 4.0;  ///< corridor: at least this far below the optical axis
  double max_lateral_ratio = 1.0;   ///< corridor: a level road's point within this many camera heights to the side
  /// Asphalt corners per m^2 of roadway (between the kerbs) that only the
  /// corridor sees; drawn from the scene seed's own sub-stream.
  /// 1.0: 9.3-9.5 road tracks a frame (bench/road_tracks), between KITTI
  /// 0005's 6 and 0027's 21 with the image front-ends' corridor.
  double texture_density_per_m2 = 1.0;
  int max_per_cell = 4;  ///< on a grid twice as fine as the bucketing's
};

template <class V>
void describe(V& v, SimRoadCorridorParams& p) {
  v.field("features", p.features, 0, 100000, "road-corridor tracks a frame, for the road measurement only; 0 = off");
  v.field("min_below_axis_deg", p.min_below_axis_deg, 0.0, 89.0, "corridor: at least this far below the axis, deg");
  v.field("max_lateral_ratio", p.max_lateral_ratio, 0.0, 100.0,
          "corridor: a level road's point within this many camera heights left or right");
  v.field("texture_density_per_m2", p.texture_density_per_m2, 0.0, 100.0,
          "asphalt corners per m^2 of roadway that only the corridor sees (its detector's threshold is the road's "
          "own texture)");
  v.field("max_per_cell", p.max_per_cell, 1, 100000, "most corridor tracks per cell of a grid twice as fine");
}

/// Feature selection over a grid; part of the dataset (the same for every method).
struct SimBucketingParams {
  int max_features = 100;  ///< most features per frame
  int rows = 4;            ///< grid rows
  int cols = 8;            ///< grid columns
  int max_per_cell = 6;    ///< most features per cell
  std::uint64_t seed = 8;  ///< tie-breaking stream
  SimRoadQuotaParams road_quota;
  SimRoadCorridorParams road_corridor;
};

template <class V>
void describe(V& v, SimBucketingParams& p) {
  v.field("max_features", p.max_features, 1, 100000, "most features per frame");
  v.field("rows", p.rows, 1, 100, "bucketing grid rows");
  v.field("cols", p.cols, 1, 100, "bucketing grid columns");
  v.field("max_per_cell", p.max_per_cell, 1, 100000, "most features per grid cell");
  v.field("seed", p.seed, "seed of the bucketing tie-break stream");
  v.section("road_quota", p.road_quota, "extra road-band tracks for the road measurement (frontend.road_quota)");
  v.section("road_corridor", p.road_corridor,
            "road-surface tracks straight ahead for the road measurement (frontend.road_corridor)");
}

// ---- Top level -----------------------------------------------------------------

struct SimParams {
  std::int64_t t0_ns = 0;  ///< time of the first frame and IMU sample, ns
  bool noise_free =
      false;  ///< master switch: no IMU noise, biases or walk, no pixel noise, no outliers, no moving cars
  SimTrajectoryParams trajectory;
  SimImuParams imu;
  SimSceneParams scene;
  SimTrafficParams traffic;
  SimCameraParams camera;
  SimOutlierParams outliers;
  SimBucketingParams bucketing;
};

template <class V>
void describe(V& v, SimParams& p) {
  v.field("t0_ns", p.t0_ns, std::int64_t{0}, std::int64_t{4000000000000000000}, "time of the first frame, ns");
  v.field("noise_free", p.noise_free, "disable every noise source, outliers and moving cars");
  v.section("trajectory", p.trajectory, "ground-truth drive");
  v.section("imu", p.imu, "IMU synthesis");
  v.section("scene", p.scene, "static street scene");
  v.section("traffic", p.traffic, "moving cars");
  v.section("camera", p.camera, "camera timing, visibility, pixel noise");
  v.section("outliers", p.outliers, "gross mismatches");
  v.section("bucketing", p.bucketing, "feature selection grid");
}

/// The built-in demo drive (equal to SimParams{}).
inline SimParams demoSimParams() { return SimParams{}; }

/// `p` with noise_free applied: IMU noise, biases and bias walk, pixel noise,
/// outliers and moving cars switched off. Other fields unchanged.
inline SimParams effectiveParams(SimParams p) {
  if (p.noise_free) {
    p.imu.noise = false;
    p.imu.bias_walk = false;
    p.imu.accel_bias_mps2.setZero();
    p.imu.gyro_bias_radps.setZero();
    p.camera.pixel_noise = false;
    p.outliers.enabled = false;
    p.traffic.enabled = false;
  }
  return p;
}

}  // namespace fcvio::sim
