// The A-frame's drive optimisation (docs/aframe-crane.md) against references the optimiser did
// not produce:
//  - pure heave, the analytic compensation: with the free rope paying out as the vessel rises,
//    r_b (alpha(t) - alpha(0)) = -(z_v(t) - z_v(0)), the load stays still up to the rope's
//    changing stretch, about (m_N g / EA) r_h = 0.82 mm here. The optimiser on uniform nodes,
//    started from zero drives, must come close: Omega <= 2 % of r_h with 16 intervals, and
//    Omega falls as the intervals grow (8, 16, 32);
//  - the default study: Omega <= 3 % of the passive Omega, feasible on the reduced model and on
//    the replay on the full model (relative difference <= 5 %), and better than a least-squares
//    fit of both drives to the kinematic target "sheave fixed in space horizontally, load at its
//    height", written in this test.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "crane/aframe/aframe_crane.h"
#include "crane/base_motion.h"
#include "crane/simulator.h"
#include "tools/io/model_file.h"
#include "tools/study/crane_problem.h"
#include "tools/study/solve.h"

namespace rfekit {
namespace {

std::string ExampleText() {
  std::ifstream in(std::string(RFEKIT_SOURCE_DIR) + "/examples/aframe.toml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The example with `line` (a whole "key = value" line of it) replaced; fails the test when absent.
std::string Replace(std::string text, const std::string& line, const std::string& by) {
  const std::size_t at = text.find("\n" + line);
  EXPECT_NE(at, std::string::npos) << line;
  if (at != std::string::npos) text.replace(at + 1, line.size(), by);
  return text;
}

study::StudyOptions RigidStudy(int max_evaluations) {
  study::StudyOptions o;
  o.boom = crane::BoomForm::kRigid;
  o.verify = false;
  o.optimise_rigid_too = false;
  o.threads = 2;
  o.max_evaluations = max_evaluations;
  return o;
}

// Pure heave (no pitch), free initial rates, RK4 at 2 ms (the rope's period is 0.3 s: h w =
// 0.04; the optimum changes by far less than the tolerances below), each count from zero drives.
// Measured: 14 mm, 0.67 mm, 0.19 mm (about 1200, 3400 and 8000 evaluations).
TEST(AFrameStudy, PureHeaveApproachesTheAnalyticCompensationAsTheNodesGrow) {
  std::string text = ExampleText();
  text = Replace(text, "pitch_amplitude = 3.0", "pitch_amplitude = 0.0");
  text = Replace(text, "initial_rates = \"zero\"", "initial_rates = \"free\"");
  text = Replace(text, "dt = 1e-3", "dt = 2e-3");
  const double r_h = 1.0;
  std::vector<double> omega;
  for (const int intervals : {8, 16, 32}) {
    std::string model = Replace(text, "gamma_intervals = 16",
                                "gamma_intervals = " + std::to_string(intervals));
    model = Replace(model, "alpha_intervals = 16", "alpha_intervals = " + std::to_string(intervals));
    const io::LoadedModel file = io::LoadModelFromString(model);
    study::StudySummary s;
    study::Solve(RigidStudy(8000), {file.crane.get(), std::nullopt}, &s);
    ASSERT_TRUE(s.ok) << s.message;
    EXPECT_EQ(s.options.method, "slsqp");
    const crane::SimulationResult& initial = s.main.initial.result;
    const crane::SimulationResult& optimal = s.main.optimal.result;
    EXPECT_GT(initial.objective, r_h);  // passive: the load follows the heave
    EXPECT_TRUE(optimal.feasible) << optimal.BriefReport();
    omega.push_back(optimal.objective);
    std::printf("  %d intervals: Omega %.6f m -> %.6f m (%d evaluations)\n", intervals,
                initial.objective, optimal.objective, s.main.optimisation.total_evaluations);
  }
  EXPECT_LE(omega[1], 0.02 * r_h);
  EXPECT_LT(omega[1], omega[0]);
  EXPECT_LT(omega[2], omega[1]);
  // The analytic drive leaves about (m_N g / EA) r_h = 0.82 mm (the rope's changing stretch);
  // the optimiser, which may also wind that stretch in and out, does better with 32 intervals.
  EXPECT_LT(omega[2], 5000.0 * 9.81 / 6e7 * r_h);
}

// The kinematic target of the default crane: at every t the A-frame angle that keeps the sheave
// at its initial horizontal position, x_S(t) = x_S(0), and the drum angle that keeps the load at
// its initial height, the rope's whole geometric length |S - W| + |N0 - S| taken in or paid out
// (its stretch held constant). Rigid A-frame.
struct KinematicTarget {
  double gamma = 0.0, alpha = 0.0;
};
KinematicTarget Target(const crane::aframe::AFrameParams& p, const Eigen::Vector2d& load0,
                       double length0, double x_sheave0, double t) {
  const crane::VesselMotion vessel(p.vessel.heave_amplitude, p.vessel.pitch_amplitude,
                                   p.vessel.frequency, p.vessel.heave_phase, p.vessel.pitch_phase);
  const crane::VesselMotion::State v = vessel.At(t);
  const Eigen::Vector2d hinge = crane::VesselPoint(v, p.frame.hinge).position;
  const Eigen::Vector2d drum = crane::VesselPoint(v, p.winch.drum).position;
  const double h = p.boom.Length();
  // x_S = x_H + h sin(gamma - theta_v) (the frame leans by gamma from the vessel's vertical).
  KinematicTarget k;
  k.gamma = v.theta + std::asin((x_sheave0 - hinge.x()) / h);
  const Eigen::Vector2d sheave =
      hinge + h * Eigen::Vector2d(std::sin(k.gamma - v.theta), std::cos(k.gamma - v.theta));
  const double length = (sheave - drum).norm() + (load0 - sheave).norm();
  k.alpha = (length0 - length) / p.winch.radius;  // alpha > 0 winds in
  return k;
}

// Double integrals Phi_j(t) = int_0^t int_0^s hat_j of the piecewise-linear hat functions on
// uniform nodes over [0, T], on a 1 ms grid (trapezoids; the hats are exact, their integral is
// piecewise quadratic: error O(1e-6) of a value of order T^2).
Eigen::MatrixXd DoubleIntegrals(int intervals, double T, const std::vector<double>& times) {
  const double dt = 1e-3;
  const int steps = static_cast<int>(std::lround(T / dt));
  Eigen::MatrixXd phi(static_cast<Eigen::Index>(times.size()), intervals + 1);
  for (int j = 0; j <= intervals; ++j) {
    const double node = j * T / intervals, width = T / intervals;
    const auto hat = [&](double t) { return std::max(0.0, 1.0 - std::abs(t - node) / width); };
    std::vector<double> once(static_cast<std::size_t>(steps) + 1, 0.0), twice(once);
    for (int i = 1; i <= steps; ++i) {
      once[i] = once[i - 1] + 0.5 * dt * (hat((i - 1) * dt) + hat(i * dt));
      twice[i] = twice[i - 1] + 0.5 * dt * (once[i - 1] + once[i]);
    }
    for (std::size_t k = 0; k < times.size(); ++k) {
      phi(static_cast<Eigen::Index>(k), j) = twice[static_cast<std::size_t>(std::lround(times[k] / dt))];
    }
  }
  return phi;
}

TEST(AFrameStudy, DefaultStudyHoldsTheLoadStillAndBeatsAKinematicLeastSquaresFit) {
  const io::LoadedModel file = io::LoadModel(std::string(RFEKIT_SOURCE_DIR) + "/examples/aframe.toml");
  study::StudyOptions options;  // the crane's suggestions: modal-3, SLSQP, 1500 evaluations
  options.threads = 2;
  options.optimise_rigid_too = false;
  study::StudySummary s;
  study::Solve(options, {file.crane.get(), std::nullopt}, &s);
  ASSERT_TRUE(s.ok) << s.message;
  const double passive = s.main.initial.result.objective;
  const double optimal = s.main.optimal.result.objective;
  // The A-frame is stiff: modal-3's passive Omega is within 0.05 % of the rigid reference.
  EXPECT_NEAR(passive, 4.88903, 2.5e-3);
  EXPECT_LE(optimal, 0.03 * passive);
  EXPECT_TRUE(s.main.optimal.result.feasible) << s.main.optimal.result.BriefReport();
  EXPECT_TRUE(s.main.verification.result.feasible) << s.main.verification.result.BriefReport();
  EXPECT_LE(s.main.relative_difference, 0.05);

  // The least-squares fit of the nodal gamma'' and alpha'' (zero initial rates, as the study)
  // to the kinematic target, sampled every 0.02 s.
  const auto* crane = dynamic_cast<const crane::aframe::AFrameCrane*>(file.crane.get());
  ASSERT_NE(crane, nullptr);
  const crane::aframe::AFrameParams& p = crane->Params();
  crane::ModelOptions reduced;
  reduced.form = crane::BoomForm::kModal;
  reduced.modes = 3;
  const auto model = crane->Build(reduced);
  const auto* aframe = dynamic_cast<const crane::aframe::AFrameModel*>(model.get());
  ASSERT_NE(aframe, nullptr);
  const Eigen::Vector2d load0 = aframe->Equilibrium().load;
  const Eigen::Vector2d sheave0 = aframe->Equilibrium().sheave;
  const double length0 = (sheave0 - aframe->Equilibrium().drum).norm() + (load0 - sheave0).norm();
  const double T = p.motion.duration;
  std::vector<double> times;
  for (int k = 0; k <= static_cast<int>(std::lround(T / 0.02)); ++k) times.push_back(0.02 * k);
  Eigen::VectorXd gamma(static_cast<Eigen::Index>(times.size())), alpha(gamma.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const KinematicTarget target = Target(p, load0, length0, sheave0.x(), times[k]);
    gamma[static_cast<Eigen::Index>(k)] = target.gamma - p.frame.angle;
    alpha[static_cast<Eigen::Index>(k)] = target.alpha;
  }
  const Eigen::MatrixXd phi_gamma = DoubleIntegrals(p.motion.gamma_intervals, T, times);
  const Eigen::MatrixXd phi_alpha = DoubleIntegrals(p.motion.alpha_intervals, T, times);
  Eigen::VectorXd decision(phi_gamma.cols() + phi_alpha.cols());
  decision << phi_gamma.colPivHouseholderQr().solve(gamma), phi_alpha.colPivHouseholderQr().solve(alpha);

  study::CraneProblem problem(*model, crane->Problem(*model), study::ProblemOptions{});
  crane::Simulator simulator(*model, problem.Criteria());
  const crane::SimulationResult fit = simulator.Run(problem.DrivesOf(decision));
  ASSERT_TRUE(fit.ok);
  std::printf("  passive %.5f m, least-squares fit %.5f m (%.2f %%), optimum %.5f m (%.2f %%)\n",
              passive, fit.objective, 100.0 * fit.objective / passive, optimal,
              100.0 * optimal / passive);
  EXPECT_LT(fit.objective, 0.1 * passive);  // the target is sensible: the fit holds the load
  EXPECT_LT(optimal, fit.objective);
}

}  // namespace
}  // namespace rfekit
