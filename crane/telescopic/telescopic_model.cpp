// The telescopic crane model: parameters, channels, the state at t = 0
// (docs/telescopic-crane.md).
#include "crane/telescopic/telescopic_model.h"

#include <cmath>
#include <stdexcept>

#include "crane/parameter_table.h"

namespace rfekit::crane::telescopic {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr auto Require = RequireParameter;

void ValidateParams(const TelescopicParams& p) {
  const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  Require(pos(p.gravity), "gravity", "> 0 m/s^2", p.gravity);
  Require(pos(p.BoomLength()), "boom length", "> 0 m (sections minus overlaps)", p.BoomLength());
  Require(p.slewing.luffing_angle > -0.5 * std::numbers::pi &&
              p.slewing.luffing_angle < 0.5 * std::numbers::pi,
          "slewing.luffing_angle", "in (-90, 90) degrees", p.slewing.luffing_angle / kDegree);
  Require(std::isfinite(p.slewing.target), "slewing.target", "finite", p.slewing.target);
  Require(pos(p.slewing.max_rate), "slewing.max_rate", "> 0 rad/s", p.slewing.max_rate);
  Require(pos(p.slewing.max_acceleration), "slewing.max_acceleration", "> 0 rad/s^2",
          p.slewing.max_acceleration);
  Require(nonneg(p.slewing.inertia), "slewing.inertia", ">= 0 kg m^2", p.slewing.inertia);
  Require(nonneg(p.slewing.damping), "slewing.damping", ">= 0 N m s/rad", p.slewing.damping);
  Require(pos(p.rope.EA), "rope.EA", "> 0 N", p.rope.EA);
  Require(nonneg(p.rope.damping_time), "rope.damping_time", ">= 0 s", p.rope.damping_time);
  Require(pos(p.rope.length), "rope.length", "> 0 m", p.rope.length);
  Require(pos(p.load.mass), "load.mass", "> 0 kg", p.load.mass);
  Require(nonneg(p.load.air_damping), "load.air_damping", ">= 0 N s/m", p.load.air_damping);
  const MotionParams& m = p.motion;
  Require(pos(m.t_R), "motion.t_R", "> 0 s", m.t_R);
  Require(m.t_H > m.t_R, "motion.t_H", "> t_R", m.t_H);
  Require(m.T > m.t_H, "motion.T", "> t_H", m.T);
  Require(m.n1 >= 1, "motion.n1", ">= 1", m.n1);
  Require(m.n2 >= 1, "motion.n2", ">= 1", m.n2);
  Require(pos(m.observation), "motion.observation", "> 0 s", m.observation);
  Require(pos(p.integration.dt), "integration.dt", "> 0 s", p.integration.dt);
  Require(p.integration.output_dt >= p.integration.dt, "integration.output_dt", ">= dt",
          p.integration.output_dt);
}

}  // namespace

rfe::BeamSpec TelescopicParams::DefaultBoom() {
  rfe::BeamSpec b;
  b.elements = 30;
  const double length[] = {10.5, 9.0, 8.0, 7.0};          // m
  const double overlap[] = {0.0, 1.5, 1.5, 1.5};          // m
  const double EI[] = {2.4e9, 1.5e9, 0.9e9, 0.5e9};       // N m^2
  const double EI_lateral[] = {1.6e9, 1.0e9, 0.6e9, 0.33e9};  // N m^2
  const double GJ[] = {9e8, 5.5e8, 3.3e8, 1.8e8};         // N m^2
  const double mass[] = {230.0, 180.0, 140.0, 110.0};     // kg/m
  for (int s = 0; s < 4; ++s) {
    rfe::BeamSection section;
    section.length = length[s];
    section.overlap = overlap[s];
    section.EI = EI[s];
    section.EI_lateral = EI_lateral[s];
    section.GJ = GJ[s];
    section.mass_per_length = mass[s];
    b.sections.push_back(section);
  }
  b.point_masses.push_back({b.Length(), 300.0, 0.0});  // the boom head with the sheave
  b.damping_ratio = 0.02;
  return b;
}

