// filter/initializer.hpp on noise-free synthetic data: the gravity direction
// and the gyroscope bias at rest, the epipolar direction of travel, and the
// rest/moving decision.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fcvio/filter/initializer.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {
namespace {

constexpr double kG = 9.81;
constexpr double kPi = 3.14159265358979323846;

/// KITTI-like rig: camera z (optical axis) along the IMU's x (forward), camera
/// x right (IMU -y), camera y down (IMU -z); 1242x375 with f = 720 px.
Rig kittiLikeRig() {
  Rig rig;
  rig.camera.K << 720, 0, 621, 0, 720, 187, 0, 0, 1;
  rig.camera.width = 1242;
  rig.camera.height = 375;
  Eigen::Matrix3d R_i_c;
  R_i_c.col(0) = -Eigen::Vector3d::UnitY();
  R_i_c.col(1) = -Eigen::Vector3d::UnitZ();
  R_i_c.col(2) = Eigen::Vector3d::UnitX();
  rig.T_i_c.q = Eigen::Quaterniond(R_i_c);
  rig.T_i_c.p = Eigen::Vector3d(0.3, 0.0, 0.7);
  return rig;
}

/// Static points ahead of the start, in the world (x forward, z up).
std::vector<Eigen::Vector3d> scenePoints(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(8, 60), y(-15, 15), z(-1.5, 6);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(x(rng), y(rng), z(rng));
  return p;
}

FrameObservations observe(const Rig& rig, const Pose& T_w_i, const std::vector<Eigen::Vector3d>& points,
                          TimestampNs t_ns) {
  FrameObservations f;
  f.t_ns = t_ns;
  const Pose T_c_w = (T_w_i * rig.T_i_c).inverse();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto px = rig.camera.project(T_c_w * points[i], 0.5);
    if (px) f.features.push_back({static_cast<std::uint64_t>(i), *px});
  }
  return f;
}

/// A noise-free IMU over [0, duration] at 100 Hz for a body at attitude R_w_i
/// moving with constant body velocity v_i and rate w_i (a car on a circle),
/// with gyro bias bg and accelerometer bias 0.
struct SyntheticDrive {
  std::vector<ImuSample> imu;
  std::vector<FrameObservations> frames;
  std::vector<Pose> poses;  ///< at the frames
};

SyntheticDrive driveThrough(const Rig& rig, const Eigen::Quaterniond& q0, const Eigen::Vector3d& v_i,
                            const Eigen::Vector3d& w_i, const Eigen::Vector3d& bg, int frames,
                            const std::vector<Eigen::Vector3d>& points) {
  SyntheticDrive d;
  const TimestampNs dt = 10'000'000;  // 100 Hz
  const int per_frame = 10;           // 10 Hz camera
  Eigen::Quaterniond q = q0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const Eigen::Vector3d g_w(0, 0, -kG);
  for (int k = 0; k <= (frames - 1) * per_frame; ++k) {
    const TimestampNs t = k * dt;
    // Specific force of a body whose velocity is constant in its own frame: w x v - R^T g.
    d.imu.push_back({t, w_i.cross(v_i) - q.conjugate() * g_w, w_i + bg});
    if (k % per_frame == 0) {
      d.frames.push_back(observe(rig, Pose{q, p}, points, t));
      d.poses.push_back(Pose{q, p});
    }
    // Exact integration over dt for a constant body rate and body velocity (fine steps).
    for (int s = 0; s < 100; ++s) {
      const double h = 1e-4;
      const Eigen::Quaterniond q_mid = q * geometry::expQuat(0.5 * h * w_i);
      p += q_mid * v_i * h;
      q = (q * geometry::expQuat(h * w_i)).normalized();
    }
  }
  return d;
}

SyntheticDrive drive(const Rig& rig, const Eigen::Quaterniond& q0, const Eigen::Vector3d& v_i,
                     const Eigen::Vector3d& w_i, const Eigen::Vector3d& bg, int frames, std::uint64_t seed) {
  return driveThrough(rig, q0, v_i, w_i, bg, frames, scenePoints(150, seed));
}

