// Integrators against closed forms: RK4 convergence order and energy, Dormand-Prince tolerance
// proportionality and dense output, CVODE on a smooth problem, divergence diagnostics, observers
// and the trajectory recorder, and option validation.

#include "rfe/integrator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "rfe/cvode_integrator.h"
#include "rfe/dormand_prince_integrator.h"
#include "rfe/rk4_integrator.h"
#include "rfe/trajectory_recorder.h"
#include "tests/rfe/integrator_test_systems.h"

namespace rfekit::rfe {
namespace {

using test::DampedOscillator;
using test::HarmonicOscillator;
using test::Pendulum;
using test::QuadraticBlowUp;
using ::testing::HasSubstr;

// Order 4: halving h divides the global error by 2^4 = 16; the brief allows +-25 % for the
// pre-asymptotic terms at the coarsest step.
constexpr double kRk4Ratio = 16.0;
constexpr double kRatioTolerance = 0.25;

double Rk4Error(double h, double t_end) {
  HarmonicOscillator system(2.0);
  const Eigen::Vector2d x0(1.0, 0.5);
  Eigen::VectorXd x = x0;
  Rk4Integrator rk4(Rk4Options{.step = h});
  const IntegrationSummary summary = rk4.Integrate(system, 0.0, t_end, x);
  EXPECT_EQ(summary.termination, IntegrationTermination::kSuccess) << summary.BriefReport();
  EXPECT_EQ(summary.t_final, t_end);
  return (x - system.Exact(t_end, x0)).norm();
}

TEST(Rk4Integrator, ConvergesWithOrderFourOnTheHarmonicOscillator) {
  // omega = 2 rad/s, 10 s (about 3 periods); h from 0.1 s (h omega = 0.2) down 4 halvings.
  std::vector<double> errors;
  for (double h = 0.1; h > 0.1 / 17.0; h /= 2.0) errors.push_back(Rk4Error(h, 10.0));
  ASSERT_EQ(errors.size(), 5u);
  for (std::size_t k = 1; k < errors.size(); ++k) {
    const double ratio = errors[k - 1] / errors[k];
    RecordProperty("ratio_" + std::to_string(k), std::to_string(ratio));
    EXPECT_NEAR(ratio, kRk4Ratio, kRatioTolerance * kRk4Ratio) << "halving " << k;
  }
}

TEST(Rk4Integrator, LastStepLandsExactlyOnTheEndTime) {
  HarmonicOscillator system(1.0);
  Rk4Integrator rk4(Rk4Options{.step = 0.3});
  EXPECT_EQ(rk4.StepCount(0.0, 1.0), 4);  // 0.3, 0.6, 0.9, then 0.1
  // 10 s at 1 ms is 10000 equal steps despite 10 / 0.001 not being exact in binary.
  rk4.SetStep(1e-3);
  EXPECT_EQ(rk4.StepCount(0.0, 10.0), 10000);
  rk4.SetStep(0.3);
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  const IntegrationSummary summary = rk4.Integrate(system, 0.0, 1.0, x);
  EXPECT_EQ(summary.steps, 4);
  EXPECT_EQ(summary.rhs_evaluations, 16);
  EXPECT_EQ(summary.t_final, 1.0);
  EXPECT_NEAR(summary.last_step_size, 0.1, 1e-15);
  // Local error of RK4 is h^5 omega^5 / 120 per step: 4 steps of <= 0.3 s give < 1e-4.
  EXPECT_LT((x - system.Exact(1.0, Eigen::Vector2d(1.0, 0.0))).norm(), 1e-4);
}

TEST(Rk4Integrator, IsDeterministicAcrossReusedCalls) {
  HarmonicOscillator system(3.0);
  Rk4Integrator rk4(Rk4Options{.step = 1e-2});
  Eigen::VectorXd a = Eigen::Vector2d(0.3, -1.0), b = a;
  rk4.Integrate(system, 0.0, 2.5, a);
  rk4.Integrate(system, 0.0, 2.5, b);
  EXPECT_EQ(a, b);  // bitwise: the same inputs give the same outputs
}

// Observer: running maximum of |E - E0| (a functional computed while integrating).
class EnergyDrift final : public IntegrationObserver {
 public:
  explicit EnergyDrift(const Pendulum& p) : p_(p) {}
  bool OnStep(double, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t step,
              const DenseOutput*) override {
    if (step == 0) e0_ = p_.Energy(x);
    max_drift_ = std::max(max_drift_, std::abs(p_.Energy(x) - e0_));
    return true;
  }
  double max_drift() const { return max_drift_; }

