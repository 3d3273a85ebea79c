// The A-frame crane's channels, forms and drive problem (docs/aframe-crane.md).
#include "crane/aframe/aframe_crane.h"

#include <algorithm>
#include <numbers>
#include <cmath>
#include <stdexcept>

#include "optim/constant_layout.h"
#include "optim/uniform_layout.h"

namespace rfekit::crane::aframe {

ChannelTable AFrameCrane::Drives(std::string_view variant) const {
  (void)ResolveVariant(variant);
  return DriveChannels(params_.motion.free_initial_rates);
}

std::vector<NamedTime> AFrameCrane::Times() const {
  return {{"T", params_.motion.duration, "end of the window in which the load is held still"}};
}

std::unique_ptr<CraneModel> AFrameCrane::Build(const ModelOptions& options) const {
  ModelOptions o = options;
  o.variant = ResolveVariant(options.variant);
  return std::make_unique<AFrameModel>(params_, o);
}

Criteria AFrameCrane::DefaultCriteria(std::string_view variant) const {
  (void)ResolveVariant(variant);
  const AFrameParams& p = params_;
  const double T = p.motion.duration;
  const TimeWindow window = TimeWindow::Closed(0.0, T);
  const double weight = p.load.mass * p.gravity;              // N
  const double m_st = weight * p.winch.radius;                // N m
  Criteria c;
  c.objective_name = "Omega";
  c.objective = FunctionalSpec::MaxOver("displacement", window);
  c.objective_unit = std::string("m");
  c.objective_description =
      "the load's largest distance from where it started, max over [0, T] of |r_N(t) - r_N(0)|";
  const auto add = [&c](auto&&... args) { c.AddConstraint(std::forward<decltype(args)>(args)...); };
  // The A-frame's angle and rate are the drive's own (the same on every form): no margin. The
  // rope tension differs between the forms by the A-frame's flexibility: a margin of 2 % of the
  // load's weight keeps the reduced optimum feasible on the full model.
  add("max_angle", FunctionalSpec::MaxOver("gamma", window), Bound::kUpper, p.frame.max_angle,
      "rad", 1.0 * kDegree, 0.0, "A-frame angle at most gamma_max");
  add("min_angle", FunctionalSpec::MinOver("gamma", window), Bound::kLower, p.frame.min_angle,
      "rad", 1.0 * kDegree, 0.0, "A-frame angle at least gamma_min");
  add("angle_rate", FunctionalSpec::MaxAbsOver("gamma_dot", window), Bound::kUpper,
      p.frame.max_rate, "rad/s", 0.05 * p.frame.max_rate, 0.0, "|gamma'| within its limit");
  add("rope_speed", FunctionalSpec::MaxAbsOver("rope_speed", window), Bound::kUpper,
      p.winch.max_rope_speed, "m/s", 0.05 * p.winch.max_rope_speed, 0.0,
      "rope speed at the drum |r_b alpha'| within its limit");
  add("min_rope_force", FunctionalSpec::MinOver("rope_force", window), Bound::kLower,
      p.rope.min_tension * weight, "N", 0.05 * weight, 0.02 * weight,
      "the rope never goes slack: tension at least S_min");
  add("max_torque", FunctionalSpec::MaxOver("torque", window), Bound::kUpper,
      p.winch.max_torque * m_st, "N m", 0.05 * m_st, 0.01 * m_st, "drum torque at most its limit");
  add("min_torque", FunctionalSpec::MinOver("torque", window), Bound::kLower,
      p.winch.min_torque * m_st, "N m", 0.05 * m_st, 0.01 * m_st,
      "drum torque at least its limit");
  const auto metric = [&c](auto&&... args) { c.AddMetric(std::forward<decltype(args)>(args)...); };
  metric("rms_displacement", FunctionalSpec::RmsOver("displacement", window), "m",
         "RMS of the load's distance from where it started over [0, T]");
  metric("max_dx", FunctionalSpec::MaxAbsOver("dx_N", window), "m", "largest horizontal displacement");
  metric("max_dz", FunctionalSpec::MaxAbsOver("dz_N", window), "m", "largest vertical displacement");
  metric("min_rope_force", FunctionalSpec::MinOver("rope_force", window), "N", "smallest rope tension");
  metric("max_rope_force", FunctionalSpec::MaxOver("rope_force", window), "N", "largest rope tension");
  metric("max_frame_moment", FunctionalSpec::MaxAbsOver("frame_moment", window), "N m",
         "largest moment of the cylinders about the hinge");
  c.AddNeverNegativeCheck("rope_never_pushed", "rope_force", "N", "rope tension never negative");
  c.t_end = T;
  return c;
}

DriveProblem AFrameCrane::DefaultProblem(const CraneModel& model) const {
  const AFrameParams& p = params_;
  DriveProblem problem;
  optim::DriveParameterisation& pp = problem.parameterisation;
  const ChannelTable& drives = model.Drives();
  for (int k = 0; k < 2; ++k) {
    optim::UniformLayout layout;
    layout.t_start = 0.0;
    layout.t_end = p.motion.duration;
    layout.intervals = k == 0 ? p.motion.gamma_intervals : p.motion.alpha_intervals;
    layout.interpolation = p.motion.interpolation;
    const double bound = k == 0 ? p.motion.max_gamma_acceleration : p.motion.max_alpha_acceleration;
    pp.AddChannel({drives[k].name, drives[k].unit, std::make_shared<optim::UniformLayout>(layout),
                   -bound, bound});
  }
  if (p.motion.free_initial_rates) {
    optim::ConstantLayout rate;
    rate.t_start = 0.0;
    rate.t_end = p.motion.duration;
    const auto layout = std::make_shared<optim::ConstantLayout>(rate);
    pp.AddChannel({drives[2].name, drives[2].unit, layout, -p.frame.max_rate, p.frame.max_rate});
    const double drum = p.winch.max_rope_speed / p.winch.radius;
    pp.AddChannel({drives[3].name, drives[3].unit, layout, -drum, drum});
  }
  // The initial drives: zero — the passive response (the A-frame and the drum held).
  problem.initial_decision = Eigen::VectorXd::Zero(pp.FullSize());
  problem.criteria = DefaultCriteria(model.Variant());
  // Omega and the constraints are maxima and minima over [0, T]: the optimiser sees their values
  // over parts of 0.1 s (the rope's period is about 0.3 s) and constrains each, a smooth
  // minimax, with SLSQP.
  problem.parts = std::max(1, static_cast<int>(std::lround(p.motion.duration / 0.1)));
  problem.method = "slsqp";
  problem.max_evaluations = 1500;
  return problem;
}

std::vector<ComparedOutput> AFrameCrane::ComparedOutputs() const {
  return {{"displacement", 1e-3, kNaN}, {"rope_force", kNaN, 0.01}, {"tip_deflection", kNaN, kNaN}};
}

std::vector<PlausibilityNote> AFrameCrane::Plausibility() const {
  const AFrameParams& p = params_;
  std::vector<PlausibilityNote> notes = BoomPlausibility(p.boom, p.gravity);
  RopeAndLoadPlausibility(&notes, p.load.mass, p.gravity, p.rope.EA, "load.mass", "rope.EA");
  // The frame's range in degrees: a span below 2 degrees was probably written in radians.
  NoteIfOutside(&notes, "aframe.max_angle", "the A-frame's range of angles max_angle - min_angle",
                (p.frame.max_angle - p.frame.min_angle) / kDegree, "degrees", 2.0, 180.0,
                "is it in radians? the file takes degrees");
  return notes;
}

std::vector<CraneDefinition::ProblemRow> AFrameCrane::ProblemStatement() const {
  const AFrameParams& p = params_;
  const auto n = [](double v, const std::string& unit) {
    return FormatNumber(v, 6) + (unit.empty() ? "" : " " + unit);
  };
  return {
      {"A-frame", n(p.boom.Length(), "m") + " high, hinged at (" + n(p.frame.hinge.x(), "") + ", " +
                      n(p.frame.hinge.y(), "m") + ") on deck, at " + n(p.frame.angle / kDegree, "degrees") +
                      " within " + n(p.frame.min_angle / kDegree, "") + " ... " +
                      n(p.frame.max_angle / kDegree, "degrees") + ", rate up to " +
                      n(p.frame.max_rate, "rad/s"),
       "aframe"},
      {"load", n(p.load.mass, "kg") + " on a rope of EA " + n(p.rope.EA, "N") +
                   ", never slacker than " + n(100.0 * p.rope.min_tension, "%") + " of its weight",
       "load.mass, rope"},
      {"vessel (sea state)",
       "heave " + n(p.vessel.heave_amplitude, "m") + " and pitch " +
           n(p.vessel.pitch_amplitude / kDegree, "degrees") + " at " + n(p.vessel.frequency, "rad/s") +
           " (period " + n(2.0 * std::numbers::pi / p.vessel.frequency, "s") + "), phases " +
           n(p.vessel.heave_phase / kDegree, "") + " / " + n(p.vessel.pitch_phase / kDegree, "degrees"),
       "vessel"},
      {"task", "hold the load still for " + n(p.motion.duration, "s") +
                   ": the least largest distance from where it started",
       "motion.duration, objective"},
      {"winch limits", "rope speed up to " + n(p.winch.max_rope_speed, "m/s") + ", drum torque " +
                           n(p.winch.min_torque, "") + " ... " + n(p.winch.max_torque, "") +
                           " x m_N g r_b",
       "winch"},
  };
}

std::vector<SketchShape> AFrameCrane::Sketch(const Trajectory& trajectory, int row,
                                             double magnify) const {
  const ChannelTable& c = trajectory.channels();
  const auto gamma = c.Find("gamma"), xn = c.Find("x_N"), zn = c.Find("z_N"), zv = c.Find("z_v"),
             theta = c.Find("theta_v"), w = c.Find("tip_deflection");
  if (!gamma || !xn || !zn || !zv || !theta || row < 0 || row >= trajectory.rows()) return {};
  const double z = trajectory.value(row, *zv), th = trajectory.value(row, *theta);
  const double ct = std::cos(th), st = std::sin(th);
  // A point of the vessel's frame in the world: R(theta_v) p + (0, z_v).
  const auto world = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(ct * p.x() - st * p.y(), z + st * p.x() + ct * p.y());
  };
  const double g = trajectory.value(row, *gamma);
  const double deflection = w ? trajectory.value(row, *w) : 0.0;
  const double L = params_.boom.Length();
  // The frame from the hinge, gamma from the vessel's vertical (positive astern), its elastic
  // line the cantilever's static shape scaled to the top's deflection.
  const Eigen::Vector2d axis(std::sin(g), std::cos(g)), normal(std::cos(g), -std::sin(g));
  SketchShape frame = CantileverSketch(params_.frame.hinge, axis, normal, L, magnify * deflection, 8);
  for (Eigen::Vector2d& p : frame.points) p = world(p);
  const Eigen::Vector2d top = frame.points.back();
  const Eigen::Vector2d load(trajectory.value(row, *xn), trajectory.value(row, *zn));
  const double deck = params_.frame.hinge.y();
  const double stern = params_.frame.hinge.x() + 0.5;  // the A-frame stands at the stern
  return {
      {SketchShape::Kind::kGround, {Eigen::Vector2d(stern - 40.0, 0.0), Eigen::Vector2d(stern + 25.0, 0.0)}},
      {SketchShape::Kind::kStructure,
       {world({stern - 35.0, deck}), world({stern, deck}), world({stern, -2.0}),
        world({stern - 33.0, -2.0}), world({stern - 35.0, deck})}},
      frame,
      {SketchShape::Kind::kRope, {world(params_.winch.drum), top, load}},
      {SketchShape::Kind::kLoad, {load}},
  };
}

std::vector<FigureSpec> AFrameCrane::Figures() const {
  return {{"load_path.png", "The load's path in space (x astern, z up)", {"z_N"}, "z_N [m]",
           "x_N", "x_N [m]"},
          {"displacement.png", "The load's distance from where it started", {"displacement"},
           "|r_N - r_N(0)| [m]"},
          {"rope_force.png", "Rope tension", {"rope_force"}, "S [N]"},
          {"angle.png", "A-frame angle", {"gamma"}, "gamma [rad]"},
          {"torque.png", "Drum torque the prescribed alpha'' needs", {"torque"}, "M [N m]"}};
}

}  // namespace rfekit::crane::aframe
