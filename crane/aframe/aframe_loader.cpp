// Reads an A-frame crane from a model file (every key in docs/model-files.md) through the
// file-format-neutral crane::ParameterTable.
#include <cmath>

#include "crane/aframe/aframe_crane.h"

namespace rfekit::crane::aframe {
namespace {

using Rule = NumberRule;
using Bound = NumberRule::Bound;

const std::vector<std::string> kCraneKeys = {"kind", "name", "gravity"};
const std::vector<std::string> kVesselKeys = {"heave_amplitude", "pitch_amplitude", "frequency",
                                              "heave_phase", "pitch_phase"};
const std::vector<std::string> kFrameKeys = {"hinge", "angle", "min_angle", "max_angle", "max_rate"};
const std::vector<std::string> kWinchKeys = {"drum", "radius", "inertia", "max_rope_speed",
                                             "min_torque", "max_torque"};
const std::vector<std::string> kRopeKeys = {"EA", "damping_time", "free_length", "min_tension"};
const std::vector<std::string> kLoadKeys = {"mass", "drag"};
const std::vector<std::string> kMotionKeys = {"duration",
                                              "gamma_intervals",
                                              "alpha_intervals",
                                              "max_gamma_acceleration",
                                              "max_alpha_acceleration",
                                              "interpolation",
                                              "initial_rates"};
const std::vector<std::string> kIntegrationKeys = {"dt", "output_dt"};
constexpr int kMaxIntervals = 10000;

double Degrees(double degrees) { return degrees * kDegree; }

}  // namespace

const std::vector<std::string>& AFrameTables() {
  static const std::vector<std::string> tables = {"vessel", "aframe", "winch",  "rope",
                                                  "load",   "motion", "integration"};
  return tables;
}

std::unique_ptr<CraneDefinition> LoadAFrameCrane(const ParameterTable& top,
                                                 const rfe::BeamSpec* boom) {
  AFrameParams p;
  if (boom != nullptr) p.boom = *boom;
  const auto crane = top.Subtable("crane", kCraneKeys);
  p.name = crane->String("name", p.name);
  p.gravity = crane->Real("gravity", p.gravity, Rule::Positive("m/s^2"));

  const auto vessel = top.Subtable("vessel", kVesselKeys);
  p.vessel.heave_amplitude =
      vessel->Real("heave_amplitude", p.vessel.heave_amplitude, Rule::NonNegative("m"));
  if (const auto a = vessel->OptionalReal(
          "pitch_amplitude", Rule::Between(Bound::kClosed, 0.0, 45.0, Bound::kClosed, "degrees"))) {
    p.vessel.pitch_amplitude = Degrees(*a);
  }
  p.vessel.frequency = vessel->Real("frequency", p.vessel.frequency, Rule::NonNegative("rad/s"));
  if (const auto b = vessel->OptionalReal("heave_phase", Rule::Any("degrees"))) {
    p.vessel.heave_phase = Degrees(*b);
  }
  if (const auto b = vessel->OptionalReal("pitch_phase", Rule::Any("degrees"))) {
    p.vessel.pitch_phase = Degrees(*b);
  }

  const auto frame = top.Subtable("aframe", kFrameKeys);
  p.frame.hinge = frame->Point("hinge", p.frame.hinge, "m");
  const Rule angle_rule = Rule::Between(Bound::kOpen, -90.0, 90.0, Bound::kOpen, "degrees",
                                        "(from the vessel's vertical, positive astern)");
  if (const auto a = frame->OptionalReal("angle", angle_rule)) p.frame.angle = Degrees(*a);
  if (const auto a = frame->OptionalReal("min_angle", angle_rule)) p.frame.min_angle = Degrees(*a);
  if (const auto a = frame->OptionalReal("max_angle", angle_rule)) p.frame.max_angle = Degrees(*a);
  p.frame.max_rate = frame->Real("max_rate", p.frame.max_rate, Rule::Positive("rad/s"));
  if (!(p.frame.min_angle < p.frame.max_angle)) {
    top.FailAtFirstPresent({"aframe.max_angle", "aframe.min_angle"}, "max_angle > min_angle (degrees)",
                           "min_angle = " + FormatNumber(p.frame.min_angle / kDegree, 6) +
                               ", max_angle = " + FormatNumber(p.frame.max_angle / kDegree, 6));
  }
  if (!(p.frame.angle >= p.frame.min_angle && p.frame.angle <= p.frame.max_angle)) {
    top.FailAtFirstPresent({"aframe.angle", "aframe.min_angle", "aframe.max_angle"},
                           "an angle in [min_angle, max_angle] = [" +
                               FormatNumber(p.frame.min_angle / kDegree, 6) + ", " +
                               FormatNumber(p.frame.max_angle / kDegree, 6) + "] degrees",
                           FormatNumber(p.frame.angle / kDegree, 6) + " degrees");
  }

  const auto winch = top.Subtable("winch", kWinchKeys);
  p.winch.drum = winch->Point("drum", p.winch.drum, "m");
  p.winch.radius = winch->Real("radius", p.winch.radius, Rule::Positive("m"));
  p.winch.inertia = winch->Real("inertia", p.winch.inertia, Rule::NonNegative("kg m^2"));
  p.winch.max_rope_speed =
      winch->Real("max_rope_speed", p.winch.max_rope_speed, Rule::Positive("m/s"));
  p.winch.min_torque = winch->Real("min_torque", p.winch.min_torque, Rule::Any("units of m_N g r_b"));
  p.winch.max_torque = winch->Real("max_torque", p.winch.max_torque, Rule::Any("units of m_N g r_b"));
  if (!(p.winch.min_torque < p.winch.max_torque)) {
    top.FailAtFirstPresent({"winch.max_torque", "winch.min_torque"}, "max_torque > min_torque",
                           "min_torque = " + FormatNumber(p.winch.min_torque) +
                               ", max_torque = " + FormatNumber(p.winch.max_torque));
  }

  const auto rope = top.Subtable("rope", kRopeKeys);
  p.rope.EA = rope->Real("EA", p.rope.EA, Rule::Positive("N"));
  p.rope.damping_time = rope->Real("damping_time", p.rope.damping_time, Rule::NonNegative("s"));
  p.rope.free_length = rope->Real("free_length", p.rope.free_length, Rule::Positive("m"));
  p.rope.min_tension = rope->Real(
      "min_tension", p.rope.min_tension,
      Rule::Between(Bound::kClosed, 0.0, 1.0, Bound::kOpen, "-", "(S_min in units of m_N g)"));

  const auto load = top.Subtable("load", kLoadKeys);
  p.load.mass = load->Real("mass", p.load.mass, Rule::Positive("kg"));
  p.load.drag = load->Real("drag", p.load.drag, Rule::NonNegative("N s/m"));

  const auto motion = top.Subtable("motion", kMotionKeys);
  p.motion.duration = motion->Real("duration", p.motion.duration, Rule::Positive("s"));
  p.motion.gamma_intervals = motion->Integer("gamma_intervals", p.motion.gamma_intervals, 1,
                                             "uniform sub-intervals of gamma''", kMaxIntervals);
  p.motion.alpha_intervals = motion->Integer("alpha_intervals", p.motion.alpha_intervals, 1,
                                             "uniform sub-intervals of alpha''", kMaxIntervals);
  p.motion.max_gamma_acceleration = motion->Real(
      "max_gamma_acceleration", p.motion.max_gamma_acceleration, Rule::Positive("rad/s^2"));
  p.motion.max_alpha_acceleration = motion->Real(
      "max_alpha_acceleration", p.motion.max_alpha_acceleration, Rule::Positive("rad/s^2"));
  p.motion.interpolation = motion->Choice("interpolation", 0, {"linear", "spline"}) == 0
                               ? optim::DriveInterpolation::kPiecewiseLinear
                               : optim::DriveInterpolation::kCubicSpline;
  p.motion.free_initial_rates = motion->Choice("initial_rates", 0, {"zero", "free"}) == 1;

  const auto integration = top.Subtable("integration", kIntegrationKeys);
  p.integration.dt = integration->Real(
      "dt", p.integration.dt,
      Rule::Between(Bound::kOpen, 0.0, p.motion.duration, Bound::kClosed, "s", "(0 < dt <= T)"));
  if (p.integration.dt > p.motion.duration) {
    top.FailAtFirstPresent({"integration.dt", "motion.duration"},
                           "dt <= T = " + FormatNumber(p.motion.duration) + " s",
                           "dt = " + FormatNumber(p.integration.dt) + " s");
  }
  p.integration.output_dt = integration->Real(
      "output_dt", p.integration.output_dt,
      Rule::AtLeast(p.integration.dt, Bound::kClosed, "s", "(output_dt >= dt)"));
  if (p.integration.output_dt < p.integration.dt) {
    top.FailAtFirstPresent({"integration.output_dt", "integration.dt"},
                           "output_dt >= dt = " + FormatNumber(p.integration.dt) + " s",
                           "output_dt = " + FormatNumber(p.integration.output_dt) + " s");
  }

  // Geometry at t = 0 (rigid A-frame, vessel at rest): the drum must not sit at the sheave.
  const double height = p.boom.Length();
  const Eigen::Vector2d sheave =
      p.frame.hinge + height * Eigen::Vector2d(std::sin(p.frame.angle), std::cos(p.frame.angle));
  if (!((p.winch.drum - sheave).norm() > 1e-3 * height)) {
    top.FailAtFirstPresent({"winch.drum", "aframe.hinge"},
                           "a drum away from the A-frame's top [" + FormatNumber(sheave.x(), 6) +
                               ", " + FormatNumber(sheave.y(), 6) + "] m",
                           "drum [" + FormatNumber(p.winch.drum.x()) + ", " +
                               FormatNumber(p.winch.drum.y()) + "] m");
  }
  return std::make_unique<AFrameCrane>(std::move(p));
}

}  // namespace rfekit::crane::aframe