 private:
  const Pendulum& p_;
  double e0_ = 0.0, max_drift_ = 0.0;
};

// The energy drift of RK4 on a conservative system is bounded by C h^4 (global order 4); on
// oscillatory problems the secular part is even O(h^5) (|R(i z)|^2 = 1 - z^6/72 + O(z^8) per step,
// times T/h steps). So each halving must divide the drift by at least 16 (-25 %: 12) and, as a
// sanity bound on the measurement, by at most 32 (+25 %: 40).
constexpr double kMinDriftRatio = 12.0;
constexpr double kMaxDriftRatio = 40.0;

TEST(Rk4Integrator, KeepsThePendulumEnergyToABoundScalingAsHToTheFourth) {
  // g = 9.81 m/s^2, L = 1 m, released from 2.5 rad (strongly nonlinear), 20 s (~6 periods).
  Pendulum pendulum(9.81, 1.0);
  std::vector<double> drifts;
  for (double h : {0.02, 0.01, 0.005, 0.0025}) {
    Eigen::VectorXd x = Eigen::Vector2d(2.5, 0.0);
    EnergyDrift drift(pendulum);
    Rk4Integrator(Rk4Options{.step = h}).Integrate(pendulum, 0.0, 20.0, x, &drift);
    drifts.push_back(drift.max_drift());
  }
  for (std::size_t k = 1; k < drifts.size(); ++k) {
    const double ratio = drifts[k - 1] / drifts[k];
    RecordProperty("drift_ratio_" + std::to_string(k), std::to_string(ratio));
    EXPECT_GT(ratio, kMinDriftRatio) << k;
    EXPECT_LT(ratio, kMaxDriftRatio) << k;
  }
  // |E0| = 7.86 J/kg; measured 5.7e-10 J/kg at h = 2.5 ms; the bound allows a factor ~2.
  EXPECT_LT(drifts.back(), 1e-9);
}

TEST(Rk4Integrator, DampsTheLinearOscillatorExactlyByItsStabilityFunction) {
  // For x'' = -omega^2 x the RK4 map has eigenvalues R(+-i h omega), R(z) = 1 + z + z^2/2 +
  // z^3/6 + z^4/24, and the energy (omega^2 x^2 + v^2)/2 is multiplied by |R(i h omega)|^2 per
  // step: E_N = E_0 |R|^(2N), a closed form to round-off.
  const double omega = 3.0, h = 0.05;
  const int steps = 400;
  HarmonicOscillator system(omega);
  Eigen::VectorXd x = Eigen::Vector2d(0.7, -0.2);
  auto energy = [&](const Eigen::VectorXd& s) {
    return 0.5 * (omega * omega * s[0] * s[0] + s[1] * s[1]);
  };
  const double e0 = energy(x);
  Rk4Integrator(Rk4Options{.step = h}).Integrate(system, 0.0, steps * h, x);
  const double z = h * omega;
  const double re = 1.0 - z * z / 2.0 + z * z * z * z / 24.0, im = z - z * z * z / 6.0;
  const double expected = e0 * std::pow(re * re + im * im, steps);
  EXPECT_NEAR(energy(x) / expected, 1.0, 1e-12);  // 400 steps of round-off (~1e-16 each)
  EXPECT_LT(energy(x), e0);                       // RK4 dissipates: |R(iz)| < 1 for z < 2.83
}

// ---- Dormand-Prince -------------------------------------------------------------------------

double DopriError(OdeSystem& system, const Eigen::Vector2d& exact_end, double tol,
                  IntegrationSummary* summary) {
  DormandPrinceOptions options;
  options.rtol = tol;
  options.atol = tol;
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.5);
  *summary = DormandPrinceIntegrator(options).Integrate(system, 0.0, 10.0, x);
  EXPECT_EQ(summary->termination, IntegrationTermination::kSuccess) << summary->BriefReport();
  return (x - exact_end).cwiseAbs().maxCoeff();
}

// Local error per step is controlled to tol; the global error at 10 s (3.2 periods) is a modest
// multiple of it since the phase error grows linearly with time: measured 1.8-7.4 tol (PI) and
// 2.6-9.8 tol (standard controller) over tol = 1e-4..1e-10. 20 leaves margin for neither more.
constexpr double kGlobalOverTol = 20.0;

TEST(DormandPrinceIntegrator, MeetsItsToleranceAndTheErrorScalesWithIt) {
  HarmonicOscillator undamped(2.0);
  DampedOscillator damped(2.0, 0.1);
  const Eigen::Vector2d x0(1.0, 0.5);
  for (int which = 0; which < 2; ++which) {
    OdeSystem& system = which == 0 ? static_cast<OdeSystem&>(undamped) : damped;
    const Eigen::Vector2d exact = which == 0 ? undamped.Exact(10.0, x0) : damped.Exact(10.0, x0);
    double previous_error = 0.0;
    std::int64_t previous_steps = 0;
    for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
      IntegrationSummary summary;
      const double error = DopriError(system, exact, tol, &summary);
      EXPECT_LT(error, kGlobalOverTol * tol) << "system " << which << " tol " << tol;
      if (previous_error > 0.0) {
        // Tolerance proportionality: two decades of tol give two decades of error (measured
        // 68-130; the steps grow by about 100^(1/5) = 2.5). Accept a factor [30, 300].
        const double ratio = previous_error / error;
        EXPECT_GT(ratio, 30.0) << "system " << which << " tol " << tol;
        EXPECT_LT(ratio, 300.0) << "system " << which << " tol " << tol;
        EXPECT_GT(summary.steps, previous_steps);
      }
      previous_error = error;
      previous_steps = summary.steps;
    }
  }
}

