// DriveParameterisation: channels of different layouts stacked into one decision, linear conditions
// imposed exactly by elimination (checked by quadrature of the built drives, independently of the
// coefficient vectors), the one-condition path bit-identical to LinearElimination, and the
// bookkeeping (names, bounds, constraint values, error messages).
//
// The k = 2 case is "end at rest at a target angle" for a prescribed slewing acceleration
// gamma''(t) on [t_0, t_1] with gamma'(t_0) = omega_0, gamma(t_0) = gamma_0:
//   gamma'(t_1) = omega_0 + integral gamma'' dt = 0,
//   gamma(t_1)  = gamma_0 + omega_0 (t_1 - t_0) + double integral of gamma'' = gamma_target.
#include "optim/drive_parameterisation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "optim/linear_elimination.h"
#include "optim/three_phase_layout.h"
#include "optim/uniform_layout.h"
#include "tests/optim/quadrature.h"

namespace rfekit::optim {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A condition c . x = rhs after elimination: round-off of a sum of ~15 products of order 1..10.
constexpr double kRoundOff = 1e-12;
// Simpson on the quartic integrand of the repeated integral (tests/optim/quadrature.h; bound there
// and in nodal_layout_test.cpp): < 1e-11 for these drives.
constexpr double kSimpsonDouble = 1e-11;

ThreePhaseLayout Lift(DriveInterpolation interpolation) {
  ThreePhaseLayout l;
  l.t_a = 0.5;
  l.t_r = 2.0;
  l.t_h = 4.5;
  l.t_b = 6.0;
  l.n1 = 3;
  l.n2 = 4;
  l.interpolation = interpolation;
  return l;
}

UniformLayout Slew(DriveInterpolation interpolation) {
  UniformLayout l;
  l.t_start = 0.5;
  l.t_end = 5.5;
  l.intervals = 5;
  l.interpolation = interpolation;
  return l;
}

// Channel 0 "torque" (three-phase, 8 decisions), channel 1 "gamma_ddot" (uniform, 6 decisions).
DriveParameterisation TwoChannels(
    DriveInterpolation interpolation = DriveInterpolation::kCubicSpline) {
  DriveParameterisation p;
  p.AddChannel(
      {"torque", "m_N g r_b", std::make_shared<ThreePhaseLayout>(Lift(interpolation)), 0.2, 1.8});
  p.AddChannel(
      {"gamma_ddot", "rad/s^2", std::make_shared<UniformLayout>(Slew(interpolation)), -0.5, 0.5});
  return p;
}

Eigen::VectorXd Random(int n, std::uint64_t seed, double lo = -0.4, double hi = 0.4) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

constexpr double kOmega0 = 0.12;  // gamma'(t_0) [rad/s]
constexpr double kGamma0 = 0.0;   // gamma(t_0) [rad]
constexpr double kTarget = 0.9;   // gamma(t_1) [rad]

// The two slewing conditions on channel 1, eliminating its last two nodal values.
void AddRestAtTarget(DriveParameterisation* p) {
  const int k = p->ChannelIndex("gamma_ddot");
  const UniformLayout& slew = dynamic_cast<const UniformLayout&>(*p->channel(k).layout);
  const double t1 = slew.t_end;
  p->AddCondition({"slew at rest at t_1", p->ChannelRow(k, slew.IntegralCoefficients(t1)), -kOmega0,
                   p->Offset(k) + slew.DecisionSize() - 1});
  p->AddCondition(
      {"slew at the target angle", p->ChannelRow(k, slew.DoubleIntegralCoefficients(t1)),
       kTarget - kGamma0 - kOmega0 * (t1 - slew.t_start), p->Offset(k) + slew.DecisionSize() - 2});
}

TEST(DriveParameterisation, StacksChannelsOfDifferentLayouts) {
  DriveParameterisation p = TwoChannels();
  EXPECT_EQ(p.ChannelCount(), 2);
  EXPECT_EQ(p.Offset(0), 0);
  EXPECT_EQ(p.Offset(1), 8);
  EXPECT_EQ(p.FullSize(), 14);
  EXPECT_EQ(p.FreeSize(), 14);
  EXPECT_EQ(p.ChannelIndex("gamma_ddot"), 1);
  EXPECT_EQ(p.channel(1).unit, "rad/s^2");
  EXPECT_THAT([&] { p.ChannelIndex("alpha"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("no channel 'alpha'; the channels are: torque gamma_ddot")));
  AddRestAtTarget(&p);
  EXPECT_EQ(p.ConditionCount(), 2);
  EXPECT_EQ(p.FreeSize(), 12);
  const Eigen::VectorXd full = Eigen::VectorXd::LinSpaced(14, 0.0, 13.0);
  EXPECT_EQ(p.ChannelDecision(1, full), Eigen::VectorXd::LinSpaced(6, 8.0, 13.0));
  Eigen::VectorXd row = Eigen::VectorXd::Zero(14);
  row.segment(8, 6).setOnes();
  EXPECT_EQ(p.ChannelRow(1, Eigen::VectorXd::Ones(6)), row);
}

TEST(DriveParameterisation, OneConditionIsBitIdenticalToLinearElimination) {
  // The drum stop of the acceleration variant (eq. 19): alpha'(t_A) + integral alpha'' = 0.
  for (const auto interpolation :
       {DriveInterpolation::kPiecewiseLinear, DriveInterpolation::kCubicSpline}) {
    const ThreePhaseLayout lift = Lift(interpolation);
    DriveParameterisation one;
    one.AddChannel({"alpha_ddot", "rad/s^2", std::make_shared<ThreePhaseLayout>(lift), -2.0, 2.0});
    one.AddCondition(
        {"drum at rest at t_B", lift.IntegralCoefficients(), -0.3, lift.DecisionSize() - 1});
    const LinearElimination elimination(lift.IntegralCoefficients(), -0.3, lift.DecisionSize() - 1);
    // The same condition embedded in two channels (zeros on the torque channel).
    DriveParameterisation two = TwoChannels(interpolation);
    const Eigen::VectorXd row = two.ChannelRow(0, lift.IntegralCoefficients());
    two.AddCondition({"drum at rest at t_B", row, -0.3, 3});
    const LinearElimination elimination_two(row, -0.3, 3);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const Eigen::VectorXd free = Random(one.FreeSize(), seed);
      const Eigen::VectorXd a = one.Expand(free);
      const Eigen::VectorXd b = elimination.Expand(free);
      for (Eigen::Index i = 0; i < a.size(); ++i)
        EXPECT_EQ(a[i], b[i]) << "entry " << i << ", seed " << seed;
      const Eigen::VectorXd free_two = Random(two.FreeSize(), seed);
      const Eigen::VectorXd c = two.Expand(free_two);
      const Eigen::VectorXd d = elimination_two.Expand(free_two);
      for (Eigen::Index i = 0; i < c.size(); ++i)
        EXPECT_EQ(c[i], d[i]) << "entry " << i << ", seed " << seed;
    }
  }
}

TEST(DriveParameterisation, ExpandSatisfiesOneConditionByQuadrature) {
  for (const auto interpolation :
       {DriveInterpolation::kPiecewiseLinear, DriveInterpolation::kCubicSpline}) {
    DriveParameterisation p = TwoChannels(interpolation);
    const UniformLayout slew = Slew(interpolation);
    p.AddCondition({"slew at rest at t_1", p.ChannelRow(1, slew.IntegralCoefficients(slew.t_end)),
                    -kOmega0, 10});
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Eigen::VectorXd full = p.Expand(Random(p.FreeSize(), seed));
      const std::vector<DriveFunction> drives = p.Build(full);
      EXPECT_NEAR(kOmega0 + testing::SimpsonIntegral(drives[1], slew.t_start, slew.t_end), 0.0,
                  kRoundOff);
    }
  }
}