InitWindow windowOf(const SyntheticDrive& d, int frames) {
  const TimestampNs t_end = d.frames[static_cast<std::size_t>(frames - 1)].t_ns;
  auto end = d.imu.begin();
  while (end != d.imu.end() && end->t_ns <= t_end) ++end;
  return InitWindow{std::span<const FrameObservations>(d.frames.data(), static_cast<std::size_t>(frames)),
                    d.imu.front(), std::span<const ImuSample>(d.imu.begin() + 1, end)};
}

double tiltErrorRad(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_true) {
  const Eigen::Vector3d up_est = q_est.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = q_true.conjugate() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0));
}

TEST(Initializer, AttitudeFromSpecificForceRecoversRollAndPitch) {
  for (const auto& [roll, pitch] :
       {std::pair{0.0, 0.0}, std::pair{0.1, -0.05}, std::pair{-0.4, 0.3}, std::pair{3.0, 1.2}}) {
    const Eigen::Quaterniond q = geometry::fromRollPitchYaw(roll, pitch, 0.7);
    const Eigen::Vector3d f_i = q.conjugate() * Eigen::Vector3d(0, 0, kG);
    EXPECT_LT(tiltErrorRad(attitudeFromSpecificForce(f_i), q), 1e-12) << roll << " " << pitch;
  }
}

// At rest, noise-free: gravity exactly, the gyro bias exactly, velocity zero.
TEST(Initializer, AtRestTheGravityAndTheGyroBiasAreExact) {
  const Rig rig = kittiLikeRig();
  const Eigen::Quaterniond q0 = geometry::fromRollPitchYaw(0.03, -0.02, 1.0);
  const Eigen::Vector3d bg(0.004, -0.002, 0.08);  // EuRoC-sized z bias
  const SyntheticDrive d = drive(rig, q0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), bg, 4, 1);
  FilterParams params;
  const SelfInitResult r = selfInitialize(params, rig, windowOf(d, 4));
  EXPECT_EQ(r.kind, StartKind::kRest) << r.summary;
  EXPECT_TRUE(r.image_decided);
  EXPECT_LT((r.state.bg - bg).norm(), 1e-12);
  EXPECT_LT(tiltErrorRad(r.state.T_w_i.q, d.poses.back().q), 1e-9);
  EXPECT_EQ(r.state.v_w.norm(), 0.0);
  // The prior is honest about the attitude: accel noise and accel bias over g.
  const double sigma_f = params.imu.accel_noise_density / std::sqrt(0.3);
  EXPECT_NEAR(r.sigma_tilt_rad, std::hypot(sigma_f, params.prior.accel_bias_sigma_mps2) / kG, 1e-12);
  EXPECT_NEAR(r.sigma_gyro_bias_radps, params.imu.gyro_noise_density / std::sqrt(0.3), 1e-12);
  EXPECT_TRUE(r.covariance.allFinite());
  EXPECT_GT(r.covariance.diagonal().minCoeff(), 0.0);
}