TEST(DormandPrinceIntegrator, PerComponentTolerancesAndStandardControllerWork) {
  HarmonicOscillator system(2.0);
  const Eigen::Vector2d x0(1.0, 0.5);
  DormandPrinceOptions options;
  options.controller = StepController::kStandard;
  options.rtol_vector = Eigen::Vector2d(1e-8, 1e-8);
  options.atol_vector = Eigen::Vector2d(1e-8, 1e-8);
  Eigen::VectorXd x = x0;
  const IntegrationSummary summary =
      DormandPrinceIntegrator(options).Integrate(system, 0.0, 10.0, x);
  EXPECT_EQ(summary.termination, IntegrationTermination::kSuccess);
  EXPECT_LT((x - system.Exact(10.0, x0)).cwiseAbs().maxCoeff(), kGlobalOverTol * 1e-8);
  // A tolerance vector of the wrong size is the caller's bug (an internal invariant), not input.
  options.atol_vector = Eigen::Vector3d(1.0, 1.0, 1.0);
  try {
    DormandPrinceIntegrator(options).Integrate(system, 0.0, 1.0, x);
    FAIL() << "a wrong-sized atol_vector was accepted";
  } catch (const std::invalid_argument&) {
    FAIL() << "a size invariant must be std::logic_error, not std::invalid_argument (bad input)";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("atol_vector has size 3"));
  }
}

