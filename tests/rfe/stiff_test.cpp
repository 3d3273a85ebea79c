// A stiff problem: a chain of N = 50 unit masses. Mass 1 hangs on the wall by a soft spring
// k_soft = 1 N/m; neighbouring masses are joined by springs k_stiff = 1e6 k_soft, with
// stiffness-proportional damping C = beta K (beta = 1e-4 s, as RFE sdes are damped: d = beta c).
// The chain then moves almost as one rigid body of 50 kg on the soft spring: the slow mode
// omega_1 ~ sqrt(k_soft / 50 kg) = 0.141 rad/s carries the motion, while the internal modes reach
// omega_max ~ 2 sqrt(k_stiff / 1 kg) = 2000 rad/s (zeta = beta omega / 2 <= 0.1, so every
// eigenvalue of the first-order system has modulus omega and RK4 needs h <= 2.785 / omega_max).
// Released at rest in the slow mode's shape (largest displacement 1 m): the stiff modes are present
// but not excited, which is what makes a problem stiff rather than merely fast. (Released from a
// uniform displacement instead, the internal modes carry ~1e-6 m, above the tolerances, so any
// integrator must resolve them and CVODE needs ~40000 steps.)
//
// Reference: the modal closed form. M = I, so K = V diag(omega^2) V^T (Eigen's
// SelfAdjointEigenSolver) and each modal coordinate p = V^T x obeys p'' + beta omega^2 p' +
// omega^2 p = 0 (an underdamped oscillator, closed form). Expected: CVODE (BDF) matches it to
// 1e-6 relative with at least 100 x fewer steps than RK4 needs for stability alone.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "rfe/cvode_integrator.h"
#include "rfe/dynamic_system.h"
#include "rfe/rk4_integrator.h"

namespace rfekit::rfe {
namespace {

constexpr int kMasses = 50;
constexpr double kSoft = 1.0;            // N/m
constexpr double kStiff = 1e6;           // N/m, 1e6 times the softest
constexpr double kBeta = 1e-4;           // s, C = beta K
constexpr double kEndTime = 20.0;        // s, about 0.45 of the slow period (44 s)
constexpr double kRk4Stability = 2.785;  // RK4's stability limit on the negative real axis

Eigen::MatrixXd ChainStiffness() {
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(kMasses, kMasses);
  k(0, 0) += kSoft;  // wall spring
  for (int i = 0; i + 1 < kMasses; ++i) {
    k(i, i) += kStiff;
    k(i + 1, i + 1) += kStiff;
    k(i, i + 1) -= kStiff;
    k(i + 1, i) -= kStiff;
  }
  return k;
}

// x = [u; u'] (m, m/s); u'' = -K u - beta K u'. RHS and analytic Jacobian, no allocation.
class SpringChain final : public OdeSystem {
 public:
  SpringChain() : k_(ChainStiffness()) {}
  int StateSize() const override { return 2 * kMasses; }
  bool Derivative(double, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    // Tridiagonal product written out: the dense K would cost 2500 flops per evaluation.
    const auto u = x.head(kMasses);
    const auto v = x.tail(kMasses);
    xdot.head(kMasses) = v;
    for (int i = 0; i < kMasses; ++i) {
      const double s_i = u[i] + kBeta * v[i];  // spring and damper act on u + beta u'
      double f = i == 0 ? -kSoft * s_i : -kStiff * (s_i - (u[i - 1] + kBeta * v[i - 1]));
      if (i + 1 < kMasses) f -= kStiff * (s_i - (u[i + 1] + kBeta * v[i + 1]));
      xdot[kMasses + i] = f;  // unit masses
    }
    return true;
  }
  bool HasJacobian() const override { return true; }
  bool Jacobian(double, Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<Eigen::MatrixXd> j) override {
    j.setZero();
    j.topRightCorner(kMasses, kMasses).setIdentity();
    j.bottomLeftCorner(kMasses, kMasses) = -k_;
    j.bottomRightCorner(kMasses, kMasses) = -kBeta * k_;
    return true;
  }
  const Eigen::MatrixXd& K() const { return k_; }

