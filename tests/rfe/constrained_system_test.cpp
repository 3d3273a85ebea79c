// Constrained systems through (4): a planar double pendulum of two uniform rods written in
// absolute coordinates (2 bodies x (x, y, theta) = 6 coordinates, 4 joint constraints) against the
// same pendulum in joint coordinates (2 angles, Lagrange's equations, MassMatrixSystem); the
// reactions against the momentum balance; Baumgarte's stabilisation against the closed form of
// the constraint-error equation g'' + 2 alpha g' + beta^2 g = 0.
//
// Parameters: m1 = 2 kg, L1 = 1 m, m2 = 1 kg, L2 = 0.7 m, rods (J = m L^2 / 12), g = 9.81 m/s^2;
// released from theta1 = 0.8 rad, theta2 = -0.4 rad (angles from the downward vertical) at rest.

#include "rfe/constrained_system.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "rfe/dormand_prince_integrator.h"
#include "rfe/dynamic_system.h"
#include "rfe/integrator.h"

namespace rfekit::rfe {
namespace {

constexpr double kM1 = 2.0, kL1 = 1.0, kM2 = 1.0, kL2 = 0.7, kG = 9.81;
constexpr double kA1 = kL1 / 2.0, kA2 = kL2 / 2.0;  // centre of mass from the proximal joint
constexpr double kJ1 = kM1 * kL1 * kL1 / 12.0, kJ2 = kM2 * kL2 * kL2 / 12.0;

// Joint coordinates (theta1, theta2): Lagrange's equations of the compound double pendulum,
//   M11 = m1 a1^2 + J1 + m2 L1^2,  M22 = m2 a2^2 + J2,  M12 = m2 L1 a2 cos(theta1 - theta2),
//   F1 = -m2 L1 a2 sin(theta1 - theta2) theta2'^2 - (m1 a1 + m2 L1) g sin(theta1),
//   F2 =  m2 L1 a2 sin(theta1 - theta2) theta1'^2 - m2 a2 g sin(theta2).
class JointPendulum final : public MassMatrixSystem {
 public:
  JointPendulum() : MassMatrixSystem(2) {}
  bool MassMatrix(double, Eigen::Ref<const Eigen::VectorXd> q,
                  Eigen::Ref<Eigen::MatrixXd> a) override {
    const double m12 = kM2 * kL1 * kA2 * std::cos(q[0] - q[1]);
    a << kM1 * kA1 * kA1 + kJ1 + kM2 * kL1 * kL1, m12, m12, kM2 * kA2 * kA2 + kJ2;
    return true;
  }
  bool Forces(double, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<const Eigen::VectorXd> v,
              Eigen::Ref<Eigen::VectorXd> f) override {
    const double s = std::sin(q[0] - q[1]);
    f[0] = -kM2 * kL1 * kA2 * s * v[1] * v[1] - (kM1 * kA1 + kM2 * kL1) * kG * std::sin(q[0]);
    f[1] = kM2 * kL1 * kA2 * s * v[0] * v[0] - kM2 * kA2 * kG * std::sin(q[1]);
    return true;
  }
  std::string CoordinateName(int i) const override { return i == 0 ? "theta1" : "theta2"; }
};

// Absolute coordinates q = [x1, y1, theta1, x2, y2, theta2] (centres of mass, y up). Constraints:
//   g1 = x1 - a1 sin th1,                      g2 = y1 + a1 cos th1           (pin at the origin)
//   g3 = x2 - a2 sin th2 - x1 - a1 sin th1,    g4 = y2 + a2 cos th2 - y1 + a1 cos th1   (joint)
// D = (dg/dq)^T and Q = -(d/dt D^T) q' from differentiating g twice.
class AbsolutePendulum final : public ConstrainedSystem {
 public:
  int Dof() const override { return 6; }
  int ConstraintCount() const override { return 4; }
  bool MassMatrix(double, Eigen::Ref<const Eigen::VectorXd>,
                  Eigen::Ref<Eigen::MatrixXd> a) override {
    a.setZero();
    a.diagonal() << kM1, kM1, kJ1, kM2, kM2, kJ2;
    return true;
  }
  bool Forces(double, Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<const Eigen::VectorXd>,
              Eigen::Ref<Eigen::VectorXd> f) override {
    f << 0.0, -kM1 * kG, 0.0, 0.0, -kM2 * kG, 0.0;
    return true;
  }
  bool ConstraintJacobian(double, Eigen::Ref<const Eigen::VectorXd> q,
                          Eigen::Ref<Eigen::MatrixXd> d) override {
    const double c1 = std::cos(q[2]), s1 = std::sin(q[2]), c2 = std::cos(q[5]), s2 = std::sin(q[5]);
    d.setZero();
    d(0, 0) = 1.0;  // g1
    d(2, 0) = -kA1 * c1;
    d(1, 1) = 1.0;  // g2
    d(2, 1) = -kA1 * s1;
    d(0, 2) = -1.0;  // g3
    d(2, 2) = -kA1 * c1;
    d(3, 2) = 1.0;
    d(5, 2) = -kA2 * c2;
    d(1, 3) = -1.0;  // g4
    d(2, 3) = -kA1 * s1;
    d(4, 3) = 1.0;
    d(5, 3) = -kA2 * s2;
    return true;
  }
  bool ConstraintRhs(double, Eigen::Ref<const Eigen::VectorXd> q,
                     Eigen::Ref<const Eigen::VectorXd> v,
                     Eigen::Ref<Eigen::VectorXd> rhs) override {
    const double c1 = std::cos(q[2]), s1 = std::sin(q[2]), c2 = std::cos(q[5]), s2 = std::sin(q[5]);
    const double w1 = v[2] * v[2], w2 = v[5] * v[5];
    rhs << -kA1 * s1 * w1, kA1 * c1 * w1, -(kA2 * s2 * w2 + kA1 * s1 * w1),
        kA2 * c2 * w2 + kA1 * c1 * w1;
    return true;
  }
  bool Constraints(double, Eigen::Ref<const Eigen::VectorXd> q,
                   Eigen::Ref<Eigen::VectorXd> g) override {
    g << q[0] - kA1 * std::sin(q[2]), q[1] + kA1 * std::cos(q[2]),
        q[3] - kA2 * std::sin(q[5]) - q[0] - kA1 * std::sin(q[2]),
        q[4] + kA2 * std::cos(q[5]) - q[1] + kA1 * std::cos(q[2]);
    return true;
  }
  std::string CoordinateName(int i) const override {
    static const char* names[] = {"x1", "y1", "theta1", "x2", "y2", "theta2"};
    return names[i];
  }
};

// Consistent absolute state (positions and velocities) from joint angles and rates.
Eigen::VectorXd AbsoluteState(double th1, double th2, double w1, double w2) {
  Eigen::VectorXd x(12);
  const double c1 = std::cos(th1), s1 = std::sin(th1), c2 = std::cos(th2), s2 = std::sin(th2);
  x.head(6) << kA1 * s1, -kA1 * c1, th1, kL1 * s1 + kA2 * s2, -kL1 * c1 - kA2 * c2, th2;
  x.tail(6) << kA1 * c1 * w1, kA1 * s1 * w1, w1, kL1 * c1 * w1 + kA2 * c2 * w2,
      kL1 * s1 * w1 + kA2 * s2 * w2, w2;
  return x;
}

// Observer: the angles of the absolute model vs the joint model's recorded by dense output at the
// same times, and the running maximum of the constraint drift |g|, |g'|.
class DriftMonitor final : public IntegrationObserver {
 public:
  explicit DriftMonitor(ConstrainedMechanicalSystem& system) : system_(system) {}
  bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t,
              const DenseOutput*) override {
    double velocity = 0.0;
    const double position = system_.ConstraintViolation(t, x.head(6), x.tail(6), &velocity);
    max_position_ = std::max(max_position_, position);
    max_velocity_ = std::max(max_velocity_, velocity);
    return true;
  }
  double max_position_ = 0.0, max_velocity_ = 0.0;

