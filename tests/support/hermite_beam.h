#pragma once
// Independent reference for beam tests: an Euler-Bernoulli cantilever (clamped at x = 0, free at
// x = L) discretised by Hermite-cubic finite elements with consistent mass matrices (e.g.
// Przemieniecki, Theory of Matrix Structural Analysis, 1968, ch. 11). Frequencies converge as
// O(h^4), so a few dozen elements per section give ~1e-9 relative accuracy for the lowest modes.
// Point masses (with their rotary inertia) must sit on a node: section ends, or the tip.

#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "rfe/beam.h"

namespace rfekit::test {

// Lowest `modes` natural frequencies (rad/s, ascending) of the clamped-free beam `spec` (EI,
// mass_per_length and point masses; section `elements` and damping ignored) with
// `elements_per_section` Hermite elements in every section.
inline Eigen::VectorXd HermiteCantileverFrequencies(const rfe::BeamSpec& spec,
                                                    int elements_per_section, int modes) {
  const int ne = elements_per_section * static_cast<int>(spec.sections.size());
  const int dofs = 2 * ne;  // (w, w') at nodes 1..ne; node 0 is clamped
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(dofs + 2, dofs + 2);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(dofs + 2, dofs + 2);
  std::vector<double> node_x(ne + 1, 0.0);
  int e = 0;
  double x0 = 0.0;
  for (const rfe::BeamSection& sec : spec.sections) {
    const double l = sec.length / elements_per_section;
    const double ei = sec.EI;
    const double mu = sec.mass_per_length;
    Eigen::Matrix4d ke;
    ke << 12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l, -12, -6 * l, 12, -6 * l,
        6 * l, 2 * l * l, -6 * l, 4 * l * l;
    ke *= ei / (l * l * l);
    Eigen::Matrix4d me;
    me << 156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l, 54, 13 * l, 156,
        -22 * l, -13 * l, -3 * l * l, -22 * l, 4 * l * l;
    me *= mu * l / 420.0;
    for (int q = 0; q < elements_per_section; ++q, ++e) {
      k.block<4, 4>(2 * e, 2 * e) += ke;
      m.block<4, 4>(2 * e, 2 * e) += me;
      node_x[e + 1] = x0 + (q + 1) * l;
    }
    x0 += sec.length;
  }
  for (const rfe::PointMass& pm : spec.point_masses) {
    int node = -1;
    for (int i = 0; i <= ne; ++i) {
      if (std::abs(node_x[i] - pm.position) <= 1e-12 * x0) node = i;
    }
    if (node < 0) throw std::invalid_argument("HermiteCantileverFrequencies: mass off a node");
    m(2 * node, 2 * node) += pm.mass;
    m(2 * node + 1, 2 * node + 1) += pm.inertia;
  }
  const Eigen::MatrixXd kf = k.bottomRightCorner(dofs, dofs);
  const Eigen::MatrixXd mf = m.bottomRightCorner(dofs, dofs);
  // Inverse form L^-1 M L^-T u = (1/omega^2) u with K = L L^T: the low modes are the largest
  // eigenvalues, so they keep full relative accuracy however large omega_max / omega_1 is.
  const Eigen::LLT<Eigen::MatrixXd> llt(kf);
  const Eigen::MatrixXd li = llt.matrixL().solve(Eigen::MatrixXd::Identity(dofs, dofs));
  const Eigen::MatrixXd a = li * mf * li.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (a + a.transpose()),
                                                          Eigen::EigenvaluesOnly);
  Eigen::VectorXd omega(modes);
  for (int j = 0; j < modes; ++j) omega[j] = 1.0 / std::sqrt(es.eigenvalues()[dofs - 1 - j]);
  return omega;
}

}  // namespace rfekit::test
