// The onshore crane model: parameters, the static equilibrium of the initial state
// (docs/onshore-crane.md) and its constants.
#include "crane/onshore/onshore_model.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "crane/parameter_table.h"
#include "crane/static_solve.h"

namespace rfekit::crane::onshore {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

constexpr auto Require = RequireParameter;

void ValidateParams(const OnshoreCraneParams& p, bool torque_variant) {
  const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  Require(pos(p.gravity), "gravity", "> 0 m/s^2", p.gravity);
  Require(std::isfinite(p.phi0) && p.phi0 > 0.0 && p.phi0 < std::numbers::pi / 2.0, "phi0",
          "in (0, 90) degrees", p.phi0 * 180.0 / std::numbers::pi);
  Require(pos(p.luffing.stiffness), "luffing.stiffness", "> 0 N/m", p.luffing.stiffness);
  Require(nonneg(p.luffing.damping), "luffing.damping", ">= 0 N s/m", p.luffing.damping);
  Require(pos(p.winch.radius), "winch.radius", "> 0 m", p.winch.radius);
  if (torque_variant) {
    Require(pos(p.winch.inertia), "winch.inertia", "> 0 kg m^2 (torque variant)", p.winch.inertia);
  } else {
    Require(nonneg(p.winch.inertia), "winch.inertia", ">= 0 kg m^2", p.winch.inertia);
  }
  Require(nonneg(p.winch.viscous_damping), "winch.viscous_damping", ">= 0 N m s",
          p.winch.viscous_damping);
  Require(pos(p.rope.EA), "rope.EA", "> 0 N", p.rope.EA);
  Require(nonneg(p.rope.damping_time), "rope.damping_time", ">= 0 s", p.rope.damping_time);
  Require(pos(p.load.mass), "load.mass", "> 0 kg", p.load.mass);
  Require(std::isfinite(p.deck.mean_level), "deck.mean_level", "finite", p.deck.mean_level);
  Require(nonneg(p.deck.heave_amplitude), "deck.heave_amplitude", ">= 0 m",
          p.deck.heave_amplitude);
  Require(nonneg(p.deck.heave_frequency), "deck.heave_frequency", ">= 0 rad/s",
          p.deck.heave_frequency);
  Require(std::isfinite(p.deck.heave_phase), "deck.heave_phase", "finite", p.deck.heave_phase);
  Require(pos(p.deck.contact_stiffness), "deck.contact_stiffness", "> 0 N/m",
          p.deck.contact_stiffness);
  Require(nonneg(p.deck.contact_damping), "deck.contact_damping", ">= 0 N s/m",
          p.deck.contact_damping);
  Require(nonneg(p.deck.friction_coefficient), "deck.friction_coefficient", ">= 0",
          p.deck.friction_coefficient);
  Require(pos(p.deck.friction_velocity), "deck.friction_velocity", "> 0 m/s",
          p.deck.friction_velocity);
  Require(pos(p.integration.dt), "integration.dt", "> 0 s", p.integration.dt);
}

}  // namespace

