// SpatialRfeModel: the three decoupled planes of the linear clamped spatial RFE beam against
// closed forms (uniform cantilever, lumped torsion chain, midpoint-rule deflections), an
// independent Hermite-cubic beam and linear torsion-rod FE of the telescopic boom written here,
// and the planar model.
#include "rfe/spatial_rfe_model.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rfekit::rfe {
namespace {

// Euler-Bernoulli clamped-free (beta_k L)^2, k = 1..3.
constexpr double kClampedFree[3] = {3.516015, 22.034492, 61.697214};
// Closed forms the RFE chain satisfies exactly: only round-off remains.
constexpr double kExact = 1e-12;

constexpr SpatialAxis kAxes[3] = {SpatialAxis::kTorsion, SpatialAxis::kLateral,
                                  SpatialAxis::kLuffing};

BeamSection Section(double length, double ei, double ei_lateral, double gj, double mu) {
  BeamSection s;
  s.length = length;
  s.EI = ei;
  s.EI_lateral = ei_lateral;
  s.GJ = gj;
  s.mass_per_length = mu;
  return s;
}

// A uniform beam whose lateral stiffness is 0.64 EI (omega scales by 0.8) and whose polar
// inertia per length is given, so that no plane can pass by using another plane's data.
BeamSpec Uniform(int n, double length = 1.0, double ei = 1.0, double mu = 1.0) {
  BeamSpec spec;
  spec.elements = n;
  spec.sections = {Section(length, ei, 0.64 * ei, 0.5 * ei, mu)};
  spec.sections[0].polar_inertia_per_length = 0.02 * mu;
  return spec;
}

// The default telescopic boom of issue 12: 4 sections, 1.5 m overlaps, 30 m extended.
BeamSpec DefaultBoom(int elements) {
  const double length[4] = {10.5, 9.0, 8.0, 7.0};
  const double ei[4] = {2.4e9, 1.5e9, 0.9e9, 0.5e9};
  const double ei_lateral[4] = {1.6e9, 1.0e9, 0.6e9, 0.33e9};
  const double gj[4] = {9e8, 5.5e8, 3.3e8, 1.8e8};
  const double mu[4] = {230.0, 180.0, 140.0, 110.0};
  BeamSpec spec;
  spec.elements = elements;
  for (int s = 0; s < 4; ++s) {
    spec.sections.push_back(Section(length[s], ei[s], ei_lateral[s], gj[s], mu[s]));
    spec.sections.back().overlap = s == 0 ? 0.0 : 1.5;
  }
  spec.point_masses = {PointMass{30.0, 300.0, 0.0}};
  return spec;
}

// The n x n block of a 3n x 3n matrix that belongs to one axis.
Eigen::MatrixXd Block(const Eigen::MatrixXd& m, SpatialAxis axis) {
  const int n = static_cast<int>(m.rows()) / 3;
  Eigen::MatrixXd b(n, n);
  for (int j = 1; j <= n; ++j) {
    for (int k = 1; k <= n; ++k) {
      b(j - 1, k - 1) = m(SpatialRfeModel::Index(j, axis), SpatialRfeModel::Index(k, axis));
    }
  }
  return b;
}

// Lowest `k` omega of K v = omega^2 M v for diagonal K > 0, via K^-1/2 M K^-1/2 (the low modes
// are its largest eigenvalues: accurate whatever omega_max / omega_1).
Eigen::VectorXd Frequencies(const Eigen::MatrixXd& m, const Eigen::VectorXd& c, int k) {
  const Eigen::VectorXd s = c.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd a = s.asDiagonal() * m * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
  const int n = static_cast<int>(c.size());
  Eigen::VectorXd w(k);
  for (int j = 0; j < k; ++j) w[j] = 1.0 / std::sqrt(es.eigenvalues()[n - 1 - j]);
  return w;
}

Eigen::VectorXd PlaneFrequencies(const SpatialRfeModel& model, SpatialAxis axis, int k) {
  return Frequencies(Block(model.MassMatrix(), axis),
                     Block(model.StiffnessMatrix(), axis).diagonal(), k);
}

double Relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(SpatialRfeModel, UniformCantileverMatchesTheExactRfeValuesInBothBendingPlanes) {
  // MODELS' RFE values of the uniform cantilever, omega in sqrt(EI / (rho A L^4)); printed to
  // 5 decimals, so half a unit of the last digit plus round-off.
  constexpr double kTableDigits = 6e-6;
  const int ns[3] = {5, 10, 20};
  const double table[3][3] = {
      {3.54855, 22.75594, 64.83396}, {3.52410, 22.21114, 62.50104}, {3.51803, 22.07845, 61.89879}};
  for (int q = 0; q < 3; ++q) {
    const SpatialRfeModel model = SpatialRfeModel::Build(Uniform(ns[q]));
    const Eigen::VectorXd luffing = PlaneFrequencies(model, SpatialAxis::kLuffing, 3);
    const Eigen::VectorXd lateral = PlaneFrequencies(model, SpatialAxis::kLateral, 3);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(luffing[j], table[q][j], kTableDigits) << ns[q] << " " << j;
      EXPECT_NEAR(lateral[j] / 0.8, table[q][j], kTableDigits) << ns[q] << " " << j;  // 0.64 EI
    }
  }
}