 private:
  Eigen::MatrixXd k_;
};

struct Modal {
  Eigen::VectorXd omega;  // rad/s, ascending
  Eigen::MatrixXd modes;  // orthonormal columns (M = I)
};

Modal ChainModes() {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(ChainStiffness());
  return {eig.eigenvalues().cwiseSqrt(), eig.eigenvectors()};
}

// Closed form of p'' + 2 sigma p' + w^2 p = 0 (sigma = beta w^2 / 2) for each mode: underdamped
// (sigma < w) e^(-sigma t) (p0 cos wd t + (q0 + sigma p0) / wd sin wd t), overdamped
// A e^(r+ t) + B e^(r- t) with r+- = -sigma +- sqrt(sigma^2 - w^2) (r+ in the cancellation-free
// form -w^2 / (sigma + sqrt(sigma^2 - w^2))).
Eigen::VectorXd ReferenceState(const Modal& modal, const Eigen::VectorXd& x0, double t) {
  const Eigen::VectorXd p0 = modal.modes.transpose() * x0.head(kMasses);
  const Eigen::VectorXd q0 = modal.modes.transpose() * x0.tail(kMasses);
  Eigen::VectorXd p(kMasses), q(kMasses);
  for (int i = 0; i < kMasses; ++i) {
    const double w = modal.omega[i], sigma = 0.5 * kBeta * w * w;
    if (sigma < w) {
      const double wd = std::sqrt(w * w - sigma * sigma);
      const double b = (q0[i] + sigma * p0[i]) / wd;
      const double e = std::exp(-sigma * t), c = std::cos(wd * t), s = std::sin(wd * t);
      p[i] = e * (p0[i] * c + b * s);
      q[i] = -sigma * p[i] + e * wd * (-p0[i] * s + b * c);
    } else {
      const double root = std::sqrt(sigma * sigma - w * w);
      const double r_plus = -w * w / (sigma + root), r_minus = -sigma - root;
      const double a = (q0[i] - r_minus * p0[i]) / (r_plus - r_minus), b = p0[i] - a;
      p[i] = a * std::exp(r_plus * t) + b * std::exp(r_minus * t);
      q[i] = a * r_plus * std::exp(r_plus * t) + b * r_minus * std::exp(r_minus * t);
    }
  }
  Eigen::VectorXd x(2 * kMasses);
  x << modal.modes * p, modal.modes * q;
  return x;
}

// At rest in the slow mode's shape, scaled to a largest displacement of 1 m.
Eigen::VectorXd InitialState() {
  const Modal modal = ChainModes();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * kMasses);
  x.head(kMasses) = modal.modes.col(0) / modal.modes.col(0).cwiseAbs().maxCoeff();
  return x;
}

TEST(StiffChain, ModalReferenceIsTheSlowMode) {
  // Sanity of the layout: omega_1 = sqrt(k_soft / 50 kg) to O(k_soft / k_stiff), omega_max near
  // 2 sqrt(k_stiff), and the slow mode is nearly a rigid translation (all masses within 0.1 %).
  const Modal modal = ChainModes();
  EXPECT_NEAR(modal.omega[0], std::sqrt(kSoft / kMasses), 1e-4);
  EXPECT_NEAR(modal.omega[kMasses - 1], 2.0 * std::sqrt(kStiff), 2.0);
  const Eigen::VectorXd u0 = InitialState().head(kMasses);
  EXPECT_GT(u0.minCoeff(), 0.999);
}

// Relative accuracy required by the brief, against the state's scale (1 m initially).
constexpr double kRelativeTolerance = 1e-6;
// "At least 100 x fewer steps than RK4 needs for stability".
constexpr double kStepAdvantage = 100.0;

TEST(StiffChain, CvodeMatchesTheModalClosedFormWithFarFewerStepsThanRk4) {
  const Modal modal = ChainModes();
  const double omega_max = modal.omega[kMasses - 1];
  const double rk4_steps = std::ceil(kEndTime / (kRk4Stability / omega_max));
  const Eigen::VectorXd reference = ReferenceState(modal, InitialState(), kEndTime);
  const double scale = InitialState().cwiseAbs().maxCoeff();
  SpringChain chain;
  for (CvodeJacobian jacobian : {CvodeJacobian::kDifferenceQuotient, CvodeJacobian::kSystem}) {
    CvodeOptions options;
    options.rtol = 1e-8;  // BDF's global error is ~10 rtol here; 1e-8 leaves the margin to 1e-6
    options.atol = 1e-10;
    options.jacobian = jacobian;
    Eigen::VectorXd x = InitialState();
    const IntegrationSummary summary = CvodeIntegrator(options).Integrate(chain, 0.0, kEndTime, x);
    ASSERT_EQ(summary.termination, IntegrationTermination::kSuccess) << summary.BriefReport();
    const double error = (x - reference).cwiseAbs().maxCoeff() / scale;
    EXPECT_LT(error, kRelativeTolerance);
    EXPECT_LT(kStepAdvantage * static_cast<double>(summary.steps), rk4_steps)
        << summary.BriefReport();
    RecordProperty(jacobian == CvodeJacobian::kSystem ? "cvode_steps_jac" : "cvode_steps_dq",
                   std::to_string(summary.steps));
    RecordProperty("rk4_steps_at_stability_limit", std::to_string(rk4_steps));
    RecordProperty(jacobian == CvodeJacobian::kSystem ? "error_jac" : "error_dq",
                   ::testing::PrintToString(error));
  }
}

TEST(StiffChain, Rk4IsStableJustBelowItsLimitAndDivergesAbove) {
  // The computed limit is real: 0.95 of it stays bounded and accurate (the slow mode is resolved
  // with h omega_1 ~ 2e-4), 1.5 of it blows up through the fastest mode.
  const Modal modal = ChainModes();
  const double h_limit = kRk4Stability / modal.omega[kMasses - 1];
  SpringChain chain;
  const Eigen::VectorXd reference = ReferenceState(modal, InitialState(), kEndTime);
  Eigen::VectorXd x = InitialState();
  Rk4Integrator rk4(Rk4Options{.step = 0.95 * h_limit});
  IntegrationSummary summary = rk4.Integrate(chain, 0.0, kEndTime, x);
  ASSERT_EQ(summary.termination, IntegrationTermination::kSuccess);
  EXPECT_LT((x - reference).cwiseAbs().maxCoeff(), kRelativeTolerance);
  x = InitialState();
  rk4.SetStep(1.5 * h_limit);
  summary = rk4.Integrate(chain, 0.0, kEndTime, x);
  EXPECT_EQ(summary.termination, IntegrationTermination::kNonFiniteState);
}

// The chain with the preconditioner of the Krylov linear solver: P = I - gamma J exactly, by
// eliminating the displacement block (docs/rfe-model.md sec. 11): (I + gamma C + gamma^2 K) w =
// -gamma (C r_v + K (r_q + gamma r_v)), z_v = r_v + w, z_q = r_q + gamma z_v, here a dense
// Cholesky of the 50 x 50 block (the test's own, independent of the RFE chain's recursion).
class PreconditionedSpringChain final : public OdeSystem {
 public:
  int StateSize() const override { return chain_.StateSize(); }
  bool Derivative(double t, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    return chain_.Derivative(t, x, xdot);
  }
  bool HasPreconditioner() const override { return true; }
  bool PreconditionerSetup(double, Eigen::Ref<const Eigen::VectorXd>, double gamma) override {
    ++setups;
    gamma_ = gamma;
    const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(kMasses, kMasses) +
                              (gamma * kBeta + gamma * gamma) * chain_.K();
    llt_.compute(a);
    return llt_.info() == Eigen::Success;
  }
  bool PreconditionerSolve(Eigen::Ref<const Eigen::VectorXd> r,
                           Eigen::Ref<Eigen::VectorXd> z) override {
    ++solves;
    const auto r_q = r.head(kMasses), r_v = r.tail(kMasses);
    const Eigen::VectorXd w =
        llt_.solve(-gamma_ * (chain_.K() * (kBeta * r_v + r_q + gamma_ * r_v)));
    z.tail(kMasses) = r_v + w;
    z.head(kMasses) = r_q + gamma_ * z.tail(kMasses);
    return true;
  }
  int setups = 0, solves = 0;

