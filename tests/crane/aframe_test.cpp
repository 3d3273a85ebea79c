// The A-frame offshore crane (crane/aframe) against references it did not produce.
//
// The model, as defined for the kind (planar, inertial frame x astern, z up):
//   vessel   z_v = r_h sin(w t + beta_h), theta_v = theta_a sin(w t + beta_p); a point p fixed in
//            the vessel is at (0, z_v) + R(theta_v) p.
//   A-frame  a beam of height h_A hinged on deck at H, at the angle gamma from the vessel's
//            vertical (positive astern), prescribed by gamma'' (drive "gamma"); its boom-frame
//            angle is theta = pi/2 + theta_v - gamma; the sheave S is its top.
//   winch    drum at W (vessel frame), radius r_b, inertia J_b, angle alpha prescribed by alpha''
//            (drive "alpha"; alpha > 0 winds in); torque M = J_b (alpha'' + theta_v'') + S r_b.
//   rope     W -> S -> N, l_u = l_u0 - r_b alpha, l_u0 = |S0 - W0| + free_length, k_r = EA / l_u,
//            dl = |S - W| + |N - S| - l_u, S = max(0, k_r (dl + beta_r dl')) for dl > 0.
//   load     m_N r_N'' = S e_NS - m_N g e_z - c_d r_N'.
// Start: the load hangs straight below the sheave, stretched statically by m_N g / k_r, moving
// with the rope's end. Functional: Omega = max over [0, T] of |r_N - r_N(0)|.
//
// The references, one per test:
//   ReferenceValues      the numbers of an independent implementation (rigid A-frame, defaults).
//   PassiveResponse      an integration of the load and the rope written here from the
//                        definition above (own vessel kinematics, sheave, rope, RK4).
//   Stabilisation        the exact heave-compensating winch drive; the load's remaining motion
//                        is the rope's changing static stretch, m_N g (l_u - l_u0) / EA.
//   EnergyBalance        the change of the mechanical energy equals the work of the cylinders,
//                        the winch and the moving vessel, with their powers derived here.
//   StaticEquilibrium    the vessel at rest: the tension m_N g, the cylinders' static moment,
//                        the Euler-Bernoulli tip deflection, and nothing moves.
//   Reduction            the modal boom (m = 3) against the full RFE chain (20 elements).
//   Lagrange             the equations of motion against the Lagrange equations of energies
//                        written here, by central differences (vessel at rest).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "lagrange_check.h"

#include "crane/aframe/aframe_crane.h"
#include "crane/aframe/aframe_model.h"
#include "crane/aframe/aframe_params.h"
#include "crane/boom.h"
#include "crane/simulator.h"
#include "crane/trajectory.h"
#include "crane_test_util.h"
#include "optim/drive_function.h"
#include "rfe/cvode_integrator.h"
#include "rfe/integrator.h"
#include "rfe/rk4_integrator.h"

