// The A-frame crane model: parameters, channels, the state at t = 0 (docs/aframe-crane.md).
#include "crane/aframe/aframe_model.h"

#include <cmath>
#include <stdexcept>

#include "crane/parameter_table.h"
#include "crane/static_solve.h"

namespace rfekit::crane::aframe {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

constexpr auto Require = RequireParameter;

void ValidateParams(const AFrameParams& p) {
  const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  Require(pos(p.gravity), "gravity", "> 0 m/s^2", p.gravity);
  Require(nonneg(p.vessel.heave_amplitude), "vessel.heave_amplitude", ">= 0 m", p.vessel.heave_amplitude);
  Require(nonneg(p.vessel.pitch_amplitude), "vessel.pitch_amplitude", ">= 0", p.vessel.pitch_amplitude);
  Require(nonneg(p.vessel.frequency), "vessel.frequency", ">= 0 rad/s", p.vessel.frequency);
  Require(p.frame.min_angle < p.frame.max_angle, "aframe.min_angle", "< aframe.max_angle", p.frame.min_angle);
  Require(pos(p.frame.max_rate), "aframe.max_rate", "> 0 rad/s", p.frame.max_rate);
  Require(pos(p.winch.radius), "winch.radius", "> 0 m", p.winch.radius);
  Require(nonneg(p.winch.inertia), "winch.inertia", ">= 0 kg m^2", p.winch.inertia);
  Require(pos(p.winch.max_rope_speed), "winch.max_rope_speed", "> 0 m/s", p.winch.max_rope_speed);
  Require(pos(p.rope.EA), "rope.EA", "> 0 N", p.rope.EA);
  Require(nonneg(p.rope.damping_time), "rope.damping_time", ">= 0 s", p.rope.damping_time);
  Require(pos(p.rope.free_length), "rope.free_length", "> 0 m", p.rope.free_length);
  Require(pos(p.load.mass), "load.mass", "> 0 kg", p.load.mass);
  Require(nonneg(p.load.drag), "load.drag", ">= 0 N s/m", p.load.drag);
  Require(pos(p.motion.duration), "motion.duration", "> 0 s", p.motion.duration);
  Require(pos(p.integration.dt), "integration.dt", "> 0 s", p.integration.dt);
}

}  // namespace

const ChannelTable& OutputChannels() {
  static const ChannelTable table = [] {
    ChannelTable t;
    const auto add = [&](int index, const char* name, const char* unit, const char* description,
                         bool in_trajectory = false) {
      t.AddAt(index, {name, unit, description, in_trajectory});
    };
    add(kGamma, "gamma", "rad", "A-frame angle from the vessel's vertical (positive astern)", true);
    add(kGammaDot, "gamma_dot", "rad/s", "A-frame angular rate", true);
    add(kGammaDdot, "gamma_ddot", "rad/s^2", "A-frame angular acceleration (drive 1)");
    add(kAlpha, "alpha", "rad", "drum angle (alpha > 0 winds the rope in)", true);
    add(kAlphaDot, "alpha_dot", "rad/s", "drum speed");
    add(kAlphaDdot, "alpha_ddot", "rad/s^2", "drum angular acceleration (drive 2)");
    add(kRopeSpeed, "rope_speed", "m/s", "rope speed at the drum r_b alpha'", true);
    add(kXN, "x_N", "m", "load position, astern", true);
    add(kZN, "z_N", "m", "load height", true);
    add(kXNDot, "x_N_dot", "m/s", "load velocity, astern");
    add(kZNDot, "z_N_dot", "m/s", "load velocity, vertical");
    add(kDxN, "dx_N", "m", "load displacement from its place at t = 0, astern", true);
    add(kDzN, "dz_N", "m", "load displacement from its place at t = 0, vertical", true);
    add(kDisplacement, "displacement", "m", "distance of the load from its place at t = 0", true);
    add(kXS, "x_S", "m", "sheave (A-frame top), astern", true);
    add(kZS, "z_S", "m", "sheave (A-frame top), height", true);
    add(kZV, "z_v", "m", "vessel heave", true);
    add(kThetaV, "theta_v", "rad", "vessel pitch (positive raises the stern)", true);
    add(kRopeForce, "rope_force", "N", "rope tension S", true);
    add(kRopeElongation, "rope_elongation", "m", "rope elongation dl (negative when slack)");
    add(kRopeUnstretched, "rope_unstretched", "m", "unstretched rope l_u = l_u0 - r_b alpha");
    add(kTorque, "torque", "N m", "drum torque the prescribed alpha'' needs", true);
    add(kFrameMoment, "frame_moment", "N m",
        "moment of the cylinders on the A-frame about the hinge that the prescribed gamma'' needs",
        true);
    add(kTipDeflection, "tip_deflection", "m", "transverse deflection of the A-frame's top", true);
    return t;
  }();
  return table;
}

