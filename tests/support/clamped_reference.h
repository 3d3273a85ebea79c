#pragma once
// Independent dense reference for the clamped chain's modes (docs/rfe-model.md sec. 5), for the
// tests of the O(n) paths (rfe/clamped_modes.h, rfe/damping_model.h, crane/boom.h).
//
// Why not the dense eigenvalues themselves: M's entries are sums J_k + (x_k - x_j) S_k of the
// whole boom's inertia, while the highest modes (a zigzag of the sdes) have a kinetic energy that
// is a tiny fraction of ||M|| |v|^2: the rounding of M's entries (1e-16 relative) moves their
// omega by ~1e-10 relative at n = 60 and ~3e-9 at n = 200 (measured, Eigen's SelfAdjoint and
// GeneralizedSelfAdjoint solvers alike, and with long double on the rounded M). The mode
// shapes are still good, and their errors lie mostly along the neighbouring modes, so the
// Rayleigh quotient omega^2 = v^T K v / (2 T(v)), with the kinetic energy T from its definition
// over the rfes in long double, is exact to second order in them: it agrees with the O(n)
// bisection to 4e-13 over every mode at n = 60 and 200 (the stepped boom, and 2e-12 on the
// uniform one, where a few neighbours cluster).

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "rfe/rfe_model.h"

namespace rfekit::test {

// v^T K v / v^T M v (rad^2/s^2) for sde rotations v (rad, n), with v^T M v = sum_i m_i w_Ci^2 +
// I_i theta_i^2 (theta_i = sum_{j<=i} v_j, w_Ci the transverse displacement of rfe i's centroid)
// accumulated from the foot in long double: no use of M, ApplyMass or the chain recursions.
inline double ClampedEnergyQuotient(const rfe::RfeModel& model, const Eigen::VectorXd& v) {
  const int n = model.ElementCount();
  long double theta = 0.0L;  // rad, rotation of rfe i
  long double w = 0.0L;      // m, transverse displacement of rfe i's proximal joint
  long double kinetic = 0.0L;
  long double elastic = 0.0L;
  for (int i = 1; i <= n; ++i) {
    const rfe::RigidElement& r = model.Rfes()[static_cast<size_t>(i)];
    const long double phi = v[i - 1];
    theta += phi;
    const long double w_c = w + theta * r.centroid;
    kinetic += r.mass * w_c * w_c + r.inertia * theta * theta;
    w += theta * r.length;
    elastic += model.Sdes()[static_cast<size_t>(i - 1)].stiffness * phi * phi;
  }
  return static_cast<double>(elastic / kinetic);
}

// Every clamped mode, densely: shapes (rad, n x n, ascending, M-normalised with the dense M) from
// Eigen's solver of the inverse symmetric form A = K^-1/2 M K^-1/2 (accurate shapes for the low
// modes whatever omega_n / omega_1), and omega (rad/s) as their energy quotients (above).
struct DenseClampedModes {
  Eigen::VectorXd omega;
  Eigen::MatrixXd shapes;
};

inline DenseClampedModes SolveDenseClampedModes(const rfe::RfeModel& model) {
  const int n = model.ElementCount();
  const Eigen::MatrixXd m = model.MassMatrix();
  const Eigen::VectorXd ks = model.StiffnessMatrix().diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(ks.asDiagonal() * m * ks.asDiagonal());
  DenseClampedModes d;
  d.omega.resize(n);
  d.shapes.resize(n, n);
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd v = ks.cwiseProduct(es.eigenvectors().col(n - 1 - k));
    d.shapes.col(k) = v / std::sqrt(v.dot(m * v));
    d.omega[k] = std::sqrt(ClampedEnergyQuotient(model, v));
  }
  return d;
}

}  // namespace rfekit::test
