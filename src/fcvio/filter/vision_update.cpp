#include "fcvio/filter/vision_update.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/QR>

#include "fcvio/filter/window_manifold.hpp"

namespace fcvio::filter {

using geometry::GeometryStatus;

namespace {

enum class Model { kTransfer, kTransferEiv, kNullspace };

Model parseModel(const std::string& name) {
  if (name == "transfer") return Model::kTransfer;
  if (name == "transfer_eiv") return Model::kTransferEiv;
  if (name == "nullspace") return Model::kNullspace;
  throw std::invalid_argument("measurement.model: unknown value '" + name +
                              "' (transfer | transfer_eiv | nullspace)");
}

/// One feature's measurement, whatever the model: D rows, observed z, noise R.
struct FeatureMeas {
  std::size_t feature_index = 0;
  PreparedFeature pf;              ///< transfer models
  Eigen::Vector3d X3;              ///< nullspace: the point in camera 3, from the prior mean
  Eigen::Matrix<double, 6, 3> A;   ///< nullspace: orthonormal left null space of the point Jacobian
  Eigen::Matrix<double, 6, 1> obs; ///< observed x3, x2, x1 (px)
  Eigen::VectorXd z;               ///< observed (D)
  Eigen::MatrixXd R;               ///< noise (D x D)
};

constexpr double kMinDepth = 0.1;

/// Pixel Jacobian of the projection of a point Y in the camera (2x3).
Eigen::Matrix<double, 2, 3> projectionJacobian(const geometry::PinholeCamera& cam, const Eigen::Vector3d& Y) {
  const double iz = 1.0 / Y.z();
  Eigen::Matrix<double, 2, 3> J;
  J << cam.K(0, 0) * iz, cam.K(0, 1) * iz, -(cam.K(0, 0) * Y.x() + cam.K(0, 1) * Y.y()) * iz * iz,
      0.0, cam.K(1, 1) * iz, -cam.K(1, 1) * Y.y() * iz * iz;
  return J;
}

/// Three-view projection of X (camera-3 frame); false if behind any camera.
bool project3(const geometry::PinholeCamera& cam, const WindowCameras& c, const Eigen::Vector3d& X,
              Eigen::Matrix<double, 6, 1>* px) {
  const Eigen::Vector3d Y[3] = {X, c.cam2.R * X + c.cam2.t, c.cam1.R * X + c.cam1.t};
  for (int k = 0; k < 3; ++k) {
    if (!(Y[k].z() > kMinDepth)) return false;
    const Eigen::Vector3d h = cam.K * (Y[k] / Y[k].z());
    px->segment<2>(2 * k) = h.head<2>();
  }
  return px->allFinite();
}

/// Triangulates X (camera-3 frame) from the three pixels: linear (midpoint-like
/// DLT on the bearings), then Gauss-Newton on the pixel reprojection error.
/// Returns the point Jacobian H_f at the solution.
bool triangulate(const geometry::PinholeCamera& cam, const WindowCameras& c,
                 const Eigen::Matrix<double, 6, 1>& obs, Eigen::Vector3d* X,
                 Eigen::Matrix<double, 6, 3>* Hf) {
  const Eigen::Matrix3d Rk[3] = {Eigen::Matrix3d::Identity(), c.cam2.R, c.cam1.R};
  const Eigen::Vector3d tk[3] = {Eigen::Vector3d::Zero(), c.cam2.t, c.cam1.t};
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    // (I - f f^T) (R X + t) = 0 with f the unit bearing.
    const Eigen::Vector3d f = cam.normalize(obs.segment<2>(2 * k)).normalized();
    const Eigen::Matrix3d Pk = Eigen::Matrix3d::Identity() - f * f.transpose();
    const Eigen::Matrix3d M = Pk * Rk[k];
    AtA += M.transpose() * M;
    Atb -= M.transpose() * (Pk * tk[k]);
  }
  Eigen::Vector3d x = AtA.ldlt().solve(Atb);
  if (!x.allFinite()) return false;
  for (int it = 0; it < 6; ++it) {
    Eigen::Matrix<double, 6, 3> H;
    Eigen::Matrix<double, 6, 1> r;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d Y = Rk[k] * x + tk[k];
      if (!(Y.z() > kMinDepth)) return false;
      const Eigen::Vector3d h = cam.K * (Y / Y.z());
      r.segment<2>(2 * k) = obs.segment<2>(2 * k) - h.head<2>();
      H.middleRows<2>(2 * k) = projectionJacobian(cam, Y) * Rk[k];
    }
    const Eigen::Vector3d step = (H.transpose() * H).ldlt().solve(H.transpose() * r);
    if (!step.allFinite()) return false;
    x += step;
    if (step.norm() < 1e-10 * (1.0 + x.norm())) break;
  }
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d Y = Rk[k] * x + tk[k];
    if (!(Y.z() > kMinDepth)) return false;
    Hf->middleRows<2>(2 * k) = projectionJacobian(cam, Y) * Rk[k];
  }
  *X = x;
  return X->allFinite() && Hf->allFinite();
}

