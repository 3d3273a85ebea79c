// The boom in its three forms behind PlanarBoomBody: the reduced form (rigid or floating-frame
// modal boom, docs/rfe-model.md sec. 6 and docs/onshore-crane.md; templated on the number of
// modes so that m <= 6 runs on fixed-size Eigen types) and the full form (rfe's planar chain in
// joint coordinates, O(n) articulated-body recursion).
#include "crane/boom.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "modal/modal_analysis.h"
#include "rfe/damping_model.h"
#include "rfe/planar_chain.h"

namespace rfekit::crane {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

// Floating-frame modal boom (m = 0: rigid). Kinematics: tip r_T = R(theta) [L, w_T],
// w_T = psi_T . p. Equations (Schur complement of the identity block):
//   (J_O + p.p) theta'' + h.p'' = -2 theta' p.p' - g (S_1 cos - sin d.p) + F.dr_T/dtheta
//   h theta'' + p''             = theta'^2 p - Omega^2 p - C_p p' - g cos d + psi_T F.R[0,1]
template <int M>
class ReducedBoom final : public PlanarBoomBody {
 public:
  using Vec = Eigen::Matrix<double, M, 1>;
  using Mat = Eigen::Matrix<double, M, M>;

  ReducedBoom(const BoomModel& model, double gravity)
      : PlanarBoomBody(model.basis.modes), basis_(&model.basis), g_(gravity) {
    const modal::ModalBasis& b = model.basis;
    m_ = b.modes;
    L_ = b.length;
    J_O_ = b.J_O;
    S_1_ = b.S_1;
    h_ = b.h;
    d_ = b.d;
    psi_ = b.psi_tip;
    omega2_ = b.omega.array().square().matrix();
    C_ = b.damping;
    hh_ = h_.squaredNorm();
    mass_ = b.mass;
    r_p_.resize(m_);
  }

  void SetState(double theta, double theta_dot, const double* q, const double* q_dot) override {
    q_ = q;
    q_dot_ = q_dot;
    theta_dot_ = theta_dot;
    const Eigen::Map<const Vec> p(q, m_);
    const Eigen::Map<const Vec> p_dot(q_dot, m_);
    cs_ = std::cos(theta);
    sn_ = std::sin(theta);
    w_T_ = psi_.dot(p);
    const double w_T_dot = psi_.dot(p_dot);
    tip_position_ = Vector2d(cs_ * L_ - sn_ * w_T_, sn_ * L_ + cs_ * w_T_);
    dT_dtheta_ = Vector2d(-cs_ * w_T_ - sn_ * L_, -sn_ * w_T_ + cs_ * L_);  // R [-w_T, L]
    e_n_ = Vector2d(-sn_, cs_);                                              // R [0, 1]
    tip_velocity_ = theta_dot * dT_dtheta_ + w_T_dot * e_n_;
    if (moving_base_) {
      tip_position_ += base_.position;
      tip_velocity_ += base_.velocity;
    }
  }

  double TipDeflection() const override { return w_T_; }

  double Accelerations(const Vector2d& tip_force, double* q_ddot) override {
    const Eigen::Map<const Vec> p(q_, m_);
    if (moving_base_) {
      const double r_theta = GeneralisedForces(tip_force);
      const double theta_ddot = (r_theta - h_.dot(r_p_)) / (J_O_ + p.squaredNorm() - hh_);
      Eigen::Map<Vec>(q_ddot, m_) = r_p_ - h_ * theta_ddot;
      return theta_ddot;
    }
    const Eigen::Map<const Vec> p_dot(q_dot_, m_);
    const double Q_theta = tip_force.dot(dT_dtheta_);
    const double Q_n = tip_force.dot(e_n_);
    const double r_theta =
        -2.0 * theta_dot_ * p.dot(p_dot) - g_ * (S_1_ * cs_ - sn_ * d_.dot(p)) + Q_theta;
    r_p_.noalias() = -(C_ * p_dot);
    r_p_ += (theta_dot_ * theta_dot_) * p - omega2_.cwiseProduct(p) - (g_ * cs_) * d_ + Q_n * psi_;
    const double theta_ddot = (r_theta - h_.dot(r_p_)) / (J_O_ + p.squaredNorm() - hh_);
    Eigen::Map<Vec>(q_ddot, m_) = r_p_ - h_ * theta_ddot;
    return theta_ddot;
  }