TEST(DormandPrinceIntegrator, RespectsMaxStep) {
  HarmonicOscillator system(1.0);
  DormandPrinceOptions options;
  options.max_step = 0.05;
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  const IntegrationSummary summary =
      DormandPrinceIntegrator(options).Integrate(system, 0.0, 1.0, x);
  EXPECT_GE(summary.steps, 20);
}

// ---- CVODE on a smooth problem ------------------------------------------------------------------

TEST(CvodeIntegrator, SolvesTheOscillatorWithDqAndAnalyticJacobians) {
  HarmonicOscillator system(2.0);
  const Eigen::Vector2d x0(1.0, 0.5);
  for (CvodeJacobian jacobian : {CvodeJacobian::kDifferenceQuotient, CvodeJacobian::kSystem}) {
    CvodeOptions options;
    options.rtol = 1e-10;
    options.atol = 1e-12;
    options.jacobian = jacobian;
    CvodeIntegrator cvode(options);
    for (int repeat = 0; repeat < 2; ++repeat) {  // the second call reuses the memory (ReInit)
      Eigen::VectorXd x = x0;
      const IntegrationSummary summary = cvode.Integrate(system, 0.0, 10.0, x);
      ASSERT_EQ(summary.termination, IntegrationTermination::kSuccess) << summary.BriefReport();
      EXPECT_EQ(summary.t_final, 10.0);
      // BDF's global error is a larger multiple of rtol than an explicit RK's (order <= 5,
      // error constant ~ 1): measured 4.2e-8 at rtol 1e-10 (871 steps).
      EXPECT_LT((x - system.Exact(10.0, x0)).cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_GT(summary.jacobian_evaluations, 0);
    }
  }
}

TEST(CvodeIntegrator, SystemJacobianRequiredWhenRequested) {
  QuadraticBlowUp system;  // no Jacobian
  CvodeOptions options;
  options.jacobian = CvodeJacobian::kSystem;
  CvodeIntegrator cvode(options);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
  try {
    cvode.Integrate(system, 0.0, 0.5, x);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("HasJacobian"));
  }
}

TEST(CvodeIntegrator, MapsEveryFlagToATerminationAndADistinctMessage) {
  const std::vector<int> errors = {-1,  -2,  -3,  -4,  -5,  -6,  -7,  -8,  -9,  -10,
                                   -11, -12, -13, -14, -15, -16, -20, -21, -22, -23,
                                   -24, -25, -26, -27, -28, -29, -30, -31, -32, -99};
  std::vector<std::string> messages;
  for (int flag : errors) {
    EXPECT_NE(CvodeFlagTermination(flag), IntegrationTermination::kSuccess) << flag;
    const std::string message = CvodeFlagMessage(flag);
    EXPECT_THAT(message, HasSubstr("CV_")) << flag;
    EXPECT_THAT(messages, ::testing::Not(::testing::Contains(message)));
    messages.push_back(message);
  }
  EXPECT_EQ(CvodeFlagTermination(-1), IntegrationTermination::kMaxStepsExceeded);
  EXPECT_EQ(CvodeFlagTermination(-3), IntegrationTermination::kStepSizeTooSmall);
  EXPECT_EQ(CvodeFlagTermination(-10), IntegrationTermination::kRhsFailure);
  EXPECT_EQ(CvodeFlagTermination(-4), IntegrationTermination::kSolverFailure);
  EXPECT_EQ(CvodeFlagTermination(0), IntegrationTermination::kSuccess);
}

// A right-hand side that refuses every state beyond t = 0.5 s: not recoverable by any step.
class FailsAfterHalfSecond final : public OdeSystem {
 public:
  int StateSize() const override { return 1; }
  bool Derivative(double t, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot[0] = -x[0];
    return t <= 0.5;
  }
};

