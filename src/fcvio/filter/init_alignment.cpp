#include "fcvio/filter/init_alignment.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "fcvio/geometry/so3.hpp"
#include "fcvio/imu/propagation.hpp"

namespace fcvio::filter {

WindowPreintegration preintegrateWindow(std::span<const FrameObservations> frames, const ImuSample& held,
                                        std::span<const ImuSample> imu, bool zero_order_hold) {
  WindowPreintegration out;
  if (frames.empty()) return out;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero(), beta = Eigen::Vector3d::Zero();
  const auto record = [&](TimestampNs t) {
    out.t_s.push_back(nsToSeconds(t - frames.front().t_ns));
    out.R_i0_ik.push_back(q.toRotationMatrix());
    out.alpha_i0.push_back(alpha);
    out.beta_i0.push_back(beta);
  };
  record(frames.front().t_ns);
  ImuSample current = held;
  std::size_t i = 0;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const TimestampNs t_a = frames[k - 1].t_ns, t_b = frames[k].t_ns;
    std::size_t j = i;
    while (j < imu.size() && imu[j].t_ns <= t_b) ++j;
    imu::forEachSegment(current, imu.subspan(i, j - i), t_a, t_b, zero_order_hold, [&](const ImuSample& m, double dt) {
      // Mid-segment attitude, as the filter's propagation (imu/propagation.hpp).
      const Eigen::Vector3d f = (q * geometry::expQuat(0.5 * dt * m.gyro_i)) * m.accel_i;
      alpha += beta * dt + 0.5 * f * dt * dt;
      beta += f * dt;
      q = (q * geometry::expQuat(dt * m.gyro_i)).normalized();
    });
    if (j > i) current = imu[j - 1];
    i = j;
    record(t_b);
  }
  return out;
}

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct Ray {
  std::size_t frame;
  Eigen::Vector3d dir;  ///< unit, camera 0's frame
};

/// Projector onto the plane normal to a unit ray: |P (X - c)| is the distance of X from the ray through c.
Eigen::Matrix3d perp(const Eigen::Vector3d& r) { return Eigen::Matrix3d::Identity() - r * r.transpose(); }

}  // namespace

