#pragma once
// The null-space measurement of one three-view feature (MeasurementModel::
// kNullspace, MSCKF-style): the point X is triangulated in camera 3 from its
// three pixels at the prior mean, and the six reprojection residuals are
// projected onto the left null space A of the point Jacobian H_f = d px / d X,
// so that the residual A^T (px_obs - px(X)) does not depend on X to first order.
// The Jacobians are here (not hidden in the update) so that the tests can
// check them against finite differences.

#include <Eigen/Core>

#include "fcvio/filter/trifocal_measurement.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::filter {

/// Smallest depth (m) a point may have in any camera of the window.
constexpr double kMinDepth = 0.1;

/// Pixels of one feature in the three images, stacked [x3; x2; x1] (px).
using ThreeViewPixels = Eigen::Matrix<double, 6, 1>;
/// d ThreeViewPixels / d X_c3, the point Jacobian H_f.
using PointJacobian = Eigen::Matrix<double, 6, 3>;
/// Orthonormal basis of the left null space of H_f: A^T H_f = 0, A^T A = I.
using NullSpaceBasis = Eigen::Matrix<double, 6, 3>;

/// d pixel / d Y of the pinhole projection pixel = K (Y / Y_z) of a point Y in
/// the camera (2x3): [fx/z, s/z, -(fx x + s y)/z^2; 0, fy/z, -fy y/z^2].
Eigen::Matrix<double, 2, 3> projectionJacobian(const geometry::PinholeCamera& camera, const Eigen::Vector3d& Y_c);

/// Pixels of X_c3 (a point in camera 3) in the three images; false if it is
/// not in front of every camera (depth <= kMinDepth) or not finite.
bool projectThreeViews(const geometry::PinholeCamera& camera, const WindowCameras& cams, const Eigen::Vector3d& X_c3,
                       ThreeViewPixels* px);

/// H_f = d projectThreeViews / d X_c3 at X_c3 (rows [x3; x2; x1]); false if X_c3
/// is not in front of every camera.
bool pointJacobian(const geometry::PinholeCamera& camera, const WindowCameras& cams, const Eigen::Vector3d& X_c3,
                   PointJacobian* H_f);

/// Triangulates X_c3 from the three observed pixels: linear (the bearings'
/// normal equations), then Gauss-Newton on the pixel reprojection error.
/// Returns the point and its Jacobian H_f at the solution; false when the
/// geometry is degenerate (point behind a camera, not finite).
bool triangulateThreeViews(const geometry::PinholeCamera& camera, const WindowCameras& cams,
                           const ThreeViewPixels& observed, Eigen::Vector3d* X_c3, PointJacobian* H_f);

/// A: the last three columns of the Householder Q of H_f = Q R.
NullSpaceBasis leftNullSpace(const PointJacobian& H_f);

}  // namespace fcvio::filter