namespace rfekit::crane {
namespace {

using aframe::AFrameCrane;
using aframe::AFrameModel;
using aframe::AFrameParams;
using Eigen::Vector2d;
using Eigen::Vector4d;
using Eigen::VectorXd;
namespace out = aframe;  // the output and energy channel enums

constexpr double kPi = std::numbers::pi;

const ModelOptions kRigid = testing::Rigid();
const ModelOptions kModal3 = testing::Modal(3);
const ModelOptions kFull20 = testing::Full();

// ---------------------------------------------------------------------------------------------
// Parameter variants and drives.

// Every dissipative element off: rope damping, boom damping, load drag.
AFrameParams Undamped(AFrameParams p) {
  p.rope.damping_time = 0.0;
  p.boom.damping_ratio.reset();
  p.boom.sde_damping_time.reset();
  p.load.drag = 0.0;
  return p;
}

// The vessel at rest (in its mean position).
AFrameParams AtRest(AFrameParams p) {
  p.vessel.heave_amplitude = 0.0;
  p.vessel.pitch_amplitude = 0.0;
  return p;
}

std::vector<optim::DriveFunction> ZeroDrives(const CraneModel& model) {
  return std::vector<optim::DriveFunction>(static_cast<size_t>(model.Drives().size()),
                                           testing::ConstantDrive(0.0));
}

// A drive through samples of f every `h` seconds on [0, t_end], piecewise linear (kinks at the
// knots; with h a multiple of the RK4 step, each step sees one linear piece).
optim::DriveFunction NodalDrive(const std::function<double(double)>& f, double t_end, double h) {
  const int n = static_cast<int>(std::lround(t_end / h));
  VectorXd t(n + 1), v(n + 1);
  for (int i = 0; i <= n; ++i) {
    t[i] = i * h;
    v[i] = f(t[i]);
  }
  optim::DriveFunction d;
  d.SetPiecewiseLinear(t, v);
  return d;
}

// The drives of the energy and reduction tests, sampled on 1 s nodes (the kind's default layout
// has 16 over 16 s): gamma'' and alpha'' of x(t) = x(0) + B (1 - cos w t)^2, which starts at
// rest with zero acceleration and stays within [x(0), x(0) + 4 B]. gamma: B = 0.02 rad, w =
// 2 pi / 8 s (up to 4.6 degrees more, |gamma'| < 0.05 rad/s); alpha: B = 0.5 rad, w = 2 pi / 10 s
// (the rope wound in and out by up to 1 m, |r_b alpha'| < 0.45 m/s). The rope stays taut.
std::vector<optim::DriveFunction> SmoothDrives(double t_end) {
  const auto ddot = [](double B, double w) {
    return [B, w](double t) { return 2.0 * B * w * w * (std::cos(w * t) - std::cos(2.0 * w * t)); };
  };
  return {NodalDrive(ddot(0.02, 2.0 * kPi / 8.0), t_end, 1.0),
          NodalDrive(ddot(0.5, 2.0 * kPi / 10.0), t_end, 1.0)};
}

// ---------------------------------------------------------------------------------------------
// The vessel's kinematics, written again from the definition (not crane::VesselMotion).

struct VesselPose {
  double z = 0.0, z_dot = 0.0, z_ddot = 0.0;              // m, m/s, m/s^2
  double theta = 0.0, theta_dot = 0.0, theta_ddot = 0.0;  // rad, rad/s, rad/s^2
};

VesselPose Vessel(const aframe::VesselParams& v, double t) {
  const double w = v.frequency, a = w * t + v.heave_phase, b = w * t + v.pitch_phase;
  VesselPose s;
  s.z = v.heave_amplitude * std::sin(a);
  s.z_dot = v.heave_amplitude * w * std::cos(a);
  s.z_ddot = -v.heave_amplitude * w * w * std::sin(a);
  s.theta = v.pitch_amplitude * std::sin(b);
  s.theta_dot = v.pitch_amplitude * w * std::cos(b);
  s.theta_ddot = -v.pitch_amplitude * w * w * std::sin(b);
  return s;
}

struct Point {
  Vector2d r, v, a;  // m, m/s, m/s^2 (inertial)
};

// r = (0, z_v) + R p, v = (0, z_v') + theta' J R p, a = (0, z_v'') + theta'' J R p - theta'^2 R p
// with R = R(theta_v), J = R(pi/2).
Point OnVessel(const VesselPose& s, const Vector2d& p) {
  const double c = std::cos(s.theta), n = std::sin(s.theta);
  const Vector2d Rp(c * p.x() - n * p.y(), n * p.x() + c * p.y());
  const Vector2d JRp(-Rp.y(), Rp.x());
  const Vector2d ez(0.0, 1.0);
  return {s.z * ez + Rp, s.z_dot * ez + s.theta_dot * JRp,
          s.z_ddot * ez + s.theta_ddot * JRp - s.theta_dot * s.theta_dot * Rp};
}

// The sheave of the rigid A-frame at the angle gamma, in the vessel's frame.
Vector2d SheaveInVessel(const AFrameParams& p, double gamma) {
  return p.frame.hinge + p.boom.Length() * Vector2d(std::sin(gamma), std::cos(gamma));
}

// The beam's mass (kg), first moment (kg m) and moment of inertia (kg m^2) about the hinge,
// from the beam specification (uniform sections plus point masses).
struct BeamInertia {
  double mass = 0.0, first_moment = 0.0, inertia = 0.0;
};
BeamInertia InertiaOf(const rfe::BeamSpec& b) {
  BeamInertia r;
  double x0 = 0.0;
  for (const rfe::BeamSection& s : b.sections) {
    const double x1 = x0 + s.length;
    r.mass += s.mass_per_length * s.length;
    r.first_moment += s.mass_per_length * (x1 * x1 - x0 * x0) / 2.0;
    r.inertia += s.mass_per_length * (x1 * x1 * x1 - x0 * x0 * x0) / 3.0;
    x0 = x1;
  }
  for (const auto& m : b.point_masses) {
    r.mass += m.mass;
    r.first_moment += m.mass * m.position;
    r.inertia += m.mass * m.position * m.position + m.inertia;
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// An independent model of the passive response with a rigid A-frame held at gamma_0 and the drum
// held: the load y = [x_N, z_N, x_N', z_N'] on the rope from W over S, both moving with the vessel.

class HeldFrameLoad {
 public:
  explicit HeldFrameLoad(const AFrameParams& p) : p_(p), sheave_(SheaveInVessel(p, p.frame.angle)) {
    const VesselPose v0 = Vessel(p.vessel, 0.0);
    const Point S = OnVessel(v0, sheave_), W = OnVessel(v0, p.winch.drum);
    l_u0_ = (S.r - W.r).norm() + p.rope.free_length;
    k_r_ = p.rope.EA / l_u0_;  // the drum is held: l_u = l_u0 throughout
    const double weight = p.load.mass * p.gravity;
    const Vector2d r_N = S.r - Vector2d(0.0, p.rope.free_length + weight / k_r_);
    // The free rope below the sheave lengthens as the span W-S shortens.
    const Vector2d e_WS = (S.r - W.r).normalized();
    const double free_rate = -e_WS.dot(S.v - W.v);
    const Vector2d v_N = S.v + free_rate * Vector2d(0.0, -1.0);
    y0_ << r_N, v_N;
  }

  double UnstretchedLength() const { return l_u0_; }
  const Vector4d& Start() const { return y0_; }

  double Tension(double t, const Vector4d& y) const {
    const VesselPose v = Vessel(p_.vessel, t);
    const Point S = OnVessel(v, sheave_), W = OnVessel(v, p_.winch.drum);
    const Vector2d d1 = W.r - S.r, d2 = y.head<2>() - S.r;
    const double l1 = d1.norm(), l2 = d2.norm();
    const double dl = l1 + l2 - l_u0_;
    const double dl_dot = -(d1 / l1).dot(S.v - W.v) + (d2 / l2).dot(y.tail<2>() - S.v);
    return dl > 0.0 ? std::max(0.0, k_r_ * (dl + p_.rope.damping_time * dl_dot)) : 0.0;
  }

  Vector4d Rate(double t, const Vector4d& y) const {
    const VesselPose v = Vessel(p_.vessel, t);
    const Point S = OnVessel(v, sheave_);
    const Vector2d e_NS = (S.r - y.head<2>()).normalized();
    const Vector2d a = (Tension(t, y) * e_NS - p_.load.drag * y.tail<2>()) / p_.load.mass -
                       Vector2d(0.0, p_.gravity);
    Vector4d r;
    r << y.tail<2>(), a;
    return r;
  }

  // Classical RK4 with step h from t to t + h.
  Vector4d Step(double t, const Vector4d& y, double h) const {
    const Vector4d k1 = Rate(t, y);
    const Vector4d k2 = Rate(t + h / 2, y + h / 2 * k1);
    const Vector4d k3 = Rate(t + h / 2, y + h / 2 * k2);
    const Vector4d k4 = Rate(t + h, y + h * k3);
    return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }

 private:
  AFrameParams p_;
  Vector2d sheave_;
  double l_u0_ = 0.0, k_r_ = 0.0;
  Vector4d y0_;
};

// ---------------------------------------------------------------------------------------------
// Helpers for runs through the library.

// The output rows of a simulation (every output_dt).
Trajectory Record(const CraneModel& model, const Criteria& criteria,
                  std::span<const optim::DriveFunction> drives, SimulationOptions options,
                  SimulationResult* result) {
  Trajectory trajectory(model.Outputs());
  TrajectoryRecorder recorder(&trajectory);
  Simulator sim(model, criteria);
  *result = sim.Run(drives, options, &recorder);
  return trajectory;
}

// =============================================================================================
// 1. The reference values of an independent implementation (rigid A-frame, defaults, RK4 1 ms):
// l_u0 = 27.43441 m, r_N(0) = (26.02742, -0.79268) m; zero drives: Omega = 4.88903 m at
// t = 13.28 s, RMS displacement 2.61037 m, minimum rope tension 41154 N.
TEST(AFrameReference, PassiveResponseOfTheDefaultCrane) {
  const AFrameParams p;
  const AFrameCrane crane(p);
  const auto model = crane.Build(kRigid);
  const auto& aframe = static_cast<const AFrameModel&>(*model);
  // Half a unit of the last quoted digit: the reference integrates the same equations with the
  // same RK4 steps, so only its rounding to the quoted digits separates the values.
  EXPECT_NEAR(aframe.Equilibrium().rope_unstretched, 27.43441, 0.5e-5);
  EXPECT_NEAR(model->InitialState()[2], 26.02742, 0.5e-5);
  EXPECT_NEAR(model->InitialState()[3], -0.79268, 0.5e-5);

  Simulator sim(*model, crane.DefaultCriteria(""));
  const SimulationResult r = sim.Run(ZeroDrives(*model));
  ASSERT_TRUE(r.ok) << r.BriefReport();
  EXPECT_TRUE(r.valid) << r.BriefReport();
  EXPECT_EQ(r.objective_name, "Omega");
  EXPECT_NEAR(r.objective, 4.88903, 0.5e-5);
  EXPECT_NEAR(r.objective_time, 13.28, 0.5e-2);
  EXPECT_NEAR(r.MetricOr("rms_displacement"), 2.61037, 0.5e-5);
  EXPECT_NEAR(r.MetricOr("min_rope_force"), 41154.0, 0.5);
  EXPECT_EQ(r.steps, 16000);
}

// =============================================================================================
// 2. The passive response (rigid A-frame held, drum held, defaults with rope damping) against the
// load-and-rope model written above: the same equations integrated by an RK4 of its own with the
// same 1 ms steps. Only the order of floating-point operations differs (the library goes through
// the boom body's frame angle, this code through R(theta_v) of the vessel point): ~1e-15
// relative per evaluation, accumulated over 16000 steps of a stable, damped oscillator, at most
// ~16000 * 30 m * 1e-15 = 5e-10 m (measured 2e-14 m).
TEST(AFramePassiveResponse, MatchesAnIndependentIntegration) {
  constexpr double kRoundOff = 1e-8;  // m, see above
  const AFrameParams p;
  const AFrameCrane crane(p);
  const auto model = crane.Build(kRigid);
  const HeldFrameLoad reference(p);
  // The initial state follows from the definition alone.
  const auto& aframe = static_cast<const AFrameModel&>(*model);
  EXPECT_NEAR(aframe.Equilibrium().rope_unstretched, reference.UnstretchedLength(), 1e-12);
  const int nq = aframe.CoordinateCount();
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(model->InitialState()[2 + k], reference.Start()[k], 1e-12);
    EXPECT_NEAR(model->InitialState()[nq + 2 + k], reference.Start()[2 + k], 1e-12);
  }

  SimulationOptions o;
  o.integrator = IntegratorKind::kRk4;
  o.output_dt = 0.02;
  SimulationResult r;
  const Trajectory trajectory =
      Record(*model, crane.DefaultCriteria(""), ZeroDrives(*model), o, &r);
  ASSERT_TRUE(r.ok) << r.BriefReport();
  ASSERT_EQ(trajectory.rows(), 801);

  const double h = p.integration.dt;
  const int steps = static_cast<int>(std::lround(p.motion.duration / h));
  const int every = static_cast<int>(std::lround(o.output_dt / h));
  Vector4d y = reference.Start();
  double omega = 0.0, rms = 0.0, min_tension = reference.Tension(0.0, y);
  double last_d2 = 0.0, max_dx = 0.0, max_dz = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * h;
    if (k > 0) y = reference.Step((k - 1) * h, y, h);
    const double d2 = (y.head<2>() - reference.Start().head<2>()).squaredNorm();
    omega = std::max(omega, std::sqrt(d2));
    if (k > 0) rms += 0.5 * h * (d2 + last_d2);  // trapezoidal, as the library's RmsOver
    last_d2 = d2;
    min_tension = std::min(min_tension, reference.Tension(t, y));
    if (k % every == 0) {
      const int row = k / every;
      EXPECT_NEAR(trajectory.time(row), t, 1e-9);
      max_dx = std::max(max_dx, std::abs(trajectory.value(row, out::kXN) - y[0]));
      max_dz = std::max(max_dz, std::abs(trajectory.value(row, out::kZN) - y[1]));
    }
  }
  EXPECT_LT(max_dx, kRoundOff);
  EXPECT_LT(max_dz, kRoundOff);
  // The functionals of the same trajectory, evaluated here on the same samples.
  EXPECT_NEAR(r.objective, omega, kRoundOff);
  EXPECT_NEAR(r.MetricOr("rms_displacement"), std::sqrt(rms / p.motion.duration), kRoundOff);
  EXPECT_NEAR(r.MetricOr("min_rope_force"), min_tension, 1e-6 * min_tension);
  // ... and they are the reference's (test 1), so this independent model reproduces it too.
  EXPECT_NEAR(omega, 4.88903, 0.5e-5);
}

// =============================================================================================
// 3. Heave compensation in closed form. No pitch, the A-frame held: the sheave S and the drum W
// translate with z_v alone, |S - W| stays constant, and the free rope below the sheave must
// lengthen with the heave for the load to stay still, i.e. the drum pays out
//     r_b (alpha(t) - alpha(0)) = -(z_v(t) - z_v(0)),   alpha'' = r_h w^2 sin(w t + beta_h) / r_b,
// with the free initial rates gamma'(0) = 0, alpha'(0) = -z_v'(0) / r_b. With a constant k_r the
// load would then not move at all; what remains is k_r = EA / l_u changing with
// l_u = l_u0 + dz_v. For a vertical rope, dl = dl_0 - u (u = z_N - z_N(0)) and exactly
//     m_N u'' = EA (dl_0 - u) / l_u - m_N g = -(m_N g dz_v + EA u) / l_u   (damping aside),
// whose quasi-static solution is u = -m_N g dz_v / EA: the tension stays m_N g and the stretch
// follows m_N g l_u / EA. With the rope's damping, m_N u'' = -k_r (u + beta_r u') - k_r (m_N g /
// EA) dz_v, k_r = EA / l_u (its 4 % change with l_u cancels from the quasi-static part and
// touches only the 0.15 % dynamic one). With beta_h = 0, dz_v = r_h sin(w t), and the rope's
// frequency sqrt(k_r / m_N) = 20.9 rad/s >> w = 0.8 rad/s, the forced response is
//     u = -(m_N g r_h / EA) |H| sin(w t - phi),  1 / H = 1 - w^2 m_N / k_r + i beta_r w,
//     Omega = (m_N g r_h / EA) |H| = 0.8175 mm * 1.0015 = 0.8187 mm,
// (phase lag phi = 8 mrad from the damping), plus a start transient (the load starts at rest,
// the forced response with u' = -m_N g z_v'/EA) of (m_N g r_h w / EA) / sqrt(k_r / m_N) = 3e-5 m,
// decaying with the rope's damping (zeta = beta_r sqrt(k_r / m_N) / 2 = 0.1, e^-2.2t) to
// ~4e-7 m by the first maximum at t = 1.96 s and 4e-8 m by t = 3 s. The passive Omega with the
// same heave is of the order of r_h.
//
// `sway` bounds the load's horizontal motion (m) and `tolerance` (relative) the vertical one
// against u(t) and Omega.
void CheckStabilisation(const ModelOptions& form, double sway, double tolerance) {
  AFrameParams p;
  p.vessel.pitch_amplitude = 0.0;
  p.motion.free_initial_rates = true;
  const AFrameCrane crane(p);
  const auto model = crane.Build(form);
  const auto& aframe = static_cast<const AFrameModel&>(*model);
  ASSERT_EQ(model->Drives().size(), 4);
  ASSERT_EQ(model->Drives().Index("alpha_rate"), 3);
  const aframe::VesselParams& v = p.vessel;
  const double r_b = p.winch.radius, w = v.frequency, T = p.motion.duration;
  const double A = v.heave_amplitude * w * w / r_b;  // rad/s^2
  // alpha'' as a cubic spline through samples every 10 ms: interpolation error
  // 5/384 h^4 A w^4 = 7e-11 rad/s^2 inside and O(h^2 A w^2) = 1e-5 rad/s^2 over the last few
  // knots (natural end condition), negligible; alpha itself is checked to 1e-9 rad below.
  const double h_knots = 0.01;
  const int n = static_cast<int>(std::lround(T / h_knots));
  VectorXd t_k(n + 1), a_k(n + 1);
  for (int i = 0; i <= n; ++i) {
    t_k[i] = i * h_knots;
    a_k[i] = A * std::sin(w * t_k[i] + v.heave_phase);
  }
  optim::DriveFunction alpha_ddot;
  alpha_ddot.SetCubicSpline(t_k, a_k, optim::EndCondition::kNatural, optim::EndCondition::kNatural);
  const double alpha_rate = -Vessel(v, 0.0).z_dot / r_b;
  const std::vector<optim::DriveFunction> drives{testing::ConstantDrive(0.0), alpha_ddot,
                                                 testing::ConstantDrive(0.0),
                                                 testing::ConstantDrive(alpha_rate)};
  SimulationOptions o;
  o.output_dt = 0.01;
  SimulationResult r;
  const Trajectory tr = Record(*model, crane.DefaultCriteria(""), drives, o, &r);
  ASSERT_TRUE(r.ok) << r.BriefReport();
  EXPECT_TRUE(r.valid) << r.BriefReport();

  double alpha_error = 0.0, x_drift = 0.0, u_error = 0.0;
  const double k_r = p.rope.EA / aframe.Equilibrium().rope_unstretched;
  const double static_sink = p.load.mass * p.gravity / p.rope.EA;  // m of sink per m of heave
  const double re = 1.0 - w * w * p.load.mass / k_r, im = p.rope.damping_time * w;  // 1 / H
  const double expected = static_sink * v.heave_amplitude / std::hypot(re, im);
  const double phi = std::atan2(im, re);
  for (int row = 0; row < tr.rows(); ++row) {
    const double t = tr.time(row);
    const double dz_v = Vessel(v, t).z - Vessel(v, 0.0).z;
    alpha_error = std::max(alpha_error, std::abs(tr.value(row, out::kAlpha) + dz_v / r_b));
    x_drift = std::max(x_drift, std::abs(tr.value(row, out::kDxN)));
    if (t > 3.0) {  // after the start transient (3e-5 m, e^-2.2t: < 4e-8 m)
      const double u = -expected * std::sin(w * t + v.heave_phase - phi);
      u_error = std::max(u_error, std::abs(tr.value(row, out::kDzN) - u));
    }
  }
  const char* name = ToString(form.form);
  // The drum follows the heave, r_b alpha = -(z_v - z_v(0)): the spline, and RK4 on a smooth
  // alpha'' (error ~h^4 |alpha''| w^4 T ~ 1e-11 rad).
  EXPECT_LT(alpha_error, 1e-9) << name;
  EXPECT_LT(x_drift, sway) << name;
  EXPECT_LT(u_error, tolerance * expected) << name;
  EXPECT_LT(r.objective, 1e-3) << name;
  EXPECT_GT(r.objective, (1.0 - tolerance) * expected) << name;
  EXPECT_LT(r.objective, (1.0 + tolerance) * std::hypot(expected, sway)) << name;

  // Without the drum drive (all four drives zero) the load rides the heave.
  Simulator passive(*model, crane.DefaultCriteria(""));
  const SimulationResult r0 = passive.Run(ZeroDrives(*model));
  ASSERT_TRUE(r0.ok) << r0.BriefReport();
  EXPECT_GT(r0.objective, 0.5 * v.heave_amplitude) << name;
}

// Rigid A-frame: everything moves vertically, so x_N stays put to round-off (1e-9 m). 0.1 % on
// the vertical: the transient's remainder (5e-4 of Omega at the first maximum, 5e-5 after 3 s),
// k_r's 4 % change acting on the 0.15 % dynamic part (6e-5), u / l_u ~ 3e-5. Measured: Omega
// 0.818715 mm against 0.818672 mm, u(t) within 7e-8 m after 3 s.
TEST(AFrameStabilisation, ExactHeaveCompensationLeavesOnlyTheRopeStretch) {
  CheckStabilisation(kRigid, 1e-9, 1e-3);
}

// The modal A-frame: the heave's acceleration (r_h w^2 = 6.5 % of g) changes the beam's static
// deflection under the transverse part of its weight (1.5e-4 m at the top) by 1e-5 m, mostly
// horizontally. That sways the load on its 15 m pendulum, sqrt(g / l) = 0.81 rad/s, close to
// resonance with w = 0.8 rad/s: from rest it grows like (1e-5 m) sqrt(g / l) t / 2, 6.5e-5 m by
// T = 16 s (measured 6.26e-5 m), bounded here by 1e-4 m. The top's sway delta e_n also changes
// the rope's path W-S-N by e_n . (e_2 - e_1) delta = 0.39 delta = 4e-6 m, which the load follows
// vertically (measured 4.0e-6 m): 1 % of Omega (8.2e-6 m) on the vertical.
TEST(AFrameStabilisation, ExactHeaveCompensationOnTheModalFrame) {
  CheckStabilisation(kModal3, 1e-4, 0.01);
}

// =============================================================================================
// 4. Energy balance. The mechanical energy E (the sum of the energy channels kinetic, gravity,
// boom_elastic, rope) changes by the work of what the model prescribes. From the equations of the
// definition (the load m_N r_N'' = -S e_2 - m_N g e_z, the rope S = k_r dl with k_r = EA / l_u,
// the drum J_b Omega_d' = M - S r_b with Omega_d = alpha' + theta_v' its absolute rate, the
// beam's momentum balance P' = F_H + S (e_1 + e_2) - M_b g e_z):
//   dE/dt = M_c theta'                       cylinders: M_c = -frame_moment on theta (the
//                                            output acts on gamma), theta' = theta_v' - gamma'
//         + F_H . v_H                        the hinge force on the moving hinge
//         + M Omega_d - S r_b theta_v'       the drum (the rope winds on by the relative alpha')
//         + S e_1 . v_W                      the rope's departure point moving with the vessel
//         + S r_b alpha' dl / (2 l_u)        k_r changing with l_u under 1/2 k_r dl^2
//         - D                                the beam's damping, where it is on
// with e_1 = (W - S)/|W - S|, e_2 = (N - S)/|N - S|. With the vessel at rest this is
// frame_moment gamma' + M alpha' + the stiffness term. The hinge work is integrated by parts,
//   int F_H . v_H = [P . v_H] - int P . a_H + int (M_b g e_z - S (e_1 + e_2)) . v_H,
// with the beam's momentum P written here per form (BeamAt). Powers by Simpson's rule on each
// step, the midpoint from the step's dense output. Rope damping and drag are off.

// The beam in the inertial frame, from its definition per form: momentum, energies, top.
// Rigid and modal: the floating frame (docs/rfe-model.md sec. 6) on the moving hinge,
//   P = M_b v_H + d/dt R(theta) [S_1, d.p],
//   T = 1/2 M_b |v_H|^2 + v_H . (P - M_b v_H) + 1/2 [(J_O + p.p) theta'^2 + 2 theta' h.p' + p'.p'],
//   V_g = g (M_b z_H + S_1 sin theta + cos theta d.p), V_e = 1/2 sum omega_k^2 p_k^2,
// with M_b, S_1, J_O from the beam specification and h, d, psi_T, omega from the modal basis.
// Full: the RFE chain from the hinge, theta_i = theta + sum_{k<=i} phi_k, body by body.
struct BeamState {
  Vector2d momentum = Vector2d::Zero();                // kg m/s
  double kinetic = 0.0, gravity = 0.0, elastic = 0.0;  // J
  Vector2d top = Vector2d::Zero();                     // m, the sheave
};

BeamState BeamAt(const AFrameModel& model, double t, Eigen::Ref<const VectorXd> x) {
  const AFrameParams& p = model.Params();
  const int nq = model.CoordinateCount(), n_def = nq - 4;
  const VesselPose v = Vessel(p.vessel, t);
  const Point H = OnVessel(v, p.frame.hinge);
  const double theta = kPi / 2 + v.theta - x[0], theta_dot = v.theta_dot - x[nq];
  const double g = p.gravity;
  BeamState b;
  if (model.Form() == BoomForm::kFull) {
    const std::vector<rfe::RigidElement>& rfes = model.Boom().rfe.Rfes();
    const std::vector<rfe::SpringDampingElement>& sdes = model.Boom().rfe.Sdes();
    Vector2d r = H.r, v_joint = H.v;
    double th = theta, om = theta_dot;
    for (int i = 0; i < static_cast<int>(rfes.size()); ++i) {
      if (i > 0) {
        th += x[3 + i];
        om += x[nq + 3 + i];
        b.elastic += 0.5 * sdes[static_cast<size_t>(i - 1)].stiffness * x[3 + i] * x[3 + i];
      }
      const rfe::RigidElement& e = rfes[static_cast<size_t>(i)];
      const Vector2d ex(std::cos(th), std::sin(th)), ep(-std::sin(th), std::cos(th));
      const Vector2d v_c = v_joint + e.centroid * om * ep;
      b.momentum += e.mass * v_c;
      b.kinetic += 0.5 * e.mass * v_c.squaredNorm() + 0.5 * e.inertia * om * om;
      b.gravity += e.mass * g * (r + e.centroid * ex).y();
      r += e.length * ex;
      v_joint += e.length * om * ep;
    }
    b.top = r;
    return b;
  }
  const modal::ModalBasis& basis = model.Boom().basis;
  const BeamInertia beam = InertiaOf(p.boom);
  const Eigen::Map<const VectorXd> q(x.data() + 4, n_def), q_dot(x.data() + nq + 4, n_def);
  const double dp = n_def > 0 ? basis.d.dot(q) : 0.0, dp_dot = n_def > 0 ? basis.d.dot(q_dot) : 0.0;
  const double w = n_def > 0 ? basis.psi_tip.dot(q) : 0.0;
  const double hp = n_def > 0 ? basis.h.dot(q_dot) : 0.0;
  const double c = std::cos(theta), s = std::sin(theta);
  const auto R = [c, s](double a, double bb) { return Vector2d(c * a - s * bb, s * a + c * bb); };
  const Vector2d P_rel = theta_dot * R(-dp, beam.first_moment) + R(0.0, dp_dot);
  b.momentum = beam.mass * H.v + P_rel;
  b.kinetic = 0.5 * beam.mass * H.v.squaredNorm() + H.v.dot(P_rel) +
              0.5 * ((beam.inertia + q.squaredNorm()) * theta_dot * theta_dot +
                     2.0 * theta_dot * hp + q_dot.squaredNorm());
  b.gravity = g * (beam.mass * H.r.y() + beam.first_moment * s + c * dp);
  for (int k = 0; k < n_def; ++k) {
    b.elastic += 0.5 * basis.omega[k] * basis.omega[k] * q[k] * q[k];
  }
  b.top = H.r + R(basis.length, w);
  return b;
}

class BalanceObserver final : public rfe::IntegrationObserver {
 public:
  BalanceObserver(const AFrameModel& model, System* system)
      : model_(model),
        p_(model.Params()),
        system_(system),
        nq_(model.CoordinateCount()),
        y_(out::kOutputCount),
        e_(out::kEnergyCount),
        x_mid_(model.StateSize()),
        x_last_(model.StateSize()),
        M_b_(InertiaOf(model.Params().boom).mass) {}

