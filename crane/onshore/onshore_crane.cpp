// The onshore crane's channels, forms and drive problem (docs/onshore-crane.md,
// docs/optimisation.md).
#include <numbers>
#include "crane/onshore/onshore_crane.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rfekit::crane::onshore {
namespace {

// Time of the first lift-off: the first step after the start at which the deck carries nothing.
class LiftOffTime final : public CustomFunctional {
 public:
  void Reset() override { time_ = kNaN; }
  void Observe(const Sample& s) override {
    if (std::isnan(time_) && s.step > 0 && s.outputs[kContactForce] <= 0.0) time_ = s.t;
  }
  double Value() const override { return time_; }
  double Time() const override { return time_; }

 private:
  double time_ = kNaN;
};

// Largest deck contact force after the first lift-off (0 when the load never lands again).
class RecontactForce final : public CustomFunctional {
 public:
  void Reset() override {
    lifted_ = false;
    force_ = 0.0;
    time_ = kNaN;
  }
  void Observe(const Sample& s) override {
    const double f = s.outputs[kContactForce];
    if (!lifted_ && s.step > 0 && f <= 0.0) {
      lifted_ = true;
    } else if (lifted_ && f > 0.0 && f > force_) {
      force_ = f;
      time_ = s.t;
    }
  }
  double Value() const override { return force_; }
  double Time() const override { return time_; }

 private:
  bool lifted_ = false;
  double force_ = 0.0;
  double time_ = kNaN;
};

const OnshoreModel& AsOnshore(const CraneModel& model) {
  const auto* onshore = dynamic_cast<const OnshoreModel*>(&model);
  if (onshore == nullptr) {
    throw std::logic_error("OnshoreCrane: the model is a " + std::string(model.Kind()) +
                           " model, not one this definition built");
  }
  return *onshore;
}

// How far the hoist rope is wound in from its just-taut initial length for the crane-level
// linearisation of a reduction study: the load then hangs about this high above the deck.
constexpr double kLinearisationWoundIn = 1.0;  // m

}  // namespace

const ChannelTable& OutputChannels() {
  static const ChannelTable table = [] {
    ChannelTable t;
    const auto add = [&](int index, const char* name, const char* unit, const char* description,
                         bool in_trajectory = false) {
      t.AddAt(index, {name, unit, description, in_trajectory});
    };
    add(kPhi, "phi", "rad", "luffing angle (boom frame at the foot, from the horizontal)", true);
    add(kPhiDot, "phi_dot", "rad/s", "luffing rate");
    add(kAlpha, "alpha", "rad", "drum angle (alpha > 0 winds the rope in)", true);
    add(kAlphaDot, "alpha_dot", "rad/s", "drum speed", true);
    add(kAlphaDdot, "alpha_ddot", "rad/s^2", "drum angular acceleration");
    add(kXN, "x_N", "m", "load position, horizontal", true);
    add(kYN, "y_N", "m", "load height", true);
    add(kXNDot, "x_N_dot", "m/s", "load velocity, horizontal");
    add(kYNDot, "y_N_dot", "m/s", "load velocity, vertical");
    add(kXT, "x_T", "m", "boom tip (sheave), horizontal");
    add(kYT, "y_T", "m", "boom tip (sheave), height");
    add(kYD, "y_d", "m", "deck level (eq. 15)", true);
    add(kYDDot, "y_d_dot", "m/s", "deck velocity");
    add(kRopeForce, "rope_force", "N", "hoist-rope tension S", true);
    add(kRopeElongation, "rope_elongation", "m", "hoist-rope elongation dl (negative when slack)");
    add(kRopeElongationRate, "rope_elongation_rate", "m/s", "hoist-rope elongation rate dl'");
    add(kRopeStiffness, "rope_stiffness", "N/m", "hoist-rope stiffness k_r = EA / l_u");
    add(kRopeUnstretched, "rope_unstretched", "m", "unstretched hoist rope l_u = l_u0 - r_b alpha");
    add(kElongationRatio, "elongation_ratio", "-",
        "dynamic over static rope elongation k_r dl / (m_N g): the integrand of eq. (17)", true);
    add(kRopeSpeed, "rope_speed", "m/s", "rope speed at the drum r_b alpha'");
    add(kLuffingForce, "luffing_force", "N", "luffing-rope tension S_L");
    add(kContactForce, "contact_force", "N", "deck normal force on the load F_c", true);
    add(kFrictionForce, "friction_force", "N", "deck friction on the load, horizontal");
    add(kTorque, "torque", "N m",
        "drum torque M: the drive (torque variant) or the torque the prescribed alpha'' needs",
        true);
    add(kTipDeflection, "tip_deflection", "m", "transverse tip displacement in the boom frame",
        true);
    add(kDrivePower, "drive_power", "W", "power of the drive on the drum M alpha'");
    add(kDeckPower, "deck_power", "W", "power of the moving deck on the contact F_c y_d'");
    add(kRopeStiffnessPower, "rope_stiffness_power", "W",
        "power of the rope stiffness change 1/2 dl^2 dk_r/dt");
    return t;
  }();
  return table;
}