TEST(SpatialRfeModel, BendingFrequenciesConvergeAtSecondOrder) {
  // err(omega_1) ~ 0.23 / n^2: err n^2 nearly constant; the O(1/n^4) term moves it by about
  // 0.4 % between n = 10 and 40, the 7-digit exact value by 0.1 % at n = 40.
  constexpr double kSpread = 0.01;
  for (const SpatialAxis axis : {SpatialAxis::kLuffing, SpatialAxis::kLateral}) {
    const double scale = axis == SpatialAxis::kLateral ? 0.8 : 1.0;
    std::vector<double> scaled;
    for (int n : {10, 20, 40}) {
      const double w = PlaneFrequencies(SpatialRfeModel::Build(Uniform(n)), axis, 1)[0] / scale;
      const double err = w / kClampedFree[0] - 1.0;
      EXPECT_GT(err, 0.0) << n;  // the RFE beam is stiffer: from above
      scaled.push_back(err * n * n);
    }
    for (double s : scaled) {
      EXPECT_NEAR(s, scaled.back(), kSpread * scaled.back());
      EXPECT_NEAR(s, 0.23, 0.005);
    }
  }
}

TEST(SpatialRfeModel, TorsionIsTheLumpedChainOfThePolarInertias) {
  // rfe 0 is clamped, rfes 1..n-1 are Delta long and the tip rfe Delta/2: the polar inertias at
  // the sdes are rho J_0 [Delta, ..., Delta, Delta/2] on springs GJ / Delta, whose modes are
  // omega_k = 2n sin((2k-1) pi / (4n)) sqrt(GJ / rho J_0) / L (the fixed-free lumped chain).
  const double length = 30.0, ei = 1.5e9, mu = 300.0;
  for (int n : {5, 10, 20}) {
    const SpatialRfeModel model = SpatialRfeModel::Build(Uniform(n, length, ei, mu));
    const double gj = 0.5 * ei, rho_j0 = 0.02 * mu, delta = length / n;
    for (int i = 1; i <= n; ++i) {
      const double expected = rho_j0 * (i < n ? delta : delta / 2);
      EXPECT_LT(Relative(model.Rfes()[i].inertia.x(), expected), kExact) << n << " " << i;
    }
    const Eigen::VectorXd w = PlaneFrequencies(model, SpatialAxis::kTorsion, 3);
    for (int k = 1; k <= 3; ++k) {
      const double expected =
          2.0 * n * std::sin((2 * k - 1) * M_PI / (4.0 * n)) * std::sqrt(gj / rho_j0) / length;
      EXPECT_LT(Relative(w[k - 1], expected), 1e-11) << n << " " << k;  // eigen-solver round-off
    }
  }
  // Towards the continuum (2k-1) pi / (2L) sqrt(GJ / rho J_0) from below, the error
  // -x^2/6 (x = (2k-1) pi / (4n)) falling by 4 when n doubles.
  Eigen::VectorXd previous;
  for (int n : {20, 40, 80}) {
    const Eigen::VectorXd w = PlaneFrequencies(SpatialRfeModel::Build(Uniform(n, length, ei, mu)),
                                               SpatialAxis::kTorsion, 3);
    Eigen::VectorXd err(3);
    for (int k = 1; k <= 3; ++k) {
      const double continuum =
          (2 * k - 1) * M_PI / (2 * length) * std::sqrt(0.5 * ei / (0.02 * mu));
      err[k - 1] = w[k - 1] / continuum - 1.0;
      const double x = (2 * k - 1) * M_PI / (4.0 * n);
      EXPECT_LT(err[k - 1], 0.0) << n << " " << k;
      EXPECT_GT(err[k - 1], -x * x / 6.0) << n << " " << k;  // sin x / x > 1 - x^2 / 6
    }
    if (previous.size() > 0) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(previous[k] / err[k], 4.0, 0.01) << n << " " << k;
    }
    previous = err;
  }
}

// Static response of the clamped linear model to generalised forces f: phi = K^-1 f.
Eigen::VectorXd Static(const SpatialRfeModel& model, const Eigen::VectorXd& f) {
  return f.cwiseQuotient(model.StiffnessMatrix().diagonal());
}

