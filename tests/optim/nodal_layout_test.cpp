// The NodalLayout interface on both layouts and both interpolations: node and decision maps,
// Build through the interface, and the integral and repeated-integral coefficient vectors against
// closed forms (constant and ramp decisions: exact polynomials) and against composite Simpson
// quadrature of the built function on random decisions.
#include "optim/nodal_layout.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "optim/three_phase_layout.h"
#include "optim/uniform_layout.h"
#include "tests/optim/quadrature.h"

namespace rfekit::optim {
namespace {

// Coefficient vectors and closed forms: a few dozen operations on values of order 1..10.
constexpr double kRoundOff = 1e-12;
// Simpson on the quartic integrand of the repeated integral (tests/optim/quadrature.h): error
// <= (b - a) H^4 4 max|f'''| / 2880 < 1e-11 for b - a < 7 s, H <= 0.5 s / 400, |f'''| < 300 (these
// random decisions in [-1, 1]); measured < 1e-14.
constexpr double kSimpsonDouble = 1e-11;

struct NamedLayout {
  std::string name;
  std::shared_ptr<const NodalLayout> layout;
};

ThreePhaseLayout Lift(DriveInterpolation interpolation) {
  ThreePhaseLayout l;
  l.t_a = 0.5;
  l.t_r = 2.0;
  l.t_h = 4.5;
  l.t_b = 6.0;
  l.n1 = 3;
  l.n2 = 4;
  l.interpolation = interpolation;
  l.start_condition = EndCondition::kClamped;
  l.end_condition = EndCondition::kNatural;
  return l;
}

UniformLayout Uniform(DriveInterpolation interpolation, EndCondition start, EndCondition end) {
  UniformLayout l;
  l.t_start = 0.25;
  l.t_end = 3.75;
  l.intervals = 7;
  l.interpolation = interpolation;
  l.start_condition = start;
  l.end_condition = end;
  return l;
}

std::vector<NamedLayout> AllLayouts() {
  return {
      {"ThreePhaseLinear",
       std::make_shared<ThreePhaseLayout>(Lift(DriveInterpolation::kPiecewiseLinear))},
      {"ThreePhaseSpline",
       std::make_shared<ThreePhaseLayout>(Lift(DriveInterpolation::kCubicSpline))},
      {"UniformLinear",
       std::make_shared<UniformLayout>(Uniform(DriveInterpolation::kPiecewiseLinear,
                                               EndCondition::kNatural, EndCondition::kNatural))},
      {"UniformSplineNaturalClamped",
       std::make_shared<UniformLayout>(Uniform(DriveInterpolation::kCubicSpline,
                                               EndCondition::kNatural, EndCondition::kClamped))},
      {"UniformSplineClampedNatural",
       std::make_shared<UniformLayout>(Uniform(DriveInterpolation::kCubicSpline,
                                               EndCondition::kClamped, EndCondition::kNatural))},
  };
}

class NodalLayoutTest : public ::testing::TestWithParam<NamedLayout> {
 protected:
  const NodalLayout& layout() const { return *GetParam().layout; }
  // Interior points, a knot, the end, and a point beyond the end (the function is held there).
  std::vector<double> EndTimes() const {
    const double a = layout().StartTime();
    const double b = layout().EndTime();
    return {a + 0.37 * (b - a), layout().NodeTimes()[2], a + 0.81 * (b - a), b, b + 0.6};
  }
  Eigen::VectorXd RandomDecision(std::mt19937_64* rng) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd d(layout().DecisionSize());
    for (Eigen::Index i = 0; i < d.size(); ++i) d[i] = u(*rng);
    return d;
  }
};

TEST_P(NodalLayoutTest, NodeAndDecisionMapsAgree) {
  const NodalLayout& l = layout();
  const Eigen::VectorXd t = l.NodeTimes();
  ASSERT_EQ(t.size(), l.NodeCount());
  EXPECT_GE(l.NodeCount(), l.DecisionSize());
  EXPECT_EQ(t[0], l.StartTime());
  EXPECT_EQ(t[t.size() - 1], l.EndTime());
  for (Eigen::Index i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]);
  for (int i = 0; i < l.DecisionSize(); ++i) {
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(l.DecisionSize());
    unit[i] = 1.0;
    const Eigen::VectorXd nodes = l.DecisionToNodes(unit);
    EXPECT_EQ(nodes[l.NodeOfDecision(i)], 1.0) << "decision " << i;
    EXPECT_EQ(l.NodesToDecision(nodes), unit) << "decision " << i;
  }
  EXPECT_THAT([&] { l.NodesToDecision(Eigen::VectorXd::Zero(l.NodeCount() + 1)); },
              ::testing::Throws<std::logic_error>());
}