const ChannelTable& EnergyChannels() {
  static const ChannelTable table{
      {"kinetic", "J", "kinetic energy of boom, drum and load"},
      {"gravity", "J", "potential of gravity (foot pin at y = 0)"},
      {"boom_elastic", "J", "elastic energy of the boom (sdes or modes)"},
      {"luffing_rope", "J", "strain energy of the luffing rope"},
      {"hoist_rope", "J", "strain energy of the hoist rope (current k_r)"},
      {"contact", "J", "strain energy of the deck contact"}};
  return table;
}

ChannelTable OnshoreCrane::Drives(std::string_view variant) const {
  return DriveChannels(ResolveVariant(variant) == kTorqueVariant);
}

std::vector<NamedTime> OnshoreCrane::Times() const {
  const LiftParams& l = params_.lift;
  return {{"t_A", l.t_A, "start of the lift"},
          {"t_R", l.t_R, "end of the start-up"},
          {"t_H", l.t_H, "start of braking"},
          {"t_B", l.t_B, "end of the lift"}};
}

std::unique_ptr<CraneModel> OnshoreCrane::Build(const ModelOptions& options) const {
  ModelOptions o = options;
  o.variant = ResolveVariant(options.variant);
  return std::make_unique<OnshoreModel>(params_, o);
}

optim::ThreePhaseLayout LiftLayout(const OnshoreCraneParams& params, bool torque_variant) {
  optim::ThreePhaseLayout layout;
  layout.t_a = params.lift.t_A;
  layout.t_r = params.lift.t_R;
  layout.t_h = params.lift.t_H;
  layout.t_b = params.lift.t_B;
  layout.n1 = params.lift.n1;
  layout.n2 = params.lift.n2;
  layout.interpolation = torque_variant ? params.torque_drive.interpolation
                                        : params.acceleration_drive.interpolation;
  // The drive starts from and returns to rest smoothly: zero slope at both outer ends.
  layout.start_condition = optim::EndCondition::kClamped;
  layout.end_condition = optim::EndCondition::kClamped;
  layout.Validate();
  return layout;
}

Eigen::VectorXd InitialDecision(const OnshoreCraneParams& params, bool torque_variant) {
  const LiftParams& lift = params.lift;
  const auto& list =
      torque_variant ? params.torque_drive.initial : params.acceleration_drive.initial;
  Eigen::VectorXd decision;
  if (torque_variant || !list.empty()) {
    decision = Eigen::Map<const Eigen::VectorXd>(list.data(), static_cast<Eigen::Index>(list.size()));
  } else {
    // The naive trapezoid: start-up nodes 0..n1-1 at +a and node n1 at 0 (so the steady phase has
    // alpha'' = 0), braking nodes at -b. The areas under the piecewise-linear alpha'' are
    // a (t_R - t_A)(n1 - 1/2)/n1 and b (t_B - t_H)(n2 - 1/2)/n2; both must equal the drum speed
    // v / r_b, so that alpha'(t_B) = 0 exactly.
    const double speed = params.acceleration_drive.rope_speed / params.winch.radius;  // rad/s
    const double a = speed / ((lift.t_R - lift.t_A) * (lift.n1 - 0.5) / lift.n1);
    const double b = speed / ((lift.t_B - lift.t_H) * (lift.n2 - 0.5) / lift.n2);
    decision.resize(lift.n1 + lift.n2 + 1);
    for (int i = 0; i < lift.n1; ++i) decision[i] = a;
    decision[lift.n1] = 0.0;
    for (int j = 1; j <= lift.n2; ++j) decision[lift.n1 + j] = -b;
  }
  const int expected = lift.n1 + lift.n2 + 1;
  if (decision.size() != expected) {
    throw std::invalid_argument("initial drive has " + std::to_string(decision.size()) +
                                " values, the lift needs n1 + n2 + 1 = " +
                                std::to_string(expected));
  }
  return decision;
}