// Moving and turning, noise-free: the direction of travel from the epipolar
// geometry and the gravity with the rotation and the centripetal force
// compensated (exact when the guessed speed is the true one).
TEST(Initializer, MovingTheDirectionOfTravelAndTheTiltAreFound) {
  const Rig rig = kittiLikeRig();
  const Eigen::Quaterniond q0 = geometry::fromRollPitchYaw(0.02, 0.04, -0.3);
  const Eigen::Vector3d v_i(8.0, 0.0, 0.0), w_i(0.0, 0.0, 0.2);  // 8 m/s on a 40 m circle
  const SyntheticDrive d = drive(rig, q0, v_i, w_i, Eigen::Vector3d::Zero(), 4, 2);
  FilterParams params;
  params.init.road_speed = false;  // the guess (the road's speed: RoadScaledSpeed* below)
  params.init.moving_speed_guess_mps = 8.0;
  const SelfInitResult r = selfInitialize(params, rig, windowOf(d, 4));
  ASSERT_EQ(r.kind, StartKind::kMoving) << r.summary;
  EXPECT_FALSE(r.speed_from_road);
  EXPECT_GT(r.direction_inliers, 100);
  const Eigen::Vector3d v_true_w = d.poses.back().q * v_i;
  const Eigen::Vector3d v_est_body = r.state.T_w_i.q.conjugate() * r.state.v_w;
  const double direction_err = std::acos(std::clamp(v_est_body.normalized().dot(v_i.normalized()), -1.0, 1.0));
  // The lever arm (camera 0.3 m ahead of, 0.7 m above the IMU) is compensated
  // (uncompensated: 7.5e-3 rad here); what is left is the chord-to-tangent approximation.
  EXPECT_LT(direction_err, 1e-3) << r.summary;
  EXPECT_NEAR(r.state.v_w.norm(), v_true_w.norm(), 1e-9);
  EXPECT_LT(tiltErrorRad(r.state.T_w_i.q, d.poses.back().q), 1e-4) << r.summary;
  // With a wrong speed guess the centripetal force is mis-compensated: the
  // tilt error stays inside the prior's sigma, which covers it.
  params.init.moving_speed_guess_mps = 3.0;
  const SelfInitResult wrong = selfInitialize(params, rig, windowOf(d, 4));
  const double tilt_err = tiltErrorRad(wrong.state.T_w_i.q, d.poses.back().q);
  EXPECT_GT(tilt_err, 0.05);  // (8 - 3) m/s * 0.2 rad/s / g = 0.10 rad
  EXPECT_LT(tilt_err, 2.0 * wrong.sigma_tilt_rad);
}

TEST(Initializer, TranslationDirectionRejectsOutliersAndPicksTheSignInFront) {
  const Rig rig = kittiLikeRig();
  const Eigen::Matrix3d K_inv = rig.camera.K.inverse();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Matrix3d R_a_b = geometry::expSO3(Eigen::Vector3d(0.01, -0.03, 0.02));
  const Eigen::Vector3d c_b = Eigen::Vector3d(0.2, -0.1, 1.0).normalized() * 0.8;  // centre of b in a
  std::vector<Eigen::Vector3d> a, b;
  for (int i = 0; i < 80; ++i) {
    const Eigen::Vector3d X_a(10 * u(rng), 3 * u(rng), 20 + 15 * u(rng));
    const Eigen::Vector3d X_b = R_a_b.transpose() * (X_a - c_b);
    a.push_back(X_a / X_a.z());
    b.push_back(X_b / X_b.z());
  }
  // Noise-free and no outliers: exact.
  const DirectionEstimate clean = translationDirection(a, b, R_a_b, 1.5 / 720, 64, 8, 3);
  ASSERT_TRUE(clean.found);
  EXPECT_EQ(clean.inliers, 80);
  EXPECT_LT((clean.direction_a - c_b.normalized()).norm(), 1e-9);
  // A quarter replaced by random pixels: rejected, but for the one or two that
  // fall on their epipolar line by chance, which pull the least-squares
  // direction by up to about a degree (parallax 0.04 rad at 20 m over 0.8 m).
  for (int i = 0; i < 20; ++i) {
    b[static_cast<std::size_t>(i)] = K_inv * Eigen::Vector3d(1242 * (u(rng) + 1) / 2, 375 * (u(rng) + 1) / 2, 1);
  }
  const DirectionEstimate d = translationDirection(a, b, R_a_b, 1.5 / 720, 64, 8, 3);
  ASSERT_TRUE(d.found);
  EXPECT_GE(d.inliers, 60);
  EXPECT_LE(d.inliers, 63);
  EXPECT_LT((d.direction_a - c_b.normalized()).norm(), 0.02) << d.inliers;
  // The sign: the points in front of both cameras (the same data, the other
  // way round, gives the opposite direction of travel).
  const DirectionEstimate back = translationDirection(b, a, R_a_b.transpose(), 1.5 / 720, 64, 8, 3);
  ASSERT_TRUE(back.found);
  EXPECT_LT((R_a_b * back.direction_a + d.direction_a).norm(), 0.03);
  // Too few tracks: no direction.
  EXPECT_FALSE(translationDirection({a[30], a[31]}, {b[30], b[31]}, R_a_b, 1.5 / 720, 64, 8, 3).found);
}