TEST(DriveParameterisation, ExpandSatisfiesTwoConditionsEndAtRestAtATargetAngle) {
  for (const auto interpolation :
       {DriveInterpolation::kPiecewiseLinear, DriveInterpolation::kCubicSpline}) {
    DriveParameterisation p = TwoChannels(interpolation);
    AddRestAtTarget(&p);
    const UniformLayout slew = Slew(interpolation);
    const double t0 = slew.t_start, t1 = slew.t_end;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Eigen::VectorXd full = p.Expand(Random(p.FreeSize(), seed));
      for (int j = 0; j < p.ConditionCount(); ++j) {
        const auto& cond = p.condition(j);
        const double scale = 1.0 + (cond.coefficients.array() * full.array()).abs().sum();
        EXPECT_NEAR(cond.coefficients.dot(full), cond.rhs, kRoundOff * scale) << cond.name;
      }
      const std::vector<DriveFunction> drives = p.Build(full);
      const double omega_1 = kOmega0 + testing::SimpsonIntegral(drives[1], t0, t1);
      const double gamma_1 =
          kGamma0 + kOmega0 * (t1 - t0) + testing::SimpsonDoubleIntegral(drives[1], t0, t1);
      EXPECT_NEAR(omega_1, 0.0, kRoundOff) << "seed " << seed;
      EXPECT_NEAR(gamma_1, kTarget, kSimpsonDouble) << "seed " << seed;
    }
  }
}

