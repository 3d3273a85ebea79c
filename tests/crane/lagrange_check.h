#pragma once
// The Lagrange checks of the crane tests: the terms of the Lagrange equations of the 2nd kind,
//   d/dt (dT/dq') - dT/dq + dV/dq = Q,
// by central differences of energies written in the tests, and the kinetic energy of a planar
// chain of rigid elements written independently of rfe/.

#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "rfe/rfe_model.h"

namespace rfekit::crane::testing {

// theta, omega: the angle and rate of element 0; phi[k], phi_dot[k] (k = 0..n-1): the relative
// rotation and rate of sde k + 1 (between elements k and k + 1).
inline double ChainKinetic(const std::vector<rfe::RigidElement>& rfes, double theta, double omega,
                           const double* phi, const double* phi_dot) {
  double T = 0.0;
  Eigen::Vector2d v_joint(0.0, 0.0);
  for (std::size_t i = 0; i < rfes.size(); ++i) {
    if (i > 0) {
      theta += phi[i - 1];
      omega += phi_dot[i - 1];
    }
    const Eigen::Vector2d e_perp(-std::sin(theta), std::cos(theta));
    const Eigen::Vector2d v_centroid = v_joint + rfes[i].centroid * omega * e_perp;
    T += 0.5 * rfes[i].mass * v_centroid.squaredNorm() + 0.5 * rfes[i].inertia * omega * omega;
    v_joint += rfes[i].length * omega * e_perp;
  }
  return T;
}

// The terms at (q, q' = v, q'' = a) for T(q, v) = 1/2 v^T A(q) v: A a, (dA/dt) v, dT/dq and
// dV/dq (A by polarisation, exact for a quadratic form; the derivatives by central differences
// of step h), and the round-off floor of the differences, 10 eps (|V| + T) / h.
struct LagrangeTerms {
  Eigen::VectorXd A_a, A_dot_v, dT_dq, dV_dq;
  double floor = 0.0;
};
inline LagrangeTerms LagrangeTermsAt(
    const std::function<double(const Eigen::VectorXd&, const Eigen::VectorXd&)>& T,
    const std::function<double(const Eigen::VectorXd&)>& V, const Eigen::VectorXd& q,
    const Eigen::VectorXd& v, const Eigen::VectorXd& a, double h) {
  const auto n = q.size();
  const auto mass = [&](const Eigen::VectorXd& qq) {
    Eigen::MatrixXd A(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        const Eigen::VectorXd ei = Eigen::VectorXd::Unit(n, i), ej = Eigen::VectorXd::Unit(n, j);
        A(i, j) = T(qq, ei + ej) - T(qq, ei) - T(qq, ej);  // polarisation
      }
    }
    return A;
  };
  LagrangeTerms r;
  r.A_a = mass(q) * a;
  r.A_dot_v = (mass(q + h * v) - mass(q - h * v)) * v / (2.0 * h);
  r.dT_dq.resize(n);
  r.dV_dq.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::VectorXd dq = h * Eigen::VectorXd::Unit(n, k);
    r.dT_dq[k] = (T(q + dq, v) - T(q - dq, v)) / (2.0 * h);
    r.dV_dq[k] = (V(q + dq) - V(q - dq)) / (2.0 * h);
  }
  r.floor = 10.0 * 2.2e-16 * (std::abs(V(q)) + T(q, v)) / h;
  return r;
}

}  // namespace rfekit::crane::testing