OnshoreModel::OnshoreModel(const OnshoreCraneParams& params, const ModelOptions& options)
    : params_(params), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (options_.variant.empty()) options_.variant = kTorqueVariant;
  if (options_.variant != kTorqueVariant && options_.variant != kAccelerationVariant) {
    throw std::invalid_argument("variant must be torque or acceleration, got '" +
                                options_.variant + "'");
  }
  const bool torque = options_.variant == kTorqueVariant;
  ValidateParams(params, torque);
  boom_ = BoomModel::Build(params.boom, options.form, options.modes, options.elements);
  const int n_def = boom_.DeformationCount();
  n_q_ = 4 + n_def;
  drives_ = DriveChannels(torque);

  Parts& c = parts_;
  c.g = params.gravity;
  c.m_N = params.load.mass;
  c.luffing.anchor = params.luffing.anchor;
  c.luffing.stiffness = params.luffing.stiffness;
  c.luffing.damping = params.luffing.damping;
  c.hoist.drum = params.winch.drum;
  c.hoist.EA = params.rope.EA;
  c.hoist.damping_time = params.rope.damping_time;
  c.hoist.drum_radius = params.winch.radius;
  c.winch.radius = params.winch.radius;
  c.winch.inertia = params.winch.inertia;
  c.winch.viscous_damping = params.winch.viscous_damping;
  c.winch.torque_driven = torque;
  c.deck.mean = params.deck.mean_level;
  c.deck.amplitude = params.deck.heave_amplitude;
  c.deck.frequency = params.deck.heave_frequency;
  c.deck.phase = params.deck.heave_phase;
  c.contact.stiffness = params.deck.contact_stiffness;
  c.contact.damping = params.deck.contact_damping;
  c.contact.friction_coefficient = params.deck.friction_coefficient;
  c.contact.friction_velocity = params.deck.friction_velocity;
  c.drive_scale = torque ? StaticTorque() : 1.0;

  // Static equilibrium of the boom at phi0 under its weight and the luffing rope, hoist rope
  // unloaded: unknowns z = [S_L, deformation], residual = the boom's generalised forces at rest.
  const double phi0 = params.phi0;
  const double g = c.g;
  const double cp = std::cos(phi0), sp = std::sin(phi0);
  const double L = boom_.rfe.Length();
  const auto luffing_direction = [&](const Vector2d& tip) {
    return Vector2d((c.luffing.anchor - tip).normalized());
  };
  // Rigid-boom estimate of S_L (deformation 0) seeds the solve.
  const Vector2d tip0(L * cp, L * sp);
  const double S_L_rigid =
      g * boom_.basis.S_1 * cp / luffing_direction(tip0).dot(Vector2d(-L * sp, L * cp));
  if (!(S_L_rigid > 0.0)) {
    throw std::invalid_argument(
        "luffing.anchor: the luffing rope cannot hold the boom at phi0 (it would have to push); "
        "put the anchor above the boom");
  }
  const std::unique_ptr<PlanarBoomBody> body = MakePlanarBoomBody(boom_, g);
  const VectorXd rest = VectorXd::Zero(n_def);
  VectorXd z = VectorXd::Zero(n_def + 1);
  z[0] = S_L_rigid;
  VectorXd scale = VectorXd::Constant(n_def + 1, body->DeformationScale());
  scale[0] = S_L_rigid;
  const auto residual = [&](const VectorXd& zz, VectorXd* r) {
    body->SetState(phi0, 0.0, zz.data() + 1, rest.data());
    body->StaticForces([&](const Vector2d& tip) -> Vector2d { return zz[0] * luffing_direction(tip); },
                       *r);
  };
  try {
    equilibrium_.newton_iterations = SolveNewton(residual, scale, &z, &equilibrium_.residual);
  } catch (const std::runtime_error&) {
    throw std::runtime_error(
        "the static equilibrium of the boom at phi0 did not converge (Newton); check the "
        "luffing-rope anchor and stiffness and the boom data");
  }
  const VectorXd q_boom = z.tail(n_def);
  body->SetState(phi0, 0.0, q_boom.data(), rest.data());
  const Vector2d r_T = body->TipPosition();
  const double S_L = z[0];
  if (!(S_L > 0.0)) {
    throw std::runtime_error("the static luffing-rope tension is not positive (" + Num(S_L) +
                             " N)");
  }
  equilibrium_.luffing_tension = S_L;
  equilibrium_.luffing_unstretched = (c.luffing.anchor - r_T).norm() - S_L / c.luffing.stiffness;
  c.luffing.unstretched = equilibrium_.luffing_unstretched;
  equilibrium_.tip_deflection = -sp * r_T.x() + cp * r_T.y();

  // Load resting on the deck under the tip, contact compressed by m_N g / k_c, moving with the
  // deck; hoist rope just taut and unloaded: l_u0 = geometric length.
  const double t_A = params.lift.t_A;
  const double y_d = c.deck.Position(t_A);
  const double y_d_dot = c.deck.Velocity(t_A);
  const Vector2d r_N(r_T.x(), y_d - c.m_N * g / c.contact.stiffness);
  if (!(r_N.y() < r_T.y())) {
    throw std::invalid_argument("deck.mean_level: the load on the deck must be below the boom tip");
  }
  c.hoist.unstretched_at_zero = (c.hoist.drum - r_T).norm() + (r_N - r_T).norm();
  c.hoist.min_unstretched = 1e-3 * c.hoist.unstretched_at_zero;
  equilibrium_.hoist_unstretched = c.hoist.unstretched_at_zero;
  equilibrium_.rope_stiffness = c.hoist.EA / c.hoist.unstretched_at_zero;

  const int nq = n_q_;
  x0_ = VectorXd::Zero(2 * nq);
  x0_[0] = phi0;
  x0_[2] = r_N.x();
  x0_[3] = r_N.y();
  x0_.segment(4, n_def) = q_boom;
  x0_[nq + 3] = y_d_dot;
}

ChannelTable DriveChannels(bool torque_variant) {
  ChannelTable t;
  if (torque_variant) {
    t.Add({"torque", "m_N g r_b", "drum torque M in units of the static holding torque m_N g r_b"});
  } else {
    t.Add({"acceleration", "rad/s^2", "drum angular acceleration alpha''"});
  }
  return t;
}

int OnshoreModel::Dof() const { return n_q_ - (parts_.winch.torque_driven ? 0 : 1); }

std::vector<std::string> OnshoreModel::CoordinateNames() const {
  std::vector<std::string> names{"phi", "alpha", "x_N", "y_N"};
  const char* prefix = options_.form == BoomForm::kFull ? "phi_" : "p_";
  for (int k = 1; k <= n_q_ - 4; ++k) names.push_back(prefix + std::to_string(k));
  return names;
}

std::string OnshoreModel::StateName(int i) const {
  if (i < 0 || i >= 2 * n_q_) return "x[" + std::to_string(i) + "]";
  const std::vector<std::string> names = CoordinateNames();
  return i < n_q_ ? names[static_cast<size_t>(i)] : names[static_cast<size_t>(i - n_q_)] + "_dot";
}

Eigen::VectorXd OnshoreModel::RepresentativeState() const {
  Eigen::VectorXd x = x0_;
  x[1] = 0.3;  // rad of rope wound in: the hoist rope is taut, every force is active
  return x;
}

double OnshoreModel::RopeFrequency() const {
  return std::sqrt(equilibrium_.rope_stiffness / parts_.m_N);
}

double OnshoreModel::ContactFrequency() const {
  return std::sqrt(parts_.contact.stiffness / parts_.m_N);
}

double OnshoreModel::HighestFrequency() const {
  return std::max({HighestBoomFrequency(), ContactFrequency(), RopeFrequency()});
}

double OnshoreModel::StaticTorque() const {
  return params_.load.mass * params_.gravity * params_.winch.radius;
}

Eigen::VectorXd OnshoreModel::RetainedModeFrequencies() const {
  return options_.form == BoomForm::kModal ? boom_.basis.omega : Eigen::VectorXd();
}

}  // namespace rfekit::crane::onshore