TEST(DriveParameterisation, ExpandInvertsReduceOnDecisionsThatSatisfyTheConditions) {
  // A full decision drawn first, the right-hand sides set from it: Expand(Reduce(full)) must give
  // it back, for one, two and three conditions (the third on the torque channel).
  const Eigen::VectorXd full = Random(14, 99);
  const ThreePhaseLayout lift = Lift(DriveInterpolation::kCubicSpline);
  const UniformLayout slew = Slew(DriveInterpolation::kCubicSpline);
  DriveParameterisation p = TwoChannels();
  const Eigen::VectorXd rows[3] = {p.ChannelRow(1, slew.IntegralCoefficients(slew.t_end)),
                                   p.ChannelRow(1, slew.DoubleIntegralCoefficients(slew.t_end)),
                                   p.ChannelRow(0, lift.IntegralCoefficients(lift.t_b))};
  const int eliminated[3] = {13, 12, 0};
  for (int k = 0; k < 3; ++k) {
    p.AddCondition({"condition " + std::to_string(k), rows[k], rows[k].dot(full), eliminated[k]});
    const Eigen::VectorXd free = p.Reduce(full);
    ASSERT_EQ(free.size(), 14 - (k + 1));
    const Eigen::VectorXd back = p.Expand(free);
    for (Eigen::Index i = 0; i < full.size(); ++i) {
      EXPECT_NEAR(back[i], full[i], kRoundOff)
          << "entry " << i << " with " << k + 1 << " conditions";
    }
  }
}

TEST(DriveParameterisation, BuildGivesTheLayoutsFunctionsOfEachSlice) {
  const DriveParameterisation p = TwoChannels();
  const ThreePhaseLayout lift = Lift(DriveInterpolation::kCubicSpline);
  const UniformLayout slew = Slew(DriveInterpolation::kCubicSpline);
  DriveParameterisation::Workspace workspace = p.MakeWorkspace();
  std::vector<DriveFunction> drives(2);
  p.Build(Random(14, 3), &workspace, drives);  // sizes the storage; the second call reuses it
  const Eigen::VectorXd full = Random(14, 4);
  p.Build(full, &workspace, drives);
  const DriveFunction torque = lift.Build(full.head(8));
  const DriveFunction gamma_ddot = slew.Build(full.tail(6));
  EXPECT_EQ(drives[0].Times(), torque.Times());
  EXPECT_EQ(drives[1].Times(), gamma_ddot.Times());
  for (int k = 0; k <= 120; ++k) {
    const double t = 0.5 + 5.5 * k / 120.0;
    EXPECT_EQ(drives[0].Value(t), torque.Value(t)) << "t = " << t;
    EXPECT_EQ(drives[0].Integral(t), torque.Integral(t)) << "t = " << t;
    EXPECT_EQ(drives[1].Value(t), gamma_ddot.Value(t)) << "t = " << t;
  }
  std::vector<DriveFunction> one(1);
  EXPECT_THAT([&] { p.Build(full, &workspace, one); },
              ThrowsMessage<std::logic_error>(  // a size invariant, not bad input
                  HasSubstr("1 drives and 2 layout workspaces for 2 channels")));
}