/// Signed Sampson distance (px) of the pixel pair (xa in camera a, xb in
/// camera b) to the epipolar geometry X_b = R X_a + t; F = K^-T [t]x R K^-1.
/// Invariant to the scale of t, so a small baseline does not shrink it.
bool sampsonDistance(const Eigen::Matrix3d& K_inv, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                     const Eigen::Vector2d& xa, const Eigen::Vector2d& xb, double* r) {
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d F = K_inv.transpose() * tx * R * K_inv;
  const Eigen::Vector3d ha = xa.homogeneous(), hb = xb.homogeneous();
  const Eigen::Vector3d Fa = F * ha, Fb = F.transpose() * hb;
  const double den = std::sqrt(Fa.head<2>().squaredNorm() + Fb.head<2>().squaredNorm());
  if (!(den > 0.0)) return false;
  *r = hb.dot(Fa) / den;
  return std::isfinite(*r);
}

}  // namespace

const char* toString(FeatureUse use) {
  switch (use) {
    case FeatureUse::kUnused: return "unused";
    case FeatureUse::kRejected: return "rejected";
    case FeatureUse::kInlier: return "inlier";
  }
  return "unknown";
}

VisionUpdateResult visionUpdate(const VisionUpdateInput& in, const FilterParams& params,
                                const SigmaWeights& weights, std::mt19937_64& rng) {
  VisionUpdateResult out;
  const auto& features = *in.features;
  const auto& camera = *in.camera;
  const Model model = parseModel(params.measurement.model);
  // Rows per feature: the model's main rows (whose norm is the RANSAC error),
  // then the optional epipolar rows.
  const int D_main = model == Model::kNullspace ? 3 : 2;
  const bool epipolar = params.measurement.epipolar_rows;
  const int D = D_main + (epipolar ? 2 : 0);
  out.inlier_mask.assign(features.size(), false);
  out.use.assign(features.size(), FeatureUse::kUnused);
  const Eigen::Matrix3d K_inv = camera.K.inverse();

  auto predict = [&](const WindowCameras& cams, const FeatureMeas& fm, Eigen::VectorXd* y) {
    y->resize(D);
    if (model == Model::kNullspace) {
      Eigen::Matrix<double, 6, 1> px;
      if (!project3(camera, cams, fm.X3, &px)) return false;
      y->head<3>() = fm.A.transpose() * px;
    } else {
      Eigen::Vector2d px;
      if (predictPixel(camera, cams, fm.pf, &px) != GeometryStatus::kOk) return false;
      y->head<2>() = px;
    }
    if (epipolar) {
      // 3 -> 2 and 2 -> 1 (X_1 = R12 X_2 + t12).
      const Eigen::Matrix3d R12 = cams.cam1.R * cams.cam2.R.transpose();
      const Eigen::Vector3d t12 = cams.cam1.t - R12 * cams.cam2.t;
      double r32 = 0.0, r21 = 0.0;
      if (!sampsonDistance(K_inv, cams.cam2.R, cams.cam2.t, fm.obs.segment<2>(0), fm.obs.segment<2>(2), &r32) ||
          !sampsonDistance(K_inv, R12, t12, fm.obs.segment<2>(2), fm.obs.segment<2>(4), &r21)) {
        return false;
      }
      (*y)(D_main) = r32;
      (*y)(D_main + 1) = r21;
    }
    return true;
  };
  // Appends the epipolar observations (0) and noise to a prepared feature.
  auto finishMeas = [&](FeatureMeas& fm, double var) {
    if (!epipolar) return;
    Eigen::VectorXd z(D);
    z.head(D_main) = fm.z;
    z.tail<2>().setZero();
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(D, D);
    R.topLeftCorner(D_main, D_main) = fm.R;
    R(D_main, D_main) = R(D_main + 1, D_main + 1) = var;
    fm.z = std::move(z);
    fm.R = std::move(R);
  };

  // 1. Prepare at the prior mean (l2, or the triangulated point and its null
  // space), prior error gate.
  const WindowCameras prior_cams = windowCameras(*in.prior, *in.T_i_c);
  std::vector<FeatureMeas> prepared;
  prepared.reserve(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    FeatureMeas fm;
    fm.feature_index = i;
    const double var = (*in.noise_var_px2)[i];
    const auto& f = features[i];
    if (!f.x1_px.allFinite() || !f.x2_px.allFinite() || !f.x3_px.allFinite()) continue;
    fm.obs << f.x3_px, f.x2_px, f.x1_px;
    if (model == Model::kNullspace) {
      const Eigen::Matrix<double, 6, 1>& obs = fm.obs;
      Eigen::Matrix<double, 6, 3> Hf;
      if (!triangulate(camera, prior_cams, obs, &fm.X3, &Hf)) continue;
      const Eigen::HouseholderQR<Eigen::Matrix<double, 6, 3>> qr(Hf);
      const Eigen::Matrix<double, 6, 6> Q = qr.householderQ();
      fm.A = Q.rightCols<3>();
      fm.z = fm.A.transpose() * obs;
      fm.R = Eigen::Matrix3d::Identity() * var;
    } else {
      if (prepareFeature(camera, prior_cams, f, i, &fm.pf) != GeometryStatus::kOk) continue;
      fm.z = f.x1_px;
      fm.R = Eigen::Matrix2d::Identity() * var;
      if (model == Model::kTransferEiv) {
        // R = var (I + J3 J3^T + J2 J2^T), J = d x1_hat / d x_obs by central differences
        // (l2 rebuilt, as it depends on both x3 and x2).
        bool ok = true;
        for (int which = 0; which < 2 && ok; ++which) {
          Eigen::Matrix2d J;
          for (int a = 0; a < 2 && ok; ++a) {
            Eigen::Vector2d pm[2];
            for (int sgn = 0; sgn < 2 && ok; ++sgn) {
              ThreeViewFeature g = f;
              Eigen::Vector2d& x = which == 0 ? g.x3_px : g.x2_px;
              x(a) += sgn == 0 ? 0.5 : -0.5;
              PreparedFeature pg;
              ok = prepareFeature(camera, prior_cams, g, i, &pg) == GeometryStatus::kOk &&
                   predictPixel(camera, prior_cams, pg, &pm[sgn]) == GeometryStatus::kOk;
            }
            if (ok) J.col(a) = pm[0] - pm[1];
          }
          if (ok) fm.R += var * J * J.transpose();
        }
        if (!ok) continue;
      }
    }
    finishMeas(fm, var);
    Eigen::VectorXd y0;
    if (!predict(prior_cams, fm, &y0)) continue;
    if ((y0 - fm.z).head(D_main).norm() > params.measurement.max_prior_error_px) {
      ++out.gated;
      out.use[i] = FeatureUse::kRejected;
      continue;
    }
    prepared.push_back(std::move(fm));
  }

  // 2. Predict through every sigma point; a feature degenerate at any sigma
  // point is dropped (its Gaussian approximation would be meaningless).
  const Eigen::MatrixXd P = *in.P;
  const SigmaPoints<WindowManifold> sp = drawSigmaPoints<WindowManifold>(*in.prior, P, weights);
  const int n_sigma = static_cast<int>(sp.points.size());
  std::vector<WindowCameras> sigma_cams;
  sigma_cams.reserve(sp.points.size());
  for (const auto& chi : sp.points) sigma_cams.push_back(windowCameras(chi, *in.T_i_c));
  std::vector<FeatureMeas> usable;
  std::vector<Eigen::MatrixXd> rows;
  usable.reserve(prepared.size());
  Eigen::VectorXd y;
  for (auto& fm : prepared) {
    Eigen::MatrixXd zrow(D, n_sigma);
    bool ok = true;
    for (int i = 0; i < n_sigma && ok; ++i) {
      ok = predict(sigma_cams[static_cast<std::size_t>(i)], fm, &y);
      if (ok) zrow.col(i) = y;
    }
    if (!ok) continue;
    usable.push_back(std::move(fm));
    rows.push_back(std::move(zrow));
  }
  const int M = static_cast<int>(usable.size());
  out.usable = M;
  if (M < params.measurement.min_features) {
    out.note = "too few usable features (" + std::to_string(M) + ")";
    return out;
  }
  Eigen::MatrixXd Z(D * M, n_sigma);
  Eigen::VectorXd z(D * M);
  std::vector<double> noise(static_cast<std::size_t>(M));
  std::vector<Eigen::MatrixXd> blocks(static_cast<std::size_t>(M));
  for (int m = 0; m < M; ++m) {
    const auto& fm = usable[static_cast<std::size_t>(m)];
    Z.middleRows(D * m, D) = rows[static_cast<std::size_t>(m)];
    z.segment(D * m, D) = fm.z;
    noise[static_cast<std::size_t>(m)] = (*in.noise_var_px2)[fm.feature_index];
    blocks[static_cast<std::size_t>(m)] = fm.R;
  }

  // 3. RANSAC with the predicted state.
  std::vector<bool> inlier(static_cast<std::size_t>(M), true);
  if (params.ransac.enabled) {
    RansacProblem pb{&sp.deltas, &Z, &z, &noise, &weights, &P, D, &blocks};
    auto errors_at = [&](const Eigen::VectorXd* dx, std::vector<double>& err) {
      const WindowState x = dx ? boxplus(*in.prior, ErrorVector(*dx)) : *in.prior;
      const WindowCameras cams = windowCameras(x, *in.T_i_c);
      Eigen::VectorXd yy;
      for (int m = 0; m < M; ++m) {
        const auto& fm = usable[static_cast<std::size_t>(m)];
        err[static_cast<std::size_t>(m)] = predict(cams, fm, &yy)
                                               ? (yy - fm.z).head(D_main).norm()
                                               : std::numeric_limits<double>::infinity();
      }
    };
    inlier = ransacWithPrediction(pb, params.ransac, rng, errors_at);
  }
  std::vector<int> idx;
  for (int m = 0; m < M; ++m) {
    const bool in_set = inlier[static_cast<std::size_t>(m)];
    if (in_set) idx.push_back(m);
    out.use[usable[static_cast<std::size_t>(m)].feature_index] = in_set ? FeatureUse::kInlier : FeatureUse::kRejected;
  }
  const int n_in = static_cast<int>(idx.size());
  out.inliers = n_in;
  if (n_in < params.measurement.min_features) {
    out.note = "too few RANSAC inliers (" + std::to_string(n_in) + " of " + std::to_string(M) + ")";
    return out;
  }

  // 4. Unscented update with all inliers.
  Eigen::MatrixXd Zi(D * n_in, n_sigma);
  Eigen::VectorXd zi(D * n_in);
  Eigen::MatrixXd Ri;
  Eigen::VectorXd ri(D * n_in);
  // Noise blocks that are diagonal (transfer, nullspace) take the fast
  // information-form update; full blocks (transfer_eiv) the dense one.
  bool diagonal = true;
  double sq = 0.0;
  for (int s = 0; s < n_in; ++s) {
    const int m = idx[static_cast<std::size_t>(s)];
    Zi.middleRows(D * s, D) = Z.middleRows(D * m, D);
    zi.segment(D * s, D) = z.segment(D * m, D);
    const Eigen::MatrixXd& B = blocks[static_cast<std::size_t>(m)];
    ri.segment(D * s, D) = B.diagonal();
    diagonal = diagonal && (B - Eigen::MatrixXd(B.diagonal().asDiagonal())).isZero(0.0);
    sq += (Z.middleRows(D * m, D_main).col(0) - z.segment(D * m, D_main)).squaredNorm();
    out.inlier_mask[usable[static_cast<std::size_t>(m)].feature_index] = true;
  }
  out.rms_innovation_px = std::sqrt(sq / n_in);
  KalmanStep step;
  Eigen::MatrixXd P_post;
  bool stepped = false;
  if (diagonal) {
    stepped = unscentedKalmanStepDiagonal(sp.deltas, Zi, zi, ri, weights, P, &step, &P_post);
  } else {
    Ri = Eigen::MatrixXd::Zero(D * n_in, D * n_in);
    for (int s = 0; s < n_in; ++s) Ri.block(D * s, D * s, D, D) = blocks[static_cast<std::size_t>(idx[static_cast<std::size_t>(s)])];
    stepped = unscentedKalmanStep(sp.deltas, Zi, zi, Ri, weights, P, &step, &P_post);
  }
  if (!stepped) {
    out.note = "innovation covariance not positive definite";
    return out;
  }
  enforceSymmetricPositive(P_post);
  out.posterior = boxplus(*in.prior, ErrorVector(step.dx));
  out.P_post = P_post;
  out.nis = step.nis;
  if (!out.posterior.allFinite() || !out.P_post.allFinite()) {
    out.note = "update not finite";
    return out;
  }
  out.applied = true;
  return out;
}

}  // namespace fcvio::filter