  double energy_start = 0.0, energy_end = 0.0;  // J
  double work = 0.0;                            // J, integral of the power
  double boundary = 0.0;                        // J, [P . v_H] from the integration by parts
  double work_scale = 0.0;                      // J, integral of the power terms' magnitudes
  double energy_range = 0.0;                    // J, max - min of E over the run
  double min_tension = 1e300;                   // N

  bool OnStep(double t, Eigen::Ref<const VectorXd> x, std::int64_t step,
              const rfe::DenseOutput* dense) override {
    double abs_power = 0.0;
    const double power = Power(t, x, &abs_power);
    system_->Energies(t, x, e_);
    const double E = e_.sum();
    if (step == 0) {
      energy_start = E;
      e_min_ = e_max_ = E;
      boundary = -MomentumTerm(t, x);
    } else {
      const double t0 = dense->StepBegin(), t1 = dense->StepEnd();
      dense->Evaluate(0.5 * (t0 + t1), x_mid_);
      double abs_mid = 0.0;
      const double mid = Power(0.5 * (t0 + t1), x_mid_, &abs_mid);
      work += (t1 - t0) / 6.0 * (last_power_ + 4.0 * mid + power);
      work_scale += (t1 - t0) / 6.0 * (last_abs_ + 4.0 * abs_mid + abs_power);
    }
    last_power_ = power;
    last_abs_ = abs_power;
    energy_end = E;
    e_min_ = std::min(e_min_, E);
    e_max_ = std::max(e_max_, E);
    energy_range = e_max_ - e_min_;
    t_last_ = t;
    x_last_ = x;
    return true;
  }
  // Adds [P . v_H] at the end.
  void Finish() { boundary += MomentumTerm(t_last_, x_last_); }