/// A street for the road-scaled speed: the road 1.65 m below the camera
/// (world z = -0.95 with the camera 0.7 m above the IMU), raised sidewalks
/// (0.13 m) beyond kerbs at +-3.8 m, a parked car, and facades.
std::vector<Eigen::Vector3d> streetPoints(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ahead(5, 30), across(-3.6, 3.6), u(0, 1);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 60; ++i) p.emplace_back(ahead(rng), across(rng), -0.95);          // road
  for (int i = 0; i < 30; ++i) {                                                        // sidewalks
    p.emplace_back(ahead(rng), (i % 2 ? 1 : -1) * (3.9 + 1.5 * u(rng)), -0.95 + 0.13);  // 0.13 m up
  }
  for (int i = 0; i < 25; ++i) p.emplace_back(9 + 4 * u(rng), -2.9 - 1.6 * u(rng), -0.75 + 1.1 * u(rng));  // car
  for (int i = 0; i < 80; ++i) {                                                                           // facades
    p.emplace_back(8 + 50 * u(rng), (i % 2 ? 1 : -1) * 9.0, -0.95 + 7 * u(rng));
  }
  return p;
}

// Moving, noise-free, on a street: the road under the car (not the sidewalk,
// not the parked car) scales the epipolar direction, and the speed is found
// without a guess.
TEST(Initializer, RoadScaledSpeedIsExactWithoutNoise) {
  const Rig rig = kittiLikeRig();
  const Eigen::Quaterniond q0 = geometry::fromRollPitchYaw(0.015, 0.0, 0.4);
  const Eigen::Vector3d v_i(11.0, 0.0, 0.0), w_i(0.0, 0.0, 0.05);
  const SyntheticDrive d = driveThrough(rig, q0, v_i, w_i, Eigen::Vector3d::Zero(), 4, streetPoints(3));
  FilterParams params;  // guess 5 m/s
  const SelfInitResult r = selfInitialize(params, rig, windowOf(d, 4));
  ASSERT_EQ(r.kind, StartKind::kMoving) << r.summary;
  ASSERT_TRUE(r.speed_from_road) << r.summary;
  // Road points, and the feet of facades at road level; a plane tilted
  // through a sidewalk or the car would give a speed off by percents.
  EXPECT_GE(r.road_speed_inliers, 30);
  EXPECT_NEAR(r.state.v_w.norm(), 11.0, 11.0 * 2e-3) << r.summary;
  // Its std: the floor (0.15) and the height prior (0.05 / 1.65) dominate.
  EXPECT_NEAR(r.sigma_speed_mps / r.state.v_w.norm(), std::hypot(0.15, 0.05 / 1.65), 0.01);
  // Without the road measurement the guess stays.
  params.road.enabled = false;
  const SelfInitResult guess = selfInitialize(params, rig, windowOf(d, 4));
  EXPECT_FALSE(guess.speed_from_road);
  EXPECT_NEAR(guess.state.v_w.norm(), 5.0, 0.05);
}

