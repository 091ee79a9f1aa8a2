// Visual-inertial alignment of a moving start (filter/init_alignment.hpp)
// against analytic motion: a car speeding up at 0.8 m/s^2 on a tilted body,
// its IMU exact, its camera seeing random points. Noise-free and without
// rotation the shape and gravity are exact; with a turn, pixel noise and
// outliers, gravity still comes out well below the 4.7 deg that the mean
// accelerometer reads into the same acceleration.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fcvio/filter/init_alignment.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Scene {
  std::vector<FrameObservations> frames;
  ImuSample held;
  std::vector<ImuSample> imu;
  std::vector<Eigen::Vector3d> cam_centres_c0;  ///< truth
  Eigen::Vector3d g_i0, v_i0;                   ///< truth, body 0
  Eigen::Matrix3d K;
  Pose T_i_c;
};

/// Body 0 is the reference frame; gravity in it tilted by roll and pitch; the
/// body moves with v0 + a t and turns at w (body z) constantly.
Scene makeScene(double yaw_rate, double pixel_noise, double outlier_fraction, std::uint64_t seed,
                double brake_after_s = -1.0) {
  Scene s;
  s.K << 718.0, 0.0, 607.0, 0.0, 718.0, 185.0, 0.0, 0.0, 1.0;
  Eigen::Matrix3d R_i_c;
  R_i_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  s.T_i_c = Pose{Eigen::Quaterniond(R_i_c), Eigen::Vector3d(1.1, -0.3, 0.7)};
  const Eigen::Matrix3d R_w_i0 = (Eigen::AngleAxisd(1.0 * kPi / 180, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(-1.5 * kPi / 180, Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
  s.g_i0 = R_w_i0.transpose() * Eigen::Vector3d(0, 0, -9.81);
  s.v_i0 = Eigen::Vector3d(8.0, 0.1, 0.0);
  const Eigen::Vector3d a_i0(0.8, 0.05, -0.02);
  const Eigen::Vector3d w(0, 0, yaw_rate);
  // The body turns while its centre accelerates along a fixed line of body 0:
  // not a car's path, but consistent kinematics, which is all the alignment assumes.
  const auto R_at = [&](double t) { return geometry::expQuat(w * t).toRotationMatrix(); };
  // From brake_after_s on (when >= 0) the acceleration is -a_i0 / 2.
  const Eigen::Vector3d a_brake = -0.5 * a_i0;
  const auto accel_at = [&](double t) { return brake_after_s >= 0 && t > brake_after_s ? a_brake : a_i0; };
  const auto p_at = [&](double t) {
    if (brake_after_s < 0 || t <= brake_after_s) return Eigen::Vector3d(s.v_i0 * t + 0.5 * a_i0 * t * t);
    const double t0 = brake_after_s, u = t - t0;
    return Eigen::Vector3d(s.v_i0 * t0 + 0.5 * a_i0 * t0 * t0 + (s.v_i0 + a_i0 * t0) * u + 0.5 * a_brake * u * u);
  };
  const auto f_at = [&](double t) { return Eigen::Vector3d(R_at(t).transpose() * (accel_at(t) - s.g_i0)); };
  const auto imuAt = [&](TimestampNs t_ns) {
    ImuSample m;
    m.t_ns = t_ns;
    m.accel_i = f_at(nsToSeconds(t_ns));
    m.gyro_i = w;
    return m;
  };
  s.held = imuAt(0);
  // 1 kHz so that the turning body's preintegration error is far below the noise.
  for (TimestampNs t = 1'000'000; t <= 1'000'000'000; t += 1'000'000) s.imu.push_back(imuAt(t));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(6.0, 45.0), uy(-12.0, 12.0), uz(-1.8, 6.0), u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, pixel_noise);
  std::vector<Eigen::Vector3d> points;  // body 0
  for (int i = 0; i < 400; ++i) points.emplace_back(ux(rng), uy(rng), uz(rng));
  std::vector<bool> outlier(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) outlier[i] = u01(rng) < outlier_fraction;
  const Eigen::Vector3d c0_i0 = s.T_i_c.p;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k;
    const Pose T_i0_ik{Eigen::Quaterniond(R_at(t)), p_at(t)};
    const Pose T_i0_ck = T_i0_ik * s.T_i_c;
    s.cam_centres_c0.push_back(R_i_c.transpose() * (T_i0_ck.p - c0_i0));
    FrameObservations f;
    f.t_ns = static_cast<TimestampNs>(k) * 100'000'000;
    for (std::size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector3d x = T_i0_ck.inverse() * points[i];
      if (x.z() < 1.0) continue;
      Eigen::Vector2d px = (s.K * x).hnormalized();
      if (px.x() < 0 || px.x() > 1241 || px.y() < 0 || px.y() > 376) continue;
      px += Eigen::Vector2d(noise(rng), noise(rng));
      if (outlier[i]) px += Eigen::Vector2d(3.0 * k, -2.0 * k);  // a car moving across
      f.features.push_back({static_cast<std::uint64_t>(i), px, false});
    }
    s.frames.push_back(f);
  }
  return s;
}

std::vector<Eigen::Matrix3d> cameraRotations(const Scene& s, const WindowPreintegration& pre) {
  const Eigen::Matrix3d R_i_c = s.T_i_c.q.toRotationMatrix();
  std::vector<Eigen::Matrix3d> R;
  for (const Eigen::Matrix3d& R_i : pre.R_i0_ik) R.push_back(R_i_c.transpose() * R_i * R_i_c);
  return R;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / kPi;
}

TEST(InitAlignment, NoiseFreeStraightIsExact) {
  const Scene s = makeScene(0.0, 0.0, 0.0, 1);
  const WindowPreintegration pre = preintegrateWindow(s.frames, s.held, s.imu, false);
  ASSERT_EQ(pre.t_s.size(), 11u);
  EXPECT_NEAR(pre.t_s.back(), 1.0, 1e-12);
  const WindowShape shape = windowShape(s.frames, cameraRotations(s, pre), s.K.inverse(), WindowShapeParams{});
  ASSERT_TRUE(shape.found) << shape.note;
  EXPECT_GT(shape.inliers, 100);
  EXPECT_LT(shape.rms_rad, 1e-9);
  const double scale = s.cam_centres_c0.back().norm();
  for (std::size_t k = 0; k < shape.centres_c0.size(); ++k) {
    EXPECT_LT((shape.centres_c0[k] * scale - s.cam_centres_c0[k]).norm(), 1e-8) << k;
  }
  const GravityAlignment g = alignGravity(pre, shape, s.T_i_c, scale, 9.81);
  ASSERT_TRUE(g.found) << g.note;
  EXPECT_LT((g.g_i0 - s.g_i0).norm(), 1e-6);
  EXPECT_LT((g.v_i0 - s.v_i0).norm(), 1e-6);
  EXPECT_NEAR(g.free_gravity_mps2, 9.81, 1e-6);
  EXPECT_LT(g.rms_m, 1e-6);
  // The scale solved too: a constant acceleration trades it against gravity
  // along the acceleration (only |g| tells them apart), and the solution
  // says so with a large std instead of a wrong exact scale.
  const GravityAlignment free = alignGravity(pre, shape, s.T_i_c, 0.0, 9.81);
  std::printf("constant acceleration, scale solved: %.3f against %.3f, relative std %.3f\n", free.scale, scale,
              free.scale_relative_sigma);
  if (free.found) { EXPECT_GT(free.scale_relative_sigma, std::abs(free.scale / scale - 1.0)); }
}

// A speed that changes unevenly (0.8 m/s^2 for half the window, then -0.4)
// observes the scale: solved from noise-free input.
TEST(InitAlignment, ScaleFromAChangingAcceleration) {
  const Scene s = makeScene(0.0, 0.0, 0.0, 4, 0.5);
  const WindowPreintegration pre = preintegrateWindow(s.frames, s.held, s.imu, false);
  const WindowShape shape = windowShape(s.frames, cameraRotations(s, pre), s.K.inverse(), WindowShapeParams{});
  ASSERT_TRUE(shape.found) << shape.note;
  const double scale = s.cam_centres_c0.back().norm();
  const GravityAlignment free = alignGravity(pre, shape, s.T_i_c, 0.0, 9.81);
  ASSERT_TRUE(free.found) << free.note;
  // The 1 kHz IMU smooths the step of the acceleration over a millisecond: not exact to 1e-9.
  EXPECT_NEAR(free.scale / scale, 1.0, 1e-3);
  EXPECT_LT(angleDeg(free.g_i0, s.g_i0), 0.01);
  EXPECT_LT((free.v_i0 - s.v_i0).norm(), 5e-3);
  // At the 2 cm floor of the residual the scale's std is 54 % here (3.9 at a
  // constant acceleration): a second of a car's speed changes hardly fixes it,
  // which is why the initializer takes it only below 4 % (times its inflation 5).
  EXPECT_LT(free.scale_relative_sigma, 1.0);
}

// With a 0.2 rad/s turn, 0.5 px noise and 10 % of the tracks on something
// moving across: the outliers leave, gravity within 0.8 deg, velocity within
// 0.2 m/s; the mean accelerometer's gravity is 4.7 deg off.
TEST(InitAlignment, TurnNoiseAndOutliers) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Scene s = makeScene(0.2, 0.5, 0.1, seed);
    const WindowPreintegration pre = preintegrateWindow(s.frames, s.held, s.imu, false);
    const WindowShape shape = windowShape(s.frames, cameraRotations(s, pre), s.K.inverse(), WindowShapeParams{});
    ASSERT_TRUE(shape.found) << shape.note;
    EXPECT_LT(shape.inliers, shape.tracks);  // the outliers left
    const double scale = s.cam_centres_c0.back().norm();
    const GravityAlignment g = alignGravity(pre, shape, s.T_i_c, scale, 9.81);
    ASSERT_TRUE(g.found) << g.note;
    const Eigen::Vector3d mean_f = s.imu[s.imu.size() / 2].accel_i;
    const double tilt = angleDeg(g.g_i0, s.g_i0), accel_tilt = angleDeg(-mean_f, s.g_i0);
    std::printf(
        "seed %llu: %d of %d tracks, rms %.2f px; gravity %.3f deg off (sigma %.3f), accelerometer %.2f deg; "
        "velocity %.3f m/s off\n",
        static_cast<unsigned long long>(seed), shape.inliers, shape.tracks, shape.rms_rad * 718, tilt,
        g.sigma_tilt_rad * 180 / kPi, accel_tilt, (g.v_i0 - s.v_i0).norm());
    EXPECT_LT(tilt, 0.8);  // measured 0.36-0.51 deg (the least squares say 0.05-0.07: its errors are not independent)
    EXPECT_GT(accel_tilt, 4.0);
    EXPECT_LT((g.v_i0 - s.v_i0).norm(), 0.2);
    const GravityAlignment free = alignGravity(pre, shape, s.T_i_c, 0.0, 9.81);
    ASSERT_TRUE(free.found) << free.note;
    std::printf("  scale solved: %.3f against %.3f (relative std %.3f), gravity %.3f deg off\n", free.scale, scale,
                free.scale_relative_sigma, angleDeg(free.g_i0, s.g_i0));
    // Its std, as the initializer inflates it (init.alignment_tilt_sigma_scale), covers the error.
    EXPECT_GT(5.0 * free.scale_relative_sigma, std::abs(free.scale / scale - 1.0));
  }
}

TEST(InitAlignment, TooFewTracksOrFramesSayWhy) {
  Scene s = makeScene(0.0, 0.0, 0.0, 1);
  for (FrameObservations& f : s.frames) f.features.resize(std::min<std::size_t>(f.features.size(), 5));
  const WindowPreintegration pre = preintegrateWindow(s.frames, s.held, s.imu, false);
  const WindowShape shape = windowShape(s.frames, cameraRotations(s, pre), s.K.inverse(), WindowShapeParams{});
  EXPECT_FALSE(shape.found);
  EXPECT_NE(shape.note.find("tracks"), std::string::npos) << shape.note;
  const GravityAlignment g = alignGravity(pre, shape, s.T_i_c, 1.0, 9.81);
  EXPECT_FALSE(g.found);
  const std::vector<FrameObservations> two(s.frames.begin(), s.frames.begin() + 2);
  const WindowShape short_shape =
      windowShape(two, std::vector<Eigen::Matrix3d>(2, Eigen::Matrix3d::Identity()), s.K.inverse(), {});
  EXPECT_FALSE(short_shape.found);
}

}  // namespace
}  // namespace fcvio::filter