TEST_P(NodalLayoutTest, BuildThroughTheInterfaceInterpolatesTheNodesAndReusesItsWorkspace) {
  const NodalLayout& l = layout();
  std::mt19937_64 rng(5);
  const Eigen::VectorXd d1 = RandomDecision(&rng);
  const Eigen::VectorXd d2 = RandomDecision(&rng);
  const std::unique_ptr<LayoutWorkspace> workspace = l.MakeWorkspace();
  DriveFunction drive;
  l.Build(d1, workspace.get(), &drive);
  l.Build(d2, workspace.get(), &drive);  // reused storage gives the fresh result
  const DriveFunction fresh = l.Build(d2);
  const std::unique_ptr<NodalLayout> clone = l.Clone();
  const DriveFunction cloned = clone->Build(d2);
  const Eigen::VectorXd t = l.NodeTimes();
  const Eigen::VectorXd nodes = l.DecisionToNodes(d2);
  for (Eigen::Index i = 0; i < t.size(); ++i)
    EXPECT_NEAR(drive.Value(t[i]), nodes[i], kRoundOff) << "node " << i;
  for (int k = 0; k <= 50; ++k) {
    const double tk = l.StartTime() + (l.EndTime() - l.StartTime()) * k / 50.0;
    EXPECT_EQ(drive.Value(tk), fresh.Value(tk));
    EXPECT_EQ(cloned.Value(tk), fresh.Value(tk));
  }
}

TEST_P(NodalLayoutTest, ConstantDecisionIntegratesInClosedForm) {
  // Every interpolation reproduces a constant (the spline system has a zero right-hand side), so
  // integral = v (t - t0) and repeated integral = v (t - t0)^2 / 2, also beyond the last node.
  const NodalLayout& l = layout();
  const double v = 1.75;
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(l.DecisionSize(), v);
  for (const double t : EndTimes()) {
    const double tau = t - l.StartTime();
    EXPECT_NEAR(l.IntegralCoefficients(t).dot(d), v * tau, kRoundOff) << "t_end = " << t;
    EXPECT_NEAR(l.DoubleIntegralCoefficients(t).dot(d), 0.5 * v * tau * tau, kRoundOff)
        << "t_end = " << t;
  }
}

