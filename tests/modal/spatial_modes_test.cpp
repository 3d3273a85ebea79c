// Spatial modes of the clamped RFE boom and the constants of its equations in a slewing frame
// (modal/spatial_modes.h, docs/rfe-model.md sec. 15): against the dense eigenproblem of the
// chain's linearisation, the Lagrangian structure the constants must have, and the classical
// rotating cantilever (Southwell's centrifugal stiffening) from an independent Hermite beam FE
// written here.
#include "modal/spatial_modes.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "rfe/integrator.h"
#include "rfe/rk4_integrator.h"
#include "rfe/spatial_chain.h"
#include "rfe/spatial_rfe_model.h"

namespace rfekit::modal {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using rfe::SpatialAxis;

rfe::BeamSpec Uniform(int n, double length, double ei, double ei_lateral, double mu) {
  rfe::BeamSpec spec;
  spec.elements = n;
  rfe::BeamSection s;
  s.length = length;
  s.EI = ei;
  s.EI_lateral = ei_lateral;
  s.GJ = 0.5 * ei;
  s.mass_per_length = mu;
  s.polar_inertia_per_length = 0.02 * mu;
  spec.sections = {s};
  spec.damping_ratio = 0.0;
  return spec;
}

// The default telescopic boom (docs/telescopic-crane.md): 4 sections with 1.5 m overlaps.
rfe::BeamSpec Telescopic(int n) {
  const double length[4] = {10.5, 9.0, 8.0, 7.0};
  const double ei[4] = {2.4e9, 1.5e9, 0.9e9, 0.5e9};
  const double ei_lateral[4] = {1.6e9, 1.0e9, 0.6e9, 0.33e9};
  const double gj[4] = {9e8, 5.5e8, 3.3e8, 1.8e8};
  const double mu[4] = {230.0, 180.0, 140.0, 110.0};
  rfe::BeamSpec spec;
  spec.elements = n;
  for (int i = 0; i < 4; ++i) {
    rfe::BeamSection s;
    s.length = length[i];
    s.overlap = i == 0 ? 0.0 : 1.5;
    s.EI = ei[i];
    s.EI_lateral = ei_lateral[i];
    s.GJ = gj[i];
    s.mass_per_length = mu[i];
    spec.sections.push_back(s);
  }
  spec.point_masses = {rfe::PointMass{30.0, 300.0, 0.0}};
  spec.damping_ratio = 0.02;
  return spec;
}

// Body x along {U}'s x (horizontal), body y up, body z = x cross y = -e_y.
Eigen::Matrix3d Horizontal() {
  Eigen::Matrix3d r;
  r << 1, 0, 0,  //
      0, 0, -1,  //
      0, 1, 0;
  return r;
}

// Boom at 50 degrees above the horizontal (as the telescopic crane's LuffingRotation).
Eigen::Matrix3d Luffed(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d r;
  r << c, -s, 0.0,     //
      0.0, 0.0, -1.0,  //
      s, c, 0.0;
  return r;
}

TEST(SpatialModes, EqualTheDenseEigenproblemOfTheChainsLinearisation) {
  // Every mode of a stepped telescopic boom (n = 8, 3n = 24 modes): the per-plane route
  // (planar modal analysis twice, the tridiagonal twist chain) against the dense 24 x 24
  // generalised eigenproblem of the chain's linearisation (rfe::LinearizeSpatialChain).
  const rfe::SpatialRfeModel beam = rfe::SpatialRfeModel::Build(Telescopic(8));
  const rfe::SpatialChain chain = rfe::SpatialChainOf(beam);
  const SpatialModeSet modes = SpatialModalAnalysis(beam, 24);
  const rfe::SpatialChainLinearisation lin = rfe::LinearizeSpatialChain(chain);
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> dense(lin.stiffness, lin.mass);
  ASSERT_EQ(dense.info(), Eigen::Success);
  for (int k = 0; k < 24; ++k) {
    EXPECT_NEAR(modes.omega[k] / std::sqrt(dense.eigenvalues()[k]), 1.0, 1e-9) << "mode " << k;
  }
  // M-orthonormal with the chain's own mass matrix (CRBA at q = 0), each mode in one plane.
  rfe::SpatialChainWorkspace ws(chain);
  MatrixXd h(chain.Dofs(), chain.Dofs());
  rfe::SpatialChainMassMatrix(chain, ws, VectorXd::Zero(chain.Dofs()), h);
  const MatrixXd gram = modes.shapes.transpose() * h * modes.shapes;
  EXPECT_LT((gram - MatrixXd::Identity(24, 24)).cwiseAbs().maxCoeff(), 1e-10);
  for (int k = 0; k < 24; ++k) {
    const int axis = static_cast<int>(modes.plane[static_cast<size_t>(k)]);
    for (int i = 0; i < chain.Dofs(); ++i) {
      if (i % 3 != axis) {
        EXPECT_EQ(modes.shapes(i, k), 0.0);
      }
    }
  }
  // The lowest three of the default boom are lateral, luffing, lateral (docs/telescopic-crane.md).
  EXPECT_EQ(modes.plane[0], SpatialAxis::kLateral);
  EXPECT_EQ(modes.plane[1], SpatialAxis::kLuffing);
  EXPECT_EQ(modes.plane[2], SpatialAxis::kLateral);
}

TEST(SpatialModes, RejectsMoreModesThanCoordinates) {
  const rfe::SpatialRfeModel beam = rfe::SpatialRfeModel::Build(Telescopic(4));
  EXPECT_EQ(SpatialModalAnalysis(beam, 3 * beam.ElementCount()).omega.size(),
            3 * beam.ElementCount());
  EXPECT_THROW(SpatialModalAnalysis(beam, 3 * beam.ElementCount() + 1), std::invalid_argument);
  EXPECT_THROW(SpatialModalAnalysis(beam, 0), std::invalid_argument);
}

TEST(SlewingModalBasis, HasTheStructureOfALagrangian) {
  // The Coriolis matrix comes from the chain's velocity products, the Euler terms from its
  // response to the turntable's acceleration: a Lagrangian system needs G = A_a - A_a^T (module
  // header). Relative to the size of A_a; the central differences leave ~1e-9 (measured,
  // printed), G itself is ~6e-4 of it.
  const rfe::SpatialRfeModel beam = rfe::SpatialRfeModel::Build(Telescopic(10));
  const rfe::SpatialChain chain = rfe::SpatialChainOf(beam);
  const SlewingModalBasis b =
      ComputeSlewingModalBasis(chain, SpatialModalAnalysis(beam, 30), Luffed(0.87),
                               Vector3d(1.5, 0.0, 2.5), Vector3d(0.0, 0.0, -9.81));
  const double scale = b.euler_stiffness.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.0);
  const MatrixXd skew = b.euler_stiffness - b.euler_stiffness.transpose();
  const double mismatch = (b.gyroscopic - skew).cwiseAbs().maxCoeff();
  std::cout << "[ measured ] |G - (A_a - A_a^T)| = " << mismatch / scale
            << " of |A_a|, |G| = " << b.gyroscopic.cwiseAbs().maxCoeff() / scale << "\n";
  EXPECT_LT(mismatch, 1e-7 * scale);
  EXPECT_GT(b.gyroscopic.cwiseAbs().maxCoeff(), 1e-4 * scale);  // not trivially zero
  // The tip: the undeformed boom's end, 30 m from the foot along the boom.
  EXPECT_NEAR((b.tip - Vector3d(1.5, 0.0, 2.5)).norm(), 30.0, 1e-12);
  // T p is the tip's small displacement: for each mode the sum of its rotations times the lever
  // arms (the chain's geometry), checked here by the chain's own kinematics at p = 1e-6 (the
  // difference quotient's error h |G| plus round-off 30 m * 1e-16 / h: ~1e-8 m).
  rfe::SpatialChainWorkspace ws(chain);
  const rfe::SpatialChainBase base = rfe::SpatialChainBase::Slewing(
      Luffed(0.87), Vector3d::UnitZ(), 0.0, 0.0, 0.0, Vector3d(1.5, 0.0, 2.5));
  for (int k = 0; k < 30; k += 7) {
    const double h = 1e-6;
    const VectorXd q = h * b.modes.shapes.col(k);
    rfe::SpatialChainKinematics(chain, base, q, VectorXd::Zero(q.size()), ws);
    const Vector3d moved = ws.joint[chain.BodyCount()] - b.tip;
    EXPECT_LT((moved / h - b.tip_shapes.col(k)).norm(), 1e-5 * b.tip_shapes.col(k).norm() + 1e-8)
        << "mode " << k;
  }
}

