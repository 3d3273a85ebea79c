// Reads an onshore crane from a model file (every key in docs/model-files.md) through the
// file-format-neutral crane::ParameterTable; validated key by key and for physical consistency
// at phi0 (luffing-rope moment arm, deck below the boom tip, drum away from the tip, y_min below
// the tip).
#include <cmath>
#include <numbers>
#include <utility>

#include "crane/onshore/onshore_crane.h"

namespace rfekit::crane::onshore {
namespace {

using Rule = NumberRule;
using Bound = NumberRule::Bound;

const std::vector<std::string> kCraneKeys = {"kind", "name", "gravity", "phi0"};
const std::vector<std::string> kLuffingKeys = {"anchor", "stiffness", "damping"};
const std::vector<std::string> kWinchKeys = {"drum", "radius", "inertia", "viscous_damping"};
const std::vector<std::string> kHoistKeys = {"EA", "damping_time"};
const std::vector<std::string> kLoadKeys = {"mass"};
const std::vector<std::string> kDeckKeys = {
    "mean_level",        "heave_amplitude", "heave_frequency",      "heave_phase",
    "contact_stiffness", "contact_damping", "friction_coefficient", "friction_velocity"};
const std::vector<std::string> kLiftKeys = {"t_A", "t_R", "t_H", "t_B", "n1",
                                            "n2", "y_min", "rope_speed_tolerance",
                                            "no_recontact"};
const std::vector<std::string> kDriveKeys = {"torque", "acceleration"};
const std::vector<std::string> kTorqueKeys = {"initial", "min", "max", "interpolation"};
const std::vector<std::string> kAccelerationKeys = {"rope_speed", "initial", "min", "max",
                                                    "interpolation"};
const std::vector<std::string> kIntegrationKeys = {"dt", "output_dt"};
const std::vector<std::string> kInterpolationNames = {"linear", "spline"};

// Physical-consistency thresholds at phi0 (rigid geometry).
// Luffing-rope moment arm about the foot pin below 1 % of L counts as "on the boom line": the
// rope tension needed to hold the boom would be > 100x the boom weight moment / L.
constexpr double kMinLuffingArmRatio = 0.01;
// Drum closer to the tip than 0.1 % of L counts as coinciding (the rope direction from the
// tip to the drum is then undefined).
constexpr double kMinDrumTipDistanceRatio = 1e-3;
constexpr double kDegree = std::numbers::pi / 180.0;  // rad per degree
// Lift sub-intervals: n1 + n2 + 1 decision values must not overflow an int (n1 = 2^31 - 1 did).
constexpr int kMaxSubintervals = 10000;

double DegreesToRadians(double degrees) {
  // Same operation order as the struct defaults (60.0 * pi / 180.0), so 60 and 90 degrees give
  // bit-identical radians.
  return degrees * std::numbers::pi / 180.0;
}

// Derived quantities (tip height, moment arm, ...) in messages: 6 significant digits.
std::string Short(double value) { return FormatNumber(value, 6); }

DriveInterpolation ReadInterpolation(const ParameterTable& t, DriveInterpolation fallback) {
  const int index = t.Choice("interpolation",
                             fallback == DriveInterpolation::kPiecewiseLinear ? 0 : 1,
                             kInterpolationNames);
  return index == 0 ? DriveInterpolation::kPiecewiseLinear : DriveInterpolation::kCubicSpline;
}

// min < max, the initial list has n1 + n2 + 1 values, each within [min, max].
void CheckDriveNodes(const ParameterTable& t, const std::vector<double>& initial, double min,
                     double max, int n_nodes, const std::string& unit, bool initial_required) {
  if (!(min < max)) {
    t.FailAtFirstPresent({t.Path("max"), t.Path("min")}, "max > min (" + unit + ")",
                         "min = " + FormatNumber(min) + ", max = " + FormatNumber(max));
  }
  if (initial.empty() && !initial_required && !t.Has("initial")) return;
  if (static_cast<int>(initial.size()) != n_nodes) {
    const std::string expected = "n1 + n2 + 1 = " + std::to_string(n_nodes) +
                                 " nodal values (" + unit + ")";
    const std::string found =
        std::to_string(initial.size()) + (initial.size() == 1 ? " value" : " values");
    if (t.Has("initial")) {
      t.FailAt("initial", expected, found,
               "the lift has n1 start-up and n2 braking sub-intervals ([lift] n1, n2)");
    }
    t.FailAtFirstPresent({"lift.n1", "lift.n2"}, expected + " in " + t.Path("initial"),
                         "the default list of " + found,
                         "give [" + t.path() + "] initial with " + std::to_string(n_nodes) +
                             " values");
  }
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (initial[i] < min || initial[i] > max) {
      t.FailAtElement("initial", i,
                      "a value in [min, max] = [" + FormatNumber(min) + ", " + FormatNumber(max) +
                          "] (" + unit + ")",
                      FormatNumber(initial[i]));
    }
  }
}

}  // namespace