TEST(SpatialRfeModel, StaticTipLoadsInEachPlaneAreTheMidpointRule) {
  // A tip force P along y (luffing) or z (lateral): virtual work gives the generalised force
  // P (L - x_k) on phi_z,k and -P (L - x_k) on phi_y,k (the lateral displacement is
  // w_z = -(x - x_k) phi_y), and delta = (P L^3 / 3 EI)(1 - 1/(4 n^2)), the midpoint rule of
  // int (L - x)^2 / EI. A tip torque T loads every phi_x,k with T: rotation T L / GJ exactly.
  const double length = 30.0, ei = 1.5e9, p = 1e5, torque = 2e4;
  for (int n : {1, 2, 3, 5, 10, 20}) {
    const SpatialRfeModel model = SpatialRfeModel::Build(Uniform(n, length, ei, 297.0));
    Eigen::VectorXd fy = Eigen::VectorXd::Zero(3 * n), fz = fy, fx = fy;
    for (int k = 1; k <= n; ++k) {
      const double arm = length - model.Sdes()[k - 1].x;
      fz[SpatialRfeModel::Index(k, SpatialAxis::kLuffing)] = p * arm;
      fy[SpatialRfeModel::Index(k, SpatialAxis::kLateral)] = -p * arm;
      fx[SpatialRfeModel::Index(k, SpatialAxis::kTorsion)] = torque;
    }
    const Eigen::VectorXd phi_z = Static(model, fz), phi_y = Static(model, fy),
                          phi_x = Static(model, fx);
    double w_y = 0.0, w_z = 0.0, rotation = 0.0;
    for (int k = 1; k <= n; ++k) {
      const double arm = length - model.Sdes()[k - 1].x;
      w_y += arm * phi_z[SpatialRfeModel::Index(k, SpatialAxis::kLuffing)];
      w_z += -arm * phi_y[SpatialRfeModel::Index(k, SpatialAxis::kLateral)];
      rotation += phi_x[SpatialRfeModel::Index(k, SpatialAxis::kTorsion)];
    }
    const double midpoint = 1.0 - 1.0 / (4.0 * n * n);
    EXPECT_LT(Relative(w_y, p * std::pow(length, 3) / (3 * ei) * midpoint), kExact) << n;
    EXPECT_LT(Relative(w_z, p * std::pow(length, 3) / (3 * 0.64 * ei) * midpoint), kExact) << n;
    EXPECT_LT(Relative(rotation, torque * length / (0.5 * ei)), kExact) << n;
    // Each plane's load moves only its own plane.
    for (int k = 1; k <= n; ++k) {
      EXPECT_EQ(phi_z[SpatialRfeModel::Index(k, SpatialAxis::kTorsion)], 0.0);
      EXPECT_EQ(phi_z[SpatialRfeModel::Index(k, SpatialAxis::kLateral)], 0.0);
      EXPECT_EQ(phi_x[SpatialRfeModel::Index(k, SpatialAxis::kLuffing)], 0.0);
    }
  }
}

// ---- Independent references for the telescopic boom: Hermite-cubic beam and linear rod FE ----

// A prismatic piece of the reference beam, with the summed properties of its sections: in
// bending the stiffness EI and the mass per length, in torsion GJ and rho J_0.
struct Piece {
  double length = 0.0;  // m
  double ei = 0.0;      // N m^2
  double mu = 0.0;      // kg/m (bending) or kg m (torsion)
};

// The default boom's pieces, by hand: sections at [0, 10.5], [9, 18], [16.5, 24.5], [23, 30]
// (each starts 1.5 m before the previous one's end), for one axis; in torsion rho J_0 is the
// steel estimate (7850 / 2.1e11)(EI + EI_lateral) of beam.h.
std::vector<Piece> DefaultBoomPieces(SpatialAxis axis) {
  const double start[4] = {0.0, 9.0, 16.5, 23.0};
  const double end[4] = {10.5, 18.0, 24.5, 30.0};
  const double ei_luffing[4] = {2.4e9, 1.5e9, 0.9e9, 0.5e9};
  const double ei_lateral[4] = {1.6e9, 1.0e9, 0.6e9, 0.33e9};
  const double gj[4] = {9e8, 5.5e8, 3.3e8, 1.8e8};
  double ei[4], mu[4];
  for (int s = 0; s < 4; ++s) {
    const double mass[4] = {230.0, 180.0, 140.0, 110.0};
    ei[s] = axis == SpatialAxis::kLuffing   ? ei_luffing[s]
            : axis == SpatialAxis::kLateral ? ei_lateral[s]
                                            : gj[s];
    mu[s] = axis == SpatialAxis::kTorsion ? 7850.0 / 2.1e11 * (ei_luffing[s] + ei_lateral[s])
                                          : mass[s];
  }
  const double cuts[8] = {0.0, 9.0, 10.5, 16.5, 18.0, 23.0, 24.5, 30.0};
  std::vector<Piece> pieces;
  for (int c = 0; c + 1 < 8; ++c) {
    Piece piece;
    piece.length = cuts[c + 1] - cuts[c];
    const double middle = 0.5 * (cuts[c] + cuts[c + 1]);
    for (int s = 0; s < 4; ++s) {
      if (start[s] < middle && middle < end[s]) {
        piece.ei += ei[s];
        piece.mu += mu[s];
      }
    }
    pieces.push_back(piece);
  }
  return pieces;
}