const ChannelTable& EnergyChannels() {
  static const ChannelTable table = [] {
    ChannelTable t;
    t.Add({"kinetic", "J", "kinetic energy of the A-frame, the drum and the load"});
    t.Add({"gravity", "J", "potential of gravity"});
    t.Add({"boom_elastic", "J", "elastic energy of the A-frame"});
    t.Add({"rope", "J", "strain energy of the rope"});
    return t;
  }();
  return table;
}

ChannelTable DriveChannels(bool free_initial_rates) {
  ChannelTable t;
  t.Add({"gamma", "rad/s^2", "A-frame angular acceleration gamma'' (the cylinders)"});
  t.Add({"alpha", "rad/s^2", "drum angular acceleration alpha'' (the winch)"});
  if (free_initial_rates) {
    t.Add({"gamma_rate", "rad/s", "A-frame rate gamma'(0) at the window's start"});
    t.Add({"alpha_rate", "rad/s", "drum speed alpha'(0) at the window's start"});
  }
  return t;
}

AFrameModel::AFrameModel(const AFrameParams& params, const ModelOptions& options)
    : params_(params), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (options_.variant.empty()) options_.variant = "acceleration";
  if (options_.variant != "acceleration") {
    throw std::invalid_argument("variant must be acceleration, got '" + options_.variant + "'");
  }
  ValidateParams(params);
  boom_ = BoomModel::Build(params.boom, options.form, options.modes, options.elements);
  const int n_def = boom_.DeformationCount();
  n_q_ = 4 + n_def;
  drives_ = DriveChannels(params.motion.free_initial_rates);

  Parts& c = parts_;
  c.g = params.gravity;
  c.m_N = params.load.mass;
  c.drag = params.load.drag;
  c.vessel = VesselMotion(params.vessel.heave_amplitude, params.vessel.pitch_amplitude,
                          params.vessel.frequency, params.vessel.heave_phase,
                          params.vessel.pitch_phase);
  c.hinge = params.frame.hinge;
  c.drum = params.winch.drum;
  c.rope.EA = params.rope.EA;
  c.rope.damping_time = params.rope.damping_time;
  c.rope.drum_radius = params.winch.radius;
  c.winch.radius = params.winch.radius;
  c.winch.inertia = params.winch.inertia;
  c.winch.torque_driven = false;
  c.free_rates = params.motion.free_initial_rates;

  // The state at t = 0: the vessel's pose, the A-frame at gamma_0 statically deflected under its
  // weight and the rope (tension m_N g on both sides of the sheave, the load hanging straight
  // below it), the drum at alpha = 0.
  const VesselMotion::State v0 = c.vessel.At(0.0);
  const PointMotion hinge = VesselPoint(v0, c.hinge);
  const PointMotion drum = VesselPoint(v0, c.drum);
  const double theta0 = FrameAngle(v0.theta, params.frame.angle);
  const std::unique_ptr<PlanarBoomBody> body = MakePlanarBoomBody(boom_, c.g);
  body->SetBase({hinge.position, hinge.velocity, Vector2d::Zero()});
  const double weight = c.m_N * c.g;
  const auto rope_force = [&](const Vector2d& tip) -> Vector2d {
    return weight * (Vector2d((drum.position - tip).normalized()) + Vector2d(0.0, -1.0));
  };
  VectorXd q_boom = VectorXd::Zero(n_def);
  const VectorXd rest = VectorXd::Zero(n_def);
  if (n_def > 0) {
    // Static deflection with the angle held: the deformation's generalised forces vanish.
    VectorXd full(n_def + 1);
    const auto residual = [&](const VectorXd& z, VectorXd* r) {
      body->SetState(theta0, 0.0, z.data(), rest.data());
      body->StaticForces(rope_force, full);
      *r = full.tail(n_def);
    };
    const VectorXd scale = VectorXd::Constant(n_def, body->DeformationScale());
    double final_residual = 0.0;
    try {
      equilibrium_.newton_iterations = SolveNewton(residual, scale, &q_boom, &final_residual);
    } catch (const std::runtime_error&) {
      throw std::runtime_error("the static deflection of the A-frame at t = 0 did not converge");
    }
  }
  body->SetState(theta0, 0.0, q_boom.data(), rest.data());
  const Vector2d sheave = body->TipPosition();
  equilibrium_.sheave = sheave;
  equilibrium_.drum = drum.position;
  equilibrium_.tip_deflection = body->TipDeflection();
  equilibrium_.rope_unstretched = (sheave - drum.position).norm() + params.rope.free_length;
  equilibrium_.rope_stiffness = c.rope.EA / equilibrium_.rope_unstretched;
  c.rope.unstretched_at_zero = equilibrium_.rope_unstretched;
  c.rope.min_unstretched = 1e-3 * equilibrium_.rope_unstretched;
  // Static stretch m_N g / k_r below the sheave (the rope's tension is m_N g on both sides).
  equilibrium_.load =
      sheave - Vector2d(0.0, params.rope.free_length + weight / equilibrium_.rope_stiffness);

  const int nq = n_q_;
  x0_ = VectorXd::Zero(2 * nq);
  x0_[0] = params.frame.angle;
  x0_[2] = equilibrium_.load.x();
  x0_[3] = equilibrium_.load.y();
  x0_.segment(4, n_def) = q_boom;
  // The load moves with the rope's end: the sheave's velocity (the vessel's at t = 0, the
  // A-frame held) plus the rate at which the free rope below the sheave lengthens.
  body->SetState(theta0, v0.theta_dot, q_boom.data(), rest.data());
  const Vector2d e_ws = (sheave - drum.position).normalized();
  const double free_rate = -e_ws.dot(body->TipVelocity() - drum.velocity);
  const Vector2d v_load = body->TipVelocity() + free_rate * Vector2d(0.0, -1.0);
  x0_[nq + 2] = v_load.x();
  x0_[nq + 3] = v_load.y();
}

std::string AFrameModel::StateName(int i) const {
  if (i < 0 || i >= 2 * n_q_) return "x[" + std::to_string(i) + "]";
  std::vector<std::string> names{"gamma", "alpha", "x_N", "z_N"};
  const char* prefix = options_.form == BoomForm::kFull ? "phi_" : "p_";
  for (int k = 1; k <= n_q_ - 4; ++k) names.push_back(prefix + std::to_string(k));
  return i < n_q_ ? names[static_cast<size_t>(i)] : names[static_cast<size_t>(i - n_q_)] + "_dot";
}

double AFrameModel::StaticTorque() const {
  return params_.load.mass * params_.gravity * params_.winch.radius;
}

double AFrameModel::RopeFrequency() const {
  return std::sqrt(equilibrium_.rope_stiffness / params_.load.mass);
}

double AFrameModel::HighestFrequency() const {
  // The A-frame's angle is prescribed: its deformation vibrates as the clamped boom.
  return std::max(boom_.highest_frequency_clamped, RopeFrequency());
}

Eigen::VectorXd AFrameModel::RetainedModeFrequencies() const {
  return options_.form == BoomForm::kModal ? boom_.basis.omega : Eigen::VectorXd();
}

}  // namespace rfekit::crane::aframe
