#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "fcvio/geometry/so3.hpp"

using namespace fcvio::geometry;

namespace {
Eigen::Vector3d randomAxis(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}
}  // namespace

TEST(So3, ExpLogRoundTripRandom) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi - 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d w = randomAxis(rng) * angle(rng);
    EXPECT_LT((logQuat(expQuat(w)) - w).norm(), 1e-12) << w.transpose();
    EXPECT_LT((logSO3(expSO3(w)) - w).norm(), 1e-9) << w.transpose();
  }
}

TEST(So3, NearZeroRotations) {
  for (double a : {0.0, 1e-15, 1e-10, 1e-8, 1e-7, 1e-5}) {
    const Eigen::Vector3d w = Eigen::Vector3d(1, -2, 0.5).normalized() * a;
    const Eigen::Quaterniond q = expQuat(w);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((logQuat(q) - w).norm(), 1e-15 + 1e-12 * a) << a;
    // Against the matrix series I + [w]x for tiny angles.
    EXPECT_LT((q.toRotationMatrix() - (Eigen::Matrix3d::Identity() + skew(w))).norm(), a * a + 1e-16);
  }
}

TEST(So3, NearPiRotations) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.4, 0.866).normalized();
  for (double eps : {1e-3, 1e-6, 1e-9}) {
    const Eigen::Vector3d w = axis * (std::numbers::pi - eps);
    EXPECT_LT((logQuat(expQuat(w)) - w).norm(), 1e-9) << eps;
    EXPECT_LT((logSO3(expSO3(w)) - w).norm(), 1e-6) << eps;
  }
  // Exactly pi: the axis is recovered up to sign and the angle is pi.
  const Eigen::Vector3d l = logQuat(expQuat(axis * std::numbers::pi));
  EXPECT_NEAR(l.norm(), std::numbers::pi, 1e-12);
  EXPECT_NEAR(std::abs(l.normalized().dot(axis)), 1.0, 1e-12);
  // q and -q give the same rotation vector.
  const Eigen::Quaterniond q = expQuat(axis * 2.0);
  Eigen::Quaterniond qn = q;
  qn.coeffs() = -q.coeffs();
  EXPECT_LT((logQuat(q) - logQuat(qn)).norm(), 1e-12);
}

TEST(So3, HamiltonConventionActiveRotation) {
  // A +90 deg yaw maps the x axis onto y (active rotation, Hamilton).
  const Eigen::Quaterniond q = expQuat(Eigen::Vector3d(0, 0, std::numbers::pi / 2));
  EXPECT_LT((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((fromRollPitchYaw(0, 0, std::numbers::pi / 2).coeffs() - q.coeffs()).norm(), 1e-12);
}

TEST(So3, BoxplusBoxminusInverse) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Quaterniond q = expQuat(randomAxis(rng) * 2.5);
    const Eigen::Vector3d d = randomAxis(rng) * 0.7;
    EXPECT_LT((boxminus(boxplus(q, d), q) - d).norm(), 1e-12);
    const Eigen::Quaterniond r = expQuat(randomAxis(rng) * 1.0);
    EXPECT_LT(boxplus(q, boxminus(r, q)).angularDistance(r), 1e-12);
  }
}

TEST(So3, WeightedMeanOnTheManifold) {
  std::mt19937_64 rng(11);
  const Eigen::Quaterniond center = expQuat(Eigen::Vector3d(0.4, -1.2, 2.0));
  // Symmetric perturbations around `center` average back to it exactly, even
  // for spreads where averaging quaternion components would be biased.
  std::vector<Eigen::Quaterniond> qs;
  std::vector<double> w;
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d d = randomAxis(rng) * 0.8;
    qs.push_back(boxplus(center, d));
    qs.push_back(boxplus(center, -d));
    w.push_back(0.05);
    w.push_back(0.05);
  }
  const Eigen::Quaterniond m = weightedMean(qs, w, qs.front());
  EXPECT_LT(m.angularDistance(center), 1e-10);
  // Two rotations with equal weight: the geodesic midpoint (slerp 0.5).
  const Eigen::Quaterniond a = expQuat(Eigen::Vector3d(0.1, 0.2, 0.3));
  const Eigen::Quaterniond b = expQuat(Eigen::Vector3d(-1.0, 0.5, 1.5));
  const Eigen::Quaterniond mid = weightedMean({a, b}, {0.5, 0.5}, a);
  EXPECT_LT(mid.angularDistance(a.slerp(0.5, b)), 1e-10);
  // Negative (unscented) weights summing to one keep the mean at the centre.
  std::vector<Eigen::Quaterniond> sig{center};
  std::vector<double> ws{-3.0};
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e(j) = 0.3;
    sig.push_back(boxplus(center, e));
    sig.push_back(boxplus(center, -e));
    ws.push_back(4.0 / 6.0);
    ws.push_back(4.0 / 6.0);
  }
  EXPECT_LT(weightedMean(sig, ws, sig.front()).angularDistance(center), 1e-10);
}