 private:
  double MomentumTerm(double t, Eigen::Ref<const VectorXd> x) const {
    return BeamAt(model_, t, x).momentum.dot(OnVessel(Vessel(p_.vessel, t), p_.frame.hinge).v);
  }

  // The beam's damping (W): p'^T C p' of the modal damping, sum d_k phi_k'^2 of the sdes.
  double BeamDissipation(Eigen::Ref<const VectorXd> x) const {
    const int n_def = nq_ - 4;
    const Eigen::Map<const VectorXd> rates(x.data() + nq_ + 4, n_def);
    if (model_.Form() == BoomForm::kFull) {
      double D = 0.0;
      for (int k = 0; k < n_def; ++k) {
        D += model_.Boom().rfe.Sdes()[static_cast<size_t>(k)].damping * rates[k] * rates[k];
      }
      return D;
    }
    return n_def == 0 ? 0.0 : rates.dot(model_.Boom().basis.damping * rates);
  }

  double Power(double t, Eigen::Ref<const VectorXd> x, double* abs_power) {
    system_->Outputs(t, x, y_);
    const VesselPose v = Vessel(p_.vessel, t);
    const Point H = OnVessel(v, p_.frame.hinge), W = OnVessel(v, p_.winch.drum);
    const Vector2d r_S(y_[out::kXS], y_[out::kZS]), r_N(x[2], x[3]);
    const double S = y_[out::kRopeForce];
    min_tension = std::min(min_tension, S);
    const Vector2d e1 = (W.r - r_S).normalized(), e2 = (r_N - r_S).normalized();
    const double gamma_dot = x[nq_], alpha = x[1], alpha_dot = x[nq_ + 1];
    const double r_b = p_.winch.radius;
    const double l_u = model_.Equilibrium().rope_unstretched - r_b * alpha;
    const double dl = (W.r - r_S).norm() + (r_N - r_S).norm() - l_u;
    const Vector2d P = BeamAt(model_, t, x).momentum;
    const double terms[] = {
        -y_[out::kFrameMoment] * (v.theta_dot - gamma_dot),                    // cylinders
        y_[out::kTorque] * (alpha_dot + v.theta_dot) - S * r_b * v.theta_dot,  // drum
        S * e1.dot(W.v),                                                       // departure point
        S * r_b * alpha_dot * dl / (2.0 * l_u),                                // k_r(l_u)
        (M_b_ * p_.gravity * Vector2d(0.0, 1.0) - S * (e1 + e2)).dot(H.v) - P.dot(H.a),  // hinge
        -BeamDissipation(x),
    };
    double sum = 0.0;
    *abs_power = 0.0;
    for (double term : terms) {
      sum += term;
      *abs_power += std::abs(term);
    }
    return sum;
  }

