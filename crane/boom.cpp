// The boom in its three forms behind PlanarBoomBody: the reduced form (rigid or floating-frame
// modal boom, docs/rfe-model.md sec. 6 and docs/onshore-crane.md; templated on the number of
// modes so that m <= 6 runs on fixed-size Eigen types) and the full form (rfe's planar chain in
// joint coordinates, O(n) articulated-body recursion).
#include "crane/boom.h"
#include "crane/reduced_boom.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "modal/modal_analysis.h"
#include "rfe/clamped_modes.h"
#include "rfe/damping_model.h"
#include "rfe/planar_chain.h"

namespace rfekit::crane {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

// ReducedBoom<M> (rigid and modal forms): crane/reduced_boom.h.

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
    // Highest frequency of the clamped chain, K v = w^2 M v of the RFE model, once: it bounds the
    // explicit step (RK4: omega dt < 2.78). Dense for the small models (O(n^3), the value they
    // always had); above, the upper end of the Sturm-count bracket (rfe/clamped_modes.h, O(n)
    // per count, relative width 1e-12): never below omega_n, so the step it sets stays stable.
    if (n <= rfe::kClampedDenseThreshold) {
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(
          b.rfe.StiffnessMatrix(), b.rfe.MassMatrix(), Eigen::EigenvaluesOnly);
      b.highest_frequency = std::sqrt(eig.eigenvalues().maxCoeff());
    } else {
      b.highest_frequency = rfe::BisectClampedFrequency(b.rfe, n).upper;
    }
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
  return WithFixedModes(
      model.basis.modes,
      [&]<int M>() -> std::unique_ptr<PlanarBoomBody> {
        return std::make_unique<ReducedBoom<M>>(model, gravity);
      },
      [&]() -> std::unique_ptr<PlanarBoomBody> {
        return std::make_unique<ReducedBoom<Eigen::Dynamic>>(model, gravity);
      });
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