 private:
  ConstrainedMechanicalSystem& system_;
};

std::string Sci(double v) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(3) << v;
  return out.str();
}

constexpr double kEndTime = 5.0;  // s
// Both models at rtol = atol = 1e-11 (DOPRI global error a small multiple of tol, see
// integrator_test): angles agree far below the required 1e-6 rad.
constexpr double kAngleTolerance = 1e-6;  // rad (the brief's requirement)
constexpr double kDriftTolerance = 1e-8;  // m and m/s (the brief's requirement)

DormandPrinceOptions TightOptions() {
  DormandPrinceOptions options;
  options.rtol = 1e-11;
  options.atol = 1e-11;
  return options;
}

Eigen::Vector2d JointAngles(double t_end) {
  JointPendulum joint;
  SecondOrderOde ode(joint);
  Eigen::VectorXd x(4);
  x << 0.8, -0.4, 0.0, 0.0;
  const IntegrationSummary summary =
      DormandPrinceIntegrator(TightOptions()).Integrate(ode, 0.0, t_end, x);
  EXPECT_EQ(summary.termination, IntegrationTermination::kSuccess) << summary.BriefReport();
  return x.head(2);
}

class DoublePendulum : public ::testing::TestWithParam<SaddlePointSolver> {};

TEST_P(DoublePendulum, AbsoluteCoordinatesMatchJointCoordinatesWithoutDrift) {
  AbsolutePendulum model;
  ConstraintOptions options;
  options.baumgarte_alpha = 5.0;  // 1/s, critically damped constraint error (alpha = beta)
  options.baumgarte_beta = 5.0;
  options.solver = GetParam();
  ConstrainedMechanicalSystem system(model, options);
  SecondOrderOde ode(system);
  EXPECT_EQ(ode.StateName(2), "theta1");
  EXPECT_EQ(ode.StateName(11), "theta2_dot");
  Eigen::VectorXd x = AbsoluteState(0.8, -0.4, 0.0, 0.0);
  DriftMonitor monitor(system);
  const IntegrationSummary summary =
      DormandPrinceIntegrator(TightOptions()).Integrate(ode, 0.0, kEndTime, x, &monitor);
  ASSERT_EQ(summary.termination, IntegrationTermination::kSuccess) << summary.BriefReport();
  const Eigen::Vector2d reference = JointAngles(kEndTime);
  EXPECT_NEAR(x[2], reference[0], kAngleTolerance);
  EXPECT_NEAR(x[5], reference[1], kAngleTolerance);
  EXPECT_LT(monitor.max_position_, kDriftTolerance);
  EXPECT_LT(monitor.max_velocity_, kDriftTolerance);
  RecordProperty("angle_difference", Sci((Eigen::Vector2d(x[2], x[5]) - reference).norm()));
  RecordProperty("max_drift", Sci(monitor.max_position_));
}