  const AFrameModel& model_;
  const AFrameParams& p_;
  System* system_;
  int nq_;
  VectorXd y_, e_, x_mid_, x_last_;
  double M_b_;
  double last_power_ = 0.0, last_abs_ = 0.0, t_last_ = 0.0, e_min_ = 0.0, e_max_ = 0.0;
};

struct Balance {
  double dE = 0.0;           // J, E(T) - E(0)
  double work = 0.0;         // J, the work of the prescribed motions (less the beam's damping)
  double scale = 0.0;        // J, integral of the power terms' magnitudes
  double range = 0.0;        // J, max - min of E
  double min_tension = 0.0;  // N
};

Balance RunBalance(const AFrameParams& p, const ModelOptions& form,
                   const std::vector<optim::DriveFunction>& drives, rfe::Integrator& integrator) {
  const AFrameModel model(p, form);
  auto system = model.MakeSystem();
  system->SetDrives(drives);
  VectorXd x(model.StateSize());
  system->StartState(x);
  BalanceObserver observer(model, system.get());
  const rfe::IntegrationSummary s =
      integrator.Integrate(*system, 0.0, p.motion.duration, x, &observer);
  EXPECT_EQ(s.termination, rfe::IntegrationTermination::kSuccess) << s.BriefReport();
  observer.Finish();
  return {observer.energy_end - observer.energy_start, observer.work + observer.boundary,
          observer.work_scale, observer.energy_range, observer.min_tension};
}

// Every form with the integrator it needs, the tolerance relative to the exchanged work
// (the integral of the power terms' magnitudes, 3e5..2e6 J here):
//  rigid  undamped, RK4 at 1 ms: the rope-load oscillation at h omega = 0.02; RK4's and
//         Simpson's h^4 errors: measured 2e-13, tolerance 1e-9.
//  modal  undamped, RK4 at 0.1 ms: its clamped modes up to 2.4e3 rad/s at h omega = 0.24, whose
//         energy RK4 loses like (h omega)^6 per step: measured 7e-13 from the static start, and
//         7e-8 with ~100 J in the beam's vibration (a start 4 mm off the static deflection):
//         tolerance 1e-7.
//  full   20 elements up to 1.2e5 rad/s: undamped, CVODE needs > 1e6 steps for 0.4 s at rtol
//         1e-10 (its error control follows the undamped sde oscillations), so the beam keeps its
//         2 % damping here and its dissipation D = sum d_k phi_k'^2 enters the balance; CVODE at
//         rtol 1e-8, max_step 1 ms: measured 1e-10 with the vessel at rest, tolerance 1e-8.
void CheckBalance(AFrameParams p, const std::vector<optim::DriveFunction>& drives,
                  const char* what) {
  p = Undamped(p);
  rfe::Rk4Integrator rk4_1ms(rfe::Rk4Options{.step = 1e-3});
  rfe::Rk4Integrator rk4_01ms(rfe::Rk4Options{.step = 1e-4});
  rfe::CvodeOptions co;
  co.rtol = 1e-8;
  co.atol = 1e-11;
  co.max_step = 1e-3;
  rfe::CvodeIntegrator cvode(co);
  const struct {
    ModelOptions form;
    rfe::Integrator* integrator;
    double tolerance;
    bool beam_damping;
  } cases[] = {{kRigid, &rk4_1ms, 1e-9, false},
               {kModal3, &rk4_01ms, 1e-7, false},
               {kFull20, &cvode, 1e-8, true}};
  for (const auto& c : cases) {
    AFrameParams pc = p;
    if (c.beam_damping) pc.boom.damping_ratio = 0.02;
    const Balance b = RunBalance(pc, c.form, drives, *c.integrator);
    const char* name = ToString(c.form.form);
    EXPECT_GT(b.min_tension, 0.0) << what << ", " << name;       // the rope stays taut
    EXPECT_GT(b.range, 0.01 * b.scale) << what << ", " << name;  // the energy does change
    EXPECT_NEAR(b.dE, b.work, c.tolerance * b.scale)
        << what << ", " << name << ": dE = " << b.dE << " J, work = " << b.work
        << " J, |work| = " << b.scale << " J, E range " << b.range << " J";
  }
}

// The vessel at rest: the hinge and the drum stand still and the work is frame_moment * gamma'
// and the drum's torque * alpha' (plus the stiffness term).
TEST(AFrameEnergyBalance, CylindersAndWinchOnAVesselAtRest) {
  const AFrameParams p = AtRest(AFrameParams());
  CheckBalance(p, SmoothDrives(p.motion.duration), "vessel at rest, smooth drives");
}

// The vessel heaving and pitching, both drives zero: the work is all the vessel's (the hinge
// force, the cylinders holding gamma, the drum turning with the deck, the departure point).
TEST(AFrameEnergyBalance, HeavingAndPitchingVesselWithDrivesHeld) {
  const AFrameParams p;
  const AFrameModel model(p, kRigid);
  CheckBalance(p, ZeroDrives(model), "vessel moving, drives zero");
}

// Both at once.
TEST(AFrameEnergyBalance, HeavingAndPitchingVesselWithSmoothDrives) {
  const AFrameParams p;
  CheckBalance(p, SmoothDrives(p.motion.duration), "vessel moving, smooth drives");
}

// The energy channels themselves against BeamAt and the definition, at states with the vessel
// heaving and pitching, every rate nonzero and the rope taut. Same quantities, other operation
// order: 1e-9 relative (plus 1e-6 J for channels near zero).
TEST(AFrameEnergyBalance, ChannelsAreTheEnergiesOfTheState) {
  const AFrameParams p;
  for (const ModelOptions& form : {kRigid, kModal3, testing::Full(6)}) {
    const AFrameModel model(p, form);
    const int nq = model.CoordinateCount();
    auto system = model.MakeSystem();
    const std::vector<optim::DriveFunction> zero = ZeroDrives(model);
    system->SetDrives(zero);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 3; ++trial) {
      const double t = 1.3 + 2.1 * trial;
      VectorXd x = model.InitialState();
      x[0] += 0.1 * u(rng);
      x[1] = 0.3 * u(rng);
      x[2] += 1.0 * u(rng);
      for (int k = 4; k < nq; ++k) x[k] += (form.form == BoomForm::kFull ? 1e-3 : 0.05) * u(rng);
      for (int k = 0; k < nq; ++k) x[nq + k] = (k < 4 ? 0.5 : 5.0) * u(rng);
      VectorXd y(out::kOutputCount), e(out::kEnergyCount);
      ASSERT_TRUE(system->Outputs(t, x, y));
      x[1] += (0.03 - y[out::kRopeElongation]) / p.winch.radius;  // stretched by 3 cm
      system->Energies(t, x, e);

      const VesselPose v = Vessel(p.vessel, t);
      const BeamState beam = BeamAt(model, t, x);
      const Point W = OnVessel(v, p.winch.drum);
      const Vector2d r_N(x[2], x[3]), v_N(x[nq + 2], x[nq + 3]);
      const double spin = x[nq + 1] + v.theta_dot;  // the drum's absolute rate
      const double l_u = model.Equilibrium().rope_unstretched - p.winch.radius * x[1];
      const double dl = (W.r - beam.top).norm() + (r_N - beam.top).norm() - l_u;
      ASSERT_NEAR(dl, 0.03, 1e-6);  // the sheave where the model has it (see the outputs)
      const double expected[] = {beam.kinetic + 0.5 * p.winch.inertia * spin * spin +
                                     0.5 * p.load.mass * v_N.squaredNorm(),
                                 beam.gravity + p.load.mass * p.gravity * r_N.y(), beam.elastic,
                                 0.5 * p.rope.EA / l_u * dl * dl};
      for (int k = 0; k < out::kEnergyCount; ++k) {
        EXPECT_NEAR(e[k], expected[k], 1e-9 * std::abs(expected[k]) + 1e-6)
            << ToString(form.form) << " trial " << trial << ": energy channel "
            << model.Energies()[k].name;
      }
    }
  }
}

// =============================================================================================
// 5. Static equilibrium with the vessel at rest, both drives zero. At t = 0 the tension is m_N g
// (the load hangs still), the drum torque m_N g r_b, the cylinders' moment the static moment of
// the beam's weight and the rope about the hinge, and the beam is deflected as an Euler-Bernoulli
// cantilever under the transverse parts of the rope force and the weight:
//   delta = P_n L^3 / (3 EI) + q_n L^4 / (8 EI),
//   P_n = S (e_1 + e_2) . e_n - m_top g cos theta_0,  q_n = -mu g cos theta_0,
//   e_n = (-sin theta_0, cos theta_0), theta_0 = pi/2 - gamma_0.
// Then nothing moves.
void CheckStatic(const ModelOptions& form) {
  const AFrameParams p = AtRest(AFrameParams());
  const AFrameCrane crane(p);
  const auto model = crane.Build(form);
  const double weight = p.load.mass * p.gravity;
  const double theta0 = kPi / 2 - p.frame.angle;
  const Vector2d e_a(std::cos(theta0), std::sin(theta0)), e_n(-std::sin(theta0), std::cos(theta0));
  const Vector2d S0 = SheaveInVessel(p, p.frame.angle);  // the vessel frame is the inertial one
  const Vector2d e1 = (p.winch.drum - S0).normalized(), e2(0.0, -1.0);
  const Vector2d F = weight * (e1 + e2);
  const BeamInertia beam = InertiaOf(p.boom);
  const double L = p.boom.Length();
  ASSERT_EQ(p.boom.sections.size(), 1u);
  ASSERT_EQ(p.boom.point_masses.size(), 1u);
  const double EI = p.boom.sections[0].EI, mu = p.boom.sections[0].mass_per_length;
  const double m_top = p.boom.point_masses[0].mass;
  const double P_n = F.dot(e_n) - m_top * p.gravity * std::cos(theta0);
  const double q_n = -mu * p.gravity * std::cos(theta0);
  const double delta = P_n * L * L * L / (3.0 * EI) + q_n * L * L * L * L / (8.0 * EI);
  // Moment on gamma that holds the frame: the rope's and the weight's moments about the hinge in
  // the sense of theta (counter-clockwise); gamma turns the other way.
  const double moment =
      L * (e_a.x() * F.y() - e_a.y() * F.x()) - p.gravity * beam.first_moment * std::cos(theta0);

  auto system = model->MakeSystem();
  const std::vector<optim::DriveFunction> zero = ZeroDrives(*model);
  system->SetDrives(zero);
  VectorXd x(model->StateSize()), y(out::kOutputCount);
  system->StartState(x);
  ASSERT_TRUE(system->Outputs(0.0, x, y));
  const char* name = ToString(form.form);
  constexpr double kRoundOff = 1e-9;  // relative: the same closed form, other operation order
  EXPECT_NEAR(y[out::kRopeForce], weight, kRoundOff * weight) << name;
  EXPECT_NEAR(y[out::kTorque], weight * p.winch.radius, kRoundOff * weight * p.winch.radius)
      << name;
  if (form.form == BoomForm::kRigid) {
    EXPECT_NEAR(y[out::kFrameMoment], moment, kRoundOff * std::abs(moment)) << name;
    EXPECT_EQ(y[out::kTipDeflection], 0.0);
  } else {
    // 0.5 %: the deflection (~1e-3 m) moves the lines of action by 1e-4 of the 10 m lever and
    // turns the rope by 1e-4 rad, the RFE chain's midpoint rule is 1 - 1/(4 n^2) of the
    // continuum (6e-4), m = 3 modes keep 99.9 % of the static compliance, the axial force is
    // 6e-4 of the buckling load (P-delta). Measured: tip 9.2103e-4 m (modal), 9.2181e-4 m (full)
    // against 9.2182e-4 m; moment 4.5e-4 above the rigid one.
    constexpr double kBeamTheory = 5e-3;
    EXPECT_NEAR(y[out::kFrameMoment], moment, kBeamTheory * std::abs(moment)) << name;
    EXPECT_NEAR(y[out::kTipDeflection], delta, kBeamTheory * std::abs(delta))
        << name << ": Euler-Bernoulli tip deflection " << delta << " m";
  }

  // A few seconds of it: the load and the beam stay where they are (rope-load period 0.3 s, the
  // beam's first clamped period ~0.03 s: many periods of any left-over oscillation).
  SimulationOptions o;
  o.t_end = 4.0;
  o.output_dt = 0.005;
  SimulationResult r;
  const Trajectory tr = Record(*model, crane.DefaultCriteria(""), zero, o, &r);
  ASSERT_TRUE(r.ok) << r.BriefReport();
  double d = 0.0, v = 0.0, tip = 0.0, dS = 0.0;
  for (int row = 0; row < tr.rows(); ++row) {
    d = std::max(d, tr.value(row, out::kDisplacement));
    v = std::max(v, std::hypot(tr.value(row, out::kXNDot), tr.value(row, out::kZNDot)));
    tip = std::max(tip, std::abs(tr.value(row, out::kTipDeflection) - y[out::kTipDeflection]));
    dS = std::max(dS, std::abs(tr.value(row, out::kRopeForce) - weight));
  }
  // The state is an equilibrium up to the static solve's Newton tolerance (steps below 1e-12 of
  // the unknowns' scale: residual accelerations ~1e-12) and round-off: 1 nm, 1 nm/s, 1 mN of
  // 49 kN (measured: 3e-15 m, 1e-13 m/s, 7e-9 N). A start off the static deflection shows as
  // millimetres (4 mm off: 8.5 mm of load motion, 8 kN of tension swing).
  EXPECT_LT(d, 1e-9) << name;
  EXPECT_LT(v, 1e-9) << name;
  EXPECT_LT(tip, 1e-9) << name;
  EXPECT_LT(dS, 1e-3) << name;
}

TEST(AFrameStaticEquilibrium, RigidFrame) { CheckStatic(kRigid); }
TEST(AFrameStaticEquilibrium, ModalFrame) { CheckStatic(kModal3); }
TEST(AFrameStaticEquilibrium, FullFrame) { CheckStatic(kFull20); }

// =============================================================================================
// 6. The modal A-frame (m = 3) against the full RFE chain (20 elements), the Chrono habit: the
// passive response and a smooth drive of both cylinders and winch, through the same simulator
// (RK4 for the modal form, CVODE for the full one). 1 % on Omega and the tension extremes, and
// channel by channel the kind's own verification tolerances (1e-3 m on the displacement, 1 % of
// m_N g on the tension): 3 clamped modes keep 99.9 % of the static compliance and the beam's
// first mode, ~100 times faster than the rope, hardly takes part. Measured: Omega within
// 1.3e-6 (passive) and 2.6e-7 (smooth drives) of each other, the displacement within 3e-5 m, the
// tension within 0.5 N.
TEST(AFrameReduction, ModalThreeModesMatchesTheFullChain) {
  constexpr double kReduction = 0.01;
  const AFrameParams p;
  const AFrameCrane crane(p);
  const auto modal = crane.Build(kModal3);
  const auto full = crane.Build(kFull20);
  const Criteria criteria = crane.DefaultCriteria("");
  const double weight = p.load.mass * p.gravity;
  const std::vector<optim::DriveFunction> passive = ZeroDrives(*modal);
  const std::vector<optim::DriveFunction> smooth = SmoothDrives(p.motion.duration);
  for (const auto* drives : {&passive, &smooth}) {
    SimulationResult rm, rf;
    const Trajectory tm = Record(*modal, criteria, *drives, SimulationOptions(), &rm);
    const Trajectory tf = Record(*full, criteria, *drives, SimulationOptions(), &rf);
    ASSERT_TRUE(rm.ok) << rm.BriefReport();
    ASSERT_TRUE(rf.ok) << rf.BriefReport();
    const char* what = drives == &passive ? "passive" : "smooth drives";
    EXPECT_NEAR(rm.objective, rf.objective, kReduction * rf.objective) << what;
    for (const char* metric : {"rms_displacement", "min_rope_force", "max_rope_force"}) {
      EXPECT_NEAR(rm.MetricOr(metric), rf.MetricOr(metric),
                  kReduction * std::abs(rf.MetricOr(metric)))
          << what << ": " << metric;
    }
    ASSERT_EQ(tm.rows(), tf.rows());
    double d_displacement = 0.0, d_tension = 0.0;
    for (int row = 0; row < tm.rows(); ++row) {
      ASSERT_NEAR(tm.time(row), tf.time(row), 1e-9);
      d_displacement = std::max(d_displacement, std::abs(tm.value(row, out::kDisplacement) -
                                                         tf.value(row, out::kDisplacement)));
      d_tension = std::max(
          d_tension, std::abs(tm.value(row, out::kRopeForce) - tf.value(row, out::kRopeForce)));
    }
    EXPECT_LT(d_displacement, 1e-3) << what;
    EXPECT_LT(d_tension, 0.01 * weight) << what;
  }
}

// =============================================================================================
// 7. The Lagrange equations of the 2nd kind, d/dt dT/dq' - dT/dq + dV/dq = Q, vessel at rest,
// dissipation off, q = [gamma, alpha, x_N, z_N, deformation], with T and V written here
// (T = 1/2 q'^T A(q) q' with A by polarisation, dA/dt, dT/dq, dV/dq by central differences) at
// random states with the rope taut. Q_gamma = frame_moment, Q_alpha = torque (the outputs the
// prescribed gamma'' and alpha'' need), Q = 0 on the load and the deformation, whose
// accelerations come from the model. The rope's stiffness is frozen at the current l_u (the
// model's S = k_r dl and drum reaction S r_b).

// Central differences with h = 1e-6 on energies ~1e6 J: truncation ~h^2, round-off
// ~1e-16 * 1e6 / 1e-6 = 1e-4 J/unit against terms of 1e3..1e6: 1e-6 relative plus a floor.
constexpr double kLagrangeTolerance = 1e-6;
constexpr double kFdStep = 1e-6;

struct Energies {
  std::function<double(const VectorXd& q, const VectorXd& v)> T;
  std::function<double(const VectorXd& q)> V;
};

// The load, the drum and the rope (stiffness k frozen) with the sheave at r_S.
double LoadRopeKinetic(const AFrameParams& p, const VectorXd& v) {
  return 0.5 * p.winch.inertia * v[1] * v[1] + 0.5 * p.load.mass * (v[2] * v[2] + v[3] * v[3]);
}
double LoadRopePotential(const AFrameParams& p, double l_u0, double k, const VectorXd& q,
                         const Vector2d& r_S) {
  const Vector2d r_N(q[2], q[3]);
  const double dl =
      (p.winch.drum - r_S).norm() + (r_N - r_S).norm() - (l_u0 - p.winch.radius * q[1]);
  return p.load.mass * p.gravity * q[3] + 0.5 * k * std::max(0.0, dl) * std::max(0.0, dl);
}

// Rigid and modal: the floating-frame boom (docs/rfe-model.md sec. 6) at theta = pi/2 - gamma,
// T_b = 1/2 [(J_O + p.p) theta'^2 + 2 theta' h.p' + p'.p'],
// V_b = g (S_1 sin theta + cos theta d.p) + 1/2 sum omega_k^2 p_k^2, r_S = H + R(theta) [L, psi.p].
// The rigid beam's J_O and S_1 from the beam specification, the modal constants from the basis.
Energies ReducedEnergies(const AFrameModel& model, double k) {
  const AFrameParams& p = model.Params();
  const modal::ModalBasis& b = model.Boom().basis;
  const int m = b.modes;
  const BeamInertia beam = InertiaOf(p.boom);
  const double l_u0 = model.Equilibrium().rope_unstretched;
  Energies e;
  e.T = [&p, &b, m, beam](const VectorXd& q, const VectorXd& v) {
    const VectorXd pm = q.segment(4, m), pd = v.segment(4, m);
    const double th_dot = -v[0];
    return 0.5 * ((beam.inertia + pm.squaredNorm()) * th_dot * th_dot + 2.0 * th_dot * b.h.dot(pd) +
                  pd.squaredNorm()) +
           LoadRopeKinetic(p, v);
  };
  e.V = [&p, &b, m, beam, l_u0, k](const VectorXd& q) {
    const VectorXd pm = q.segment(4, m);
    const double th = kPi / 2 - q[0], c = std::cos(th), s = std::sin(th);
    const double w = b.psi_tip.dot(pm);
    const Vector2d r_S = p.frame.hinge + Vector2d(c * b.length - s * w, s * b.length + c * w);
    return p.gravity * (beam.first_moment * s + c * b.d.dot(pm)) +
           0.5 * (b.omega.array().square() * pm.array().square()).sum() +
           LoadRopePotential(p, l_u0, k, q, r_S);
  };
  return e;
}

// Full: the RFE chain written from scratch from the hinge, theta_i = pi/2 - gamma + sum phi_k,
// joints r_{i+1} = r_i + lambda_i e(theta_i), centroids r_i + a_i e(theta_i).
Energies FullEnergies(const AFrameModel& model, double k) {
  const AFrameParams& p = model.Params();
  const std::vector<rfe::RigidElement>& rfes = model.Boom().rfe.Rfes();
  const std::vector<rfe::SpringDampingElement>& sdes = model.Boom().rfe.Sdes();
  const int n = static_cast<int>(sdes.size());
  const double l_u0 = model.Equilibrium().rope_unstretched;
  Energies e;
  e.T = [&p, &rfes](const VectorXd& q, const VectorXd& v) {
    return LoadRopeKinetic(p, v) + testing::ChainKinetic(rfes, kPi / 2 - q[0], -v[0], q.data() + 4, v.data() + 4);
  };
  e.V = [&p, &rfes, &sdes, n, l_u0, k](const VectorXd& q) {
    double V = 0.0, th = kPi / 2 - q[0];
    Vector2d r = p.frame.hinge;
    for (int i = 0; i <= n; ++i) {
      if (i > 0) {
        th += q[3 + i];
        V += 0.5 * sdes[i - 1].stiffness * q[3 + i] * q[3 + i];
      }
      const Vector2d ex(std::cos(th), std::sin(th));
      V += rfes[i].mass * p.gravity * (r + rfes[i].centroid * ex).y();
      r += rfes[i].length * ex;
    }
    return V + LoadRopePotential(p, l_u0, k, q, r);
  };
  return e;
}

void CheckLagrange(const ModelOptions& form, double deformation_scale) {
  const AFrameParams p = AtRest(Undamped(AFrameParams()));
  const AFrameModel model(p, form);
  const int nq = model.CoordinateCount();
  // gamma'' = 0.05 rad/s^2, alpha'' = 0.7 rad/s^2: both generalised forces carry inertia terms.
  const std::vector<optim::DriveFunction> drives{testing::ConstantDrive(0.05),
                                                 testing::ConstantDrive(0.7)};
  auto system = model.MakeSystem();
  system->SetDrives(drives);
  std::mt19937 rng(20240917);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    VectorXd x = model.InitialState();
    const double t = 0.37 + trial;
    x[0] += 0.2 * u(rng);  // gamma within +-0.2 rad of 10 degrees
    x[1] = 0.5 * u(rng);
    for (int k = 4; k < nq; ++k) x[k] += deformation_scale * u(rng);
    for (int k = 0; k < nq; ++k) x[nq + k] = (k < 4 ? 1.0 : 300.0 * deformation_scale) * u(rng);
    x[nq] *= 0.2;          // gamma' ~0.2 rad/s
    x[2] += 2.0 * u(rng);  // the load off the sheave's vertical
    // Rope taut: wound in until it is stretched by 5 cm.
    VectorXd y(out::kOutputCount);
    ASSERT_TRUE(system->Outputs(t, x, y));
    x[1] += (0.05 - y[out::kRopeElongation]) / p.winch.radius;
    ASSERT_TRUE(system->Outputs(t, x, y));
    ASSERT_GT(y[out::kRopeForce], 0.0);

    VectorXd xdot(2 * nq);
    ASSERT_TRUE(system->Derivative(t, x, xdot));
    const VectorXd q = x.head(nq), v = x.tail(nq), a = xdot.tail(nq);
    EXPECT_EQ(a[0], 0.05);
    EXPECT_EQ(a[1], 0.7);
    const double k = p.rope.EA / (model.Equilibrium().rope_unstretched - p.winch.radius * x[1]);
    const Energies e =
        form.form == BoomForm::kFull ? FullEnergies(model, k) : ReducedEnergies(model, k);
    const testing::LagrangeTerms L = testing::LagrangeTermsAt(e.T, e.V, q, v, a, kFdStep);
    for (int c = 0; c < nq; ++c) {
      const double Q = c == 0 ? y[out::kFrameMoment] : c == 1 ? y[out::kTorque] : 0.0;
      const double residual = L.A_a[c] + L.A_dot_v[c] - L.dT_dq[c] + L.dV_dq[c] - Q;
      const double scale = std::abs(L.A_a[c]) + std::abs(L.A_dot_v[c]) + std::abs(L.dT_dq[c]) +
                           std::abs(L.dV_dq[c]) + std::abs(Q);
      EXPECT_LE(std::abs(residual), kLagrangeTolerance * scale + L.floor)
          << ToString(form.form) << " trial " << trial << " coordinate " << model.StateName(c)
          << ": A q'' = " << L.A_a[c] << ", dV/dq = " << L.dV_dq[c] << ", Q = " << Q;
    }
  }
}