DriveProblem OnshoreCrane::DefaultProblem(const CraneModel& model) const {
  const OnshoreModel& crane = AsOnshore(model);
  const OnshoreCraneParams& p = params_;
  const bool torque = crane.TorqueDriven();
  const LiftParams& lift = p.lift;
  DriveProblem problem;

  // The drive: the three-phase lift's nodal values (paper eq. 21), one channel.
  const auto layout = std::make_shared<optim::ThreePhaseLayout>(LiftLayout(p, torque));
  const Channel& drive = crane.Drives()[0];
  problem.parameterisation.AddChannel(
      {drive.name, drive.unit, layout, torque ? p.torque_drive.min : p.acceleration_drive.min,
       torque ? p.torque_drive.max : p.acceleration_drive.max});
  if (!torque) {
    // (19) with alpha'' piecewise linear: alpha'(t_B) = alpha'(t_A) + c . decision = 0, imposed
    // exactly by eliminating the steady-phase value. It has the largest weight in the integral
    // (t_H - t_R plus half a sub-interval each side), so a move of another node changes it least:
    // eliminating the last braking node instead made every move of a pattern search swing that
    // node across its bounds.
    const double alpha_dot_0 = crane.InitialState()[crane.CoordinateCount() + 1];
    problem.parameterisation.AddCondition(
        {"drum at rest at t_B", problem.parameterisation.ChannelRow(0, layout->IntegralCoefficients()),
         -alpha_dot_0, lift.n1});
  }
  problem.initial_decision = InitialDecision(p, torque);
  problem.criteria = DefaultCriteria(crane.Variant());
  return problem;
}

Criteria OnshoreCrane::DefaultCriteria(std::string_view variant) const {
  const OnshoreCraneParams& p = params_;
  const bool torque = ResolveVariant(variant) == kTorqueVariant;
  const LiftParams& lift = p.lift;
  Criteria c;

  // The functional (17) and the constraints (18)-(20); scales measure violations, margins
  // tighten the constraints on the reduced model so that its optimum stays feasible when it is
  // replayed on the full RFE model.
  const double m_st = p.load.mass * p.gravity * p.winch.radius;  // N m
  c.objective_name = "Omega";
  c.objective = FunctionalSpec::MaxOver("elongation_ratio", TimeWindow::HalfOpen(lift.t_A, lift.t_B));
  c.objective_unit = "-";
  c.objective_description =
      "dynamic overload factor of the hoist rope: max of dl / dl_stat over the lift (eq. 17)";
  const auto add = [&c](auto&&... args) { c.AddConstraint(std::forward<decltype(args)>(args)...); };
  add("final_height", FunctionalSpec::ValueAt("y_N", lift.t_B), Bound::kLower, lift.y_min, "m",
      0.1, 0.02, "load height at t_B at least y_min (eq. 18)");
  // In the acceleration variant (19) holds exactly by the elimination: no margin.
  add("final_rope_speed", FunctionalSpec::AbsValueAt("rope_speed", lift.t_B), Bound::kUpper,
      lift.rope_speed_tolerance, "m/s", 0.05, torque ? 0.2 * lift.rope_speed_tolerance : 0.0,
      "drum at rest at t_B: |r_b alpha'(t_B)| within the tolerance (eq. 19)");
  // The torque drive is the same function on every model: no margin needed.
  const TimeWindow during = TimeWindow::Closed(lift.t_A, lift.t_B);
  add("max_torque", FunctionalSpec::MaxOver("torque", during), Bound::kUpper,
      p.torque_drive.max * m_st, "N m", 0.05 * m_st, torque ? 0.0 : 0.01 * m_st,
      "drum torque at most M_max (eq. 20)");
  add("min_torque", FunctionalSpec::MinOver("torque", during), Bound::kLower,
      p.torque_drive.min * m_st, "N m", 0.05 * m_st, torque ? 0.0 : 0.01 * m_st,
      "drum torque at least M_min (eq. 20)");
  if (lift.no_recontact) {
    add("no_recontact",
        FunctionalSpec::Custom("largest deck contact force after the first lift-off",
                               [](const ChannelTable&) { return std::make_unique<RecontactForce>(); }),
        Bound::kUpper, 0.0, "N", 1.0, 0.0, "the load does not land on the deck again");
  }

  const auto metric = [&c](auto&&... args) { c.AddMetric(std::forward<decltype(args)>(args)...); };
  metric("lift_off_time",
         FunctionalSpec::Custom("time of the first lift-off from the deck",
                                [](const ChannelTable&) { return std::make_unique<LiftOffTime>(); }),
         "s", "first time the deck carries nothing");
  metric("max_rope_force", FunctionalSpec::MaxOver("rope_force"), "N", "largest hoist-rope tension");
  metric("final_height", FunctionalSpec::ValueAt("y_N", lift.t_B), "m", "load height at t_B");
  metric("final_rope_speed", FunctionalSpec::ValueAt("rope_speed", lift.t_B), "m/s",
         "rope speed r_b alpha' at t_B");
  metric("max_torque", FunctionalSpec::MaxOver("torque", during), "N m", "largest drum torque");
  metric("min_torque", FunctionalSpec::MinOver("torque", during), "N m", "smallest drum torque");

  // A rope never pushes and a deck never pulls (tension-only models): a run that breaks either
  // is not physical.
  c.AddNeverNegativeCheck("rope_never_pushed", "rope_force", "N", "hoist-rope tension never negative");
  c.AddNeverNegativeCheck("deck_never_pulled", "contact_force", "N",
                          "deck contact force never negative");
  c.t_end = lift.t_B;
  return c;
}