TEST(DriveParameterisation, FreeVariablesAreNamedByChannelNodeAndTime) {
  DriveParameterisation p = TwoChannels();
  p.AddCondition(
      {"torque mean", p.ChannelRow(0, Eigen::VectorXd::Ones(8)), 8.0, 4});  // node 5 of the torque
  AddRestAtTarget(&p);                                                      // gamma_ddot nodes 4, 5
  const std::vector<Variable> v = p.FreeVariables();
  ASSERT_EQ(v.size(), 11u);
  // Torque: decisions 0..3 are nodes 0..3 at 0.5 + 0.5 i; decision 4 (node 5, t_H + 0.375) is
  // eliminated; decisions 5..7 are nodes 6..8 at 4.5 + 0.375 j, j = 2..4.
  const std::vector<std::string> expected = {
      "torque_0(t=0.500)",     "torque_1(t=1.000)",     "torque_2(t=1.500)",
      "torque_3(t=2.000)",     "torque_6(t=5.250)",     "torque_7(t=5.625)",
      "torque_8(t=6.000)",     "gamma_ddot_0(t=0.500)", "gamma_ddot_1(t=1.500)",
      "gamma_ddot_2(t=2.500)", "gamma_ddot_3(t=3.500)"};
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(v[i].name, expected[i]);
    EXPECT_EQ(v[i].lower, i < 7 ? 0.2 : -0.5) << v[i].name;
    EXPECT_EQ(v[i].upper, i < 7 ? 1.8 : 0.5) << v[i].name;
    EXPECT_EQ(v[i].scale, 0.0);
  }
}