TEST(AFrameLagrange, RigidFrameEquationsFollowFromTheEnergies) { CheckLagrange(kRigid, 0.0); }
TEST(AFrameLagrange, ModalFrameEquationsFollowFromTheEnergies) { CheckLagrange(kModal3, 0.3); }
TEST(AFrameLagrange, FullFrameEquationsFollowFromTheEnergies) {
  CheckLagrange(testing::Full(6), 0.05);  // large sde rotations: the chain is exact in them
}

// The rigid beam's inertia constants of the basis are those of the specification (the rigid and
// modal energies above rely on it): a uniform beam and a point mass, exact in the RFE division.
TEST(AFrameLagrange, BeamConstantsMatchTheSpecification) {
  const AFrameParams p;
  const BeamInertia beam = InertiaOf(p.boom);
  EXPECT_DOUBLE_EQ(beam.mass, 3500.0);
  EXPECT_DOUBLE_EQ(beam.first_moment, 20000.0);
  EXPECT_DOUBLE_EQ(beam.inertia, 150000.0);
  for (const ModelOptions& o : {kRigid, kModal3}) {
    const AFrameModel model(p, o);
    const modal::ModalBasis& b = model.Boom().basis;
    EXPECT_NEAR(b.mass, beam.mass, 1e-9 * beam.mass);
    EXPECT_NEAR(b.S_1, beam.first_moment, 1e-9 * beam.first_moment);
    // The RFE division lumps each segment's rotary inertia into its rigid element exactly.
    EXPECT_NEAR(b.J_O, beam.inertia, 1e-9 * beam.inertia);
  }
}

}  // namespace
}  // namespace rfekit::crane
