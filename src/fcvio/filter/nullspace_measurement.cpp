#include "fcvio/filter/nullspace_measurement.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>

namespace fcvio::filter {

namespace {

/// Camera k of the window as X_ck = R_ck_c3[k] X_c3 + t_ck_c3[k], k = 0 (camera 3), 1 (camera 2), 2 (camera 1).
struct ThreeViewRig {
  Eigen::Matrix3d R_ck_c3[3];
  Eigen::Vector3d t_ck_c3[3];
};

ThreeViewRig threeViewRig(const WindowCameras& cams) {
  return {{Eigen::Matrix3d::Identity(), cams.cam2.R_ck_c3, cams.cam1.R_ck_c3},
          {Eigen::Vector3d::Zero(), cams.cam2.t_ck_c3, cams.cam1.t_ck_c3}};
}

/// H_f of the rig at X_c3; false if X_c3 is not in front of every camera.
bool pointJacobianOfRig(const geometry::PinholeCamera& camera, const ThreeViewRig& rig, const Eigen::Vector3d& X_c3,
                        PointJacobian* H_f) {
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d Y = rig.R_ck_c3[k] * X_c3 + rig.t_ck_c3[k];
    if (!(Y.z() > kMinDepth)) return false;
    H_f->middleRows<2>(2 * k) = projectionJacobian(camera, Y) * rig.R_ck_c3[k];
  }
  return true;
}

}  // namespace

Eigen::Matrix<double, 2, 3> projectionJacobian(const geometry::PinholeCamera& camera, const Eigen::Vector3d& Y_c) {
  const auto& K = camera.K;
  const double iz = 1.0 / Y_c.z();
  Eigen::Matrix<double, 2, 3> J;
  J << K(0, 0) * iz, K(0, 1) * iz, -(K(0, 0) * Y_c.x() + K(0, 1) * Y_c.y()) * iz * iz, 0.0, K(1, 1) * iz,
      -K(1, 1) * Y_c.y() * iz * iz;
  return J;
}

bool projectThreeViews(const geometry::PinholeCamera& camera, const WindowCameras& cams, const Eigen::Vector3d& X_c3,
                       ThreeViewPixels* px) {
  const Eigen::Vector3d Y[3] = {X_c3, cams.cam2.R_ck_c3 * X_c3 + cams.cam2.t_ck_c3,
                                cams.cam1.R_ck_c3 * X_c3 + cams.cam1.t_ck_c3};
  for (int k = 0; k < 3; ++k) {
    if (!(Y[k].z() > kMinDepth)) return false;
    const Eigen::Vector3d h = camera.K * (Y[k] / Y[k].z());
    px->segment<2>(2 * k) = h.head<2>();
  }
  return px->allFinite();
}

bool pointJacobian(const geometry::PinholeCamera& camera, const WindowCameras& cams, const Eigen::Vector3d& X_c3,
                   PointJacobian* H_f) {
  return pointJacobianOfRig(camera, threeViewRig(cams), X_c3, H_f);
}

bool triangulateThreeViews(const geometry::PinholeCamera& camera, const WindowCameras& cams,
                           const ThreeViewPixels& observed, Eigen::Vector3d* X_c3, PointJacobian* H_f) {
  const ThreeViewRig rig = threeViewRig(cams);
  // Linear start: sum_k |(I - f_k f_k^T) (R_k X + t_k)|^2 -> min, f_k the unit bearing.
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d f = camera.normalize(observed.segment<2>(2 * k)).normalized();
    const Eigen::Matrix3d Pk = Eigen::Matrix3d::Identity() - f * f.transpose();
    const Eigen::Matrix3d M = Pk * rig.R_ck_c3[k];
    AtA += M.transpose() * M;
    Atb -= M.transpose() * (Pk * rig.t_ck_c3[k]);
  }
  Eigen::Vector3d x = AtA.ldlt().solve(Atb);
  if (!x.allFinite()) return false;
  // Gauss-Newton on the pixel reprojection error.
  for (int it = 0; it < 6; ++it) {
    Eigen::Matrix<double, 6, 3> H;
    Eigen::Matrix<double, 6, 1> r;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d Y = rig.R_ck_c3[k] * x + rig.t_ck_c3[k];
      if (!(Y.z() > kMinDepth)) return false;
      const Eigen::Vector3d h = camera.K * (Y / Y.z());
      r.segment<2>(2 * k) = observed.segment<2>(2 * k) - h.head<2>();
      H.middleRows<2>(2 * k) = projectionJacobian(camera, Y) * rig.R_ck_c3[k];
    }
    const Eigen::Vector3d step = (H.transpose() * H).ldlt().solve(H.transpose() * r);
    if (!step.allFinite()) return false;
    x += step;
    if (step.norm() < 1e-10 * (1.0 + x.norm())) break;
  }
  if (!pointJacobianOfRig(camera, rig, x, H_f)) return false;
  *X_c3 = x;
  return X_c3->allFinite() && H_f->allFinite();
}

NullSpaceBasis leftNullSpace(const PointJacobian& H_f) {
  const Eigen::HouseholderQR<PointJacobian> qr(H_f);
  const Eigen::Matrix<double, 6, 6> Q = qr.householderQ();
  return Q.rightCols<3>();
}

}  // namespace fcvio::filter