std::vector<PlausibilityNote> OnshoreCrane::Plausibility() const {
  const OnshoreCraneParams& p = params_;
  std::vector<PlausibilityNote> notes = BoomPlausibility(p.boom, p.gravity);
  RopeAndLoadPlausibility(&notes, p.load.mass, p.gravity, p.rope.EA, "load.mass", "hoist_rope.EA");
  // phi0 in (0, 90) degrees: below 2 degrees it is probably radians (30 degrees = 0.52 rad).
  NoteIfOutside(&notes, "crane.phi0", "the luffing angle phi0", p.phi0 * 180.0 / std::numbers::pi,
                "degrees", 2.0, 90.0, "is it in radians? the file takes degrees");
  return notes;
}

std::vector<CraneDefinition::ProblemRow> OnshoreCrane::ProblemStatement() const {
  const OnshoreCraneParams& p = params_;
  const auto n = [](double v, const std::string& unit) {
    return FormatNumber(v, 6) + (unit.empty() ? "" : " " + unit);
  };
  const double deg = 180.0 / std::numbers::pi;
  const double m_st = p.load.mass * p.gravity * p.winch.radius;
  return {
      {"boom", n(p.boom.Length(), "m") + ", " + std::to_string(p.boom.sections.size()) +
                   " section(s), " + std::to_string(p.boom.elements) + " sdes, luffed at " +
                   n(p.phi0 * deg, "degrees"),
       "boom, crane.phi0"},
      {"load", n(p.load.mass, "kg") + " on a single-fall rope, EA " + n(p.rope.EA, "N"),
       "load.mass, hoist_rope.EA"},
      {"deck (sea state)",
       "heave " + n(p.deck.heave_amplitude, "m") + " at " + n(p.deck.heave_frequency, "rad/s") +
           " (period " + n(2.0 * std::numbers::pi / p.deck.heave_frequency, "s") + "), phase " +
           n(p.deck.heave_phase * deg, "degrees") + ", mean level " + n(p.deck.mean_level, "m"),
       "deck"},
      {"lift phases", "start-up " + n(p.lift.t_A, "") + " ... " + n(p.lift.t_R, "s") +
                          ", steady ... " + n(p.lift.t_H, "s") + ", braking ... " +
                          n(p.lift.t_B, "s"),
       "lift.t_A ... lift.t_B"},
      {"target", "load at least " + n(p.lift.y_min, "m") + " high at t_B, rope speed within " +
                     n(p.lift.rope_speed_tolerance, "m/s") + " (paper eqs. 18-19)",
       "lift.y_min, lift.rope_speed_tolerance"},
      {"drum torque limits", n(p.torque_drive.min, "") + " ... " + n(p.torque_drive.max, "") +
                                 " x m_N g r_b = " + n(p.torque_drive.min * m_st, "") + " ... " +
                                 n(p.torque_drive.max * m_st, "N m") + " (paper eq. 20)",
       "drive.torque.min, drive.torque.max"},
  };
}

