// The onshore crane in its three forms (MODELS.md 3.2, 4.2-4.3; docs/onshore-crane.md).
#include "crane/onshore_crane.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "crane/onshore_forces.h"
#include "crane/onshore_impl.h"
#include "modal/modal_analysis.h"
#include "rfe/planar_chain.h"
#include "rfe/rfe_model.h"

namespace rfekit::crane {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;
using internal::CraneConstants;
using internal::CraneForces;

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void Require(bool ok, const std::string& field, const std::string& rule, double got) {
  if (!ok) throw std::invalid_argument(field + " must be " + rule + ", got " + Num(got));
}

void ValidateParams(const OnshoreCraneParams& p, DriveVariant variant) {
  const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  Require(pos(p.gravity), "gravity", "> 0 m/s^2", p.gravity);
  Require(std::isfinite(p.phi0) && p.phi0 > 0.0 && p.phi0 < std::numbers::pi / 2.0, "phi0",
          "in (0, 90) degrees", p.phi0 * 180.0 / std::numbers::pi);
  Require(pos(p.luffing.stiffness), "luffing.stiffness", "> 0 N/m", p.luffing.stiffness);
  Require(nonneg(p.luffing.damping), "luffing.damping", ">= 0 N s/m", p.luffing.damping);
  Require(pos(p.winch.radius), "winch.radius", "> 0 m", p.winch.radius);
  if (variant == DriveVariant::kTorque) {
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

// Newton's method with a forward-difference Jacobian for the small static problems of the
// initial state (MODELS.md 4.3). `scale` is the typical size of each unknown (FD step and
// convergence test). Returns the iterations used; throws std::runtime_error when not converged.
template <class Residual>
int SolveNewton(Residual&& residual, const VectorXd& scale, VectorXd* z, double* final_residual) {
  constexpr int kMaxIterations = 50;
  // The unknowns are converged when the Newton step is below 1e-12 of their scale (the static
  // problems are nearly linear: 2-4 iterations).
  constexpr double kStepTolerance = 1e-12;
  constexpr double kFdStep = 1e-7;  // relative to scale; the residuals are smooth and ~linear
  const int n = static_cast<int>(z->size());
  VectorXd r(n), r_h(n), z_h(n);
  Eigen::MatrixXd J(n, n);
  for (int it = 1; it <= kMaxIterations; ++it) {
    residual(*z, &r);
    for (int j = 0; j < n; ++j) {
      z_h = *z;
      z_h[j] += kFdStep * scale[j];
      residual(z_h, &r_h);
      J.col(j) = (r_h - r) / (kFdStep * scale[j]);
    }
    const VectorXd step = J.partialPivLu().solve(-r);
    *z += step;
    if (!step.allFinite()) break;
    if ((step.array() / scale.array()).abs().maxCoeff() < kStepTolerance) {
      residual(*z, &r);
      *final_residual = r.lpNorm<Eigen::Infinity>();
      return it;
    }
  }
  throw std::runtime_error(
      "OnshoreCrane: the static equilibrium of the boom at phi0 did not converge (Newton); check "
      "the luffing-rope anchor and stiffness and the boom data");
}

}  // namespace

const char* ToString(BoomForm form) {
  switch (form) {
    case BoomForm::kRigid: return "rigid";
    case BoomForm::kModal: return "modal";
    case BoomForm::kFull: return "full";
  }
  return "?";
}

const char* ToString(DriveVariant variant) {
  return variant == DriveVariant::kTorque ? "torque" : "acceleration";
}

bool OnshoreCraneOptions::IsValid(std::string* error) const {
  std::string e;
  if (elements < 0) {
    e = "elements must be >= 0 (0 = boom.elements of the model), got " + std::to_string(elements);
  } else if (form == BoomForm::kModal && modes < 1) {
    e = "modes must be >= 1 for the modal form (use form rigid for m = 0), got " +
        std::to_string(modes);
  }
  if (error != nullptr) *error = e;
  return e.empty();
}

OnshoreCrane::OnshoreCrane(const OnshoreCraneParams& params, const OnshoreCraneOptions& options)
    : impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("OnshoreCraneOptions: " + error);
  ValidateParams(params, options.variant);
  Impl& I = *impl_;
  I.params = params;
  I.options = options;
  rfe::BeamSpec spec = params.boom;
  if (options.elements > 0) {
    spec.elements = options.elements;
    for (rfe::BeamSection& s : spec.sections) s.elements = 0;
  }
  I.model = rfe::RfeModel::Build(spec);
  const int n = I.model.ElementCount();
  if (options.form == BoomForm::kModal && options.modes > n) {
    throw std::invalid_argument("OnshoreCraneOptions: modes must be <= the boom's elements (" +
                                std::to_string(n) + "), got " + std::to_string(options.modes));
  }
  const int m = options.form == BoomForm::kModal ? options.modes : 0;
  I.basis = modal::ComputeModalBasis(I.model, m);  // m = 0: J_O and S_1 only
  I.n_q = 4 + (options.form == BoomForm::kFull ? n : m);

  CraneConstants& c = I.constants;
  c.g = params.gravity;
  c.m_N = params.load.mass;
  c.EA = params.rope.EA;
  c.beta_r = params.rope.damping_time;
  c.r_b = params.winch.radius;
  c.J_b = params.winch.inertia;
  c.b_alpha = params.winch.viscous_damping;
  c.P_L = params.luffing.anchor;
  c.D = params.winch.drum;
  c.k_L = params.luffing.stiffness;
  c.b_L = params.luffing.damping;
  c.y_d0 = params.deck.mean_level;
  c.r_d = params.deck.heave_amplitude;
  c.w_d = params.deck.heave_frequency;
  c.beta_d = params.deck.heave_phase;
  c.k_c = params.deck.contact_stiffness;
  c.b_c = params.deck.contact_damping;
  c.mu = params.deck.friction_coefficient;
  c.v_eps = params.deck.friction_velocity;
  c.torque_variant = options.variant == DriveVariant::kTorque;

  // Static equilibrium of the boom at phi0 under its weight and the luffing rope, hoist rope
  // unloaded (MODELS.md 4.3): unknowns z = [S_L, deformation], residual = generalised forces.
  const double phi0 = params.phi0;
  const double g = c.g;
  const double cp = std::cos(phi0), sp = std::sin(phi0);
  const double L = I.model.Length();
  VectorXd q_boom;  // deformation coordinates at equilibrium (p or phi_1..phi_n)
  Vector2d r_T;
  const auto luffing_direction = [&](const Vector2d& tip) {
    return Vector2d((c.P_L - tip).normalized());
  };
  // Rigid-boom estimate of S_L (MODELS 4.3 with p = 0) seeds both solves.
  const Vector2d tip0(L * cp, L * sp);
  const double S_L_rigid =
      g * I.basis.S_1 * cp / luffing_direction(tip0).dot(Vector2d(-L * sp, L * cp));
  if (!(S_L_rigid > 0.0)) {
    throw std::invalid_argument(
        "luffing.anchor: the luffing rope cannot hold the boom at phi0 (it would have to push); "
        "put the anchor above the boom");
  }
  VectorXd z;
  VectorXd scale;
  if (options.form == BoomForm::kFull) {
    // Chain coordinates [phi0, phi_1..phi_n] at rest; the residual is the chain's bias
    // b(q, 0) = -(generalised forces of gravity, sde springs and the luffing force at the tip).
    rfe::PlanarChainWorkspace ws(I.model);
    const VectorXd zeros = VectorXd::Zero(n + 1);
    const Vector2d gravity(0.0, -g);
    VectorXd q(n + 1);
    q[0] = phi0;
    z = VectorXd::Zero(n + 1);
    z[0] = S_L_rigid;
    scale = VectorXd::Constant(n + 1, 1e-3);  // rad, typical sde rotation
    scale[0] = S_L_rigid;
    const auto residual = [&](const VectorXd& zz, VectorXd* r) {
      q.tail(n) = zz.tail(n);
      rfe::ChainKinematics(I.model, Vector2d::Zero(), q, zeros, ws);
      const rfe::PointForce luffing{L, zz[0] * luffing_direction(ws.joint[n + 1])};
      rfe::ChainBiasForces(I.model, ws, q, zeros, gravity, {&luffing, 1}, *r);
    };
    I.equilibrium.newton_iterations = SolveNewton(residual, scale, &z, &I.equilibrium.residual);
    q_boom = z.tail(n);
    q.tail(n) = q_boom;
    rfe::ChainKinematics(I.model, Vector2d::Zero(), q, zeros, ws);
    r_T = ws.joint[n + 1];
  } else {
    const modal::ModalBasis& b = I.basis;
    z = VectorXd::Zero(m + 1);
    z[0] = S_L_rigid;
    scale = VectorXd::Ones(m + 1);  // modal coordinates: sqrt(kg) m, of order 1 here
    scale[0] = S_L_rigid;
    const auto tip = [&](const VectorXd& p) {
      const double w = b.psi_tip.dot(p);
      return Vector2d(cp * L - sp * w, sp * L + cp * w);
    };
    const auto residual = [&](const VectorXd& zz, VectorXd* r) {
      const VectorXd p = zz.tail(m);
      const double w = b.psi_tip.dot(p);
      const Vector2d F = zz[0] * luffing_direction(tip(p));
      // MODELS 3.2 at rest: r_phi and r_p with the tip force F.
      (*r)[0] = -g * (b.S_1 * cp - sp * b.d.dot(p)) + F.dot(Vector2d(-cp * w - sp * L, -sp * w + cp * L));
      r->tail(m) = -b.omega.array().square().matrix().cwiseProduct(p) - g * cp * b.d +
                   F.dot(Vector2d(-sp, cp)) * b.psi_tip;
    };
    I.equilibrium.newton_iterations = SolveNewton(residual, scale, &z, &I.equilibrium.residual);
    q_boom = z.tail(m);
    r_T = tip(q_boom);
  }
  const double S_L = z[0];
  if (!(S_L > 0.0)) {
    throw std::runtime_error("OnshoreCrane: the static luffing-rope tension is not positive (" +
                             Num(S_L) + " N)");
  }
  I.equilibrium.luffing_tension = S_L;
  I.equilibrium.luffing_unstretched = (c.P_L - r_T).norm() - S_L / c.k_L;
  c.l_L0 = I.equilibrium.luffing_unstretched;
  I.equilibrium.tip_deflection = -sp * r_T.x() + cp * r_T.y();

  // Load resting on the deck under the tip, contact compressed by m_N g / k_c, moving with the
  // deck; hoist rope just taut and unloaded: l_u0 = geometric length (MODELS.md 4.3).
  const double t_A = params.lift.t_A;
  const double y_d = c.y_d0 + c.r_d * std::sin(c.w_d * t_A + c.beta_d);
  const double y_d_dot = c.r_d * c.w_d * std::cos(c.w_d * t_A + c.beta_d);
  const Vector2d r_N(r_T.x(), y_d - c.m_N * g / c.k_c);
  if (!(r_N.y() < r_T.y())) {
    throw std::invalid_argument("deck.mean_level: the load on the deck must be below the boom tip");
  }
  c.l_u0 = (c.D - r_T).norm() + (r_N - r_T).norm();
  c.l_u_min = 1e-3 * c.l_u0;
  I.equilibrium.hoist_unstretched = c.l_u0;
  I.equilibrium.rope_stiffness = c.EA / c.l_u0;

  const int nq = I.n_q;
  I.x0 = VectorXd::Zero(2 * nq);
  I.x0[0] = phi0;
  I.x0[2] = r_N.x();
  I.x0[3] = r_N.y();
  I.x0.segment(4, q_boom.size()) = q_boom;
  I.x0[nq + 3] = y_d_dot;

  if (options.form == BoomForm::kFull && n > 0) {
    // Highest frequency of the clamped chain, K v = w^2 M v of the RFE model (dense, once): it
    // bounds the explicit step (RK4: omega dt < 2.78).
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        I.model.StiffnessMatrix(), I.model.MassMatrix(), Eigen::EigenvaluesOnly);
    I.omega_max = std::sqrt(eig.eigenvalues().maxCoeff());
  } else if (m > 0) {
    I.omega_max = I.basis.omega.maxCoeff();
  }
}