TEST(Integrators, ReportAnUnrecoverableRhsFailure) {
  FailsAfterHalfSecond system;
  Rk4Integrator rk4(Rk4Options{.step = 0.1});
  DormandPrinceIntegrator dopri;
  CvodeIntegrator cvode;
  for (Integrator* integrator : std::vector<Integrator*>{&rk4, &dopri, &cvode}) {
    Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
    const IntegrationSummary summary = integrator->Integrate(system, 0.0, 1.0, x);
    EXPECT_EQ(summary.termination, IntegrationTermination::kRhsFailure) << summary.BriefReport();
    EXPECT_LE(summary.t_final, 0.5 + 1e-12) << summary.integrator;
    EXPECT_TRUE(x.allFinite());
    // The returned state is the trajectory's at t_final: x = exp(-t) to the integrator's accuracy.
    EXPECT_NEAR(x[0], std::exp(-summary.t_final), 1e-4) << summary.integrator;
  }
}

// ---- divergence ---------------------------------------------------------------------------

TEST(Rk4Integrator, ReportsTheBlowUpOfXSquaredAsANonFiniteStateWithItsComponent) {
  QuadraticBlowUp system;  // x = 1 / (1 - t)
  Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
  const IntegrationSummary summary =
      Rk4Integrator(Rk4Options{.step = 0.01}).Integrate(system, 0.0, 2.0, x);
  ASSERT_EQ(summary.termination, IntegrationTermination::kNonFiniteState);
  EXPECT_EQ(summary.failed_component, 0);
  EXPECT_EQ(summary.failed_component_name, "blow_up");
  EXPECT_FALSE(std::isfinite(summary.failed_value));
  // RK4 lags the true singularity at t = 1 by a few steps; overflow follows within ~10 steps.
  EXPECT_GT(summary.failure_time, 1.0);
  EXPECT_LT(summary.failure_time, 1.2);
  EXPECT_EQ(summary.failure_step,
            static_cast<std::int64_t>(std::lround(summary.failure_time / 0.01)));
  EXPECT_THAT(summary.message, HasSubstr("blow_up"));
  EXPECT_THAT(summary.message, HasSubstr("step " + std::to_string(summary.failure_step)));
  EXPECT_TRUE(x.allFinite());  // the last accepted state is returned
}

TEST(DormandPrinceIntegrator, StopsAtTheSingularityOfXSquaredNamingIt) {
  QuadraticBlowUp system;
  Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
  const IntegrationSummary summary = DormandPrinceIntegrator().Integrate(system, 0.0, 2.0, x);
  EXPECT_THAT(summary.termination, ::testing::AnyOf(IntegrationTermination::kStepSizeTooSmall,
                                                    IntegrationTermination::kNonFiniteState))
      << summary.BriefReport();
  EXPECT_EQ(summary.failed_component, 0);
  EXPECT_EQ(summary.failed_component_name, "blow_up");
  EXPECT_THAT(summary.message, HasSubstr("blow_up"));
  EXPECT_GT(summary.failure_step, 1);
  // Adaptive steps approach t = 1 geometrically: the failure is at the singularity.
  EXPECT_NEAR(summary.failure_time, 1.0, 1e-6);
  EXPECT_GT(std::abs(summary.failed_value), 1e6);
}

TEST(Rk4Integrator, UnstableStepOnAStiffOscillatorIsDetectedWithTheComponentName) {
  // omega = 1000 rad/s, h omega = 4 > 2 sqrt(2): |R(4i)| = 7.6 per step, overflow in ~350 steps.
  HarmonicOscillator system(1000.0);
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  const IntegrationSummary summary =
      Rk4Integrator(Rk4Options{.step = 4e-3}).Integrate(system, 0.0, 10.0, x);
  ASSERT_EQ(summary.termination, IntegrationTermination::kNonFiniteState);
  EXPECT_THAT(summary.failed_component_name, ::testing::AnyOf("position", "velocity"));
  EXPECT_THAT(summary.message, HasSubstr(summary.failed_component_name));
  EXPECT_GT(summary.failure_step, 300);
  EXPECT_LT(summary.failure_step, 400);
}