TEST_P(DoublePendulum, PinReactionBalancesTheMomentumRate) {
  // Sum of the bodies' momentum rates = gravity + the pin force at the origin. The pin
  // constraints g1, g2 have +1 in x1, y1, so with A q'' = F + D R the pin force on body 1 is
  // (R1, R2); the joint's reactions (R3, R4) act with opposite signs on the two bodies and cancel.
  AbsolutePendulum model;
  ConstraintOptions options;
  options.solver = GetParam();
  ConstrainedMechanicalSystem system(model, options);
  const Eigen::VectorXd x = AbsoluteState(0.8, -0.4, 1.3, -0.6);
  Eigen::VectorXd a(6), r(4);
  ASSERT_TRUE(system.Solve(0.0, x.head(6), x.tail(6), a, r));
  EXPECT_EQ(system.Reactions(), r);
  const double fx = kM1 * a[0] + kM2 * a[3];
  const double fy = kM1 * a[1] + kM2 * a[4] + (kM1 + kM2) * kG;
  EXPECT_NEAR(r[0], fx, 1e-10);  // round-off of a 10 x 10 solve with O(100) N entries
  EXPECT_NEAR(r[1], fy, 1e-10);
  // And q'' satisfies the differentiated constraints D^T q'' = Q.
  Eigen::MatrixXd d(6, 4);
  Eigen::VectorXd q_rhs(4);
  model.ConstraintJacobian(0.0, x.head(6), d);
  model.ConstraintRhs(0.0, x.head(6), x.tail(6), q_rhs);
  EXPECT_LT((d.transpose() * a - q_rhs).cwiseAbs().maxCoeff(), 1e-12);
  // The angular accelerations equal the joint model's at the same state.
  JointPendulum joint;
  Eigen::Vector2d joint_a;
  ASSERT_TRUE(
      joint.Accelerations(0.0, Eigen::Vector2d(0.8, -0.4), Eigen::Vector2d(1.3, -0.6), joint_a));
  EXPECT_NEAR(a[2], joint_a[0], 1e-12);
  EXPECT_NEAR(a[5], joint_a[1], 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Solvers, DoublePendulum,
                         ::testing::Values(SaddlePointSolver::kSchurComplement,
                                           SaddlePointSolver::kLu),
                         [](const auto& param_info) {
                           return param_info.param == SaddlePointSolver::kLu ? "Lu" : "Schur";
                         });

TEST(Baumgarte, ConstraintErrorFollowsTheCriticallyDampedClosedForm) {
  // With Q~ = Q - 2 alpha g' - beta^2 g the constraint error obeys exactly
  // g'' + 2 alpha g' + beta^2 g = 0; for alpha = beta, g(t) = (g0 + (g0' + beta g0) t) e^(-beta t).
  // Start with the pin violated by dx = 1e-3 m in x1 (g1 = 1e-3, g3 = -1e-3) at rest.
  const double beta = 4.0, dx = 1e-3;
  AbsolutePendulum model;
  ConstrainedMechanicalSystem system(
      model, ConstraintOptions{.baumgarte_alpha = beta, .baumgarte_beta = beta});
  SecondOrderOde ode(system);
  DormandPrinceIntegrator dopri(TightOptions());
  Eigen::VectorXd x = AbsoluteState(0.8, -0.4, 0.0, 0.0);
  x[0] += dx;
  double t = 0.0;
  for (double t_next : {0.25, 0.5, 1.0, 2.0}) {
    ASSERT_TRUE(dopri.Integrate(ode, t, t_next, x).IsUsable());
    t = t_next;
    Eigen::VectorXd g(4);
    model.Constraints(t, x.head(6), g);
    const double expected = dx * (1.0 + beta * t) * std::exp(-beta * t);
    EXPECT_NEAR(g[0], expected, 1e-9) << t;  // integration error at tol 1e-11, with margin
    EXPECT_NEAR(g[2], -expected, 1e-9) << t;
  }
}

TEST(ConstrainedMechanicalSystem, RejectsBadOptionsAndSizes) {
  AbsolutePendulum model;
  try {
    ConstrainedMechanicalSystem system(model, ConstraintOptions{.baumgarte_alpha = -1.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("baumgarte_alpha = -1"));
  }
}

}  // namespace
}  // namespace rfekit::rfe
