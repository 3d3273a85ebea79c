// The telescopic crane's channels, forms and drive problem (docs/telescopic-crane.md).
#include "crane/telescopic/telescopic_crane.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <Eigen/Dense>

#include "crane/plausibility.h"
#include "crane/simulator.h"
#include "optim/drive_parameterisation.h"

namespace rfekit::crane::telescopic {
namespace {

// The trapezoid's unit patterns: +1 at the start-up nodes before t_R, -1 at the braking nodes
// after t_H (decision vectors of the layout).
std::pair<Eigen::VectorXd, Eigen::VectorXd> TrapezoidPatterns(
    const optim::ThreePhaseLayout& layout) {
  Eigen::VectorXd up = Eigen::VectorXd::Zero(layout.DecisionSize());
  Eigen::VectorXd down = up;
  up.head(layout.n1).setOnes();
  down.tail(layout.n2).setConstant(-1.0);
  return {up, down};
}

}  // namespace

ChannelTable TelescopicCrane::Drives(std::string_view variant) const {
  return DriveChannels(ResolveVariant(variant));
}

std::vector<NamedTime> TelescopicCrane::Times() const {
  const MotionParams& m = params_.motion;
  return {{"t_R", m.t_R, "end of the slew's start-up"},
          {"t_H", m.t_H, "start of the slew's braking"},
          {"T", m.T, "end of the slew"},
          {"T_end", m.T + m.observation, "end of the observation of the residual sway"}};
}

std::unique_ptr<CraneModel> TelescopicCrane::Build(const ModelOptions& options) const {
  ModelOptions o = options;
  o.variant = ResolveVariant(options.variant);
  return std::make_unique<TelescopicModel>(params_, o);
}

optim::ThreePhaseLayout TelescopicCrane::Layout() const {
  const MotionParams& m = params_.motion;
  optim::ThreePhaseLayout layout;
  layout.t_a = 0.0;
  layout.t_r = m.t_R;
  layout.t_h = m.t_H;
  layout.t_b = m.T;
  layout.n1 = m.n1;
  layout.n2 = m.n2;
  layout.interpolation = m.interpolation;
  return layout;
}

Eigen::VectorXd TelescopicCrane::NaiveTrapezoid() const {
  const optim::ThreePhaseLayout layout = Layout();
  const auto [up, down] = TrapezoidPatterns(layout);
  const Eigen::VectorXd rate = layout.IntegralCoefficients(layout.t_b);
  const Eigen::VectorXd angle = layout.DoubleIntegralCoefficients(layout.t_b);
  // a up + b down: psi'(T) = 0 and psi(T) = psi_T, two linear equations in (a, b).
  Eigen::Matrix2d A;
  A << rate.dot(up), rate.dot(down), angle.dot(up), angle.dot(down);
  const Eigen::Vector2d ab = A.fullPivLu().solve(Eigen::Vector2d(0.0, params_.slewing.target));
  return ab[0] * up + ab[1] * down;
}

Eigen::VectorXd TelescopicCrane::NaiveTorque() const {
  // The naive trapezoid's pattern in torque: M_a at the start-up nodes before t_R, 0 coasting,
  // -M_b at the braking nodes after t_H, with (M_a, M_b) such that the rigid crane (torque
  // variant: psi free, the load swinging) ends at psi_T with psi'(T) = 0. Newton on the two end
  // conditions, the Jacobian by differences of rigid runs, from the rigid-body guess
  // M = (J_s + I_b + m_N r_T^2) psi''; the end conditions are close to linear in (M_a, M_b), so
  // two or three iterations reach 1e-9 of psi_T.
  ModelOptions options;
  options.form = BoomForm::kRigid;
  options.variant = "torque";
  const TelescopicModel model(params_, options);
  const optim::ThreePhaseLayout layout = Layout();
  // (Not a structured binding: the lambda below captures them, which clang 14 refuses.)
  const std::pair<Eigen::VectorXd, Eigen::VectorXd> patterns = TrapezoidPatterns(layout);
  const Eigen::VectorXd& up = patterns.first;
  const Eigen::VectorXd& down = patterns.second;
  optim::DriveParameterisation drive;
  drive.AddChannel({"torque", "N m", std::make_shared<optim::ThreePhaseLayout>(layout), -1e300,
                    1e300});
  Criteria criteria;
  criteria.objective = FunctionalSpec::ValueAt("psi", params_.motion.T);
  criteria.AddMetric("rate", FunctionalSpec::ValueAt("psi_dot", params_.motion.T), "rad/s", "");
  criteria.t_end = params_.motion.T;
  Simulator simulator(model, criteria);
  const auto miss = [&](const Eigen::Vector2d& m) {
    const SimulationResult r = simulator.Run(drive.Build(m[0] * up + m[1] * down));
    if (!r.ok) {
      throw std::runtime_error("the naive slew on the rigid crane failed: " +
                               r.integration.message);
    }
    return Eigen::Vector2d(r.objective - params_.slewing.target, r.metrics.front().value);
  };
  const Eigen::Vector3d tip = TipAtZero(params_);
  const double inertia = params_.slewing.inertia + model.BoomSlewInertia() +
                         params_.load.mass * (tip.x() * tip.x() + tip.y() * tip.y());
  const Eigen::VectorXd guess = NaiveTrapezoid();
  Eigen::Vector2d m(inertia * guess[0], -inertia * guess[guess.size() - 1]);
  Eigen::Vector2d f = miss(m);
  for (int iteration = 0; iteration < 4 && std::abs(f[0]) > 1e-9 * std::abs(params_.slewing.target);
       ++iteration) {
    Eigen::Matrix2d jacobian;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d probe = m;
      const double h = 1e-4 * std::max(std::abs(m[k]), 1.0);
      probe[k] += h;
      jacobian.col(k) = (miss(probe) - f) / h;
    }
    m -= jacobian.fullPivLu().solve(f);
    f = miss(m);
  }
  return m[0] * up + m[1] * down;
}