  // The angle prescribed: p'' = r_p - h theta''; the drive's moment closes the theta equation
  // (J_O + p.p) theta'' + h.p'' = r_theta + M.
  double PrescribedAccelerations(double theta_ddot, const Vector2d& tip_force,
                                 double* q_ddot) override {
    const Eigen::Map<const Vec> p(q_, m_);
    const double r_theta = GeneralisedForces(tip_force);
    Eigen::Map<Vec> p_ddot(q_ddot, m_);
    p_ddot = r_p_ - h_ * theta_ddot;
    return (J_O_ + p.squaredNorm()) * theta_ddot + h_.dot(p_ddot) - r_theta;
  }

  BoomEnergies Energies() override {
    const Eigen::Map<const Vec> p(q_, m_);
    const Eigen::Map<const Vec> p_dot(q_dot_, m_);
    BoomEnergies e;
    const double pp = p.squaredNorm();
    e.kinetic = 0.5 * ((J_O_ + pp) * theta_dot_ * theta_dot_ + 2.0 * theta_dot_ * h_.dot(p_dot) +
                       p_dot.squaredNorm());
    e.gravity = g_ * (S_1_ * sn_ + cs_ * d_.dot(p));
    e.elastic = 0.5 * omega2_.dot(p.cwiseProduct(p));
    if (moving_base_) {
      // In the crane's frame: T = T_rel + v_B . d(first moment)/dt + 1/2 M |v_B|^2, and the
      // gravity of the mass at the foot's height.
      const double dp = d_.dot(p);
      const Vector2d moment_rate = theta_dot_ * Vector2d(-sn_ * S_1_ - cs_ * dp, cs_ * S_1_ - sn_ * dp) +
                                   d_.dot(p_dot) * e_n_;
      e.kinetic += base_.velocity.dot(moment_rate) + 0.5 * mass_ * base_.velocity.squaredNorm();
      e.gravity += g_ * mass_ * base_.position.y();
    }
    return e;
  }

  // The static problems work on the basis' dynamic-size vectors (they run once per model).
  void StaticForces(const std::function<Vector2d(const Vector2d&)>& tip_force_at,
                    Eigen::Ref<VectorXd> forces) override {
    const modal::ModalBasis& b = *basis_;
    const VectorXd p = Eigen::Map<const VectorXd>(q_, m_);
    const double cp = cs_, sp = sn_;
    const double w = b.psi_tip.dot(p);
    const Vector2d foot = moving_base_ ? base_.position : Vector2d::Zero();
    const Vector2d tip_force = tip_force_at(foot + Vector2d(cp * L_ - sp * w, sp * L_ + cp * w));
    forces[0] = -g_ * (b.S_1 * cp - sp * b.d.dot(p)) +
                tip_force.dot(Vector2d(-cp * w - sp * L_, -sp * w + cp * L_));
    forces.tail(m_) = -b.omega.array().square().matrix().cwiseProduct(p) - g_ * cp * b.d +
                      tip_force.dot(Vector2d(-sp, cp)) * b.psi_tip;
  }

  double DeformationScale() const override { return 1.0; }