// Stiffness and mass matrices of a clamped FE model, free dofs only.
struct FeMatrices {
  Eigen::MatrixXd k, m;
};

// Clamped-free Hermite-cubic beam (consistent mass, e.g. Przemieniecki, Theory of Matrix
// Structural Analysis, ch. 11) with `per_piece` elements in every piece (so nodes at every
// section boundary) and a point mass at the tip; dofs (w, w') of nodes 1..N.

FeMatrices Hermite(const std::vector<Piece>& pieces, int per_piece, double tip_mass) {
  const int ne = per_piece * static_cast<int>(pieces.size());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(2 * ne + 2, 2 * ne + 2), m = k;
  int e = 0;
  for (const Piece& piece : pieces) {
    const double l = piece.length / per_piece;
    Eigen::Matrix4d ke, me;
    ke << 12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l, -12, -6 * l, 12, -6 * l,
        6 * l, 2 * l * l, -6 * l, 4 * l * l;
    me << 156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l, 54, 13 * l, 156, -22 * l,
        -13 * l, -3 * l * l, -22 * l, 4 * l * l;
    for (int q = 0; q < per_piece; ++q, ++e) {
      k.block<4, 4>(2 * e, 2 * e) += piece.ei / (l * l * l) * ke;
      m.block<4, 4>(2 * e, 2 * e) += piece.mu * l / 420.0 * me;
    }
  }
  m(2 * ne, 2 * ne) += tip_mass;
  return {k.bottomRightCorner(2 * ne, 2 * ne), m.bottomRightCorner(2 * ne, 2 * ne)};
}

Eigen::VectorXd FeFrequencies(const FeMatrices& beam, int modes) {
  // L^-1 M L^-T u = (1/omega^2) u with K = L L^T: the low modes keep full relative accuracy.
  const int dofs = static_cast<int>(beam.k.rows());
  const Eigen::LLT<Eigen::MatrixXd> llt(beam.k);
  const Eigen::MatrixXd li = llt.matrixL().solve(Eigen::MatrixXd::Identity(dofs, dofs));
  const Eigen::MatrixXd a = li * beam.m * li.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (a + a.transpose()),
                                                          Eigen::EigenvaluesOnly);
  Eigen::VectorXd omega(modes);
  for (int j = 0; j < modes; ++j) omega[j] = 1.0 / std::sqrt(es.eigenvalues()[dofs - 1 - j]);
  return omega;
}

// Tip deflection under a tip force P: the cubic elements are exact for nodal loads on
// piecewise-constant EI.
double HermiteTipDeflection(const FeMatrices& beam, double p) {
  const int dofs = static_cast<int>(beam.k.rows());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs);
  f[dofs - 2] = p;
  return beam.k.llt().solve(f)[dofs - 2];
}