Criteria TelescopicCrane::DefaultCriteria(std::string_view variant) const {
  const bool torque = ResolveVariant(variant) == "torque";
  const TelescopicParams& p = params_;
  const double T = p.motion.T, T_end = T + p.motion.observation;
  const TimeWindow slew = TimeWindow::Closed(0.0, T);
  const TimeWindow after = TimeWindow::Closed(T, T_end);
  Criteria c;
  c.objective_name = "Omega";
  c.objective = FunctionalSpec::MaxOver("sway", after);
  c.objective_unit = std::string("m");
  c.objective_description =
      "residual sway: max over [T, T + T_obs] of the load's horizontal distance from where it "
      "hangs at rest at psi_T";
  const SlewingParams& s = p.slewing;
  // In the acceleration variant psi' is the drive's own integral, the same on every form: no
  // margin; the torque variant's psi' and the acceleration variant's torque depend on the form
  // (the boom's flexibility): a margin on the reduced model.
  const auto add = [&c](auto&&... args) { c.AddConstraint(std::forward<decltype(args)>(args)...); };
  add("slew_rate", FunctionalSpec::MaxAbsOver("psi_dot", slew), Bound::kUpper, s.max_rate, "rad/s",
      0.05 * s.max_rate, torque ? 0.02 * s.max_rate : 0.0, "slewing rate |psi'| at most psi'_max");
  add("max_torque", FunctionalSpec::MaxAbsOver("slewing_torque", slew), Bound::kUpper,
      s.max_torque, "N m", 0.05 * s.max_torque, torque ? 0.0 : 0.02 * s.max_torque,
      "slewing torque |M| at most M_max");
  if (torque) {
    // The end conditions the acceleration variant eliminates exactly, here within tolerances.
    add("final_angle_above", FunctionalSpec::ValueAt("psi", T), Bound::kLower,
        s.target - s.angle_tolerance, "rad", s.angle_tolerance, 0.2 * s.angle_tolerance,
        "slewing angle at T at least psi_T - angle_tolerance");
    add("final_angle_below", FunctionalSpec::ValueAt("psi", T), Bound::kUpper,
        s.target + s.angle_tolerance, "rad", s.angle_tolerance, 0.2 * s.angle_tolerance,
        "slewing angle at T at most psi_T + angle_tolerance");
    add("final_rate", FunctionalSpec::AbsValueAt("psi_dot", T), Bound::kUpper, s.rate_tolerance,
        "rad/s", s.rate_tolerance, 0.2 * s.rate_tolerance,
        "upper structure at rest at T: |psi'(T)| within rate_tolerance (the brake then holds it)");
  }
  const auto metric = [&c](auto&&... args) { c.AddMetric(std::forward<decltype(args)>(args)...); };
  metric("residual_energy", FunctionalSpec::ValueAt("residual_energy", T), "J",
         "the load's energy above its rest at psi_T, at T (kinetic + gravity + rope strain)");
  metric("max_slew_rate", FunctionalSpec::MaxAbsOver("psi_dot", slew), "rad/s", "largest |psi'|");
  metric("final_angle", FunctionalSpec::ValueAt("psi", T), "rad", "slewing angle at T");
  metric("final_rate", FunctionalSpec::ValueAt("psi_dot", T), "rad/s", "slewing rate at T");
  metric("max_torque", FunctionalSpec::MaxAbsOver("slewing_torque", slew), "N m",
         "largest |M| of the slewing drive during the slew");
  metric("drive_energy", FunctionalSpec::IntegralOver("slewing_power", slew), "J",
         "work of the slewing drive over the slew");
  metric("max_swing", FunctionalSpec::MaxOver("swing", slew), "m",
         "largest horizontal distance of the load from below the tip during the slew");
  metric("max_rope_force", FunctionalSpec::MaxOver("rope_force"), "N", "largest rope tension");
  metric("min_rope_force", FunctionalSpec::MinOver("rope_force"), "N", "smallest rope tension");
  c.AddNeverNegativeCheck("rope_never_pushed", "rope_force", "N", "rope tension never negative");
  c.t_end = T_end;
  return c;
}