// An independent Euler-Bernoulli cantilever by Hermite cubic elements (w, w' per node, the foot
// clamped) in a plane, spinning about an axis at distance r0 before its foot, perpendicular to
// the beam: the centrifugal tension N(x) = mu Omega^2 ((L^2 - x^2)/2 + r0 (L - x)) adds the
// geometric stiffness int N w'^2 dx; in the plane of the spin (lag) the spin softening
// -Omega^2 int mu w^2 dx adds too. The lowest omega (rad/s) in the turning frame.
double HermiteSpinningCantilever(double length, double ei, double mu, double omega, double r0,
                                 bool in_plane_of_spin, int elements = 40) {
  const int dofs = 2 * elements;  // node 0 clamped
  MatrixXd K = MatrixXd::Zero(dofs, dofs), M = MatrixXd::Zero(dofs, dofs);
  const double h = length / elements;
  const double gauss_x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                             0.8611363115940526};
  const double gauss_w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                             0.3478548451374538};
  for (int e = 0; e < elements; ++e) {
    Eigen::Matrix4d ke, me, kg = Eigen::Matrix4d::Zero();
    ke << 12, 6 * h, -12, 6 * h, 6 * h, 4 * h * h, -6 * h, 2 * h * h, -12, -6 * h, 12, -6 * h,
        6 * h, 2 * h * h, -6 * h, 4 * h * h;
    ke *= ei / (h * h * h);
    me << 156, 22 * h, 54, -13 * h, 22 * h, 4 * h * h, 13 * h, -3 * h * h, 54, 13 * h, 156, -22 * h,
        -13 * h, -3 * h * h, -22 * h, 4 * h * h;
    me *= mu * h / 420.0;
    for (int g = 0; g < 4; ++g) {
      const double xi = 0.5 * (gauss_x[g] + 1.0), x = (e + xi) * h;
      const double tension =
          mu * omega * omega * (0.5 * (length * length - x * x) + r0 * (length - x));
      const Eigen::Vector4d dn((-6 * xi + 6 * xi * xi) / h, 1 - 4 * xi + 3 * xi * xi,
                               (6 * xi - 6 * xi * xi) / h, -2 * xi + 3 * xi * xi);
      kg += 0.5 * h * gauss_w[g] * tension * dn * dn.transpose();
    }
    Eigen::Matrix4d k_total = ke + kg;
    if (in_plane_of_spin) k_total -= omega * omega * me;
    for (int a = 0; a < 4; ++a) {
      for (int c = 0; c < 4; ++c) {
        const int ia = 2 * e + a - 2, ic = 2 * e + c - 2;  // global dof, -1/-2: clamped
        if (ia < 0 || ic < 0) continue;
        K(ia, ic) += k_total(a, c);
        M(ia, ic) += me(a, c);
      }
    }
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> eig(K, M, Eigen::EigenvaluesOnly);
  return std::sqrt(eig.eigenvalues()[0]);
}

