#pragma once
// The sliding-window state x = [p1, v, q1, ba, bg, p2, q2, p3, q3, h] (31
// numbers, 28 error dimensions). Index 1 is the NEWEST frame, 3 the oldest. Poses are of
// the IMU in the world: T_w_ik = (q_w_ik, p_w_ik) is IMU pose k (ik: the IMU
// frame at window index k); v_w is the newest IMU velocity in the world.
//
// Error-state layout (boxplus/boxminus, right perturbation on rotations):
//   [0,3) dp1  [3,6) dv  [6,9) dth1  [9,12) dba  [12,15) dbg
//   [15,18) dp2  [18,21) dth2  [21,24) dp3  [24,27) dth3  [27] dh
// h is the camera's height above the road (the road-plane measurement,
// road_update.hpp, observes it); with the road measurement off nothing
// observes it and it never correlates with the rest, so the other 27
// dimensions behave exactly as without it (UkfParams: kappa = 3 - L keeps
// the sigma points of the others where they were).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fcvio/core/types.hpp"

namespace fcvio::filter {

constexpr int kErrorDim = 28;
using ErrorVector = Eigen::Matrix<double, kErrorDim, 1>;
using ErrorCovariance = Eigen::Matrix<double, kErrorDim, kErrorDim>;

namespace idx {
constexpr int kP1 = 0, kV = 3, kTh1 = 6, kBa = 9, kBg = 12, kP2 = 15, kTh2 = 18, kP3 = 21, kTh3 = 24, kH = 27;
}

struct WindowState {
  Eigen::Vector3d p_w_i1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_i1 = Eigen::Quaterniond::Identity();
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_w_i2 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_i2 = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_w_i3 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_i3 = Eigen::Quaterniond::Identity();
  double camera_height_m = 0.0;  ///< the camera's height above the road, m (constant, a slow random walk)

  Pose pose1() const { return {q_w_i1, p_w_i1}; }  ///< T_w_i1
  Pose pose2() const { return {q_w_i2, p_w_i2}; }  ///< T_w_i2
  Pose pose3() const { return {q_w_i3, p_w_i3}; }  ///< T_w_i3
  /// The window's three poses (newest first), e.g. the true ones of an evaluation.
  void setPoses(const Pose& T_w_i1, const Pose& T_w_i2, const Pose& T_w_i3) {
    p_w_i1 = T_w_i1.p;
    q_w_i1 = T_w_i1.q;
    p_w_i2 = T_w_i2.p;
    q_w_i2 = T_w_i2.q;
    p_w_i3 = T_w_i3.p;
    q_w_i3 = T_w_i3.q;
  }
  bool allFinite() const;
};

/// x (+) dx.
WindowState boxplus(const WindowState& x, const ErrorVector& dx);
/// x (-) x_ref, so that boxplus(x_ref, boxminus(x, x_ref)) == x.
ErrorVector boxminus(const WindowState& x, const WindowState& x_ref);

/// Anchored update (MeasurementParams::anchor_window): replaces the optimal
/// step dx = K nu of an update from (prior, P_prior) to (*posterior,
/// *P_posterior) by (I - A) dx, where A copies the oldest pose's position
/// correction into all three position blocks, so the oldest position stays.
/// For any gain K' = (I - A) K the exact posterior covariance is
/// P - K' Pxy^T - Pxy K'^T + K' Pyy K'^T = P+ + A (P - P+) A^T with P+ the
/// optimal posterior, so only P+ is needed (test_window_state checks it
/// against the Joseph form).
void anchorOldestPosition(const WindowState& prior, const Eigen::MatrixXd& P_prior, WindowState* posterior,
                          Eigen::MatrixXd* P_posterior);

/// What a consider (Schmidt) update leaves where it was.
struct ConsiderSet {
  bool oldest_position = false;  ///< the anchored window (anchorOldestPosition)
  /// The camera-height state: updates that do not measure the road (features,
  /// zero velocity) must not move it through its correlation with the scale.
  /// The height is tied to the speed by the road rows (distance = h); a
  /// feature update that corrects the speed would otherwise drag the height
  /// with it, and the height (whose prior is the only absolute scale there
  /// is at constant speed) would walk with the speed instead of holding it.
  bool camera_height = false;
};

/// The consider update of ConsiderSet from the optimal posterior: the step
/// becomes (I - A) dx, where A copies the oldest position's correction into
/// every position block (oldest_position) and selects the height
/// (camera_height), and the covariance P+ + A (P - P+) A^T, exact for that
/// gain (the algebra of anchorOldestPosition holds for any A).
void considerPosterior(const WindowState& prior, const Eigen::MatrixXd& P_prior, const ConsiderSet& set,
                       WindowState* posterior, Eigen::MatrixXd* P_posterior);

}  // namespace fcvio::filter