// Lie-group properties at the edge cases (as Sophus' LieGroupTests and
// Basalt's so3 tests): near the identity, where the closed forms switch to
// series, and near pi, where Log is least well conditioned.
namespace {
const double kEdgeAngles[] = {
    0.0, 1e-12, 1e-8, 0.99e-4, 1.01e-4, 1e-3, 0.3, 1.5, 2.5, 3.0, std::numbers::pi - 1e-3, std::numbers::pi - 1e-6};
const Eigen::Vector3d kAxes[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d(0.3, -0.4, 0.866).normalized(),
                                 Eigen::Vector3d(-1.0, 2.0, 0.5).normalized()};

/// Central differences of f: R^3 -> R^3 at w, step h.
template <class F>
Eigen::Matrix3d numericJacobian(F&& f, const Eigen::Vector3d& w, double h) {
  Eigen::Matrix3d J;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(j) * h;
    J.col(j) = (f(w + e) - f(w - e)) / (2.0 * h);
  }
  return J;
}
}  // namespace

TEST(So3, ExpLogRoundTripNearIdentityAndPi) {
  for (const Eigen::Vector3d& axis : kAxes) {
    for (const double a : kEdgeAngles) {
      const Eigen::Vector3d w = axis * a;
      EXPECT_LT((logQuat(expQuat(w)) - w).norm(), 1e-9 * (1.0 + a)) << a;
      EXPECT_NEAR(expQuat(w).norm(), 1.0, 1e-15) << a;
      // Exp(Log(q)) is q as a rotation (q and -q are the same rotation).
      const Eigen::Quaterniond q = fromRollPitchYaw(0.1, -0.2, 0.3) * expQuat(w);
      EXPECT_LT(expQuat(logQuat(q)).angularDistance(q), 1e-12) << a;
    }
  }
}

TEST(So3, RightJacobianMatchesFiniteDifferences) {
  // Exp(w + d) = Exp(w) Exp(Jr(w) d + O(d^2)): d/dd Log(Exp(w)^-1 Exp(w + d)) = Jr(w).
  for (const Eigen::Vector3d& axis : kAxes) {
    for (const double a : kEdgeAngles) {
      const Eigen::Vector3d w = axis * a;
      const Eigen::Quaterniond q = expQuat(w);
      const auto local = [&](const Eigen::Vector3d& v) { return boxminus(expQuat(v), q); };
      const Eigen::Matrix3d J_num = numericJacobian(local, w, 1e-6);
      EXPECT_LT((rightJacobianSO3(w) - J_num).norm(), 1e-8) << "angle " << a << "\n" << J_num;
    }
  }
}

TEST(So3, RightJacobianInverseMatchesFiniteDifferencesOfLog) {
  // Log(Exp(w) Exp(d)) = w + Jr^-1(w) d + O(d^2), up to (not across) pi.
  for (const Eigen::Vector3d& axis : kAxes) {
    for (const double a : kEdgeAngles) {
      if (a > std::numbers::pi - 1e-2) continue;  // Log jumps at pi: no derivative across it
      const Eigen::Vector3d w = axis * a;
      const Eigen::Quaterniond q = expQuat(w);
      const auto perturbed = [&](const Eigen::Vector3d& d) { return logQuat(q * expQuat(d)); };
      const Eigen::Matrix3d J_num = numericJacobian(perturbed, Eigen::Vector3d::Zero(), 1e-6);
      EXPECT_LT((rightJacobianInverseSO3(w) - J_num).norm(), 1e-7) << "angle " << a << "\n" << J_num;
    }
  }
  // Just below pi the derivative still exists when the step stays below pi.
  const Eigen::Vector3d w = kAxes[1] * (std::numbers::pi - 1e-2);
  const Eigen::Quaterniond q = expQuat(w);
  const auto perturbed = [&](const Eigen::Vector3d& d) { return logQuat(q * expQuat(d)); };
  EXPECT_LT((rightJacobianInverseSO3(w) - numericJacobian(perturbed, Eigen::Vector3d::Zero(), 1e-7)).norm(), 1e-6);
}

TEST(So3, RightJacobianInverseIsTheInverse) {
  for (const Eigen::Vector3d& axis : kAxes) {
    for (const double a : kEdgeAngles) {
      const Eigen::Vector3d w = axis * a;
      EXPECT_LT((rightJacobianSO3(w) * rightJacobianInverseSO3(w) - Eigen::Matrix3d::Identity()).norm(), 1e-12) << a;
      // Jr(w) w = w: the rotation axis is not changed by the Jacobian.
      EXPECT_LT((rightJacobianSO3(w) * w - w).norm(), 1e-14) << a;
    }
  }
}

TEST(So3, BoxplusBoxminusNearIdentityAndPi) {
  for (const Eigen::Vector3d& axis : kAxes) {
    for (const double a : kEdgeAngles) {
      const Eigen::Quaterniond q = expQuat(axis * a);
      for (const double d_angle : {0.0, 1e-9, 1e-4, 0.5, std::numbers::pi - 1e-3}) {
        const Eigen::Vector3d d = kAxes[2].cross(axis).normalized() * d_angle;
        // (q (+) d) (-) q = d for |d| < pi, and q_ref (+) (q (-) q_ref) = q.
        EXPECT_LT((boxminus(boxplus(q, d), q) - d).norm(), 1e-9 * (1.0 + d_angle)) << a << " " << d_angle;
        const Eigen::Quaterniond r = boxplus(q, d);
        EXPECT_LT(boxplus(q, boxminus(r, q)).angularDistance(r), 1e-12) << a << " " << d_angle;
      }
      EXPECT_EQ(boxminus(q, q), Eigen::Vector3d::Zero()) << a;
    }
  }
}