 private:
  // The floating-frame equations' right-hand sides in the foot's translating frame, where the
  // field f = g - a_foot acts on every mass: returns r_theta and fills r_p_,
  //   r_theta = -2 theta' p.p' + f . d(first moment)/dtheta + F . dr_T/dtheta,
  //   r_p     = theta'^2 p - Omega^2 p - C_p p' + (f . e_n) d + (F . e_n) psi_T.
  double GeneralisedForces(const Vector2d& tip_force) {
    const Eigen::Map<const Vec> p(q_, m_);
    const Eigen::Map<const Vec> p_dot(q_dot_, m_);
    const Vector2d f = Vector2d(0.0, -g_) - (moving_base_ ? base_.acceleration : Vector2d::Zero());
    const double dp = d_.dot(p);
    const double field_theta = f.x() * (-sn_ * S_1_ - cs_ * dp) + f.y() * (cs_ * S_1_ - sn_ * dp);
    r_p_.noalias() = -(C_ * p_dot);
    r_p_ += (theta_dot_ * theta_dot_) * p - omega2_.cwiseProduct(p) + f.dot(e_n_) * d_ +
            tip_force.dot(e_n_) * psi_;
    return -2.0 * theta_dot_ * p.dot(p_dot) + field_theta + tip_force.dot(dT_dtheta_);
  }

  const modal::ModalBasis* basis_;
  double g_;
  int m_ = 0;
  double L_ = 0.0, J_O_ = 0.0, S_1_ = 0.0, hh_ = 0.0, mass_ = 0.0;
  Vec h_, d_, psi_, omega2_, r_p_;
  Mat C_;
  // State of the last SetState.
  const double* q_ = nullptr;
  const double* q_dot_ = nullptr;
  double theta_dot_ = 0.0, cs_ = 1.0, sn_ = 0.0, w_T_ = 0.0;
  Vector2d dT_dtheta_ = Vector2d::Zero(), e_n_ = Vector2d::Zero();
};

// The full RFE chain of rfe/planar_chain.h with q_chain = [theta, phi_1..phi_n] (theta_0 of rfe 0),
// foot pin at the origin, the crane's force at the tip x = L.
class FullBoom final : public PlanarBoomBody {
 public:
  FullBoom(const BoomModel& model, double gravity)
      : PlanarBoomBody(model.rfe.ElementCount()),
        model_(&model.rfe),
        n_(model.rfe.ElementCount()),
        ws_(model.rfe),
        q_(n_ + 1),
        v_(n_ + 1),
        qdd_(n_ + 1),
        damping_ws_(model.rfe),
        gravity_(0.0, -gravity) {
    tip_[0].x = model_->Length();
    if (model_->Damping().HasNonDiagonalPart()) damping_tau_ = VectorXd::Zero(n_ + 1);
  }

  void SetState(double theta, double theta_dot, const double* q, const double* q_dot) override {
    q_[0] = theta;
    v_[0] = theta_dot;
    q_.tail(n_) = Eigen::Map<const VectorXd>(q, n_);
    v_.tail(n_) = Eigen::Map<const VectorXd>(q_dot, n_);
    rfe::ChainKinematics(*model_, moving_base_ ? base_.position : Vector2d::Zero(), q_, v_, ws_);
    tip_position_ = ws_.joint[n_ + 1];  // = ChainPointPosition(x = L)
    tip_velocity_ = ws_.joint_velocity[n_ + 1];
    if (moving_base_) tip_velocity_ += base_.velocity;
  }

  // Transverse tip displacement in the frame of rfe 0 (rotated by theta).
  double TipDeflection() const override {
    const Vector2d r = moving_base_ ? Vector2d(tip_position_ - base_.position) : tip_position_;
    return -std::sin(q_[0]) * r.x() + std::cos(q_[0]) * r.y();
  }

  double Accelerations(const Vector2d& tip_force, double* q_ddot) override {
    tip_[0].force = tip_force;
    // ws_ holds the angles of q_ (from ChainKinematics, or the energy functions on the same q_):
    // the articulated-body pass reuses their cos and sin.
    rfe::ChainForwardDynamicsAfterKinematics(*model_, ws_, q_, v_, Field(), tip_, JointTorques(),
                                             qdd_);
    Eigen::Map<VectorXd>(q_ddot, n_) = qdd_.tail(n_);
    return qdd_[0];
  }