TEST(DriveParameterisation, EliminatedBoundsAreTwoInequalitiesPerCondition) {
  DriveParameterisation p = TwoChannels();
  p.AddCondition({"torque mean", p.ChannelRow(0, Eigen::VectorXd::Ones(8)), 8.0, 4});
  AddRestAtTarget(&p);
  const std::vector<Constraint> c = p.EliminatedBoundConstraints(0.05, 50.0);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_EQ(c[0].name, "torque mean: upper");
  EXPECT_EQ(c[1].name, "torque mean: lower");
  EXPECT_EQ(c[5].name, "slew at the target angle: lower");
  EXPECT_DOUBLE_EQ(c[0].scale, 0.05 * 1.6);  // torque range
  EXPECT_DOUBLE_EQ(c[2].scale, 0.05 * 1.0);  // gamma_ddot range
  EXPECT_EQ(c[3].weight, 50.0);
  EXPECT_EQ(c[3].tolerance, 0.0);
  Eigen::VectorXd full = Eigen::VectorXd::Constant(14, 0.0);
  full[4] = 2.0;    // above the torque's upper bound 1.8 by 0.2
  full[13] = -0.1;  // inside [-0.5, 0.5]
  full[12] = -0.7;  // below the lower bound -0.5 by 0.2
  Eigen::VectorXd g(6);
  p.EliminatedBoundValues(full, g);
  EXPECT_NEAR(g[0], 0.2, kRoundOff);   // x_e - upper > 0: violated
  EXPECT_NEAR(g[1], -1.8, kRoundOff);  // lower - x_e < 0
  EXPECT_NEAR(g[2], -0.6, kRoundOff);  // condition 1 eliminates entry 13
  EXPECT_NEAR(g[3], -0.4, kRoundOff);
  EXPECT_NEAR(g[4], -1.2, kRoundOff);  // condition 2 eliminates entry 12
  EXPECT_NEAR(g[5], 0.2, kRoundOff);   // lower - x_e > 0: violated
  Eigen::VectorXd short_g(5);
  EXPECT_THAT([&] { p.EliminatedBoundValues(full, short_g); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("expected 2 * ConditionCount() = 6")));
  EXPECT_THAT([&] { p.EliminatedBoundConstraints(0.0, 1.0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("scale_fraction = 0")));
}

TEST(DriveParameterisation, RejectsBadConditions) {
  DriveParameterisation p = TwoChannels();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(14);
  EXPECT_THAT(
      [&] {
        p.AddCondition({"short", Eigen::VectorXd::Ones(8), 0.0, 0});
      },
      ThrowsMessage<std::invalid_argument>(
          HasSubstr("condition 0 'short': coefficients have 8 entries, the full decision has 14")));
  EXPECT_THAT(
      [&] {
        p.AddCondition({"far", ones, 0.0, 14});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("eliminated index 14 outside 0..13")));
  Eigen::VectorXd zero_pivot = ones;
  zero_pivot[3] = 0.0;
  EXPECT_THAT(
      [&] {
        p.AddCondition({"zero pivot", zero_pivot, 0.0, 3});
      },
      ThrowsMessage<std::invalid_argument>(
          HasSubstr("c[3] = 0 of the eliminated entry is (close to) zero, "
                    "the entry cannot be solved for")));
  p.AddCondition({"first", ones, 1.0, 2});
  EXPECT_THAT(
      [&] {
        p.AddCondition({"second", ones, 2.0, 2});
      },
      ThrowsMessage<std::invalid_argument>(
          HasSubstr("eliminated index 2 is already solved from condition 0 'first'")));
  // Proportional on the eliminated entries 2 and 5: the 2 x 2 system is singular.
  Eigen::VectorXd twice = 2.0 * ones;
  twice[0] = 7.0;
  EXPECT_THAT(
      [&] {
        p.AddCondition({"singular", twice, 2.0, 5});
      },
      ThrowsMessage<std::invalid_argument>(
          HasSubstr("system of the 2 eliminated entries is singular")));
  EXPECT_EQ(p.ConditionCount(), 1);  // the rejected conditions left no trace
  EXPECT_EQ(p.FreeSize(), 13);
  EXPECT_THAT(
      [&] {
        p.AddChannel({"late", "1", std::make_shared<UniformLayout>(), 0.0, 1.0});
      },
      ThrowsMessage<std::logic_error>(HasSubstr("add every channel before the first condition")));
}

TEST(DriveParameterisation, RejectsBadChannels) {
  DriveParameterisation p = TwoChannels();
  EXPECT_THAT(
      [&] {
        p.AddChannel({"torque", "1", std::make_shared<UniformLayout>(), 0.0, 1.0});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("'torque': name already used by channel 0")));
  EXPECT_THAT(
      [&] {
        p.AddChannel({"beta", "1", nullptr, 0.0, 1.0});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("channel 2 'beta': no layout")));
  EXPECT_THAT(
      [&] {
        p.AddChannel({"beta", "1", std::make_shared<UniformLayout>(), 1.0, 1.0});
      },
      ThrowsMessage<std::invalid_argument>(
          HasSubstr("bounds [1, 1] must be finite with lower < upper")));
  UniformLayout bad;
  bad.intervals = 0;
  EXPECT_THAT(
      [&] {
        p.AddChannel({"beta", "1", std::make_shared<UniformLayout>(bad), 0.0, 1.0});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("intervals = 0")));
  EXPECT_EQ(p.ChannelCount(), 2);
  EXPECT_EQ(p.FullSize(), 14);
}

TEST(DriveParameterisation, KeepsAPrivateCopyOfEachLayout) {
  auto slew = std::make_shared<UniformLayout>(Slew(DriveInterpolation::kPiecewiseLinear));
  DriveParameterisation p;
  p.AddChannel({"gamma_ddot", "rad/s^2", slew, -1.0, 1.0});
  slew->intervals = 9;  // the caller's layout changes; the parameterisation's does not
  EXPECT_EQ(p.FullSize(), 6);
  EXPECT_EQ(p.channel(0).layout->DecisionSize(), 6);
}

}  // namespace
}  // namespace rfekit::optim