// The lowest frequencies (rad/s, ascending) of p'' + Omega G p' + (Lambda + Omega^2 A_w) p = 0,
// the boom spinning steadily at Omega, seen in the turning frame.
std::vector<double> SpinningFrequencies(const SlewingModalBasis& b, double omega) {
  const int m = static_cast<int>(b.stiffness.rows());
  MatrixXd a = MatrixXd::Zero(2 * m, 2 * m);
  a.topRightCorner(m, m).setIdentity();
  a.bottomLeftCorner(m, m) = -(b.stiffness + omega * omega * b.centrifugal_stiffness);
  a.bottomRightCorner(m, m) = -omega * b.gyroscopic;
  const Eigen::EigenSolver<MatrixXd> eig(a, false);
  std::vector<double> f;
  for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i) {
    if (eig.eigenvalues()[i].imag() > 0.0) f.push_back(eig.eigenvalues()[i].imag());
  }
  std::sort(f.begin(), f.end());
  return f;
}

TEST(SlewingModalBasis, SpinningCantileverStiffensAsSouthwellAgainstAHermiteBeam) {
  // A horizontal uniform cantilever (L = 10 m, EI = 1e7, EI_lateral = 0.64e7 N m^2, 50 kg/m)
  // spinning about the vertical at Omega = 15 rad/s (about its first bending frequency), its foot
  // on the axis and 2 m off it. Out of the plane of the spin (luffing, "flap") the centrifugal
  // tension stiffens the first mode by about sqrt(1 + 1.19 Omega^2 / omega_0^2); in the plane
  // (lateral, "lag") the spin softening takes Omega^2 back. The RFE chain (n = 60, all 180
  // modes) against the Hermite beam: the RFE division's error is ~0.23 / n^2 = 6e-5 relative
  // (docs/rfe-model.md sec. 5); tolerance 5e-4.
  const double L = 10.0, ei = 1e7, mu = 50.0, spin = 15.0;
  const rfe::SpatialRfeModel beam = rfe::SpatialRfeModel::Build(Uniform(60, L, ei, 0.64 * ei, mu));
  const rfe::SpatialChain chain = rfe::SpatialChainOf(beam);
  const SpatialModeSet modes = SpatialModalAnalysis(beam, 180);
  for (const double r0 : {0.0, 2.0}) {
    const SlewingModalBasis b = ComputeSlewingModalBasis(chain, modes, Horizontal(),
                                                         Vector3d(r0, 0.0, 0.0), Vector3d::Zero());
    const std::vector<double> f = SpinningFrequencies(b, spin);
    const double lag = HermiteSpinningCantilever(L, 0.64 * ei, mu, spin, r0, true);
    const double flap = HermiteSpinningCantilever(L, ei, mu, spin, r0, false);
    const double lag_0 = HermiteSpinningCantilever(L, 0.64 * ei, mu, 0.0, r0, true);
    const double flap_0 = HermiteSpinningCantilever(L, ei, mu, 0.0, r0, false);
    ASSERT_GE(f.size(), 2u);
    std::cout << "[ measured ] r0 = " << r0 << " m: lag " << f[0] << " rad/s (Hermite " << lag
              << ", at rest " << lag_0 << "), flap " << f[1] << " (Hermite " << flap << ", at rest "
              << flap_0 << ")\n";
    EXPECT_NEAR(f[0] / lag, 1.0, 5e-4) << "r0 = " << r0 << ": lag " << f[0] << " vs " << lag;
    EXPECT_NEAR(f[1] / flap, 1.0, 5e-4) << "r0 = " << r0 << ": flap " << f[1] << " vs " << flap;
    // The effect is large, so the check is not passed by the non-spinning modes.
    EXPECT_GT(flap / flap_0, 1.3);
    EXPECT_GT(lag / lag_0, 1.05);
    // The straight boom is the spinning equilibrium: no centrifugal load on the bending modes.
    EXPECT_LT(b.centrifugal_load.cwiseAbs().maxCoeff(), 1e-9 * mu * L * L * L);
  }
}