  double PrescribedAccelerations(double theta_ddot, const Vector2d& tip_force,
                                 double* q_ddot) override {
    tip_[0].force = tip_force;
    const double moment = rfe::ChainForwardDynamicsPrescribedAfterKinematics(
        *model_, ws_, q_, v_, theta_ddot, Field(), tip_, JointTorques(), qdd_);
    Eigen::Map<VectorXd>(q_ddot, n_) = qdd_.tail(n_);
    return moment;
  }

  BoomEnergies Energies() override {
    BoomEnergies e;
    const Vector2d base = moving_base_ ? base_.position : Vector2d::Zero();
    // Elastic part alone: the chain's potential without gravity (1/2 sum c_k phi_k^2).
    e.elastic = rfe::ChainPotentialEnergy(*model_, ws_, base, q_, Vector2d::Zero());
    e.gravity = rfe::ChainPotentialEnergy(*model_, ws_, base, q_, gravity_) - e.elastic;
    // Last: the potentials redo the kinematics at rest, the kinetic energy with the rates, and
    // the momentum below reads its centroid velocities.
    e.kinetic = rfe::ChainKineticEnergy(*model_, ws_, q_, v_);
    if (moving_base_) {
      // In the crane's frame: T = T_rel + v_B . sum m_i v_Ci,rel + 1/2 M |v_B|^2.
      Vector2d momentum = Vector2d::Zero();
      double mass = 0.0;
      for (int i = 0; i <= n_; ++i) {
        const double m = model_->Rfes()[static_cast<size_t>(i)].mass;
        momentum += m * ws_.centroid_velocity[static_cast<size_t>(i)];
        mass += m;
      }
      e.kinetic += base_.velocity.dot(momentum) + 0.5 * mass * base_.velocity.squaredNorm();
    }
    return e;
  }

  // The chain's bias at rest is minus the generalised forces: b(q, 0) = -Q.
  void StaticForces(const std::function<Vector2d(const Vector2d&)>& tip_force_at,
                    Eigen::Ref<VectorXd> forces) override {
    v_.setZero();
    rfe::ChainKinematics(*model_, moving_base_ ? base_.position : Vector2d::Zero(), q_, v_, ws_);
    tip_[0].force = tip_force_at(ws_.joint[n_ + 1]);
    rfe::ChainBiasForces(*model_, ws_, q_, v_, gravity_, tip_, forces);
    forces = -forces;
  }

  double DeformationScale() const override { return 1e-3; }  // rad, a typical sde rotation

  bool HasNewtonSolver() const override { return true; }

  // The chain's stiff part is its sde springs and dampers, diagonal in joint coordinates
  // (K = diag(0, c_k), D = diag(0, d_k); a non-diagonal damping would be left to the Krylov
  // iterations): eliminating z_q = r_q + gamma z_v from (I - gamma J) z = r gives
  // (H + gamma D + gamma^2 K) z_v = H r_v - gamma K r_q, i.e. with z_v = r_v + w
  //   (H + diag(a)) w = -gamma (D r_v + K (r_q + gamma r_v)),  a = gamma d + gamma^2 c,
  // solved by the armature articulated-body recursion (docs/rfe-model.md sec. 11).
  bool NewtonSetup(double gamma, bool angle_prescribed) override {
    gamma_ = gamma;
    armature_[0] = 0.0;
    for (int k = 1; k <= n_; ++k) {
      const rfe::SpringDampingElement& sde = model_->Sdes()[static_cast<size_t>(k - 1)];
      armature_[k] = gamma * sde.damping + gamma * gamma * sde.stiffness;
    }
    // H depends on the relative angles q_1..q_n alone (a rotation of the whole chain leaves it),
    // so theta's value in q_ does not matter here.
    rfe::ChainArmatureFactorize(*model_, q_, armature_, angle_prescribed, factor_);
    return true;
  }