// ---- observers and the recorder -------------------------------------------------------------

class StopAfter final : public IntegrationObserver {
 public:
  explicit StopAfter(double t_stop) : t_stop_(t_stop) {}
  bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd>, std::int64_t step,
              const DenseOutput*) override {
    calls_.push_back(step);
    return t < t_stop_;
  }
  std::vector<std::int64_t> calls_;

 private:
  double t_stop_;
};

TEST(Integrators, StopWhenTheObserverAsksAndCallItOncePerStepFromT0) {
  HarmonicOscillator system(2.0);
  Rk4Integrator rk4(Rk4Options{.step = 0.01});
  DormandPrinceIntegrator dopri;
  CvodeIntegrator cvode;
  for (Integrator* integrator : std::vector<Integrator*>{&rk4, &dopri, &cvode}) {
    StopAfter observer(0.5);
    const Eigen::Vector2d x0(1.0, 0.0);
    Eigen::VectorXd x = x0;
    const IntegrationSummary summary = integrator->Integrate(system, 0.0, 3.0, x, &observer);
    EXPECT_EQ(summary.termination, IntegrationTermination::kStoppedByObserver);
    EXPECT_GE(summary.t_final, 0.5);
    ASSERT_EQ(observer.calls_.size(), static_cast<std::size_t>(summary.steps + 1));
    for (std::size_t k = 0; k < observer.calls_.size(); ++k) EXPECT_EQ(observer.calls_[k], k);
    // x is the state at t_final (defaults: each integrator is accurate to 1e-5 here).
    EXPECT_LT((x - system.Exact(summary.t_final, x0)).norm(), 1e-5) << summary.integrator;
  }
}

TEST(TrajectoryRecorder, RecordsAtExactOutputTimesWithDenseOutput) {
  HarmonicOscillator system(2.0);
  const Eigen::Vector2d x0(1.0, 0.5);
  // RK4 with a step that does not divide the interval (dense output, order 3: error ~ h^4),
  // RK4 with one that does (step states reproduced), Dormand-Prince and CVODE (their interpolants).
  Rk4Integrator rk4_coarse(Rk4Options{.step = 0.003});
  Rk4Integrator rk4_fine(Rk4Options{.step = 0.01});
  DormandPrinceOptions dp_options;
  dp_options.rtol = dp_options.atol = 1e-10;
  DormandPrinceIntegrator dopri(dp_options);
  CvodeOptions cv_options;
  cv_options.rtol = 1e-10;
  cv_options.atol = 1e-12;
  CvodeIntegrator cvode(cv_options);
  // Accuracy of the samples: RK4 free interpolant at h = 3 ms ~ (h omega)^4 / 24 ~ 5e-10;
  // DOPRI's 4th-order interpolant and CVODE's at their tolerances; bounds with margin 10.
  const std::vector<std::pair<Integrator*, double>> cases = {
      {&rk4_coarse, 1e-8}, {&rk4_fine, 1e-8}, {&dopri, 1e-8}, {&cvode, 1e-6}};
  for (const auto& [integrator, bound] : cases) {
    TrajectoryRecorder recorder(TrajectoryRecorderOptions{.interval = 0.1});
    Eigen::VectorXd x = x0;
    const IntegrationSummary summary = integrator->Integrate(system, 0.0, 1.05, x, &recorder);
    ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
    // 0, 0.1, ..., 1.0 on the grid, plus the final state at 1.05.
    ASSERT_EQ(recorder.SampleCount(), 12) << summary.integrator;
    for (int k = 0; k <= 10; ++k) {
      EXPECT_EQ(recorder.Times()[k], 0.1 * k);
      EXPECT_LT((recorder.State(k) - system.Exact(0.1 * k, x0)).norm(), bound)
          << summary.integrator << " sample " << k;
    }
    EXPECT_EQ(recorder.Times()[11], 1.05);
    EXPECT_EQ(recorder.State(11), x);
    EXPECT_EQ(recorder.States().cols(), 12);
  }
}