TEST(SpatialRfeModel, TelescopicBoomMatchesHermiteFiniteElementsInBothPlanes) {
  // Reference: 20 Hermite elements per piece (<= 0.45 m). Measured against 10 and 40 per piece,
  // it is within 5e-8 on modes 1-3 (O(h^4) discretisation ~2e-8 on mode 3, and on mode 1 the
  // round-off floor of the double-precision K, which finer meshes raise), 400 times below the
  // RFE error. That is O(1/n^2): at n = 120 (Delta = 0.25 m) the uniform beam's are 1.6e-5,
  // 5.6e-5 and 9.1e-5 on modes 1-3 (measured here: 2.1e-5, 5.2e-5, 9.3e-5 in both planes), so
  // 2e-4 bounds it with margin; it falls by 4 from n = 60 (band 0.1: the O(1/n^4) term).
  constexpr double kRfeError = 2e-4;
  const double p = 1e4;
  const SpatialRfeModel m60 = SpatialRfeModel::Build(DefaultBoom(60));
  const SpatialRfeModel m120 = SpatialRfeModel::Build(DefaultBoom(120));
  for (const SpatialAxis axis : {SpatialAxis::kLuffing, SpatialAxis::kLateral}) {
    const FeMatrices fe = Hermite(DefaultBoomPieces(axis), 20, 300.0);
    const Eigen::VectorXd ref = FeFrequencies(fe, 3);
    const Eigen::VectorXd w60 = PlaneFrequencies(m60, axis, 3);
    const Eigen::VectorXd w120 = PlaneFrequencies(m120, axis, 3);
    for (int j = 0; j < 3; ++j) {
      const double e60 = w60[j] / ref[j] - 1.0, e120 = w120[j] / ref[j] - 1.0;
      EXPECT_GT(e120, 0.0) << j;
      EXPECT_LT(e120, kRfeError) << j;
      EXPECT_NEAR(e60 / e120, 4.0, 0.1) << j;
    }
    // Tip deflection: the RFE sum is the midpoint rule of P int (L - x)^2 / EI, short by
    // P sum Delta^3 / (12 EI) <= P L Delta^2 / (12 EI_min) (EI constant on every segment).
    const int axis_index = static_cast<int>(axis);
    double delta_rfe = 0.0;
    for (const SpatialSpringDampingElement& sde : m120.Sdes()) {
      const double arm = 30.0 - sde.x;
      delta_rfe += p * arm * arm / sde.stiffness[axis_index];
    }
    const double delta_fe = HermiteTipDeflection(fe, p);
    const double ei_min = axis == SpatialAxis::kLateral ? 0.33e9 : 0.5e9;
    const double bound = p * 30.0 * 0.25 * 0.25 / (12.0 * ei_min);
    EXPECT_GT(delta_fe - delta_rfe, 0.0);
    EXPECT_LT(delta_fe - delta_rfe, bound);
  }
}

// Clamped-free torsion rod of linear elements (consistent mass rho J_0 l / 6 [2 1; 1 2],
// stiffness GJ / l [1 -1; -1 1]), `per_piece` in every piece; dofs the twists of nodes 1..N.
FeMatrices TorsionRod(const std::vector<Piece>& pieces, int per_piece) {
  const int ne = per_piece * static_cast<int>(pieces.size());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(ne + 1, ne + 1), m = k;
  int e = 0;
  for (const Piece& piece : pieces) {
    const double l = piece.length / per_piece;
    Eigen::Matrix2d ke, me;
    ke << 1, -1, -1, 1;
    me << 2, 1, 1, 2;
    for (int q = 0; q < per_piece; ++q, ++e) {
      k.block<2, 2>(e, e) += piece.ei / l * ke;
      m.block<2, 2>(e, e) += piece.mu * l / 6.0 * me;
    }
  }
  return {k.bottomRightCorner(ne, ne), m.bottomRightCorner(ne, ne)};
}

TEST(SpatialRfeModel, TelescopicTorsionMatchesALinearElementRod) {
  // Reference: the rod's frequencies converge as O(h^2) from above, so the Richardson value
  // (4 w_{h/2} - w_h) / 3 of 40 and 80 elements per piece is O(h^4): within 1e-9 of the one of
  // 80 and 160 (measured). The RFE chain of discs converges as O(1/n^2) from below (the uniform
  // beam: -x^2/6, x = (2k-1) pi / (4n), 7e-6, 6e-5, 1.8e-4 for modes 1-3 at n = 120; measured
  // here -1.3e-5, -6.5e-5, -1.7e-4); 4e-4 bounds it with margin.
  constexpr double kRfeError = 4e-4;
  const std::vector<Piece> pieces = DefaultBoomPieces(SpatialAxis::kTorsion);
  const Eigen::VectorXd coarse = FeFrequencies(TorsionRod(pieces, 40), 3);
  const Eigen::VectorXd fine = FeFrequencies(TorsionRod(pieces, 80), 3);
  const Eigen::VectorXd ref = (4.0 * fine - coarse) / 3.0;
  const Eigen::VectorXd w60 =
      PlaneFrequencies(SpatialRfeModel::Build(DefaultBoom(60)), SpatialAxis::kTorsion, 3);
  const Eigen::VectorXd w120 =
      PlaneFrequencies(SpatialRfeModel::Build(DefaultBoom(120)), SpatialAxis::kTorsion, 3);
  for (int j = 0; j < 3; ++j) {
    const double e60 = w60[j] / ref[j] - 1.0, e120 = w120[j] / ref[j] - 1.0;
    EXPECT_LT(e120, 0.0) << j;
    EXPECT_GT(e120, -kRfeError) << j;
    EXPECT_NEAR(e60 / e120, 4.0, 0.1) << j;
  }
}