  void NewtonSolve(const double* r_q, const double* r_v, double* z_q, double* z_v) override {
    const double g = gamma_;
    w_[0] = 0.0;
    for (int k = 1; k <= n_; ++k) {
      const rfe::SpringDampingElement& sde = model_->Sdes()[static_cast<size_t>(k - 1)];
      w_[k] = -g * (sde.damping * r_v[k] + sde.stiffness * (r_q[k] + g * r_v[k]));
    }
    rfe::ChainArmatureSolve(*model_, factor_, w_, w_);
    for (int k = 0; k <= n_; ++k) {
      z_v[k] = r_v[k] + w_[k];
      z_q[k] = r_q[k] + g * z_v[k];
    }
  }

 private:
  // Joint torques beyond the chain's diagonal sde dampers: none (stiffness damping), or the
  // modal / Rayleigh models' alpha M phi' + W diag(delta) W^T phi' (rfe/damping_model.h), on
  // the sdes only (never on the foot pin: the boom's rigid rotation is not damped).
  const VectorXd& JointTorques() {
    if (damping_tau_.size() == 0) return no_torque_;
    damping_tau_.setZero();
    rfe::AddDeformationDampingTorques(*model_, v_.tail(n_), damping_tau_.tail(n_), damping_ws_);
    return damping_tau_;
  }

  // Gravity in the foot's translating frame: g - a_foot.
  Vector2d Field() const {
    return moving_base_ ? Vector2d(gravity_ - base_.acceleration) : gravity_;
  }

  const rfe::RfeModel* model_;
  int n_;
  rfe::PlanarChainWorkspace ws_;
  VectorXd q_, v_, qdd_;                 // rad, rad/s, rad/s^2: chain coordinates (n + 1)
  VectorXd no_torque_;                   // empty: no joint torques beyond the sdes'
  VectorXd damping_tau_;                 // N m (n + 1, or empty): non-diagonal sde damping
  rfe::DampingWorkspace damping_ws_;
  Vector2d gravity_;                     // m/s^2, (0, -g)
  std::array<rfe::PointForce, 1> tip_;  // N, the crane's force on the tip
  // Newton solve (NewtonSetup/NewtonSolve).
  rfe::ChainArmatureFactor factor_{*model_};
  VectorXd armature_ = VectorXd::Zero(n_ + 1);  // kg m^2
  VectorXd w_ = VectorXd::Zero(n_ + 1);
  double gamma_ = 0.0;  // s
};

}  // namespace

BoomModel BoomModel::Build(const rfe::BeamSpec& beam, BoomForm form, int modes, int elements) {
  BoomModel b;
  b.form = form;
  rfe::BeamSpec spec = beam;
  if (elements > 0) {
    spec.elements = elements;
    for (rfe::BeamSection& s : spec.sections) s.elements = 0;
  }
  b.rfe = rfe::RfeModel::Build(spec);
  const int n = b.rfe.ElementCount();
  if (form == BoomForm::kModal && modes > n) {
    throw std::invalid_argument("modes must be <= the boom's elements (" + std::to_string(n) +
                                "), got " + std::to_string(modes));
  }
  const int m = form == BoomForm::kModal ? modes : 0;
  b.basis = modal::ComputeModalBasis(b.rfe, m);  // m = 0: J_O and S_1 only
  if (form == BoomForm::kFull && n > 0) {
    // Highest frequency of the clamped chain, K v = w^2 M v of the RFE model (dense, once): it
    // bounds the explicit step (RK4: omega dt < 2.78).
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        b.rfe.StiffnessMatrix(), b.rfe.MassMatrix(), Eigen::EigenvaluesOnly);
    b.highest_frequency = std::sqrt(eig.eigenvalues().maxCoeff());
    b.highest_frequency_clamped = b.highest_frequency;
  } else if (m > 0) {
    // The modal boom pinned at its foot: the modes' frequencies rise with the free rotation
    // (mass I - h h^T / J_O) and the stiffness-proportional damping gives the highest ones real
    // eigenvalues near -beta omega^2. An explicit step must resolve the largest |lambda| of
    // x' = [0 I; -M^-1 K, -M^-1 C] x, not only omega_m.
    // With the angle prescribed the mass is I: the clamped modes.
    const auto spectral_radius = [&](const Eigen::MatrixXd& M) {
      const Eigen::MatrixXd Minv = M.inverse();
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
      A.topRightCorner(m, m).setIdentity();
      A.bottomLeftCorner(m, m) = -Minv * b.basis.omega.array().square().matrix().asDiagonal();
      A.bottomRightCorner(m, m) = -Minv * b.basis.damping;
      return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
    };
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
    b.highest_frequency = std::max(
        b.basis.omega.maxCoeff(), spectral_radius(I - b.basis.h * b.basis.h.transpose() / b.basis.J_O));
    b.highest_frequency_clamped = std::max(b.basis.omega.maxCoeff(), spectral_radius(I));
  }
  return b;
}