OnshoreCrane::~OnshoreCrane() = default;
OnshoreCrane::OnshoreCrane(OnshoreCrane&&) noexcept = default;
OnshoreCrane& OnshoreCrane::operator=(OnshoreCrane&&) noexcept = default;

const OnshoreCraneParams& OnshoreCrane::Params() const { return impl_->params; }
const OnshoreCraneOptions& OnshoreCrane::Options() const { return impl_->options; }
int OnshoreCrane::CoordinateCount() const { return impl_->n_q; }
int OnshoreCrane::StateSize() const { return 2 * impl_->n_q; }
int OnshoreCrane::Dof() const {
  return impl_->n_q - (impl_->options.variant == DriveVariant::kAcceleration ? 1 : 0);
}
int OnshoreCrane::Modes() const { return impl_->n_q - 4; }
int OnshoreCrane::Elements() const { return impl_->model.ElementCount(); }
const Eigen::VectorXd& OnshoreCrane::InitialState() const { return impl_->x0; }
const InitialEquilibrium& OnshoreCrane::Equilibrium() const { return impl_->equilibrium; }
const rfe::RfeModel& OnshoreCrane::BoomModel() const { return impl_->model; }
const modal::ModalBasis& OnshoreCrane::Basis() const { return impl_->basis; }
double OnshoreCrane::HighestBoomFrequency() const { return impl_->omega_max; }
double OnshoreCrane::RopeFrequency() const {
  return std::sqrt(impl_->equilibrium.rope_stiffness / impl_->constants.m_N);
}
double OnshoreCrane::ContactFrequency() const {
  return std::sqrt(impl_->constants.k_c / impl_->constants.m_N);
}

std::vector<std::string> OnshoreCrane::CoordinateNames() const {
  std::vector<std::string> names{"phi", "alpha", "x_N", "y_N"};
  const char* prefix = impl_->options.form == BoomForm::kFull ? "phi_" : "p_";
  for (int k = 1; k <= impl_->n_q - 4; ++k) names.push_back(prefix + std::to_string(k));
  return names;
}

std::string OnshoreCrane::StateName(int i) const {
  const int nq = impl_->n_q;
  if (i < 0 || i >= 2 * nq) return "x[" + std::to_string(i) + "]";
  const std::vector<std::string> names = CoordinateNames();
  return i < nq ? names[i] : names[i - nq] + "_dot";
}

std::unique_ptr<OnshoreSystem> OnshoreCrane::MakeSystem(const Drive& drive) const {
  return internal::MakeOnshoreSystem(*this, drive);
}

}  // namespace rfekit::crane