// The nonlinear chain itself, spinning steadily at Omega about the vertical through its foot
// (a turntable: body 0 turned by Omega t), started in its lowest in-plane (lag) mode at a small
// amplitude: its joint angles are the turning frame's coordinates, and the projection of q(t) on
// the mode must oscillate at the reduced model's spinning frequency. The chain is integrated here
// by RK4 at 0.1 ms (its highest mode ~2e3 rad/s) over six periods; the frequency from the times
// of the upward zero crossings (interpolated linearly: error ~(h omega)^2 ~ 1e-6). Tolerance 1e-4
// (measured 7e-6): the amplitude's nonlinearity (1e-4 rad) and the other modes the start does not
// leave exactly at rest (the Coriolis coupling) stay below it; the non-spinning frequency is 12 %
// lower.
class SpinningChain final : public rfe::OdeSystem {
 public:
  SpinningChain(const rfe::SpatialChain& chain, const Eigen::Matrix3d& mount, double omega)
      : chain_(chain), ws_(chain), mount_(mount), omega_(omega), qdd_(chain.Dofs()) {}
  int StateSize() const override { return 2 * chain_.Dofs(); }
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
    const int n = chain_.Dofs();
    rfe::SpatialChainBase base;
    base.rotation = Eigen::AngleAxisd(omega_ * t, Vector3d::UnitZ()).toRotationMatrix() * mount_;
    base.angular_velocity = omega_ * Vector3d::UnitZ();
    rfe::SpatialChainForwardDynamics(chain_, ws_, base, x.head(n), x.tail(n), Vector3d::Zero(),
                                     {}, VectorXd(), qdd_);
    xdot.head(n) = x.tail(n);
    xdot.tail(n) = qdd_;
    return true;
  }

 private:
  const rfe::SpatialChain& chain_;
  rfe::SpatialChainWorkspace ws_;
  Eigen::Matrix3d mount_;
  double omega_;
  VectorXd qdd_;
};