WindowShape windowShape(std::span<const FrameObservations> frames, const std::vector<Eigen::Matrix3d>& R_c0_ck,
                        const Eigen::Matrix3d& K_inv, const WindowShapeParams& params) {
  WindowShape out;
  const std::size_t n_frames = frames.size();
  if (n_frames < 3 || R_c0_ck.size() != n_frames) {
    out.note = "window shape: needs three frames or more";
    return out;
  }
  // Tracks by id (ordered: the same input gives the same sums), rays rotated into camera 0.
  std::map<std::uint64_t, std::vector<Ray>> by_id;
  for (std::size_t k = 0; k < n_frames; ++k) {
    for (const FeatureObservation& f : frames[k].features) {
      if (!f.pixel.allFinite()) continue;
      by_id[f.track_id].push_back({k, (R_c0_ck[k] * (K_inv * f.pixel.homogeneous())).normalized()});
    }
  }
  const double cos_parallax = std::cos(params.min_parallax_deg * kDegToRad);
  std::vector<std::vector<Ray>> tracks;
  for (auto& [id, rays] : by_id) {
    if (rays.size() >= 2 && rays.front().dir.dot(rays.back().dir) < cos_parallax) tracks.push_back(std::move(rays));
  }
  out.tracks = static_cast<int>(tracks.size());
  if (out.tracks < params.min_tracks) {
    out.note = "window shape: " + std::to_string(out.tracks) + " tracks with parallax";
    return out;
  }
  const Eigen::Index dim = static_cast<Eigen::Index>(3 * (n_frames - 1));  // c_1..c_K; c_0 = 0
  std::vector<bool> active(tracks.size(), true);
  std::vector<Eigen::Vector3d> c(n_frames, Eigen::Vector3d::Zero()), X(tracks.size(), Eigen::Vector3d::Zero());
  std::vector<std::vector<double>> weight(tracks.size());
  for (std::size_t j = 0; j < tracks.size(); ++j) weight[j].assign(tracks[j].size(), 1.0);
  constexpr int kRounds = 4;
  for (int round = 0; round < kRounds; ++round) {
    // Reduced normal matrix: each track's point eliminated (X = M^-1 sum w P c).
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(dim, dim);
    int used = 0;
    for (std::size_t j = 0; j < tracks.size(); ++j) {
      if (!active[j]) continue;
      const std::vector<Ray>& rays = tracks[j];
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
      std::vector<Eigen::Matrix3d> WP(rays.size());
      for (std::size_t a = 0; a < rays.size(); ++a) {
        WP[a] = weight[j][a] * perp(rays[a].dir);
        M += WP[a];
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
      if (!(eig.eigenvalues()(0) > 1e-9 * eig.eigenvalues()(2))) continue;
      const Eigen::Matrix3d M_inv = M.inverse();
      ++used;
      for (std::size_t a = 0; a < rays.size(); ++a) {
        if (rays[a].frame == 0) continue;
        const Eigen::Index ia = static_cast<Eigen::Index>(3 * (rays[a].frame - 1));
        Q.block<3, 3>(ia, ia) += WP[a];
        for (std::size_t b = 0; b < rays.size(); ++b) {
          if (rays[b].frame == 0) continue;
          const Eigen::Index ib = static_cast<Eigen::Index>(3 * (rays[b].frame - 1));
          Q.block<3, 3>(ia, ib) -= WP[a] * M_inv * WP[b];
        }
      }
    }
    if (used < params.min_tracks) {
      out.note = "window shape: " + std::to_string(used) + " well-conditioned tracks";
      return out;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Q);
    const Eigen::VectorXd x = eig.eigenvectors().col(0);
    for (std::size_t k = 1; k < n_frames; ++k) c[k] = x.segment<3>(static_cast<Eigen::Index>(3 * (k - 1)));
    const double length = c.back().norm();
    if (!(length > 1e-9)) {
      out.note = "window shape: no motion from the first to the last frame";
      return out;
    }
    for (Eigen::Vector3d& ck : c) ck /= length;
    // Points, and the sign that puts them in front of the cameras.
    int ahead = 0, behind = 0;
    for (std::size_t j = 0; j < tracks.size(); ++j) {
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      for (std::size_t a = 0; a < tracks[j].size(); ++a) {
        const Eigen::Matrix3d WP = weight[j][a] * perp(tracks[j][a].dir);
        M += WP;
        rhs += WP * c[tracks[j][a].frame];
      }
      X[j] = M.ldlt().solve(rhs);
      if (!active[j]) continue;
      const double depth = (X[j] - c[tracks[j].front().frame]).dot(tracks[j].front().dir);
      (depth > 0 ? ahead : behind) += 1;
    }
    if (behind > ahead) {
      for (Eigen::Vector3d& ck : c) ck = -ck;
      for (Eigen::Vector3d& Xj : X) Xj = -Xj;
    }
    // Ray errors as angles; weights 1 / range^2 turn the distances into angles next round.
    const double threshold = params.inlier_rad * (round == 0 ? 4.0 : 1.0);
    double ss = 0.0;
    int n_obs = 0, inliers = 0;
    for (std::size_t j = 0; j < tracks.size(); ++j) {
      double worst = 0.0;
      bool in_front = true;
      std::vector<double> err(tracks[j].size());
      for (std::size_t a = 0; a < tracks[j].size(); ++a) {
        const Eigen::Vector3d d = X[j] - c[tracks[j][a].frame];
        const double range = std::max(d.norm(), 1e-9);
        if (d.dot(tracks[j][a].dir) <= 0.0) in_front = false;
        err[a] = (perp(tracks[j][a].dir) * d).norm() / range;
        worst = std::max(worst, err[a]);
        weight[j][a] = 1.0 / (range * range);
      }
      if (!active[j]) continue;
      if (!in_front || worst > threshold) {
        active[j] = false;
        continue;
      }
      ++inliers;
      for (const double e : err) {
        ss += e * e;
        ++n_obs;
      }
    }
    out.inliers = inliers;
    out.rms_rad = n_obs > 0 ? std::sqrt(ss / n_obs) : 0.0;
    if (inliers < params.min_tracks) {
      out.note = "window shape: " + std::to_string(inliers) + " inlier tracks of " + std::to_string(out.tracks);
      return out;
    }
  }
  out.found = true;
  out.centres_c0 = c;
  return out;
}

GravityAlignment alignGravity(const WindowPreintegration& imu, const WindowShape& shape, const Pose& T_i_c,
                              double scale, double gravity_mps2, const AlignmentNoise& noise) {
  GravityAlignment out;
  const std::size_t n = imu.t_s.size();
  if (!shape.found || shape.centres_c0.size() != n || n < 4 || !(gravity_mps2 > 0.0)) {
    out.note = "alignment: no shape or gravity";
    return out;
  }
  const bool solve_scale = !(scale > 0.0);
  const Eigen::Matrix3d R_i_c = T_i_c.q.toRotationMatrix();
  // The IMU's position is s q_k + lever_k: the shape (in body 0) and the lever arm's turn.
  std::vector<Eigen::Vector3d> q(n), rhs(n);
  for (std::size_t k = 1; k < n; ++k) {
    q[k] = R_i_c * shape.centres_c0[k];
    rhs[k] = T_i_c.p - imu.R_i0_ik[k] * T_i_c.p - imu.alpha_i0[k];
    if (!solve_scale) rhs[k] += scale * q[k];
  }
  // Each frame's rows weighted by their std: the shape's, and the accelerometer's double integral.
  std::vector<double> w(n, 1.0);
  for (std::size_t k = 1; k < n; ++k) {
    const double t = imu.t_s[k];
    w[k] = 1.0 / std::hypot(noise.shape_sigma_m, noise.accel_density * t * std::sqrt(t / 3.0));
  }
  const bool prior = noise.mean_accel_sigma_mps2 > 0.0 && imu.t_s.back() > 0.0;
  const Eigen::Vector3d mean_f = imu.beta_i0.back() / std::max(imu.t_s.back(), 1e-12);  // mean R f, body 0
  const double w_prior = prior ? 1.0 / noise.mean_accel_sigma_mps2 : 0.0;
  const Eigen::Index pos_rows = static_cast<Eigen::Index>(3 * (n - 1));
  const Eigen::Index rows = pos_rows + (prior ? 3 : 0);
  const Eigen::Index s_col = solve_scale ? 1 : 0;
  // 1. Free gravity: [v0, g0, (s)]: v0 t + g0 t^2 / 2 (- s q) = rhs.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, 6 + s_col);
  Eigen::VectorXd y(rows);
  for (std::size_t k = 1; k < n; ++k) {
    const Eigen::Index r = static_cast<Eigen::Index>(3 * (k - 1));
    const double t = imu.t_s[k];
    A.block<3, 3>(r, 0) = w[k] * t * Eigen::Matrix3d::Identity();
    A.block<3, 3>(r, 3) = w[k] * 0.5 * t * t * Eigen::Matrix3d::Identity();
    if (solve_scale) A.block<3, 1>(r, 6) = -w[k] * q[k];
    y.segment<3>(r) = w[k] * rhs[k];
  }
  if (prior) {  // mean acceleration mean_f + g0 = 0
    A.block<3, 3>(pos_rows, 3) = w_prior * Eigen::Matrix3d::Identity();
    y.segment<3>(pos_rows) = -w_prior * mean_f;
  }
  const Eigen::VectorXd free = A.colPivHouseholderQr().solve(y);
  out.free_gravity_mps2 = free.segment<3>(3).norm();
  if (!free.allFinite() || !(out.free_gravity_mps2 > 0.0)) {
    out.note = "alignment: degenerate (the frames' times)";
    return out;
  }
  // 2. |g0| fixed: g0 = G (n + B d), refined twice in the tangent plane: [v0, d, (s)].
  Eigen::Vector3d dir = free.segment<3>(3).normalized();
  out.scale = solve_scale ? free(6) : scale;
  Eigen::MatrixXd A2 = Eigen::MatrixXd::Zero(rows, 5 + s_col);
  Eigen::VectorXd y2(rows), x;
  for (int round = 0; round < 2; ++round) {
    const Eigen::Vector3d helper = std::abs(dir.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    Eigen::Matrix<double, 3, 2> B;
    B.col(0) = dir.cross(helper).normalized();
    B.col(1) = dir.cross(B.col(0));
    for (std::size_t k = 1; k < n; ++k) {
      const Eigen::Index r = static_cast<Eigen::Index>(3 * (k - 1));
      const double t = imu.t_s[k];
      A2.block<3, 3>(r, 0) = w[k] * t * Eigen::Matrix3d::Identity();
      A2.block<3, 2>(r, 3) = w[k] * 0.5 * t * t * gravity_mps2 * B;
      if (solve_scale) A2.block<3, 1>(r, 5) = -w[k] * q[k];
      y2.segment<3>(r) = w[k] * (rhs[k] - 0.5 * t * t * gravity_mps2 * dir);
    }
    if (prior) {
      A2.block<3, 2>(pos_rows, 3) = w_prior * gravity_mps2 * B;
      y2.segment<3>(pos_rows) = -w_prior * (mean_f + gravity_mps2 * dir);
    }
    x = A2.colPivHouseholderQr().solve(y2);
    if (!x.allFinite()) {
      out.note = "alignment: degenerate gravity refinement";
      return out;
    }
    dir = (dir + B * x.segment<2>(3)).normalized();
    out.v_i0 = x.head<3>();
    if (solve_scale) out.scale = x(5);
  }
  out.g_i0 = gravity_mps2 * dir;
  // Residuals at the final gravity; the covariance from the rows' stds,
  // scaled up when the residuals are larger than they say (never down:
  // noise-free input must not claim an exact scale where the geometry does
  // not fix it, as at a constant acceleration, which trades the scale
  // against gravity along it).
  double ss = 0.0, chi2 = 0.0;
  for (std::size_t k = 1; k < n; ++k) {
    const double t = imu.t_s[k];
    const Eigen::Vector3d shape_term = solve_scale ? Eigen::Vector3d(-out.scale * q[k]) : Eigen::Vector3d::Zero();
    const double e2 = (out.v_i0 * t + 0.5 * t * t * out.g_i0 + shape_term - rhs[k]).squaredNorm();
    ss += e2;
    chi2 += e2 * w[k] * w[k];
  }
  if (prior) chi2 += (mean_f + out.g_i0).squaredNorm() * w_prior * w_prior;
  const double dof = std::max(1.0, static_cast<double>(rows - A2.cols()));
  out.rms_m = std::sqrt(ss / std::max(1.0, static_cast<double>(pos_rows - A2.cols())));
  out.chi2_per_dof = chi2 / dof;
  const Eigen::MatrixXd cov = std::max(1.0, out.chi2_per_dof) * (A2.transpose() * A2).inverse();
  out.sigma_velocity_mps = std::sqrt(cov.block<3, 3>(0, 0).diagonal().maxCoeff());
  out.sigma_tilt_rad = std::sqrt(cov.block<2, 2>(3, 3).diagonal().maxCoeff());
  if (solve_scale) out.scale_relative_sigma = std::sqrt(cov(5, 5)) / std::max(std::abs(out.scale), 1e-12);
  out.found = out.v_i0.allFinite() && out.g_i0.allFinite() && std::isfinite(out.sigma_tilt_rad) && out.scale > 0.0;
  if (!out.found) out.note = out.scale > 0.0 ? "alignment: not finite" : "alignment: the solved scale is not positive";
  return out;
}

}  // namespace fcvio::filter
