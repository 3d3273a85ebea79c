// The telescopic crane's full RFE form (docs/telescopic-crane.md, "The full RFE form") against
// references it did not produce: the spatial beam's own linear matrices (the chain adapter) and
// the cantilever's closed-form static deflection with the RFE chain's exact discretisation
// factors. The runs of whole slews (the stiff-boom limit, the energy balance, the default 27 s)
// take minutes and are in telescopic_full_slow_test.cpp.
#include <cmath>
#include <iostream>
#include <numbers>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "crane/telescopic/telescopic_crane.h"
#include "crane/telescopic/telescopic_model.h"
#include "rfe/spatial_chain.h"
#include "rfe/spatial_rfe_model.h"

namespace rfekit::crane::telescopic {
namespace {

ModelOptions FormOptions(BoomForm form) {
  ModelOptions o;
  o.form = form;
  return o;
}

double RelativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

// The adapter carries every rfe and sde over: the chain linearised at phi = 0 (and its CRBA mass
// matrix there) is the spatial beam's linear clamped model. Both sides sum the same terms in a
// different order, so only round-off separates them.
TEST(TelescopicFull, ChainOfTheDefaultBoomLinearisesToTheSpatialBeamMatrices) {
  constexpr double kRoundOff = 1e-10;  // relative, Frobenius norm
  const rfe::SpatialRfeModel beam = rfe::SpatialRfeModel::Build(TelescopicParams::DefaultBoom());
  const rfe::SpatialChain chain = rfe::SpatialChainOf(beam);
  ASSERT_EQ(chain.JointCount(), 30);
  EXPECT_DOUBLE_EQ(chain.Length(), 30.0);
  const rfe::SpatialChainLinearisation lin = rfe::LinearizeSpatialChain(chain);
  EXPECT_LT(RelativeDifference(lin.mass, beam.MassMatrix()), kRoundOff);
  EXPECT_LT(RelativeDifference(lin.stiffness, beam.StiffnessMatrix()), kRoundOff);
  EXPECT_LT(RelativeDifference(lin.damping, beam.DampingMatrix()), kRoundOff);
  rfe::SpatialChainWorkspace ws(chain);
  Eigen::MatrixXd h(chain.Dofs(), chain.Dofs());
  rfe::SpatialChainMassMatrix(chain, ws, Eigen::VectorXd::Zero(chain.Dofs()), h);
  EXPECT_LT(RelativeDifference(h, beam.MassMatrix()), kRoundOff);
}

TEST(TelescopicFull, BuildsTheFullForm) {
  const TelescopicCrane crane{TelescopicParams{}};
  EXPECT_TRUE(crane.HasForm(BoomForm::kFull));
  const auto model = crane.Build(FormOptions(BoomForm::kFull));
  EXPECT_EQ(model->Dof(), 93);
  EXPECT_EQ(model->StateSize(), 186);
  EXPECT_EQ(model->Name(), "full-30");
  EXPECT_EQ(model->StateName(0), "phi_x_1");
  EXPECT_EQ(model->StateName(89), "phi_z_30");
  EXPECT_EQ(model->StateName(92), "z_N");
  EXPECT_EQ(model->StateName(185), "z_N_dot");
  const auto& m = dynamic_cast<const TelescopicModel&>(*model);
  const Eigen::Vector3d sag = m.TipAtRest() - TipAtZero(m.Params());
  const Eigen::Vector3d normal = LuffingRotation(m.Params()).col(1);
  EXPECT_LT(sag.dot(normal), 0.0);  // the boom sags under its weight and the load
  EXPECT_NEAR(sag.y(), 0.0, 1e-12);
  std::cout << "[ measured ] default boom: static tip deflection " << -sag.dot(normal)
            << " m normal to the axis (" << sag.transpose() << " m), " << m.StaticIterations()
            << " Newton iterations; highest frequency " << m.HighestFrequency() << " rad/s\n";
  ModelOptions elements = FormOptions(BoomForm::kFull);
  elements.elements = 12;
  EXPECT_EQ(crane.Build(elements)->Dof(), 39);
}

// A uniform single-section boom at theta = 40 degrees, clamped, under its weight and the hanging
// load. Its deflection normal to the axis is the cantilever's, w = P_n L^3/(3EI) + q_n L^4/(8EI)
// with the normal components P_n = m_N g cos(theta), q_n = rho A g cos(theta), times the exact
// RFE factors of the midpoint-rule chain: (1 - 1/(4n^2)) for the tip load and (1 - 1/(2n^2)) for
// the distributed one (docs/rfe-model.md sec. 13; sum of (j - 1/2)^2 and (j - 1/2)^3). The
// nonlinear chain adds the axial load's P-delta effect, a relative amplification of order
// P_axial / P_Euler, and the second-order geometry (w/L)^2; the tolerance is twice that bound.
TEST(TelescopicFull, StaticTipDeflectionIsTheCantileverWithTheRfeFactors) {
  for (const int n : {5, 30}) {
    TelescopicParams p;
    p.slewing.luffing_angle = 40.0 * kDegree;
    rfe::BeamSpec& b = p.boom;
    b = rfe::BeamSpec();
    b.elements = n;
    rfe::BeamSection s;
    s.length = 30.0;
    s.EI = 2.0e11;  // N m^2: stiff enough that the P-delta effect stays at 1e-4
    s.EI_lateral = 1.2e11;
    s.GJ = 8.0e10;
    s.mass_per_length = 200.0;
    b.sections = {s};
    b.damping_ratio = 0.02;
    const TelescopicModel model(p, FormOptions(BoomForm::kFull));
    const double th = p.slewing.luffing_angle, g = p.gravity, L = 30.0;
    const double P_n = p.load.mass * g * std::cos(th), q_n = 200.0 * g * std::cos(th);
    const double w = P_n * std::pow(L, 3) / (3.0 * s.EI) * (1.0 - 1.0 / (4.0 * n * n)) +
                     q_n * std::pow(L, 4) / (8.0 * s.EI) * (1.0 - 1.0 / (2.0 * n * n));
    const double P_axial = (p.load.mass + 200.0 * L) * g * std::sin(th);
    const double P_euler = std::numbers::pi * std::numbers::pi * s.EI / (4.0 * L * L);
    const double bound = 2.0 * (P_axial / P_euler + std::pow(w / L, 2));
    const Eigen::Vector3d normal(-std::sin(th), 0.0, std::cos(th));  // body y at psi = 0
    const Eigen::Vector3d delta = model.TipAtRest() - TipAtZero(p);
    EXPECT_NEAR(-delta.dot(normal), w, bound * w) << "n = " << n;
    EXPECT_NEAR(delta.y(), 0.0, 1e-12) << "no lateral deflection in the luffing plane";
    EXPECT_LE(model.StaticIterations(), 5);
    std::cout << "[ measured ] n = " << n << ": w = " << -delta.dot(normal) << " m, closed form "
              << w << " m, relative " << (-delta.dot(normal) - w) / w << " (bound " << bound
              << ")\n";
    // The load hangs l_u + m_N g / k_r below the deflected tip, at rest: the state derivative
    // vanishes (to the Newton solve's residual).
    const auto system = model.MakeSystem();
    Eigen::VectorXd xdot(model.StateSize());
    ASSERT_TRUE(system->Derivative(0.0, model.InitialState(), xdot));
    EXPECT_LT(xdot.lpNorm<Eigen::Infinity>(), 1e-6) << "1/s^2 or m/s^2";
  }
}

}  // namespace
}  // namespace rfekit::crane::telescopic