TEST(SlewingModalBasis, SpinningFrequencyIsTheNonlinearChainsOwn) {
  const double L = 10.0, ei = 1e7, mu = 50.0, spin = 15.0;
  const rfe::SpatialRfeModel beam = rfe::SpatialRfeModel::Build(Uniform(10, L, ei, 0.64 * ei, mu));
  const rfe::SpatialChain chain = rfe::SpatialChainOf(beam);
  const SpatialModeSet modes = SpatialModalAnalysis(beam, 30);
  const SlewingModalBasis b =
      ComputeSlewingModalBasis(chain, modes, Horizontal(), Vector3d::Zero(), Vector3d::Zero());
  const double expected = SpinningFrequencies(b, spin)[0];
  ASSERT_EQ(modes.plane[0], SpatialAxis::kLateral);
  const VectorXd shape = modes.shapes.col(0);
  VectorXd m_shape(shape.size());
  beam.ApplyMass(shape, m_shape);  // the projection p_1 = Phi_1^T M q
  SpinningChain system(chain, Horizontal(), spin);
  VectorXd x = VectorXd::Zero(2 * chain.Dofs());
  x.head(chain.Dofs()) = (1e-4 / shape.cwiseAbs().maxCoeff()) * shape;
  const double h = 1e-4;
  rfe::Rk4Options o;
  o.step = h;
  rfe::Rk4Integrator rk4(o);
  // Upward zero crossings of p_1(t), by stepping the integrator one step at a time.
  std::vector<double> crossings;
  double t = 0.0, previous = m_shape.dot(x.head(chain.Dofs()));
  while (crossings.size() < 7 && t < 10.0) {
    ASSERT_EQ(rk4.Integrate(system, t, t + h, x).termination,
              rfe::IntegrationTermination::kSuccess);
    t += h;
    const double p = m_shape.dot(x.head(chain.Dofs()));
    if (previous < 0.0 && p >= 0.0) crossings.push_back(t - h * p / (p - previous));
    previous = p;
  }
  ASSERT_EQ(crossings.size(), 7u);
  const double measured = 2.0 * std::numbers::pi * 6.0 / (crossings.back() - crossings.front());
  std::cout << "[ measured ] the chain spinning at " << spin << " rad/s: lag " << measured
            << " rad/s, the reduced model's " << expected << " (at rest " << modes.omega[0]
            << ")\n";
  EXPECT_NEAR(measured / expected, 1.0, 1e-4);
  EXPECT_GT(expected / modes.omega[0], 1.1);
}

}  // namespace
}  // namespace rfekit::modal