TEST(SpatialRfeModel, TelescopicTipTorqueTwistsByTheSumOfThePieceCompliances) {
  // GJ is constant on every segment, so T sum Delta / GJ_k = T int dx / GJ(x) exactly: the
  // pieces by hand with the overlaps' summed GJ (9e8, 9e8 + 5.5e8, 5.5e8, 5.5e8 + 3.3e8, ...).
  const double torque = 5e3;
  const double piece[7] = {9.0, 1.5, 6.0, 1.5, 5.0, 1.5, 5.5};
  const double gj[7] = {9e8, 14.5e8, 5.5e8, 8.8e8, 3.3e8, 5.1e8, 1.8e8};
  double expected = 0.0;
  for (int v = 0; v < 7; ++v) expected += torque * piece[v] / gj[v];
  for (int n : {7, 30, 120}) {
    const SpatialRfeModel model = SpatialRfeModel::Build(DefaultBoom(n));
    Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * n);
    for (int k = 1; k <= n; ++k) f[SpatialRfeModel::Index(k, SpatialAxis::kTorsion)] = torque;
    EXPECT_LT(Relative(Static(model, f).sum(), expected), kExact) << n;
  }
}

TEST(SpatialRfeModel, TelescopicTorsionalInertiaIsTheSummedPolarInertia) {
  // Without the key the steel estimate (7850 / 2.1e11)(EI + EI_lateral) per section; the
  // overlaps add both sections' inertia: int rho J_0 dx over the boom = sum over the sections.
  const SpatialRfeModel model = SpatialRfeModel::Build(DefaultBoom(30));
  const BeamSpec spec = DefaultBoom(30);
  double expected = 0.0;
  for (const BeamSection& s : spec.sections) {
    expected += 7850.0 / 2.1e11 * (s.EI + *s.EI_lateral) * s.length;
  }
  double total = 0.0;
  for (const SpatialRigidElement& r : model.Rfes()) total += r.inertia.x();
  EXPECT_LT(Relative(total, expected), kExact);
}

TEST(SpatialRfeModel, PlanarTelescopicModelIsTheLuffingBlock) {
  const SpatialRfeModel model = SpatialRfeModel::Build(DefaultBoom(30));
  const RfeModel planar = RfeModel::Build(DefaultBoom(30));
  const Eigen::MatrixXd m = model.MassMatrix();
  EXPECT_EQ(Block(m, SpatialAxis::kLuffing), planar.MassMatrix());
  EXPECT_EQ(Block(model.StiffnessMatrix(), SpatialAxis::kLuffing), planar.StiffnessMatrix());
  EXPECT_EQ(Block(m, SpatialAxis::kLateral), planar.MassMatrix());
  // Nothing couples the planes of the straight beam.
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (a == b) continue;
      for (int j = 1; j <= 30; ++j) {
        for (int k = 1; k <= 30; ++k) {
          EXPECT_EQ(m(SpatialRfeModel::Index(j, kAxes[a]), SpatialRfeModel::Index(k, kAxes[b])),
                    0.0);
        }
      }
    }
  }
  // The extended length, and a segment boundary at every section start and end.
  EXPECT_DOUBLE_EQ(planar.Length(), 30.0);
  std::vector<double> edges = {0.0};
  for (const SpringDampingElement& sde : planar.Sdes())
    edges.push_back(sde.x + sde.segment_length / 2);
  for (double cut : {9.0, 10.5, 16.5, 18.0, 23.0, 24.5, 30.0}) {
    bool found = false;
    for (double e : edges) found = found || std::abs(e - cut) < 1e-12;
    EXPECT_TRUE(found) << cut;
  }
  // Segments shared by length (ideal 9, 1.5, 6, 1.5, 5, 1.5, 5.5; ties to the foot side).
  EXPECT_EQ(planar.IntervalElements(), (std::vector<int>{9, 2, 6, 2, 5, 1, 5}));
  // In an overlap the sde carries both sections' stiffness: [9, 10.5] has 2 segments of 0.75 m.
  const SpringDampingElement& in_overlap = planar.Sdes()[9];
  EXPECT_DOUBLE_EQ(in_overlap.x, 9.375);
  EXPECT_DOUBLE_EQ(in_overlap.stiffness, (2.4e9 + 1.5e9) / 0.75);
  EXPECT_DOUBLE_EQ(model.Sdes()[9].stiffness.y(), (1.6e9 + 1.0e9) / 0.75);
  EXPECT_DOUBLE_EQ(model.Sdes()[9].stiffness.x(), (9e8 + 5.5e8) / 0.75);
  // Mass: the sections' masses (overlaps counted twice, they are two tubes) and the head.
  EXPECT_NEAR(planar.TotalMass(), 230 * 10.5 + 180 * 9 + 140 * 8 + 110 * 7 + 300, 1e-9);
}