const std::vector<std::string>& OnshoreTables() {
  static const std::vector<std::string> tables = {"luffing_rope", "winch", "hoist_rope", "load",
                                                  "deck",         "lift",  "drive", "integration"};
  return tables;
}

std::unique_ptr<CraneDefinition> LoadOnshoreCrane(const ParameterTable& top,
                                                  const rfe::BeamSpec* boom) {
  OnshoreCraneParams p;
  if (boom != nullptr) p.boom = *boom;

  const auto crane_table = top.Subtable("crane", kCraneKeys);
  p.name = crane_table->String("name", p.name);
  p.gravity = crane_table->Real("gravity", p.gravity, Rule::Positive("m/s^2"));
  if (const auto phi0 = crane_table->OptionalReal(
          "phi0", Rule::Between(Bound::kOpen, 0.0, 90.0, Bound::kOpen, "degrees",
                                "(luffing angle above the horizontal)"))) {
    p.phi0 = DegreesToRadians(*phi0);
  }

  const auto luffing = top.Subtable("luffing_rope", kLuffingKeys);
  p.luffing.anchor = luffing->Point("anchor", p.luffing.anchor, "m");
  p.luffing.stiffness = luffing->Real("stiffness", p.luffing.stiffness, Rule::Positive("N/m"));
  p.luffing.damping = luffing->Real("damping", p.luffing.damping, Rule::NonNegative("N s/m"));

  const auto winch = top.Subtable("winch", kWinchKeys);
  p.winch.drum = winch->Point("drum", p.winch.drum, "m");
  p.winch.radius = winch->Real("radius", p.winch.radius, Rule::Positive("m"));
  p.winch.inertia = winch->Real("inertia", p.winch.inertia, Rule::Positive("kg m^2"));
  p.winch.viscous_damping =
      winch->Real("viscous_damping", p.winch.viscous_damping, Rule::NonNegative("N m s"));

  const auto rope = top.Subtable("hoist_rope", kHoistKeys);
  p.rope.EA = rope->Real("EA", p.rope.EA, Rule::Positive("N"));
  p.rope.damping_time = rope->Real("damping_time", p.rope.damping_time, Rule::NonNegative("s"));

  const auto load = top.Subtable("load", kLoadKeys);
  p.load.mass = load->Real("mass", p.load.mass, Rule::Positive("kg"));

  const auto deck = top.Subtable("deck", kDeckKeys);
  p.deck.mean_level = deck->Real("mean_level", p.deck.mean_level, Rule::Any("m"));
  p.deck.heave_amplitude =
      deck->Real("heave_amplitude", p.deck.heave_amplitude, Rule::NonNegative("m"));
  p.deck.heave_frequency =
      deck->Real("heave_frequency", p.deck.heave_frequency, Rule::NonNegative("rad/s"));
  if (const auto phase = deck->OptionalReal("heave_phase", Rule::Any("degrees"))) {
    p.deck.heave_phase = DegreesToRadians(*phase);
  }
  p.deck.contact_stiffness =
      deck->Real("contact_stiffness", p.deck.contact_stiffness, Rule::Positive("N/m"));
  p.deck.contact_damping =
      deck->Real("contact_damping", p.deck.contact_damping, Rule::NonNegative("N s/m"));
  p.deck.friction_coefficient =
      deck->Real("friction_coefficient", p.deck.friction_coefficient, Rule::NonNegative("-"));
  p.deck.friction_velocity =
      deck->Real("friction_velocity", p.deck.friction_velocity, Rule::Positive("m/s"));

  const auto lift = top.Subtable("lift", kLiftKeys);
  p.lift.t_A = lift->Real("t_A", p.lift.t_A, Rule::Any("s"));
  p.lift.t_R = lift->Real("t_R", p.lift.t_R, Rule::Any("s"));
  p.lift.t_H = lift->Real("t_H", p.lift.t_H, Rule::Any("s"));
  p.lift.t_B = lift->Real("t_B", p.lift.t_B, Rule::Any("s"));
  {
    const std::vector<std::pair<std::string, double>> times = {
        {"t_A", p.lift.t_A}, {"t_R", p.lift.t_R}, {"t_H", p.lift.t_H}, {"t_B", p.lift.t_B}};
    for (std::size_t i = 0; i + 1 < times.size(); ++i) {
      const auto& [a, ta] = times[i];
      const auto& [b, tb] = times[i + 1];
      if (!(ta < tb)) {
        top.FailAtFirstPresent({"lift." + b, "lift." + a}, "phase times t_A < t_R < t_H < t_B (s)",
                               a + " = " + FormatNumber(ta) + " s, " + b + " = " +
                                   FormatNumber(tb) + " s");
      }
    }
  }
  p.lift.n1 = lift->Integer("n1", p.lift.n1, 1, "start-up sub-intervals", kMaxSubintervals);
  p.lift.n2 = lift->Integer("n2", p.lift.n2, 1, "braking sub-intervals", kMaxSubintervals);
  p.lift.y_min = lift->Real("y_min", p.lift.y_min, Rule::Any("m"));
  p.lift.rope_speed_tolerance =
      lift->Real("rope_speed_tolerance", p.lift.rope_speed_tolerance, Rule::Positive("m/s"));
  p.lift.no_recontact = lift->Boolean("no_recontact", p.lift.no_recontact);
  const int n_nodes = p.lift.n1 + p.lift.n2 + 1;

  const auto drive = top.Subtable("drive", kDriveKeys);
  const auto torque = drive->Subtable("torque", kTorqueKeys);
  const std::string torque_unit = "units of m_N g r_b";
  p.torque_drive.initial =
      torque->RealList("initial", p.torque_drive.initial, Rule::Any(torque_unit));
  p.torque_drive.min = torque->Real("min", p.torque_drive.min, Rule::Any(torque_unit));
  p.torque_drive.max = torque->Real("max", p.torque_drive.max, Rule::Any(torque_unit));
  p.torque_drive.interpolation = ReadInterpolation(*torque, p.torque_drive.interpolation);
  CheckDriveNodes(*torque, p.torque_drive.initial, p.torque_drive.min, p.torque_drive.max,
                  n_nodes, torque_unit, /*initial_required=*/true);

  const auto acceleration = drive->Subtable("acceleration", kAccelerationKeys);
  auto& ad = p.acceleration_drive;
  ad.rope_speed = acceleration->Real("rope_speed", ad.rope_speed, Rule::Positive("m/s"));
  ad.initial = acceleration->RealList("initial", ad.initial, Rule::Any("rad/s^2"));
  ad.min = acceleration->Real("min", ad.min, Rule::Any("rad/s^2"));
  ad.max = acceleration->Real("max", ad.max, Rule::Any("rad/s^2"));
  ad.interpolation = ReadInterpolation(*acceleration, ad.interpolation);
  CheckDriveNodes(*acceleration, ad.initial, ad.min, ad.max, n_nodes, "rad/s^2",
                  /*initial_required=*/false);

  const auto integration = top.Subtable("integration", kIntegrationKeys);
  const double lift_duration = p.lift.t_B - p.lift.t_A;
  p.integration.dt = integration->Real(
      "dt", p.integration.dt,
      Rule::Between(Bound::kOpen, 0.0, lift_duration, Bound::kClosed, "s",
                    "(0 < dt <= t_B - t_A)"));
  if (p.integration.dt > lift_duration) {  // a default dt with a very short lift
    top.FailAtFirstPresent({"integration.dt", "lift.t_B"},
                           "dt <= t_B - t_A = " + FormatNumber(lift_duration) + " s",
                           "dt = " + FormatNumber(p.integration.dt) + " s");
  }
  p.integration.output_dt = integration->Real(
      "output_dt", p.integration.output_dt,
      Rule::AtLeast(p.integration.dt, Bound::kClosed, "s", "(output_dt >= dt)"));
  if (p.integration.output_dt < p.integration.dt) {  // a default output_dt with a large dt
    top.FailAtFirstPresent({"integration.output_dt", "integration.dt"},
                           "output_dt >= dt = " + FormatNumber(p.integration.dt) + " s",
                           "output_dt = " + FormatNumber(p.integration.output_dt) + " s");
  }

  // The naive trapezoid accelerates the drum over [t_A, t_R] and decelerates it over
  // [t_H, t_B]: alpha'' = v / (r_b (t_R - t_A)) and -v / (r_b (t_B - t_H)) must be in bounds.
  if (ad.initial.empty()) {
    const double up = ad.rope_speed / (p.winch.radius * (p.lift.t_R - p.lift.t_A));
    const double down = -ad.rope_speed / (p.winch.radius * (p.lift.t_B - p.lift.t_H));
    if (up > ad.max || down < ad.min) {
      top.FailAtFirstPresent(
          {acceleration->Path("rope_speed"), acceleration->Path("max"), acceleration->Path("min")},
          "a rope speed whose trapezoid drum accelerations v/(r_b (t_R - t_A)) and "
          "-v/(r_b (t_B - t_H)) lie in [min, max] = [" + FormatNumber(ad.min) + ", " +
              FormatNumber(ad.max) + "] (rad/s^2)",
          "rope_speed = " + FormatNumber(ad.rope_speed) + " m/s giving " + Short(up) + " and " +
              Short(down) + " rad/s^2",
          "lower rope_speed, widen [min, max], or give the nodal values in 'initial'");
    }
  }

  // Physical consistency at phi0, rigid geometry: tip r_T = L (cos phi0, sin phi0).
  const double length = p.boom.Length();
  const Eigen::Vector2d tip = length * Eigen::Vector2d(std::cos(p.phi0), std::sin(p.phi0));
  const double tip_height = tip.y();
  const std::string at_phi0 = " at phi0 = " + Short(p.phi0 / kDegree) + " deg";
  {
    // Moment of the luffing-rope force about O per unit tension: r_T x e_L = (r_T x P_L)/|P_L - r_T|.
    const Eigen::Vector2d anchor = p.luffing.anchor;
    const double distance = (anchor - tip).norm();
    const double arm =
        distance > 0.0 ? (tip.x() * anchor.y() - tip.y() * anchor.x()) / distance : 0.0;
    const double min_arm = kMinLuffingArmRatio * length;
    if (!(arm > min_arm)) {
      std::string found = "anchor [" + FormatNumber(anchor.x()) + ", " +
                          FormatNumber(anchor.y()) + "] m with moment arm " + Short(arm) + " m";
      found += arm < -min_arm ? ": it lies below the boom line, so a tension-only rope would "
                                "pull the boom down"
                              : ": it lies on the boom line, so the rope cannot hold the boom";
      top.FailAtFirstPresent({"luffing_rope.anchor", "crane.phi0"},
                             "a luffing-rope anchor above the boom line, with a moment arm about "
                             "the foot pin > " + Short(min_arm) + " m" + at_phi0,
                             found, "the default anchor is [-5, 12] m (mast top behind the foot)");
    }
  }
  {
    const double crest = p.deck.mean_level + p.deck.heave_amplitude;
    if (!(crest < tip_height)) {
      top.FailAtFirstPresent({"deck.mean_level", "deck.heave_amplitude", "crane.phi0"},
                             "a deck crest mean_level + heave_amplitude below the boom tip height "
                             "L sin(phi0) = " + Short(tip_height) + " m" + at_phi0,
                             "mean_level + heave_amplitude = " + Short(crest) + " m");
    }
  }
  {
    const double gap = (p.winch.drum - tip).norm();
    if (!(gap > kMinDrumTipDistanceRatio * length)) {
      top.FailAtFirstPresent({"winch.drum", "crane.phi0"},
                             "a drum away from the boom tip [" + Short(tip.x()) + ", " +
                                 Short(tip.y()) + "] m" + at_phi0,
                             "drum [" + FormatNumber(p.winch.drum.x()) + ", " +
                                 FormatNumber(p.winch.drum.y()) + "] m, " + Short(gap) +
                                 " m from the tip");
    }
  }
  if (!(p.lift.y_min < tip_height)) {
    top.FailAtFirstPresent({"lift.y_min", "crane.phi0"},
                           "a target height below the boom tip height L sin(phi0) = " +
                               Short(tip_height) + " m" + at_phi0,
                           FormatNumber(p.lift.y_min) + " m");
  }
  return std::make_unique<OnshoreCrane>(std::move(p));
}

}  // namespace rfekit::crane::onshore