DriveProblem TelescopicCrane::DefaultProblem(const CraneModel& model) const {
  const TelescopicParams& p = params_;
  DriveProblem problem;
  optim::DriveParameterisation& pp = problem.parameterisation;
  const auto layout = std::make_shared<optim::ThreePhaseLayout>(Layout());
  const Channel& drive = model.Drives()[0];
  problem.criteria = DefaultCriteria(model.Variant());
  // The residual sway is a maximum over [T, T + T_obs]: SLSQP on its values over parts of the
  // window (the pendulum's period is about 7 s) as a smooth minimax.
  problem.parts = std::max(1, static_cast<int>(std::lround(p.motion.observation / 0.5)));
  problem.method = "slsqp";
  problem.max_evaluations = 600;
  if (model.Variant() == "torque") {
    // The nodal torques, free in all three phases (the coasting phase's holds the rate against
    // b_s and the boom), from the naive trapezoid's torque on the rigid crane; the end
    // conditions are constraints (DefaultCriteria).
    const double bound = p.slewing.max_torque;
    pp.AddChannel({drive.name, drive.unit, layout, -bound, bound});
    problem.initial_decision = NaiveTorque().cwiseMax(-bound).cwiseMin(bound);
    return problem;
  }
  const double bound = p.slewing.max_acceleration;
  pp.AddChannel({drive.name, drive.unit, layout, -bound, bound});
  const int n1 = layout->n1, n2 = layout->n2, size = layout->DecisionSize();
  // Coasting: the steady phase (decision n1, the nodes at t_R and t_H) at psi'' = 0.
  Eigen::VectorXd steady = Eigen::VectorXd::Zero(size);
  steady[n1] = 1.0;
  pp.AddCondition({"coasting at psi'' = 0", steady, 0.0, n1});
  // psi'(T) = integral psi'' = 0 and psi(T) = double integral = psi_T (from rest at psi = 0),
  // solved for a start-up node and a braking node: the angle condition weighs the start-up nodes
  // most (T - t_i) and the braking ones least, so the 2 x 2 system of the two is well apart from
  // singular.
  const int start_node = n1 >= 2 ? 1 : 0;
  const int brake_node = n2 >= 2 ? n1 + n2 - 1 : n1 + n2;
  pp.AddCondition({"at rest at T", pp.ChannelRow(0, layout->IntegralCoefficients(layout->t_b)),
                   0.0, brake_node});
  pp.AddCondition({"at the target at T",
                   pp.ChannelRow(0, layout->DoubleIntegralCoefficients(layout->t_b)),
                   p.slewing.target, start_node});
  problem.initial_decision = NaiveTrapezoid();
  return problem;
}

std::vector<FigureSpec> TelescopicCrane::Figures() const {
  return {{"load_path.png", "Top view of the load's path (x, y)", {"y_N"}, "y_N [m]", "x_N",
           "x_N [m]"},
          {"sway.png", "Residual sway: the load's horizontal distance from its rest at psi_T",
           {"sway"}, "sway [m]"},
          {"slew_angle.png", "Slewing angle", {"psi"}, "psi [rad]"},
          {"slew_rate.png", "Slewing rate", {"psi_dot"}, "psi' [rad/s]"},
          {"slew_acceleration.png", "Slewing acceleration", {"psi_ddot"}, "psi'' [rad/s^2]"},
          {"slew_torque.png", "Slewing torque", {"slewing_torque"}, "M [N m]"},
          {"rope_force.png", "Rope tension", {"rope_force"}, "S [N]"},
          {"tip_lateral.png", "Lateral deflection of the boom tip", {"tip_lateral_deflection"},
           "w_lat [m]"}};
}