// Recorded from the planar RfeModel of commit 7e95b7d (before overlaps and the profile) for
// RecordedSpec(): hexadecimal floats, so the comparison below is bit for bit.
BeamSpec RecordedSpec() {
  BeamSpec spec;
  spec.elements = 17;
  spec.sections = {Section(12.0, 4e8, 3e8, 1e8, 300.0), Section(10.0, 2e8, 1.5e8, 0.7e8, 220.0),
                   Section(8.1, 8e7, 6e7, 3e7, 150.0)};
  spec.point_masses = {PointMass{12.0, 250.0, 40.0}, PointMass{30.1, 400.0, 25.0}};
  spec.damping_ratio = 0.02;
  return spec;
}

TEST(SpatialRfeModel, BeamsWithoutOverlapKeepThePlanarModelBitForBit) {
  const RfeModel model = RfeModel::Build(RecordedSpec());
  const Eigen::MatrixXd mm = model.MassMatrix();
  double m = 0.0;
  for (int i = 0; i < mm.rows(); ++i) {
    for (int j = 0; j < mm.cols(); ++j) m += mm(i, j) * (i + 1) * (j + 2);
  }
  double sx = 0, sl = 0, sd = 0, ri = 0, rc = 0, rm = 0;
  for (size_t k = 0; k < model.Sdes().size(); ++k) {
    sx += model.Sdes()[k].x * (k + 1);
    sl += model.Sdes()[k].segment_length * (k + 1);
    sd += model.Sdes()[k].damping * (k + 1);
  }
  for (size_t k = 0; k < model.Rfes().size(); ++k) {
    ri += model.Rfes()[k].inertia * (k + 1);
    rc += model.Rfes()[k].centroid * (k + 1);
    rm += model.Rfes()[k].mass * (k + 1);
  }
  EXPECT_EQ(m, 0x1.b26876126b1f7p+31);
  EXPECT_EQ(model.DampingBeta(), 0x1.0e8d225712f53p-7);
  EXPECT_EQ(sx, 0x1.6fac888888888p+11);
  EXPECT_EQ(sl, 0x1.168cccccccccdp+8);
  EXPECT_EQ(sd, 0x1.04846edc57069p+27);
  EXPECT_EQ(ri, 0x1.0563a3d7b702ep+14);
  EXPECT_EQ(rc, 0x1.2fbfe9b871f08p+7);
  EXPECT_EQ(rm, 0x1.0dbp+16);
  EXPECT_EQ(model.Length(), 0x1.e19999999999ap+4);
  EXPECT_EQ(model.FirstClampedFrequency(), 0x1.360e5bf38c682p+2);
  // The new keys at their neutral values change nothing either.
  BeamSpec keyed = RecordedSpec();
  for (BeamSection& s : keyed.sections) {
    s.overlap = 0.0;
    s.polar_inertia_per_length = 1.0;
  }
  const RfeModel same = RfeModel::Build(keyed);
  EXPECT_EQ(same.MassMatrix(), mm);
  EXPECT_EQ(same.StiffnessMatrix(), model.StiffnessMatrix());
  EXPECT_EQ(same.DampingMatrix(), model.DampingMatrix());
}

TEST(SpatialRfeModel, ApplyMassSparseMatricesAndKineticEnergyAgree) {
  BeamSpec spec = DefaultBoom(24);
  spec.point_masses.push_back(PointMass{10.5, 150.0, 12.0});
  const SpatialRfeModel model = SpatialRfeModel::Build(spec);
  const int n = model.ElementCount();
  const Eigen::MatrixXd m = model.MassMatrix();
  EXPECT_EQ((m - m.transpose()).norm(), 0.0);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(m).info(), Eigen::Success);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(3 * n);
  Eigen::VectorXd y(3 * n);
  model.ApplyMass(x, y);
  EXPECT_LT((y - m * x).norm(), kExact * (m * x).norm());
  EXPECT_LT((Eigen::MatrixXd(model.SparseMassMatrix()) - m).norm(), kExact * m.norm());
  EXPECT_EQ(model.SparseMassMatrix().nonZeros(), 3 * n * n);
  EXPECT_EQ(model.SparseStiffnessMatrix().nonZeros(), 3 * n);
  EXPECT_EQ(Eigen::MatrixXd(model.SparseStiffnessMatrix()), model.StiffnessMatrix());
  // Independent: the kinetic energy of the rigid rfes as 3D bodies for the joint rates x. rfe i
  // turns at omega_i = sum_{j <= i} x_j (small rotations add as vectors); its centroid moves at
  // sum_{j <= i} omega_j-part x (r_C - r_j), r along the x axis; T = 1/2 (m v^2 + omega J omega).
  double t = 0.0;
  for (int i = 1; i <= n; ++i) {
    const SpatialRigidElement& r = model.Rfes()[i];
    const Eigen::Vector3d r_c(r.x_begin + r.centroid, 0.0, 0.0);
    Eigen::Vector3d omega = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
    for (int j = 1; j <= i; ++j) {
      const Eigen::Vector3d rate = x.segment<3>(3 * (j - 1));
      omega += rate;
      v += rate.cross(r_c - Eigen::Vector3d(model.Sdes()[j - 1].x, 0.0, 0.0));
    }
    t += 0.5 * (r.mass * v.squaredNorm() + omega.dot(r.inertia.cwiseProduct(omega)));
  }
  EXPECT_LT(Relative(0.5 * x.dot(m * x), t), kExact);
  // The point mass's own inertia is on the rfe that holds it, about every axis.
  const int holder = model.Planar().RfeIndexAt(10.5);
  EXPECT_DOUBLE_EQ(model.Rfes()[holder].inertia.z(), model.Planar().Rfes()[holder].inertia);
  EXPECT_EQ(model.Rfes()[holder].inertia.y(), model.Rfes()[holder].inertia.z());
}

