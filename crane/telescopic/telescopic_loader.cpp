// Reads a telescopic crane from a model file (every key in docs/model-files.md) through the
// file-format-neutral crane::ParameterTable.
#include <cmath>

#include "crane/telescopic/telescopic_crane.h"

namespace rfekit::crane::telescopic {
namespace {

using Rule = NumberRule;
using Bound = NumberRule::Bound;

const std::vector<std::string> kCraneKeys = {"kind", "name", "gravity"};
const std::vector<std::string> kSlewingKeys = {
    "foot",    "luffing_angle", "target",     "max_rate",        "max_acceleration",
    "inertia", "damping",       "max_torque", "angle_tolerance", "rate_tolerance"};
const std::vector<std::string> kRopeKeys = {"EA", "damping_time", "length"};
const std::vector<std::string> kLoadKeys = {"mass", "air_damping"};
const std::vector<std::string> kMotionKeys = {"t_R", "t_H", "T", "n1", "n2", "observation",
                                              "interpolation"};
const std::vector<std::string> kIntegrationKeys = {"dt", "output_dt"};
constexpr int kMaxIntervals = 10000;

}  // namespace

const std::vector<std::string>& TelescopicTables() {
  static const std::vector<std::string> tables = {"slewing", "rope", "load", "motion",
                                                  "integration"};
  return tables;
}

std::unique_ptr<CraneDefinition> LoadTelescopicCrane(const ParameterTable& top,
                                                     const rfe::BeamSpec* boom) {
  TelescopicParams p;
  if (boom != nullptr) p.boom = *boom;
  const auto crane = top.Subtable("crane", kCraneKeys);
  p.name = crane->String("name", p.name);
  p.gravity = crane->Real("gravity", p.gravity, Rule::Positive("m/s^2"));

  const auto slewing = top.Subtable("slewing", kSlewingKeys);
  const Eigen::Vector3d foot = p.slewing.foot;
  const std::vector<double> f =
      slewing->RealList("foot", {foot.x(), foot.y(), foot.z()}, Rule::Any("m"));
  if (f.size() != 3) {
    slewing->FailAt("foot", "a point [x, y, z] of three numbers (m) in the upper structure's frame",
                    std::to_string(f.size()) + " numbers");
  }
  p.slewing.foot = Eigen::Vector3d(f[0], f[1], f[2]);
  if (const auto a = slewing->OptionalReal(
          "luffing_angle", Rule::Between(Bound::kOpen, -90.0, 90.0, Bound::kOpen, "degrees",
                                         "(the boom axis above the horizontal)"))) {
    p.slewing.luffing_angle = *a * kDegree;
  }
  if (const auto a = slewing->OptionalReal(
          "target", Rule::Between(Bound::kClosed, -720.0, 720.0, Bound::kClosed, "degrees",
                                  "(the slewing angle psi_T at T)"))) {
    p.slewing.target = *a * kDegree;
  }
  p.slewing.max_rate = slewing->Real("max_rate", p.slewing.max_rate, Rule::Positive("rad/s"));
  p.slewing.max_acceleration =
      slewing->Real("max_acceleration", p.slewing.max_acceleration, Rule::Positive("rad/s^2"));
  p.slewing.inertia = slewing->Real("inertia", p.slewing.inertia, Rule::NonNegative("kg m^2"));
  p.slewing.damping = slewing->Real("damping", p.slewing.damping, Rule::NonNegative("N m s/rad"));
  p.slewing.max_torque = slewing->Real("max_torque", p.slewing.max_torque, Rule::Positive("N m"));
  if (const auto a = slewing->OptionalReal(
          "angle_tolerance", Rule::Between(Bound::kOpen, 0.0, 90.0, Bound::kClosed, "degrees",
                                           "(on psi(T) in the torque variant)"))) {
    p.slewing.angle_tolerance = *a * kDegree;
  }
  p.slewing.rate_tolerance =
      slewing->Real("rate_tolerance", p.slewing.rate_tolerance, Rule::Positive("rad/s"));

  const auto rope = top.Subtable("rope", kRopeKeys);
  p.rope.EA = rope->Real("EA", p.rope.EA, Rule::Positive("N"));
  p.rope.damping_time = rope->Real("damping_time", p.rope.damping_time, Rule::NonNegative("s"));
  p.rope.length = rope->Real("length", p.rope.length, Rule::Positive("m"));

  const auto load = top.Subtable("load", kLoadKeys);
  p.load.mass = load->Real("mass", p.load.mass, Rule::Positive("kg"));
  p.load.air_damping = load->Real("air_damping", p.load.air_damping, Rule::NonNegative("N s/m"));

  const auto motion = top.Subtable("motion", kMotionKeys);
  MotionParams& m = p.motion;
  m.t_R = motion->Real("t_R", m.t_R, Rule::Positive("s"));
  m.t_H = motion->Real("t_H", m.t_H, Rule::Positive("s"));
  m.T = motion->Real("T", m.T, Rule::Positive("s"));
  if (!(m.t_R < m.t_H && m.t_H < m.T)) {
    top.FailAtFirstPresent({"motion.t_H", "motion.t_R", "motion.T"}, "0 < t_R < t_H < T",
                           "t_R = " + FormatNumber(m.t_R) + ", t_H = " + FormatNumber(m.t_H) +
                               ", T = " + FormatNumber(m.T) + " s");
  }
  m.n1 = motion->Integer("n1", m.n1, 1, "start-up sub-intervals", kMaxIntervals);
  m.n2 = motion->Integer("n2", m.n2, 1, "braking sub-intervals", kMaxIntervals);
  m.observation = motion->Real("observation", m.observation, Rule::Positive("s"));
  m.interpolation = motion->Choice("interpolation", 0, {"linear", "spline"}) == 0
                        ? optim::DriveInterpolation::kPiecewiseLinear
                        : optim::DriveInterpolation::kCubicSpline;

  const auto integration = top.Subtable("integration", kIntegrationKeys);
  p.integration.dt = integration->Real(
      "dt", p.integration.dt,
      Rule::Between(Bound::kOpen, 0.0, m.T, Bound::kClosed, "s", "(0 < dt <= T)"));
  if (p.integration.dt > m.T) {
    top.FailAtFirstPresent({"integration.dt", "motion.T"}, "dt <= T = " + FormatNumber(m.T) + " s",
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

  // The extended boom: its sections must be longer than their overlaps.
  if (!(p.BoomLength() > 0.0)) {
    top.FailAtFirstPresent({"boom.section"}, "sections longer than their overlaps (L > 0)",
                           "L = " + FormatNumber(p.BoomLength()) + " m");
  }
  return std::make_unique<TelescopicCrane>(std::move(p));
}

}  // namespace rfekit::crane::telescopic