std::vector<PlausibilityNote> TelescopicCrane::Plausibility() const {
  const TelescopicParams& p = params_;
  std::vector<PlausibilityNote> notes;
  RopeAndLoadPlausibility(&notes, p.load.mass, p.gravity, p.rope.EA, "load.mass", "rope.EA");
  NoteIfOutside(&notes, "slewing.target", "the slewing target psi_T", std::abs(p.slewing.target) / kDegree,
                "degrees", 1.0, 360.0, "is it in radians? the file takes degrees");
  NoteIfOutside(&notes, "slewing.max_rate", "the slewing rate limit", p.slewing.max_rate, "rad/s",
                0.01, 1.0, "truck cranes slew at about 0.1 ... 0.3 rad/s (1 ... 3 rpm)");
  return notes;
}

std::vector<CraneDefinition::ProblemRow> TelescopicCrane::ProblemStatement() const {
  const TelescopicParams& p = params_;
  const auto n = [](double v, const std::string& unit) {
    return FormatNumber(v, 6) + (unit.empty() ? "" : " " + unit);
  };
  const Eigen::Vector3d tip = TipAtZero(p);
  return {
      {"boom", n(p.BoomLength(), "m") + " at " + n(p.slewing.luffing_angle / kDegree, "degrees") +
                   " from the foot (" + n(p.slewing.foot.x(), "") + ", " + n(p.slewing.foot.y(), "") +
                   ", " + n(p.slewing.foot.z(), "m") + "): tip at radius " +
                   n(std::hypot(tip.x(), tip.y()), "m") + ", height " + n(tip.z(), "m") +
                   " (rigid boom)",
       "boom, slewing"},
      {"load", n(p.load.mass, "kg") + " on " + n(p.rope.length, "m") + " of rope, EA " +
                   n(p.rope.EA, "N"),
       "load, rope"},
      {"task", "slew by " + n(p.slewing.target / kDegree, "degrees") + " in " + n(p.motion.T, "s") +
                   " and leave the least sway over the next " + n(p.motion.observation, "s"),
       "slewing.target, motion"},
      {"limits", "|psi'| up to " + n(p.slewing.max_rate, "rad/s") + ", nodal |psi''| up to " +
                     n(p.slewing.max_acceleration, "rad/s^2") + ", |M| up to " +
                     n(p.slewing.max_torque, "N m"),
       "slewing.max_rate, slewing.max_acceleration, slewing.max_torque"},
      {"upper structure", "J_s " + n(p.slewing.inertia, "kg m^2") + ", drive damping b_s " +
                              n(p.slewing.damping, "N m s/rad") +
                              "; the torque variant ends within " +
                              n(p.slewing.angle_tolerance / kDegree, "degrees") + " and " +
                              n(p.slewing.rate_tolerance, "rad/s") + " of rest at psi_T",
       "slewing.inertia, slewing.damping, slewing.angle_tolerance, slewing.rate_tolerance"},
  };
}

std::vector<SketchShape> TelescopicCrane::Sketch(const Trajectory& trajectory, int row,
                                                 double /*magnify*/) const {
  // A top view (x, y): the slewing ring, the boom's plan from the foot to the tip, the rope's
  // plan from the tip to the load, and the load's rest at the target.
  const ChannelTable& c = trajectory.channels();
  const auto psi = c.Find("psi"), xn = c.Find("x_N"), yn = c.Find("y_N");
  if (!psi || !xn || !yn || row < 0 || row >= trajectory.rows()) return {};
  const double angle = trajectory.value(row, *psi);
  const Eigen::Vector3d tip0 = TipAtZero(params_);
  const Eigen::Vector3d foot = params_.slewing.foot;
  // A point of the upper structure's frame seen from above with the crane turned by `by`.
  const auto plan_at = [](const Eigen::Vector3d& u, double by) {
    return Eigen::Vector2d(std::cos(by) * u.x() - std::sin(by) * u.y(),
                           std::sin(by) * u.x() + std::cos(by) * u.y());
  };
  const auto plan = [&](const Eigen::Vector3d& u) { return plan_at(u, angle); };
  SketchShape ring{SketchShape::Kind::kGround, {}};
  const double r = 1.2 * std::max(1.0, std::abs(foot.x()));
  for (int i = 0; i <= 24; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 24;
    ring.points.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  const Eigen::Vector2d tip = plan(tip0);
  const Eigen::Vector2d load(trajectory.value(row, *xn), trajectory.value(row, *yn));
  const Eigen::Vector2d rest = plan_at(tip0, params_.slewing.target);
  return {ring,
          {SketchShape::Kind::kStructure, {plan(foot), tip}},
          {SketchShape::Kind::kRope, {tip, load}},
          {SketchShape::Kind::kGround, {rest - Eigen::Vector2d(0.5, 0.0), rest + Eigen::Vector2d(0.5, 0.0)}},
          {SketchShape::Kind::kLoad, {load}}};
}

}  // namespace rfekit::crane::telescopic