TEST_P(NodalLayoutTest, CoefficientsMatchSimpsonQuadratureOnRandomDecisions) {
  const NodalLayout& l = layout();
  std::mt19937_64 rng(2024);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd d = RandomDecision(&rng);
    const DriveFunction f = l.Build(d);
    for (const double t : EndTimes()) {
      EXPECT_NEAR(l.IntegralCoefficients(t).dot(d), testing::SimpsonIntegral(f, l.StartTime(), t),
                  kRoundOff)
          << "t_end = " << t;
      EXPECT_NEAR(l.DoubleIntegralCoefficients(t).dot(d),
                  testing::SimpsonDoubleIntegral(f, l.StartTime(), t), kSimpsonDouble)
          << "t_end = " << t;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, NodalLayoutTest, ::testing::ValuesIn(AllLayouts()),
                         [](const ::testing::TestParamInfo<NamedLayout>& param) {
                           return param.param.name;
                         });

TEST(NodalLayout, UniformRampIntegratesInClosedForm) {
  // f = alpha + beta (t - t0) at the nodes: linear interpolation and the natural spline both
  // reproduce the line, so integral = alpha tau + beta tau^2/2, repeated = alpha tau^2/2 + beta
  // tau^3/6.
  const double alpha = -0.4, beta = 0.9;
  for (const auto interpolation :
       {DriveInterpolation::kPiecewiseLinear, DriveInterpolation::kCubicSpline}) {
    const UniformLayout l = Uniform(interpolation, EndCondition::kNatural, EndCondition::kNatural);
    const Eigen::VectorXd t = l.NodeTimes();
    const Eigen::VectorXd d = alpha + beta * (t.array() - l.t_start);
    for (const double t_end : {0.9, 2.0, 3.75}) {
      const double tau = t_end - l.t_start;
      EXPECT_NEAR(l.IntegralCoefficients(t_end).dot(d), alpha * tau + beta * tau * tau / 2.0,
                  kRoundOff);
      EXPECT_NEAR(l.DoubleIntegralCoefficients(t_end).dot(d),
                  alpha * tau * tau / 2.0 + beta * tau * tau * tau / 6.0, kRoundOff);
    }
  }
}

TEST(NodalLayout, ThreePhaseTrapezoidIntegratesInClosedForm) {
  // Piecewise linear ramp 0 -> 1 over start-up (T1 = t_R - t_A), 1 in the steady phase, 1 -> 0 over
  // braking (T2 = t_B - t_H): F and G below are the exact integral and repeated integral.
  const ThreePhaseLayout l = Lift(DriveInterpolation::kPiecewiseLinear);
  Eigen::VectorXd d(l.DecisionSize());
  d << 0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 0.75, 0.5, 0.25, 0.0;
  const double ta = l.t_a, tr = l.t_r, th = l.t_h, tb = l.t_b, T1 = tr - ta, T2 = tb - th;
  auto F = [&](double t) {
    if (t <= tr) return (t - ta) * (t - ta) / (2 * T1);
    if (t <= th) return T1 / 2 + (t - tr);
    const double s = std::min(t, tb) - th;
    return T1 / 2 + (th - tr) + s - s * s / (2 * T2);
  };
  auto G = [&](double t) {
    if (t <= tr) return std::pow(t - ta, 3) / (6 * T1);
    if (t <= th) return T1 * T1 / 6 + T1 / 2 * (t - tr) + (t - tr) * (t - tr) / 2;
    const double g_h = T1 * T1 / 6 + T1 / 2 * (th - tr) + (th - tr) * (th - tr) / 2;
    const double s = std::min(t, tb) - th;
    const double g = g_h + F(th) * s + s * s / 2 - s * s * s / (6 * T2);
    return g + F(tb) * std::max(0.0, t - tb);  // held at 0 after t_B: G grows linearly
  };
  for (const double t : {1.2, 2.0, 3.3, 4.5, 5.1, 6.0, 6.7}) {
    EXPECT_NEAR(l.IntegralCoefficients(t).dot(d), F(t), kRoundOff) << "t_end = " << t;
    EXPECT_NEAR(l.DoubleIntegralCoefficients(t).dot(d), G(t), kRoundOff) << "t_end = " << t;
  }
}

TEST(NodalLayout, BuildRejectsAWorkspaceOfAnotherLayout) {
  const ThreePhaseLayout lift = Lift(DriveInterpolation::kPiecewiseLinear);
  const UniformLayout uniform =
      Uniform(DriveInterpolation::kPiecewiseLinear, EndCondition::kNatural, EndCondition::kNatural);
  const std::unique_ptr<LayoutWorkspace> wrong = uniform.MakeWorkspace();
  DriveFunction drive;
  const NodalLayout& l = lift;
  EXPECT_THAT([&] { l.Build(Eigen::VectorXd::Zero(l.DecisionSize()), wrong.get(), &drive); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("not a ThreePhaseWorkspace")));
  const std::unique_ptr<LayoutWorkspace> wrong_too = lift.MakeWorkspace();
  const NodalLayout& u = uniform;
  EXPECT_THAT([&] { u.Build(Eigen::VectorXd::Zero(u.DecisionSize()), wrong_too.get(), &drive); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("not a UniformWorkspace")));
}

TEST(NodalLayout, ValidateThrowsTheIsValidMessage) {
  ThreePhaseLayout lift = Lift(DriveInterpolation::kPiecewiseLinear);
  lift.n1 = 0;
  const NodalLayout& l = lift;
  EXPECT_THAT([&] { l.Validate(); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("n1 = 0")));
}

}  // namespace
}  // namespace rfekit::optim