 private:
  SpringChain chain_;
  double gamma_ = 0.0;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

TEST(StiffChain, CvodeKrylovWithTheExactNewtonPreconditionerMatchesTheClosedForm) {
  const Modal modal = ChainModes();
  const Eigen::VectorXd reference = ReferenceState(modal, InitialState(), kEndTime);
  const double scale = InitialState().cwiseAbs().maxCoeff();
  PreconditionedSpringChain chain;
  CvodeOptions options;
  options.rtol = 1e-8;  // as the dense run above
  options.atol = 1e-10;
  options.linear_solver = CvodeLinearSolver::kKrylov;
  options.preconditioner_setup_frequency = 1;  // P at every step (the count checked below)
  Eigen::VectorXd x = InitialState();
  const IntegrationSummary summary = CvodeIntegrator(options).Integrate(chain, 0.0, kEndTime, x);
  ASSERT_EQ(summary.termination, IntegrationTermination::kSuccess) << summary.BriefReport();
  EXPECT_LT((x - reference).cwiseAbs().maxCoeff() / scale, kRelativeTolerance);
  // The hooks are used: a setup per step (preconditioner_setup_frequency = 1) and a solve per
  // GMRES iteration. With P^-1 exact up to the difference-quotient Jacobian-vector product, GMRES
  // converges in one iteration per Newton iteration (<= 3 per step, CVODE's default bound).
  EXPECT_GE(chain.setups, summary.steps / 2);
  EXPECT_EQ(summary.jacobian_evaluations, chain.setups);
  EXPECT_GT(chain.solves, 0);
  EXPECT_LE(summary.linear_iterations, 3 * (summary.steps + summary.rejected_steps))
      << summary.BriefReport();
}

TEST(StiffChain, CvodeKrylovOptionsAreChecked) {
  CvodeOptions options;
  std::string error;
  options.krylov_dimension = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "CvodeOptions::krylov_dimension = 0; expected in [1, 500]");
  options.krylov_dimension = 10;
  options.preconditioner_setup_frequency = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "CvodeOptions::preconditioner_setup_frequency = 0; expected >= 1");
  options.preconditioner_setup_frequency = 1;
  options.linear_tolerance_factor = -1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "CvodeOptions::linear_tolerance_factor = -1; expected finite > 0");
}

}  // namespace
}  // namespace rfekit::rfe