TEST(TrajectoryRecorder, WithIntervalZeroRecordsEveryStep) {
  HarmonicOscillator system(1.0);
  TrajectoryRecorder recorder;
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  const IntegrationSummary summary =
      Rk4Integrator(Rk4Options{.step = 0.25}).Integrate(system, 0.0, 1.0, x, &recorder);
  ASSERT_EQ(recorder.SampleCount(), summary.steps + 1);
  EXPECT_EQ(recorder.Times(), (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
}

TEST(ObserverChain, CallsAllObserversAndStopsIfAnyAsks) {
  HarmonicOscillator system(1.0);
  StopAfter stop(0.2);
  TrajectoryRecorder recorder;
  ObserverChain chain{&stop, &recorder};
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  const IntegrationSummary summary =
      Rk4Integrator(Rk4Options{.step = 0.1}).Integrate(system, 0.0, 1.0, x, &chain);
  EXPECT_EQ(summary.termination, IntegrationTermination::kStoppedByObserver);
  EXPECT_EQ(recorder.SampleCount(), 3);  // t = 0, 0.1, 0.2: the recorder saw the last step too
}

// ---- input checks -------------------------------------------------------------------------

template <typename Options>
std::string ValidationError(const Options& options) {
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  return error;
}

TEST(IntegratorOptions, NameTheFieldValueAndRule) {
  EXPECT_THAT(ValidationError(Rk4Options{.step = -1.0}), HasSubstr("Rk4Options::step = -1"));
  EXPECT_THAT(ValidationError(Rk4Options{.step = 1e-3, .max_steps = 0}),
              HasSubstr("max_steps = 0"));
  DormandPrinceOptions dp;
  dp.atol = 0.0;
  EXPECT_THAT(ValidationError(dp), HasSubstr("DormandPrinceOptions::atol = 0"));
  dp = DormandPrinceOptions();
  dp.safety = 1.5;
  EXPECT_THAT(ValidationError(dp), HasSubstr("safety = 1.5"));
  CvodeOptions cv;
  cv.max_order = 6;
  EXPECT_THAT(ValidationError(cv), HasSubstr("CvodeOptions::max_order = 6"));
  EXPECT_THAT(ValidationError(TrajectoryRecorderOptions{.interval = -0.1}),
              HasSubstr("interval = -0.1"));
  EXPECT_TRUE(Rk4Options().IsValid(nullptr));
  EXPECT_TRUE(DormandPrinceOptions().IsValid(nullptr));
  EXPECT_TRUE(CvodeOptions().IsValid(nullptr));
  EXPECT_THROW(Rk4Integrator(Rk4Options{.step = 0.0}), std::invalid_argument);
  EXPECT_THROW(CvodeIntegrator{cv}, std::invalid_argument);
}

TEST(Integrators, RejectBadArgumentsWithAMessage) {
  HarmonicOscillator system(1.0);
  Rk4Integrator rk4;
  Eigen::VectorXd wrong_size = Eigen::VectorXd::Zero(3);
  try {
    rk4.Integrate(system, 0.0, 1.0, wrong_size);
    FAIL();
  } catch (const std::invalid_argument& e) {
    FAIL() << "a size mismatch is a programming error (std::logic_error), not bad input: " << e.what();
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("x has size 3 but system.StateSize() = 2"));
  }
  Eigen::VectorXd x = Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0);
  try {
    DormandPrinceIntegrator().Integrate(system, 0.0, 1.0, x);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("position"));
  }
  x.setZero();
  EXPECT_THROW(rk4.Integrate(system, 1.0, 0.0, x), std::invalid_argument);
  const IntegrationSummary not_run;
  EXPECT_EQ(not_run.termination, IntegrationTermination::kNotRun);
}

}  // namespace
}  // namespace rfekit::rfe