int BoomModel::DeformationCount() const {
  return form == BoomForm::kFull ? rfe.ElementCount() : basis.modes;
}

int BoomModel::Modes() const { return DeformationCount(); }

std::unique_ptr<PlanarBoomBody> MakePlanarBoomBody(const BoomModel& model, double gravity) {
  if (model.form == BoomForm::kFull) return std::make_unique<FullBoom>(model, gravity);
  switch (model.basis.modes) {
    case 0: return std::make_unique<ReducedBoom<0>>(model, gravity);
    case 1: return std::make_unique<ReducedBoom<1>>(model, gravity);
    case 2: return std::make_unique<ReducedBoom<2>>(model, gravity);
    case 3: return std::make_unique<ReducedBoom<3>>(model, gravity);
    case 4: return std::make_unique<ReducedBoom<4>>(model, gravity);
    case 5: return std::make_unique<ReducedBoom<5>>(model, gravity);
    case 6: return std::make_unique<ReducedBoom<6>>(model, gravity);
    default: return std::make_unique<ReducedBoom<Eigen::Dynamic>>(model, gravity);
  }
}

BoomNewtonPreconditioner::BoomNewtonPreconditioner(int coordinates, int deformation,
                                                   bool angle_free)
    : nq_(coordinates),
      n_def_(deformation),
      angle_free_(angle_free),
      r_q_(VectorXd::Zero(1 + deformation)),
      r_v_(VectorXd::Zero(1 + deformation)),
      z_q_(VectorXd::Zero(1 + deformation)),
      z_v_(VectorXd::Zero(1 + deformation)) {
  if (nq_ != 4 + n_def_) {
    throw std::logic_error("BoomNewtonPreconditioner: " + std::to_string(nq_) +
                           " coordinates for a boom with " + std::to_string(n_def_) +
                           " deformation coordinates; expected 4 + that");
  }
}

bool BoomNewtonPreconditioner::Setup(PlanarBoomBody& boom, double gamma) {
  gamma_ = gamma;
  return boom.NewtonSetup(gamma, !angle_free_);
}

void BoomNewtonPreconditioner::Solve(PlanarBoomBody& boom, Eigen::Ref<const VectorXd> r,
                                     Eigen::Ref<VectorXd> z) {
  const int nq = nq_;
  // Every coordinate by its kinematic rows; the boom's then overwritten by its block.
  z.tail(nq) = r.tail(nq);
  z.head(nq) = r.head(nq) + gamma_ * r.tail(nq);
  r_q_[0] = r[0];
  r_v_[0] = r[nq];
  r_q_.tail(n_def_) = r.segment(4, n_def_);
  r_v_.tail(n_def_) = r.segment(nq + 4, n_def_);
  boom.NewtonSolve(r_q_.data(), r_v_.data(), z_q_.data(), z_v_.data());
  if (angle_free_) {
    z[0] = z_q_[0];
    z[nq] = z_v_[0];
  }
  z.segment(4, n_def_) = z_q_.tail(n_def_);
  z.segment(nq + 4, n_def_) = z_v_.tail(n_def_);
}

}  // namespace rfekit::crane