const ChannelTable& OutputChannels() {
  static const ChannelTable table = [] {
    ChannelTable t;
    const auto add = [&](int index, const char* name, const char* unit, const char* description,
                         bool in_trajectory = false) {
      t.AddAt(index, {name, unit, description, in_trajectory});
    };
    add(kPsi, "psi", "rad", "slewing angle of the upper structure about the vertical", true);
    add(kPsiDot, "psi_dot", "rad/s", "slewing rate", true);
    add(kPsiDdot, "psi_ddot", "rad/s^2", "slewing acceleration (the drive; 0 after T)", true);
    add(kXN, "x_N", "m", "load position, x (the boom's direction at psi = 0)", true);
    add(kYN, "y_N", "m", "load position, y", true);
    add(kZN, "z_N", "m", "load height", true);
    add(kXNDot, "x_N_dot", "m/s", "load velocity, x");
    add(kYNDot, "y_N_dot", "m/s", "load velocity, y");
    add(kZNDot, "z_N_dot", "m/s", "load velocity, z");
    add(kXT, "x_T", "m", "boom tip (sheave), x", true);
    add(kYT, "y_T", "m", "boom tip (sheave), y", true);
    add(kZT, "z_T", "m", "boom tip (sheave), height", true);
    add(kSway, "sway", "m",
        "horizontal distance of the load from where it hangs at rest at the target psi_T", true);
    add(kSwing, "swing", "m", "horizontal distance of the load from the point below the tip", true);
    add(kRopeForce, "rope_force", "N", "hoist rope tension S", true);
    add(kRopeElongation, "rope_elongation", "m", "rope elongation dl (negative when slack)");
    add(kResidualEnergy, "residual_energy", "J",
        "the load's kinetic, gravity and rope strain energy above its rest at psi_T", true);
    add(kSheavePower, "sheave_power", "W", "power the moving sheave puts into the rope and load");
    add(kDissipation, "dissipation", "W", "power lost in the rope's and the air's damping");
    add(kTipLateral, "tip_lateral_deflection", "m",
        "lateral (slewing-plane) deflection of the boom tip (0 on the rigid boom)", true);
    return t;
  }();
  return table;
}

const ChannelTable& EnergyChannels() {
  static const ChannelTable table = [] {
    ChannelTable t;
    t.Add({"kinetic", "J", "kinetic energy of the load"});
    t.Add({"gravity", "J", "potential of gravity of the load (z = 0 on the slewing ring's plane)"});
    t.Add({"rope", "J", "strain energy of the hoist rope"});
    return t;
  }();
  return table;
}

const ChannelTable& DriveChannels() {
  static const ChannelTable table = [] {
    ChannelTable t;
    t.Add({"psi", "rad/s^2", "slewing acceleration psi'' of the upper structure"});
    return t;
  }();
  return table;
}

Vector3d TipAtZero(const TelescopicParams& params) {
  const double th = params.slewing.luffing_angle;
  return params.slewing.foot + params.BoomLength() * Vector3d(std::cos(th), 0.0, std::sin(th));
}

TelescopicModel::TelescopicModel(const TelescopicParams& params, const ModelOptions& options)
    : params_(params), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (options_.variant.empty()) options_.variant = "acceleration";
  if (options_.variant != "acceleration") {
    throw std::invalid_argument("variant must be acceleration, got '" + options_.variant + "'");
  }
  if (options_.form != BoomForm::kRigid) {
    throw std::invalid_argument(
        std::string("boom form '") + ToString(options_.form) +
        "' of the telescopic crane needs the spatial RFE boom, which is not built yet: the "
        "telescopic crane runs on the rigid boom (--boom rigid, or --modes 0)");
  }
  ValidateParams(params);
  rope_stiffness_ = params.rope.EA / params.rope.length;
  const double m = params.load.mass, g = params.gravity;
  const double stretch = StaticStretch();
  // At rest: kinetic 0, gravity m g z_eq, rope 1/2 k dl^2 with dl the static stretch.
  equilibrium_energy_ =
      m * g * EquilibriumAt(params.slewing.target).z() + 0.5 * rope_stiffness_ * stretch * stretch;
  x0_ = VectorXd::Zero(6);
  x0_.head<3>() = EquilibriumAt(0.0);
}

double TelescopicModel::StaticStretch() const {
  return params_.load.mass * params_.gravity / rope_stiffness_;
}

double TelescopicModel::RopeFrequency() const {
  return std::sqrt(rope_stiffness_ / params_.load.mass);
}

Vector3d TelescopicModel::EquilibriumAt(double psi) const {
  const Vector3d tip0 = TipAtZero(params_);
  const double c = std::cos(psi), s = std::sin(psi);
  return Vector3d(c * tip0.x() - s * tip0.y(), s * tip0.x() + c * tip0.y(),
                  tip0.z() - params_.rope.length - StaticStretch());
}

std::string TelescopicModel::StateName(int i) const {
  static const char* names[] = {"x_N", "y_N", "z_N", "x_N_dot", "y_N_dot", "z_N_dot"};
  if (i < 0 || i >= 6) return "x[" + std::to_string(i) + "]";
  return names[i];
}

}  // namespace rfekit::crane::telescopic
