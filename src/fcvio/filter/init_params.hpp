#pragma once
// Parameters of the filter's start (filter/initializer.hpp): self-initialisation
// from the sensors, or (for comparisons with the paper) the ground truth of the
// first frame. Plain struct; described in config/describe_filter.hpp.

#include <string>

namespace fcvio::filter {

struct InitParams {
  /// "self": the filter starts from its own sensors (IMU and image), never from
  /// ground truth; "groundtruth": from the ground-truth pose, velocity and
  /// biases of the first frame (the paper's protocol).
  std::string mode = "self";
  /// Sensor data the initializer looks at: the filter's first frame is the
  /// first frame at least this long after the recording's first frame.
  double window_s = 0.3;
  /// Rest test of the IMU over the window (the image must agree, with the
  /// filter's own standstill flow threshold).
  double rest_max_accel_std_mps2 = 0.5;   ///< std of |accelerometer| per axis (norm over axes)
  double rest_max_gyro_std_radps = 0.05;  ///< std of the gyroscope per axis (norm over axes)
  /// |mean gyroscope|: a bound above any turn-on bias (EuRoC's MEMS: 0.08
  /// rad/s), since at rest the mean IS the bias.
  double rest_max_gyro_norm_radps = 0.2;
  double rest_velocity_sigma_mps = 0.05;  ///< velocity std after a detected standstill
  /// Moving start: the speed is not observable from one camera and the IMU in
  /// a fraction of a second, so it starts from this guess with a large std.
  double moving_speed_guess_mps = 5.0;
  double moving_speed_sigma_mps = 5.0;
  /// Moving start with the road measurement on (filter.road, vehicle.camera_height_m):
  /// the speed from the road instead of the guess. The window's first and last
  /// frames, triangulated along the epipolar direction, put the road plane at
  /// a distance that the camera height turns into metres (road_baseline.hpp).
  bool road_speed = true;
  int road_speed_min_points = 6;          ///< road-plane inliers needed, else the guess
  double road_speed_inlier_ratio = 0.05;  ///< plane inliers within this fraction of its distance
  /// The road speed's std from each road point's height noise (the pixel
  /// noise, measurement.pixel_sigma, through its own two-view triangulation)
  /// and the plane fit's covariance, the normal's uncertainty extrapolated to
  /// the camera included; the speed itself is the same. Else from the
  /// residuals' mean offset, which claimed a tenth of the scatter
  /// (tests/filter/test_road_baseline.cpp).
  bool road_speed_noise_model = true;
  /// Relative std of the road speed beyond the fit's own and the height
  /// prior's: slope and pitch under the car, points just off the road (one
  /// window's road distance scatters by 10-13 % on real KITTI frames).
  double road_speed_sigma_floor = 0.15;
  /// Moving start with the road's speed: the road plane's normal is a second
  /// gravity estimate, blind to the car's acceleration that tilts the mean
  /// accelerometer's, with this std (the road's grade and camber, the fit),
  /// deg; 0: not used.
  double road_tilt_sigma_deg = 0.0;
  /// A moving start whose window finds no road speed (too few road points, an
  /// implausible plane) waits for one: the window slides on frame by frame
  /// for at most this long past the first try, then the start takes the
  /// guess. A guess that is off by a factor of two puts the road at twice its
  /// height, where the road rows no longer look for it (0052, a car at 2.3
  /// m/s, started at 5 m/s: 300-460 % end-point drift). 0: no wait.
  double road_speed_wait_s = 1.5;
  /// Moving start from a visual-inertial alignment over the whole window
  /// (init_alignment.hpp): the camera centres from the tracks and the gyro,
  /// up to scale, against the IMU's preintegrated specific force, give
  /// gravity apart from the car's own acceleration; the road (over the
  /// window's last road_speed_span_s) or the guess gives the scale. Without
  /// it, or when it fails, gravity is the mean accelerometer (0.8 m/s^2 of
  /// speeding up reads as 4.7 deg of pitch) and the speed the road's over the
  /// whole window.
  /// Off by default: measured (docs/results/self-initialisation.md), its
  /// gravity is only as good as a second's shape, whose smooth errors its
  /// least squares cannot see: on the simulator at a steady 8 m/s it moves a
  /// right accelerometer gravity by 2.6-5.7 deg; over 10 runs Table I
  /// self-initialised goes 5.60 -> 6.00 %, KITTI 0005 KLT 10.8 -> 37 %. It
  /// does fix KITTI 0027's speeding-up start (pitch 3.1 deg off -> 0.1-0.2
  /// deg) once that drive's frames take a regular trigger's times instead of
  /// the OXTS packets' (an experiment; the reader keeps the OXTS times).
  bool alignment = false;
  /// The alignment's window, s: a start that the first window_s finds moving
  /// waits until its window is this long (gravity from a second's shape is
  /// a few tenths of a degree; from 0.3 s, no better than the accelerometer).
  double alignment_window_s = 1.0;
  double road_speed_span_s = 0.3;               ///< alignment: the road's frames span this, s (the window's last)
  int alignment_min_tracks = 15;                ///< tracks seen with parallax, inliers of the shape
  double alignment_inlier_px = 2.0;             ///< a track's ray misses its point by at most this, px
  double alignment_tilt_sigma_floor_deg = 0.5;  ///< gravity's std at least this, deg
  /// The least squares' gravity std (rows weighted by the shape's 2 cm and
  /// the accelerometer's double integral, filter.imu.accel_noise_density,
  /// with the prior moving_accel_sigma_mps2 on the car's mean acceleration)
  /// times this: its rows share errors that it takes as independent.
  double alignment_tilt_sigma_scale = 1.5;
  /// An aligned gravity further than this from the mean accelerometer's is
  /// not believed (a car does not accelerate at g sin of it), deg.
  double alignment_max_tilt_change_deg = 10.0;
  /// The alignment is not used when its rows' chi2 per degree of freedom
  /// exceeds this: the shape and the IMU disagree (KITTI 0005, SIFT: 6.2 with
  /// the road's speed 66 % high and gravity 3.4 deg off; the agreeing starts
  /// of 0005 KLT, 0027 and 0052: 0.05-1.1).
  double alignment_max_chi2_per_dof = 3.0;
  /// Without a road the alignment's own scale is used when its relative std
  /// (times alignment_tilt_sigma_scale) is below this; else the guess.
  double alignment_max_scale_sigma = 0.2;
  /// A moving start is settled by the filter (init_settle.hpp): the filter
  /// runs over this long after the start, its attitude (and with
  /// settle_speed its velocity) is carried back to the start through the
  /// IMU, and the filter restarts from there over the same frames. The
  /// frames of those seconds come out when it is done: that long a latency,
  /// once. 0: off. Measured (docs/results/self-initialisation.md, session
  /// 15): real KITTI self-initialised, mean of 6 drive x front-end cells,
  /// 9.2 -> 7.5 % final drift with the tilt alone (0027 SIFT 9.3 -> 5.9 %),
  /// 6.7 % with settle_speed; Table I unchanged.
  double settle_s = 4.0;
  int settle_passes = 1;  ///< times the settling is repeated (each from the previous start)
  /// Carry the velocity back too, through the accelerometer (else the
  /// start's one-window road speed stays, whose error on real KITTI windows
  /// is 14-38 % RMS, bench/start_road_speed). Real self-initialised, mean of
  /// 6 cells, 7.47 -> 6.73 %; Table I unchanged (4.20 %).
  bool settle_speed = true;
  double settle_min_tilt_sigma_deg = 0.3;  ///< the settled tilt's std at least this, deg
  /// With settle_speed: the settled start's prior is the end's covariance
  /// carried back through the same integration (a numerical Jacobian of the
  /// carry-back), so the speed and the tilt keep their correlation: a tilt
  /// error dth at the end comes back with a speed error of about g dth T.
  /// Else independent stds (for the speed: the end's, g sigma_tilt T and the
  /// accelerometer bias's std times T).
  bool settle_correlated = true;
  /// Unknown vehicle acceleration over the window (braking, speeding up,
  /// bumps): it tilts the gravity estimate by about a / g.
  double moving_accel_sigma_mps2 = 0.7;
  /// Smallest std of the velocity direction from the epipolar estimate, rad.
  double moving_direction_sigma_rad = 0.03;
  /// Epipolar translation direction: tracks needed, inlier threshold and
  /// RANSAC hypotheses (2-point samples, seeded by filter.ransac.seed).
  int direction_min_tracks = 8;
  double direction_inlier_px = 1.5;
  int direction_hypotheses = 64;
};

}  // namespace fcvio::filter