TEST(SpatialRfeModel, DampingIsBetaTimesStiffnessOnEveryAxis) {
  BeamSpec spec = DefaultBoom(30);
  spec.damping_ratio = 0.02;
  const SpatialRfeModel model = SpatialRfeModel::Build(spec);
  // beta = 2 zeta_1 / omega_1 of the first clamped luffing mode.
  const double w1 = PlaneFrequencies(model, SpatialAxis::kLuffing, 1)[0];
  EXPECT_LT(Relative(model.DampingBeta(), 2 * 0.02 / w1), 1e-12);
  for (const SpatialSpringDampingElement& sde : model.Sdes()) {
    for (int a = 0; a < 3; ++a)
      EXPECT_DOUBLE_EQ(sde.damping[a], model.DampingBeta() * sde.stiffness[a]);
  }
  EXPECT_EQ(model.DampingMatrix(), model.DampingBeta() * model.StiffnessMatrix());
  EXPECT_EQ(model.SparseDampingMatrix().nonZeros(), 90);
}

void ExpectMessage(const BeamSpec& spec, const std::string& message) {
  try {
    SpatialRfeModel::Build(spec);
    ADD_FAILURE() << "no exception, expected: " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(message));
  }
}

TEST(SpatialRfeModel, BadSpecsThrowNamingTheField) {
  BeamSpec spec = DefaultBoom(30);
  spec.sections[2].overlap = 12.0;
  ExpectMessage(spec,
                "boom.section[2].overlap = 12 m must be less than the section's length 8 m and "
                "the previous section's 9 m");
  spec = DefaultBoom(30);
  spec.sections[3].overlap = 7.0;  // equal to its own length
  ExpectMessage(spec, "boom.section[3].overlap = 7 m must be less than the section's length 7 m");
  spec = DefaultBoom(30);
  spec.sections[1].overlap = -0.5;
  ExpectMessage(spec, "boom.section[1].overlap must be >= 0, got -0.5");
  spec = DefaultBoom(30);
  spec.sections[0].overlap = 1.0;
  ExpectMessage(spec,
                "boom.section[0].overlap must be 0 (the first section starts at the foot), got 1");
  spec = DefaultBoom(30);
  spec.sections[1].polar_inertia_per_length = -2.0;
  ExpectMessage(spec, "boom.section[1].polar_inertia_per_length must be >= 0, got -2");
  spec = DefaultBoom(30);
  spec.sections[2].elements = 5;
  ExpectMessage(spec, "boom.section[2].elements = 5 cannot be used on a telescopic boom");
  spec = DefaultBoom(30);
  spec.point_masses[0].position = 34.0;  // within sum(length) = 34.5 but beyond the extended 30
  ExpectMessage(spec, "boom.point_mass[0].position must be in [0, L = 30] m, got 34");
  spec = DefaultBoom(30);
  spec.sections[1].EI_lateral.reset();
  ExpectMessage(spec,
                "boom.section[1].EI_lateral (N m^2, bending in the slewing plane) is required");
  spec = DefaultBoom(30);
  spec.sections[3].GJ.reset();
  ExpectMessage(spec, "boom.section[3].GJ (N m^2, torsion) is required");
  spec = DefaultBoom(30);
  spec.damping_model = DampingModel::kRayleigh;
  spec.rayleigh_damping_ratios = {0.01, 0.02};
  ExpectMessage(spec, "the spatial beam model supports only \"stiffness\"");
  spec = DefaultBoom(30);
  spec.sections[3].polar_inertia_per_length = 0.0;
  ExpectMessage(spec, "has no polar inertia");
  // The planar model checks the same overlap rules.
  spec = DefaultBoom(30);
  spec.sections[2].overlap = 12.0;
  EXPECT_THROW(RfeModel::Build(spec), std::invalid_argument);
}

}  // namespace
}  // namespace rfekit::rfe
