#include "fcvio/filter/feature_measurement.hpp"

#include <cmath>

#include "fcvio/core/error.hpp"

namespace fcvio::filter {

using geometry::GeometryStatus;

namespace {

Eigen::Matrix3d fundamental(const Eigen::Matrix3d& K_inv, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return K_inv.transpose() * tx * R * K_inv;
}

EpipolarPair epipolarPair(const Eigen::Matrix3d& K_inv, const WindowCameras& c) {
  const Eigen::Matrix3d R_c1_c2 = c.cam1.R_ck_c3 * c.cam2.R_ck_c3.transpose();
  const Eigen::Vector3d t_c1_c2 = c.cam1.t_ck_c3 - R_c1_c2 * c.cam2.t_ck_c3;
  return {fundamental(K_inv, c.cam2.R_ck_c3, c.cam2.t_ck_c3), fundamental(K_inv, R_c1_c2, t_c1_c2)};
}

/// Signed Sampson distance (px) of the pixel pair (xa, xb) to x_b^T F x_a = 0.
/// Invariant to the scale of F, so a small baseline does not shrink it.
bool sampsonDistance(const Eigen::Matrix3d& F, const Eigen::Vector2d& xa, const Eigen::Vector2d& xb, double* r) {
  const Eigen::Vector3d ha = xa.homogeneous(), hb = xb.homogeneous();
  const Eigen::Vector3d Fa = F * ha, Fb = F.transpose() * hb;
  const double den = std::sqrt(Fa.head<2>().squaredNorm() + Fb.head<2>().squaredNorm());
  if (!(den > 0.0)) return false;
  *r = hb.dot(Fa) / den;
  return std::isfinite(*r);
}

/// The observed x1 and its noise: var I, and for transfer_eiv plus
/// var (J3 J3^T + J2 J2^T), J = d x1_hat / d x_obs by central differences of
/// half a pixel (l2 rebuilt, as it depends on both x3 and x2).
bool measureTransfer(const MeasurementSetup& s, const WindowCameras& prior, const ThreeViewFeature& f, double var,
                     FeatureMeasurement* fm) {
  if (prepareFeature(s.camera, prior, f, &fm->transfer) != GeometryStatus::kOk) return false;
  fm->z.head<2>() = f.x1_px;
  fm->R.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() * var;
  if (s.model != MeasurementModel::kTransferEiv) return true;
  Eigen::Matrix2d R = fm->R.topLeftCorner<2, 2>();
  for (int which = 0; which < 2; ++which) {
    Eigen::Matrix2d J;
    for (int a = 0; a < 2; ++a) {
      Eigen::Vector2d pm[2];
      for (int sgn = 0; sgn < 2; ++sgn) {
        ThreeViewFeature g = f;
        Eigen::Vector2d& x = which == 0 ? g.x3_px : g.x2_px;
        x(a) += sgn == 0 ? 0.5 : -0.5;
        PreparedFeature pg;
        if (prepareFeature(s.camera, prior, g, &pg) != GeometryStatus::kOk ||
            predictPixel(s.camera, prior, pg, &pm[sgn]) != GeometryStatus::kOk) {
          return false;
        }
      }
      J.col(a) = pm[0] - pm[1];
    }
    R += var * J * J.transpose();
  }
  fm->R.topLeftCorner<2, 2>() = R;
  return true;
}

/// The point triangulated at the prior, its null space A, z = A^T x_obs, R = var I.
bool measureNullspace(const MeasurementSetup& s, const WindowCameras& prior, double var, FeatureMeasurement* fm) {
  PointJacobian H_f;
  if (!triangulateThreeViews(s.camera, prior, fm->observed, &fm->X_c3, &H_f)) return false;
  fm->A = leftNullSpace(H_f);
  fm->z.head<3>() = fm->A.transpose() * fm->observed;
  fm->R.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * var;
  return true;
}

}  // namespace

MeasurementModel parseMeasurementModel(const std::string& name) {
  if (name == "transfer") return MeasurementModel::kTransfer;
  if (name == "transfer_eiv") return MeasurementModel::kTransferEiv;
  if (name == "nullspace") return MeasurementModel::kNullspace;
  throw Error("filter.measurement.model: unknown value '" + name + "' (transfer | transfer_eiv | nullspace)");
}

const char* toString(MeasurementModel model) {
  switch (model) {
    case MeasurementModel::kTransfer: return "transfer";
    case MeasurementModel::kTransferEiv: return "transfer_eiv";
    case MeasurementModel::kNullspace: return "nullspace";
  }
  return "unknown";
}

bool isDiagonal(const FeatureNoise& R) { return (R - FeatureNoise(R.diagonal().asDiagonal())).isZero(0.0); }

bool kalmanStepOnFeatures(const Eigen::MatrixXd& deltas, const Eigen::MatrixXd& Z, const Eigen::VectorXd& z,
                          std::span<const FeatureNoise> noise, int rows, std::span<const int> subset,
                          const SigmaWeights& weights, const Eigen::MatrixXd& P, KalmanStep* step,
                          Eigen::MatrixXd* P_post) {
  const int D = rows;
  const int n = static_cast<int>(subset.size());
  Eigen::MatrixXd Zs(D * n, Z.cols());
  Eigen::VectorXd zs(D * n), rs(D * n);
  bool diagonal = true;
  for (int s = 0; s < n; ++s) {
    const int m = subset[static_cast<std::size_t>(s)];
    Zs.middleRows(D * s, D) = Z.middleRows(D * m, D);
    zs.segment(D * s, D) = z.segment(D * m, D);
    const FeatureNoise& B = noise[static_cast<std::size_t>(m)];
    rs.segment(D * s, D) = B.diagonal();
    diagonal = diagonal && isDiagonal(B);
  }
  if (diagonal) return unscentedKalmanStepDiagonal(deltas, Zs, zs, rs, weights, P, step, P_post);
  Eigen::MatrixXd Rs = Eigen::MatrixXd::Zero(D * n, D * n);
  for (int s = 0; s < n; ++s)
    Rs.block(D * s, D * s, D, D) = noise[static_cast<std::size_t>(subset[static_cast<std::size_t>(s)])];
  return unscentedKalmanStep(deltas, Zs, zs, Rs, weights, P, step, P_post);
}

MeasurementSetup measurementSetup(MeasurementModel model, bool epipolar_rows, const geometry::PinholeCamera& camera,
                                  const Pose& T_i_c) {
  MeasurementSetup s;
  s.model = model;
  s.epipolar_rows = epipolar_rows;
  s.main_rows = model == MeasurementModel::kNullspace ? 3 : 2;
  s.rows = s.main_rows + (epipolar_rows ? 2 : 0);
  s.camera = camera;
  s.T_i_c = T_i_c;
  if (epipolar_rows) s.K_inv = camera.K.inverse();
  return s;
}

WindowGeometry windowGeometry(const MeasurementSetup& setup, const WindowState& x) {
  WindowGeometry g;
  g.cams = windowCameras(x, setup.T_i_c);
  if (setup.epipolar_rows) g.epipolar = epipolarPair(setup.K_inv, g.cams);
  return g;
}

bool measureAtPrior(const MeasurementSetup& setup, const WindowGeometry& prior, const ThreeViewFeature& feature,
                    std::size_t index, double var_px2, FeatureMeasurement* fm) {
  if (!feature.x1_px.allFinite() || !feature.x2_px.allFinite() || !feature.x3_px.allFinite()) return false;
  fm->feature_index = index;
  fm->observed << feature.x3_px, feature.x2_px, feature.x1_px;
  // Epipolar rows: observed 0, variance var_px2, uncorrelated with the main rows.
  fm->z.setZero(setup.rows);
  fm->R.setZero(setup.rows, setup.rows);
  for (int j = setup.main_rows; j < setup.rows; ++j) fm->R(j, j) = var_px2;
  return setup.model == MeasurementModel::kNullspace ? measureNullspace(setup, prior.cams, var_px2, fm)
                                                     : measureTransfer(setup, prior.cams, feature, var_px2, fm);
}

bool predictMeasurement(const MeasurementSetup& setup, const WindowGeometry& g, const FeatureMeasurement& fm,
                        FeatureVector* y) {
  y->resize(setup.rows);
  if (setup.model == MeasurementModel::kNullspace) {
    ThreeViewPixels px;
    if (!projectThreeViews(setup.camera, g.cams, fm.X_c3, &px)) return false;
    y->head<3>() = fm.A.transpose() * px;
  } else {
    Eigen::Vector2d px;
    if (predictPixel(setup.camera, g.cams, fm.transfer, &px) != GeometryStatus::kOk) return false;
    y->head<2>() = px;
  }
  if (setup.epipolar_rows) {
    const EpipolarPair& epi = *g.epipolar;
    double r32 = 0.0, r21 = 0.0;
    if (!sampsonDistance(epi.F32, fm.observed.segment<2>(0), fm.observed.segment<2>(2), &r32) ||
        !sampsonDistance(epi.F21, fm.observed.segment<2>(2), fm.observed.segment<2>(4), &r21)) {
      return false;
    }
    (*y)(setup.main_rows) = r32;
    (*y)(setup.main_rows + 1) = r21;
  }
  return true;
}

double mainRowError(const MeasurementSetup& setup, const FeatureVector& y, const FeatureMeasurement& fm) {
  return (y - fm.z).head(setup.main_rows).norm();
}

}  // namespace fcvio::filter