std::vector<SketchShape> OnshoreCrane::Sketch(const Trajectory& trajectory, int row,
                                              double magnify) const {
  const ChannelTable& c = trajectory.channels();
  const auto phi = c.Find("phi"), xn = c.Find("x_N"), yn = c.Find("y_N"), yd = c.Find("y_d"),
             w = c.Find("tip_deflection");
  if (!phi || !xn || !yn || !yd || row < 0 || row >= trajectory.rows()) return {};
  const double f = trajectory.value(row, *phi);
  const double deflection = w ? trajectory.value(row, *w) : 0.0;
  const double L = params_.boom.Length();
  const Eigen::Vector2d axis(std::cos(f), std::sin(f)), normal(-std::sin(f), std::cos(f));
  // The boom's elastic line drawn as the clamped cantilever's static shape.
  const SketchShape boom =
      CantileverSketch(Eigen::Vector2d::Zero(), axis, normal, L, magnify * deflection, 12);
  const Eigen::Vector2d tip = boom.points.back();
  const Eigen::Vector2d load(trajectory.value(row, *xn), trajectory.value(row, *yn));
  const Eigen::Vector2d& drum = params_.winch.drum;
  const double deck = trajectory.value(row, *yd);
  return {
      {SketchShape::Kind::kGround, {Eigen::Vector2d(-5.0, 0.0), Eigen::Vector2d(2.0, 0.0)}},
      {SketchShape::Kind::kGround,
       {Eigen::Vector2d(load.x() - 6.0, deck), Eigen::Vector2d(load.x() + 6.0, deck)}},
      boom,
      {SketchShape::Kind::kRope, {drum, tip, load}},
      {SketchShape::Kind::kLoad, {load}},
  };
}

std::vector<FigureSpec> OnshoreCrane::Figures() const {
  return {{"elongation.png",
           "Relative rope elongation dl / dl_stat (paper Fig. 5/8): I initial, II optimised on the "
           "rigid boom, III optimised on the reduced model, and III replayed on the full RFE model",
           {"elongation_ratio"},
           "dl / dl_stat [-]"},
          {"height.png", "Load height y_N with the deck height y_d", {"y_N", "y_d"}, "y [m]"},
          {"drum_speed.png", "Drum angular speed", {"alpha_dot"}, "alpha' [rad/s]"},
          {"torque.png", "Drum torque (the drive, or the torque a prescribed alpha'' needs)",
           {"torque"}, "M [N m]"}};
}

std::vector<ComparedOutput> OnshoreCrane::ComparedOutputs() const {
  return {{"rope_force", kNaN, 0.01}, {"y_N", 1e-3, kNaN}, {"tip_deflection", kNaN, kNaN}};
}

std::string OnshoreCrane::LinearisationVariant() const { return kAccelerationVariant; }

std::optional<OperatingPoint> OnshoreCrane::LinearisationPoint(const CraneModel& model) const {
  const OnshoreModel& crane = AsOnshore(model);
  const int nq = crane.CoordinateCount();
  OperatingPoint point;
  point.description = "load hanging on the rope wound in by " +
                      FormatNumber(kLinearisationWoundIn) + " m from just taut, drum held";
  point.state = crane.InitialState();
  point.state.tail(nq).setZero();
  point.state[1] += kLinearisationWoundIn / params_.winch.radius;
  // The load rises by the rope wound in less the rope's static stretch under its weight.
  const double stretch =
      params_.load.mass * params_.gravity / crane.Equilibrium().rope_stiffness;
  point.state[3] += kLinearisationWoundIn - stretch;
  for (int i = 0; i < nq; ++i) {
    if (i != 1) point.free_coordinates.push_back(i);  // every q but the held drum angle
  }
  point.check = [](const Eigen::VectorXd& y) -> std::string {
    if (y[kContactForce] > 0.0 || y[kRopeForce] <= 0.0) {
      return "at the equilibrium the load is not hanging on a taut rope (contact force " +
             FormatNumber(y[kContactForce], 6) + " N, rope force " +
             FormatNumber(y[kRopeForce], 6) + " N)";
    }
    return {};
  };
  return point;
}

}  // namespace rfekit::crane::onshore