// With 0.7 px of pixel noise and a tenth of the tracks mismatched the road
// speed stays within its std; without any point below the horizon there is no
// road, and the guess is used.
TEST(Initializer, RoadScaledSpeedWithNoiseAndWithoutARoad) {
  const Rig rig = kittiLikeRig();
  const Eigen::Quaterniond q0 = geometry::fromRollPitchYaw(-0.01, 0.0, 0.0);
  const Eigen::Vector3d v_i(7.0, 0.0, 0.0), w_i(0.0, 0.0, -0.1);
  SyntheticDrive d = driveThrough(rig, q0, v_i, w_i, Eigen::Vector3d::Zero(), 4, streetPoints(5));
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 0.7);
  std::uniform_real_distribution<double> u(0, 1);
  for (auto& f : d.frames) {
    for (auto& o : f.features) o.pixel += Eigen::Vector2d(noise(rng), noise(rng));
  }
  for (std::size_t i = 0; i < d.frames.back().features.size(); i += 10) {
    d.frames.back().features[i].pixel = Eigen::Vector2d(1242 * u(rng), 375 * u(rng));
  }
  FilterParams params;
  const SelfInitResult r = selfInitialize(params, rig, windowOf(d, 4));
  ASSERT_TRUE(r.speed_from_road) << r.summary;
  const double err = r.state.v_w.norm() - 7.0;
  EXPECT_LT(std::abs(err), 0.05 * 7.0) << r.summary;
  EXPECT_LT(std::abs(err), 2.0 * r.sigma_speed_mps) << r.summary;

  // Only points above the camera: no road.
  std::vector<Eigen::Vector3d> high;
  for (const Eigen::Vector3d& p : streetPoints(5))
    if (p.z() > 1.2) high.push_back(p);
  const SyntheticDrive sky = driveThrough(rig, q0, v_i, w_i, Eigen::Vector3d::Zero(), 4, high);
  const SelfInitResult none = selfInitialize(params, rig, windowOf(sky, 4));
  ASSERT_EQ(none.kind, StartKind::kMoving);
  EXPECT_FALSE(none.speed_from_road) << none.summary;
  EXPECT_EQ(none.road_speed_inliers, 0);
  EXPECT_NEAR(none.state.v_w.norm(), 5.0, 0.1) << none.summary;
}

// The car speeding up reads as pitch in the mean accelerometer: 0.8 m/s^2 of
// forward specific force tilts its gravity by 4.7 deg. The road plane's normal
// (init.road_tilt_sigma_deg) does not see the acceleration: on a level street
// it pulls gravity back by the weights of the two stds, and says how far.
TEST(Initializer, TheRoadsNormalPullsAnAcceleratingStartsGravityBack) {
  const Rig rig = kittiLikeRig();
  const Eigen::Quaterniond q0 = geometry::fromRollPitchYaw(0.01, 0.0, 0.2);
  const Eigen::Vector3d v_i(9.0, 0.0, 0.0), w_i(0.0, 0.0, 0.0);
  SyntheticDrive d = driveThrough(rig, q0, v_i, w_i, Eigen::Vector3d::Zero(), 4, streetPoints(3));
  for (ImuSample& m : d.imu) m.accel_i.x() += 0.8;  // what speeding up adds to the accelerometer
  FilterParams params;
  const SelfInitResult plain = selfInitialize(params, rig, windowOf(d, 4));
  ASSERT_TRUE(plain.speed_from_road) << plain.summary;
  const double plain_err = tiltErrorRad(plain.state.T_w_i.q, d.poses[3].q) * 180 / kPi;
  params.init.road_tilt_sigma_deg = 2.0;
  const SelfInitResult fused = selfInitialize(params, rig, windowOf(d, 4));
  ASSERT_TRUE(fused.speed_from_road) << fused.summary;
  const double fused_err = tiltErrorRad(fused.state.T_w_i.q, d.poses[3].q) * 180 / kPi;
  // The accelerometer's std here is 0.7 m/s^2 / g (4.1 deg): the road's
  // weight is 4.1^2 / (4.1^2 + 2^2) = 0.81. What is left is mostly the road
  // fit's own tilt on this street (its plane takes in the cambered edge):
  // measured 1.33 deg against 4.66 deg, the pull 3.76 deg.
  EXPECT_NEAR(plain_err, std::atan(0.8 / kG) * 180 / kPi, 0.1);
  EXPECT_LT(fused_err, 0.35 * plain_err) << fused.summary;
  EXPECT_GT(fused.road_tilt_change_deg, 0.6 * plain_err);
  EXPECT_LT(fused.road_tilt_change_deg, plain_err + 0.5);
  EXPECT_LT(fused.sigma_tilt_rad, plain.sigma_tilt_rad);
  EXPECT_LT(fused.sigma_tilt_rad * 180 / kPi, 2.0);
  EXPECT_NE(fused.summary.find("its normal moved gravity"), std::string::npos) << fused.summary;
}

}  // namespace
}  // namespace fcvio::filter
