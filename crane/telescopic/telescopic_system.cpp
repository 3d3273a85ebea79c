// The right-hand sides of the telescopic crane (docs/telescopic-crane.md). Rigid boom: the slew
// moves the tip sheave on a circle; the load swings on the elastic rope below it. Modal form: the
// boom's spatial modes in the turning frame move the tip. Full form: the slew moves the foot piece
// of the spatial RFE chain, whose tip carries the rope; the chain's forward dynamics (O(n)) gives
// phi''. The rope and the load are the same on every form (RopeAndLoad). In the acceleration
// variant the slew is prescribed; in the torque variant psi is a coordinate while the drive turns
// the upper structure ([0, T], "free") and held by the brake after T: each form then solves its
// psi row with the boom's (docs/telescopic-crane.md "The slewing torque variant").
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "crane/grid_sincos.h"
#include "crane/kept_derivative.h"
#include "crane/reduced_boom.h"
#include "crane/telescopic/telescopic_model.h"
#include "modal/spatial_modes.h"
#include "rfe/spatial_chain.h"

namespace rfekit::crane::telescopic {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kNoTime = std::numeric_limits<double>::quiet_NaN();
// Times within this (relative) count as the same (crane::Simulator's rule for output rows).
constexpr double kSameTime = 1e-9;

struct SlewState {
  double psi = 0.0, psi_dot = 0.0, psi_ddot = 0.0;  // rad, rad/s, rad/s^2
};

// The slew at t, the same for every form: psi'' from the drive on [0, T] and zero after T; psi'
// and psi its exact integrals from rest at psi = 0 (they continue linearly after T); all zero
// without a drive. `cursor` is the drive's interval hint.
SlewState SlewAt(std::span<const optim::DriveFunction> drives, double t, double t_end,
                 int* cursor) {
  SlewState slew;
  if (drives.empty()) return slew;
  const optim::DriveFunction& f = drives.front();
  const double t_in = std::min(t, t_end);
  const double rate = f.Integral(t_in, cursor);
  slew.psi = f.DoubleIntegral(t_in, cursor) + rate * (t - t_in);
  slew.psi_dot = rate;
  slew.psi_ddot = t <= t_end ? f.Value(t, cursor) : 0.0;
  return slew;
}

// The hoist rope from the sheave T to the load N (tension-only, elastic, damped) and the load, the
// same on every form: Update with the load's and the tip's positions and velocities, then read the
// tension, the load's acceleration, energies and the outputs every form shares.
class RopeAndLoad {
 public:
  explicit RopeAndLoad(const TelescopicModel& model)
      : equilibrium_(model.EquilibriumAt(model.Params().slewing.target)),
        k_(model.RopeStiffness()),
        b_(model.Params().rope.damping_time * model.RopeStiffness()),
        m_(model.Params().load.mass),
        inv_m_(1.0 / model.Params().load.mass),
        g_(model.Params().gravity),
        c_a_(model.Params().load.air_damping),
        l_u_(model.Params().rope.length),
        energy_zero_(model.EquilibriumEnergy()) {}

  void Update(const Vector3d& r, const Vector3d& v, const Vector3d& tip,
              const Vector3d& tip_velocity) {
    r_ = r;
    v_ = v;
    tip_ = tip;
    tip_velocity_ = tip_velocity;
    d_ = r - tip;
    const double l = d_.norm();
    u_ = d_ / l;  // e_TN
    dl_ = l - l_u_;
    dl_dot_ = u_.dot(v - tip_velocity);
    S_ = dl_ > 0.0 ? std::max(0.0, k_ * dl_ + b_ * dl_dot_) : 0.0;
  }

  // The rope's pull on the tip, towards the load: S e_TN (N, world).
  Vector3d PullOnTip() const { return S_ * u_; }
  // r_N'' (m/s^2, world) into a[0..2].
  void LoadAcceleration(double* a) const {
    const Vector3d acc = (-S_ * u_ - c_a_ * v_) * inv_m_;
    a[0] = acc.x();
    a[1] = acc.y();
    a[2] = acc.z() - g_;
  }
  double LoadKinetic() const { return 0.5 * m_ * v_.squaredNorm(); }
  // The load's angular momentum about the slewing axis z (N m s).
  double LoadAngularMomentum() const { return m_ * (r_.x() * v_.y() - r_.y() * v_.x()); }
  // The moment of the rope's pull on the tip about the slewing axis, (r_T x S e_TN)_z (N m).
  double MomentOnTip() const { return S_ * (tip_.x() * u_.y() - tip_.y() * u_.x()); }
  double LoadGravity() const { return m_ * g_ * r_.z(); }
  double Strain() const { return dl_ > 0.0 ? 0.5 * k_ * dl_ * dl_ : 0.0; }

  // Every output channel but the boom's: the slew, the load, the tip, sway, swing, the rope, the
  // residual energy, the sheave's power and the rope's and the air's dissipation (the forms add
  // the boom's dissipation and the lateral tip deflection).
  void WriteOutputs(const SlewState& slew, double* y) const {
    y[kPsi] = slew.psi;
    y[kPsiDot] = slew.psi_dot;
    y[kPsiDdot] = slew.psi_ddot;
    for (int i = 0; i < 3; ++i) {
      y[kXN + i] = r_[i];
      y[kXNDot + i] = v_[i];
      y[kXT + i] = tip_[i];
    }
    y[kSway] = std::hypot(r_.x() - equilibrium_.x(), r_.y() - equilibrium_.y());
    y[kSwing] = std::hypot(d_.x(), d_.y());
    y[kRopeForce] = S_;
    y[kRopeElongation] = dl_;
    y[kResidualEnergy] = LoadKinetic() + LoadGravity() + Strain() - energy_zero_;
    // d/dt (kinetic + gravity + strain) = sheave power - dissipation (docs/telescopic-crane.md).
    y[kSheavePower] = -S_ * u_.dot(tip_velocity_);
    y[kDissipation] = (dl_ > 0.0 ? (S_ - k_ * dl_) * dl_dot_ : 0.0) + c_a_ * v_.squaredNorm();
  }

 private:
  Vector3d equilibrium_;
  double k_, b_, m_, inv_m_, g_, c_a_, l_u_, energy_zero_;
  // The last Update: the load, the tip, d = r_N - r_T, u = e_TN, the elongation, its rate and S.
  Vector3d r_ = Vector3d::Zero(), v_ = Vector3d::Zero(), tip_ = Vector3d::Zero(),
           tip_velocity_ = Vector3d::Zero(), d_ = Vector3d::Zero(), u_ = Vector3d::Zero();
  double dl_ = 0.0, dl_dot_ = 0.0, S_ = 0.0;
};

// What the three forms share as a crane::System: the drives and the slew's time cache, and the
// Derivative / Outputs / Energies entry points, all through one Evaluate that computes what is
// asked for (null pointers: not asked for).
class TelescopicSystemBase : public System {
 public:
  // reject_non_finite: the full form's (CVODE tries non-finite states); the other forms, run by
  // RK4, fuse the outputs with the derivative (Outputs below).
  TelescopicSystemBase(const TelescopicModel& model, bool reject_non_finite)
      : model_(&model),
        rope_(model),
        dof_(model.Dof()),
        o_(model.SlewDofs()),
        inertia_(model.Params().slewing.inertia),
        damping_(model.Params().slewing.damping),
        t_end_(model.Params().motion.T),
        t_brake_(t_end_ + kSameTime * std::max(1.0, std::abs(t_end_))),
        torque_driven_(model.TorqueDriven()),
        reject_non_finite_(reject_non_finite),
        fuse_outputs_(!reject_non_finite),
        kept_(model.StateSize()) {}

  int StateSize() const override { return model_->StateSize(); }
  std::string StateName(int i) const override { return model_->StateName(i); }
  void StartState(Eigen::Ref<VectorXd> x) override { x = model_->InitialState(); }
  void SetDrives(std::span<const optim::DriveFunction> drives) override {
    drives_ = drives;
    cursor_ = 0;
    time_ = kNoTime;
    kept_.Forget();  // the kept derivative belongs to the old drives
  }
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
    if (reject_non_finite_ && !x.allFinite()) return false;
    if (fuse_outputs_ && kept_.Reuse(t, x.data(), xdot.data())) return true;
    Evaluate(t, x, xdot.data(), nullptr, nullptr);
    return true;
  }
  // RK4 asks for the outputs of an accepted step where its next step starts: the derivative is
  // computed there too and kept for that step's first stage (one evaluation of five per step
  // saved; bit for bit the one Derivative computes, the outputs' extra terms do not enter it).
  bool Outputs(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    if (!fuse_outputs_) {
      Evaluate(t, x, nullptr, values.data(), nullptr);
      return true;
    }
    kept_.Forget();
    Evaluate(t, x, kept_.Slot(), values.data(), nullptr);
    kept_.Keep(t, x.data());
    return true;
  }
  void Energies(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    Evaluate(t, x, nullptr, nullptr, values.data());
  }

 protected:
  virtual void Evaluate(double t, const Eigen::Ref<const VectorXd>& x, double* xdot, double* y,
                        double* e) = 0;
  // The form's part of a new slew: slew_ is set (psi'' = 0 while free: the form's result).
  virtual void OnNewSlew() = 0;
  // The slew at (t, x). Acceleration variant: SlewAt(t), kept for the next call at the same t
  // (RK4's middle stages share their time). Torque variant: psi and psi' from the state while
  // free (t <= T; the drive's torque M(t) into torque_), the brake's hold after T (psi(T) from
  // the state, psi' = psi'' = 0).
  void Slew(double t, const Eigen::Ref<const VectorXd>& x) {
    if (!torque_driven_) {
      if (t == time_) return;
      time_ = t;
      slew_ = SlewAt(drives_, t, t_end_, &cursor_);
      OnNewSlew();
      return;
    }
    if (t != time_) {
      time_ = t;
      free_ = t <= t_brake_;
      torque_ = free_ && !drives_.empty() ? drives_.front().Value(std::min(t, t_end_), &cursor_)
                                          : 0.0;
    }
    slew_.psi = x[0];
    slew_.psi_dot = free_ ? x[dof_] : 0.0;
    slew_.psi_ddot = 0.0;
    OnNewSlew();
  }
  bool TorqueDriven() const { return torque_driven_; }
  // The torque variant's psi rows of xdot (psi', psi''; zero while the brake holds).
  void WriteSlewRates(double* xdot) const {
    if (o_ == 0) return;
    xdot[0] = slew_.psi_dot;
    xdot[dof_] = slew_.psi_ddot;
  }
  // The upper structure's own kinetic energy, 1/2 J_s psi'^2 (J).
  double SlewKinetic() const { return 0.5 * inertia_ * slew_.psi_dot * slew_.psi_dot; }
  // The outputs of the slewing drive: its torque (the drive's while free, else what the form
  // says the prescribed slew or the brake needs), its power, the drive's damping b_s psi'^2 added
  // to the dissipation, and the whole crane's angular momentum about z from the boom's part.
  void WriteSlewOutputs(double torque, double boom_momentum, double* y) const {
    const double w = slew_.psi_dot;
    y[kSlewTorque] = torque;
    y[kSlewPower] = torque * w;
    y[kDissipation] += damping_ * w * w;
    y[kAngularMomentum] = inertia_ * w + boom_momentum + rope_.LoadAngularMomentum();
  }

  const TelescopicModel* model_;
  RopeAndLoad rope_;
  SlewState slew_;
  int dof_, o_;              // the state's half, the slew's dofs before the form's (0 or 1)
  double inertia_, damping_;  // J_s, b_s
  bool free_ = false;         // the torque variant's slew on [0, T]: psi'' from the dynamics
  double torque_ = 0.0;       // N m, the drive's M(t) while free

 private:
  // T, and the brake's time: T up to the simulator's time tolerance, so that a step or an output
  // row that ends within round-off of T still sees the slew of [0, T].
  double t_end_, t_brake_;
  bool torque_driven_;
  bool reject_non_finite_, fuse_outputs_;
  std::span<const optim::DriveFunction> drives_;
  int cursor_ = 0;
  double time_ = kNoTime;
  KeptDerivative kept_;  // the derivative at the last Outputs call (fused forms)
};

// The rigid boom: the tip turns with the upper structure, r_T = R_z(psi) r_T(0); the state is the
// load's.
class TelescopicSystem final : public TelescopicSystemBase {
 public:
  explicit TelescopicSystem(const TelescopicModel& model)
      : TelescopicSystemBase(model, false),
        tip0_(TipAtZero(model.Params())),
        boom_inertia_(model.BoomSlewInertia()) {}

 private:
  void OnNewSlew() override {
    Eigen::Vector2d u;  // (cos psi, sin psi); psi changes little from call to call
    psi_sincos_.Evaluate(slew_.psi, &u, nullptr);
    const double c = u.x(), s = u.y();
    // r_T = R_z(psi) r_T(0), v_T = psi' e_z x r_T (tip0_ has y = 0 in {U}).
    tip_ = Vector3d(c * tip0_.x() - s * tip0_.y(), s * tip0_.x() + c * tip0_.y(), tip0_.z());
    tip_velocity_ = slew_.psi_dot * Vector3d(-tip_.y(), tip_.x(), 0.0);
  }

  void Evaluate(double t, const Eigen::Ref<const VectorXd>& x, double* xdot, double* y,
                double* e) override {
    Slew(t, x);
    const int o = o_;
    const Vector3d r(x[o], x[o + 1], x[o + 2]);
    const Vector3d v(x[dof_ + o], x[dof_ + o + 1], x[dof_ + o + 2]);
    rope_.Update(r, v, tip_, tip_velocity_);
    // The psi row: (J_s + I_b) psi'' = M - b_s psi' + (r_T x S e_TN)_z.
    const double j = inertia_ + boom_inertia_, w = slew_.psi_dot;
    if (free_) slew_.psi_ddot = (torque_ - damping_ * w + rope_.MomentOnTip()) / j;
    if (xdot != nullptr) {
      WriteSlewRates(xdot);
      xdot[o] = v.x();
      xdot[o + 1] = v.y();
      xdot[o + 2] = v.z();
      rope_.LoadAcceleration(xdot + dof_ + o);
    }
    if (e != nullptr) {
      e[kKinetic] = rope_.LoadKinetic() + SlewKinetic() + 0.5 * boom_inertia_ * w * w;
      e[kGravity] = rope_.LoadGravity();
      e[kRope] = rope_.Strain();
      e[kBoomElastic] = 0.0;  // the rigid boom stores none
    }
    if (y != nullptr) {
      rope_.WriteOutputs(slew_, y);
      y[kTipLateral] = 0.0;
      const double torque =
          free_ ? torque_ : j * slew_.psi_ddot + damping_ * w - rope_.MomentOnTip();
      WriteSlewOutputs(torque, boom_inertia_ * w, y);
    }
  }

  Vector3d tip0_;
  double boom_inertia_;  // I_b
  Vector3d tip_ = Vector3d::Zero(), tip_velocity_ = Vector3d::Zero();  // at the slew's time
  GridSinCos psi_sincos_;
};

// The full form: the slew prescribes the chain's foot piece (body 0 at R_z(psi) R_luff), the
// chain's tip carries the rope.
class TelescopicFullSystem final : public TelescopicSystemBase {
 public:
  explicit TelescopicFullSystem(const TelescopicModel& model)
      : TelescopicSystemBase(model, true),
        chain_(model.Chain()),
        ws_(*model.Chain()),
        nq_(model.Chain()->Dofs()),
        tip_index_(model.Chain()->BodyCount()),
        mount_(LuffingRotation(model.Params())),
        tip0_(TipAtZero(model.Params())),
        gravity_(0.0, 0.0, -model.Params().gravity),
        qdd_(VectorXd::Zero(model.Chain()->Dofs())),
        qdd_scratch_(VectorXd::Zero(model.Chain()->Dofs())),
        newton_(*model.Chain()),
        armature_(VectorXd::Zero(model.Chain()->Dofs())),
        newton_rhs_(VectorXd::Zero(model.Chain()->Dofs())),
        newton_w_(VectorXd::Zero(model.Chain()->Dofs())) {
    forces_[0].x = chain_->Length();
    turntable_.mount = mount_;
    turntable_.foot = model.Params().slewing.foot;
    turntable_.inertia = inertia_;
    turntable_.damping = damping_;
  }

  // The preconditioner of CVODE's Newton-Krylov iteration (docs/rfe-model.md sec. 16): the
  // chain's stiff part, its sde springs and dampers, solved exactly in O(n) by the armature
  // recursion at the state's angles; the load's rows kinematic (z_v = r_v, z_q = r_q + gamma
  // z_v). The rope, the slewing foot's and the velocity terms are the low-rank and small rest
  // that the Krylov iterations supply; the torque variant's psi rows kinematic too.
  bool HasPreconditioner() const override { return true; }
  bool PreconditionerSetup(double /*t*/, Eigen::Ref<const VectorXd> x, double gamma) override {
    gamma_ = gamma;
    const std::vector<rfe::SpatialChainJoint>& joints = chain_->Joints();
    for (int k = 0; k < chain_->JointCount(); ++k) {
      armature_.segment<3>(3 * k) = gamma * joints[static_cast<size_t>(k)].damping +
                                    (gamma * gamma) * joints[static_cast<size_t>(k)].stiffness;
    }
    return rfe::SpatialChainArmatureFactorize(*chain_, x.segment(o_, nq_), armature_, newton_);
  }
  bool PreconditionerSolve(Eigen::Ref<const VectorXd> r, Eigen::Ref<VectorXd> z) override {
    const int n3 = nq_, half = dof_, o = o_;
    const double g = gamma_;
    // Every coordinate by its kinematic rows; the chain's then by its Newton block:
    // (H + diag(a)) w = -gamma (D r_v + K (r_q + gamma r_v)), z_v = r_v + w, z_q = r_q + gamma z_v.
    z.tail(half) = r.tail(half);
    z.head(half) = r.head(half) + g * r.tail(half);
    const std::vector<rfe::SpatialChainJoint>& joints = chain_->Joints();
    for (int k = 0; k < chain_->JointCount(); ++k) {
      const rfe::SpatialChainJoint& joint = joints[static_cast<size_t>(k)];
      const auto r_q = r.segment<3>(o + 3 * k);
      const auto r_v = r.segment<3>(half + o + 3 * k);
      newton_rhs_.segment<3>(3 * k) =
          -g * (joint.damping.cwiseProduct(r_v) + joint.stiffness.cwiseProduct(r_q + g * r_v));
    }
    rfe::SpatialChainArmatureSolve(*chain_, newton_, newton_rhs_, newton_w_);
    z.segment(half + o, n3) = r.segment(half + o, n3) + newton_w_;
    z.segment(o, n3) = r.segment(o, n3) + g * z.segment(half + o, n3);
    return true;
  }

 private:
  // The prescribed motion of body 0 (the foot piece) the slew makes (rfe::SpatialTurntable):
  // R_W0 = R_z(psi) R_luff, omega = psi' e_z, alpha = psi'' e_z, the foot point r_A = R_z(psi) A
  // with r_A' = omega x r_A and r_A'' = alpha x r_A + omega x (omega x r_A).
  void OnNewSlew() override {
    base_ = turntable_.BaseAt(slew_.psi, slew_.psi_dot, slew_.psi_ddot);
    rotation_ = base_.rotation * mount_.transpose();  // R_z(psi)
  }

  void Evaluate(double t, const Eigen::Ref<const VectorXd>& x, double* xdot, double* y,
                double* e) override {
    Slew(t, x);
    const int n3 = nq_, o = o_, h = dof_;
    const auto q = x.segment(o, n3);
    const auto v = x.segment(h + o, n3);
    const Vector3d r = x.segment<3>(o + n3);
    const Vector3d rv = x.segment<3>(h + o + n3);
    // The tip (the sheave) from the chain's kinematics: joint n + 1.
    rfe::SpatialChainKinematics(*chain_, base_, q, v, ws_);
    const Vector3d tip = ws_.joint[tip_index_];
    rope_.Update(r, rv, tip, ws_.joint_velocity[tip_index_]);
    forces_[0].force = rope_.PullOnTip();
    if (xdot != nullptr || (y != nullptr && free_)) {
      if (free_) {
        // The turntable a revolute root joint of the same pass (docs/rfe-model.md sec. 17).
        slew_.psi_ddot = rfe::SpatialChainForwardDynamicsOnTurntable(
            *chain_, ws_, turntable_, slew_.psi, slew_.psi_dot, torque_, q, v, gravity_, forces_,
            no_tau_, qdd_);
      } else {
        rfe::SpatialChainForwardDynamics(*chain_, ws_, base_, q, v, gravity_, forces_, no_tau_,
                                         qdd_);
      }
    }
    if (xdot != nullptr) {
      Eigen::Map<VectorXd> xd(xdot, 2 * h);
      WriteSlewRates(xdot);
      xd.segment(o, n3) = v;
      xd.segment<3>(o + n3) = rv;
      xd.segment(h + o, n3) = qdd_;
      rope_.LoadAcceleration(xdot + h + o + n3);
    }
    if (e != nullptr) {
      // The chain's energies recompute its kinematics: the tip above is no longer needed.
      e[kKinetic] = rope_.LoadKinetic() + SlewKinetic() +
                    rfe::SpatialChainKineticEnergy(*chain_, ws_, base_, q, v);
      e[kGravity] =
          rope_.LoadGravity() + rfe::SpatialChainGravityEnergy(*chain_, ws_, base_, q, gravity_);
      e[kRope] = rope_.Strain();
      e[kBoomElastic] = rfe::SpatialChainElasticEnergy(*chain_, q);
    }
    if (y != nullptr) {
      rope_.WriteOutputs(slew_, y);
      y[kDissipation] += rfe::SpatialChainDissipationPower(*chain_, v);
      // Along the upper structure's lateral direction R_z(psi) e_y, from the undeformed tip.
      y[kTipLateral] = (rotation_ * Vector3d::UnitY()).dot(tip - rotation_ * tip0_);
      WriteSlewOutputs(free_ ? torque_ : PrescribedTorque(q, v),
                       rfe::SpatialChainAngularMomentum(*chain_, ws_, base_, q, v).z(), y);
    }
  }

  // The torque the prescribed slew (or the brake) needs: psi'' of the free turntable is affine
  // in the torque, psi''(M) = a + b M (b > 0, the articulated inertia's inverse), so two passes
  // give M = (psi''_prescribed - a) / b. Outputs only.
  double PrescribedTorque(const Eigen::Ref<const VectorXd>& q,
                          const Eigen::Ref<const VectorXd>& v) {
    // The second torque at the drive's scale keeps the difference well above round-off.
    const double unit = model_->Params().slewing.max_torque;
    const double a = rfe::SpatialChainForwardDynamicsOnTurntable(
        *chain_, ws_, turntable_, slew_.psi, slew_.psi_dot, 0.0, q, v, gravity_, forces_, no_tau_,
        qdd_scratch_);
    const double b = (rfe::SpatialChainForwardDynamicsOnTurntable(
                          *chain_, ws_, turntable_, slew_.psi, slew_.psi_dot, unit, q, v,
                          gravity_, forces_, no_tau_, qdd_scratch_) -
                      a) /
                     unit;
    return (slew_.psi_ddot - a) / b;
  }

  const rfe::SpatialChain* chain_;
  rfe::SpatialChainWorkspace ws_;
  int nq_, tip_index_;
  Eigen::Matrix3d mount_;
  rfe::SpatialTurntable turntable_;  // about e_z, the foot at A
  Vector3d tip0_, gravity_;
  VectorXd qdd_, qdd_scratch_;
  VectorXd no_tau_;  // no extra joint torques
  rfe::SpatialPointForce forces_[1];  // the rope at the tip
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();  // R_z(psi)
  rfe::SpatialChainBase base_;
  // The Newton block (PreconditionerSetup / Solve): the factor, gamma, the armature
  // gamma d + gamma^2 c per angle and the solve's scratch.
  rfe::SpatialChainArmatureFactor newton_;
  double gamma_ = 0.0;
  VectorXd armature_, newton_rhs_, newton_w_;
};

// The modal form: the boom's m spatial modes in the turning frame {U} (modal/spatial_modes.h),
// p'' = -(C + psi' G) p' - (Lambda + K_g + psi'' A_a + psi'^2 A_w) p - (c_g + psi'' b_a +
// psi'^2 b_w) + J_T(p)^T F_U, the tip r_T(p) = r_T0 + T p + 1/2 [p^T G_a p] in {U}, turned by
// R_z(psi) into the world. The psi row of the same Lagrangian (docs/telescopic-crane.md "The
// slewing torque variant"), with c = b_a + A_a p and J(p) = J_s + I_0 - 2 b_w.p - p^T A_w p:
// c.p'' + J(p) psi'' = M - b_s psi' + (r_T x S e_TN)_z - p'^T A_a p' + 2 psi' (b_w + A_w p).p'
// — solved with the p rows by eliminating p'' while the torque drives, read for the torque
// otherwise. Small loops over m (a few modes): no Eigen temporaries, no allocation.
//
// M: the number of modes as a compile-time constant (crane::WithFixedModes: the loops over the
// modes unrolled, the basis' matrices copied into fixed-size members) or Eigen::Dynamic. The
// same operations in the same order for every M: the results do not depend on it.
template <int M>
class TelescopicModalSystem final : public TelescopicSystemBase {
  using Vec = Eigen::Matrix<double, M, 1>;
  using Mat = Eigen::Matrix<double, M, M>;

 public:
  explicit TelescopicModalSystem(const TelescopicModel& model)
      : TelescopicSystemBase(model, false),
        basis_(model.Modal()),
        m_modes_(static_cast<int>(model.Modal()->modes.omega.size())),
        tip0_(model.Modal()->tip),
        undeformed_tip_(TipAtZero(model.Params())),
        stiffness_(model.Modal()->stiffness + model.Modal()->gravity_stiffness),
        modal_damping_(model.Modal()->damping),
        gyroscopic_(model.Modal()->gyroscopic),
        euler_stiffness_(model.Modal()->euler_stiffness),
        centrifugal_stiffness_(model.Modal()->centrifugal_stiffness),
        gravity_load_(model.Modal()->gravity_load),
        euler_load_(model.Modal()->euler_load),
        centrifugal_load_(model.Modal()->centrifugal_load),
        tip_shapes_(model.Modal()->tip_shapes),
        tip_curvature_{model.Modal()->tip_curvature[0], model.Modal()->tip_curvature[1],
                       model.Modal()->tip_curvature[2]},
        k_eff_(stiffness_),
        c_eff_(model.Modal()->damping),
        f_eff_(model.Modal()->gravity_load),
        acc_(Vec::Zero(m_modes_)),
        coupling_(Vec::Zero(m_modes_)),
        centrifugal_p_(Vec::Zero(m_modes_)),
        jacobian_(3, m_modes_) {}

 private:
  // cos and sin of psi, and the modal matrices the slew sets. The acceleration variant's slew
  // depends on t alone and is kept for the calls at the same t (two of RK4's four); the torque
  // variant's changes at every call (psi and psi' are state), and there Evaluate applies the
  // slew's terms to p and p' directly from the products of the psi row instead.
  void OnNewSlew() override {
    Eigen::Vector2d u;  // (cos psi, sin psi)
    psi_sincos_.Evaluate(slew_.psi, &u, nullptr);
    cos_ = u.x();
    sin_ = u.y();
    if (TorqueDriven()) return;
    const double a = slew_.psi_ddot, w2 = slew_.psi_dot * slew_.psi_dot;
    const int m = Modes();
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < m; ++i) {
        k_eff_(i, j) = stiffness_(i, j) + a * euler_stiffness_(i, j) +
                       w2 * centrifugal_stiffness_(i, j);
        c_eff_(i, j) = modal_damping_(i, j) + slew_.psi_dot * gyroscopic_(i, j);
      }
      f_eff_[j] = gravity_load_[j] + a * euler_load_[j] + w2 * centrifugal_load_[j];
    }
  }

  void Evaluate(double t, const Eigen::Ref<const VectorXd>& x, double* xdot, double* y,
                double* e) override {
    Slew(t, x);
    const modal::SlewingModalBasis& basis = *basis_;
    const int m = Modes(), o = o_, h = dof_;
    const double* p = x.data() + o;
    const double* pd = x.data() + h + o;
    const Vector3d r(x[o + m], x[o + m + 1], x[o + m + 2]);
    const Vector3d rv(x[h + o + m], x[h + o + m + 1], x[h + o + m + 2]);
    // The tip in {U}: r_T0 + T p + 1/2 [p^T G_a p]; its Jacobian J_T = T + [(G_a p)^T].
    Vector3d tip_u = tip0_, tip_rate_u = Vector3d::Zero();
    for (int a = 0; a < 3; ++a) {
      const Mat& G = tip_curvature_[static_cast<size_t>(a)];
      double position = 0.0, rate = 0.0;
      for (int j = 0; j < m; ++j) {
        double gp = 0.0;
        for (int i = 0; i < m; ++i) gp += G(i, j) * p[i];
        const double jac = tip_shapes_(a, j) + gp;
        jacobian_(a, j) = jac;
        position += (tip_shapes_(a, j) + 0.5 * gp) * p[j];
        rate += jac * pd[j];
      }
      tip_u[a] += position;
      tip_rate_u[a] = rate;
    }
    // Into the world: r_T = R tip_u, v_T = R (omega x tip_u + tip_rate_u), omega = psi' e_z.
    const double c = cos_, s = sin_, w = slew_.psi_dot;
    const Vector3d vu(tip_rate_u.x() - w * tip_u.y(), tip_rate_u.y() + w * tip_u.x(),
                      tip_rate_u.z());
    const Vector3d tip(c * tip_u.x() - s * tip_u.y(), s * tip_u.x() + c * tip_u.y(), tip_u.z());
    rope_.Update(r, rv, tip,
                 Vector3d(c * vu.x() - s * vu.y(), s * vu.x() + c * vu.y(), vu.z()));
    // The psi row's coupling c = b_a + A_a p, inertia J(p) and the rest of its right side
    // (without M - b_s psi'), and the boom's angular momentum about z, c.p' + psi' (J(p) - J_s).
    // In the torque variant (the psi row is solved, and its products A_a p and A_w p give the p
    // rows' slew terms) or for the outputs (the torque and L_z): the acceleration variant's
    // right-hand side does without.
    double inertia = inertia_ + basis.slew_inertia, rest = rope_.MomentOnTip();
    double boom_momentum = 0.0;
    const bool torque_driven = TorqueDriven();
    const bool psi_row = torque_driven || y != nullptr;
    for (int i = 0; psi_row && i < m; ++i) {
      double ap = euler_load_[i], awp = 0.0, aad = 0.0, awd = 0.0;
      for (int j = 0; j < m; ++j) {
        ap += euler_stiffness_(i, j) * p[j];
        awp += centrifugal_stiffness_(i, j) * p[j];
        aad += euler_stiffness_(i, j) * pd[j];
        awd += centrifugal_stiffness_(i, j) * pd[j];
      }
      coupling_[i] = ap;
      centrifugal_p_[i] = awp;
      inertia -= 2.0 * centrifugal_load_[i] * p[i] + p[i] * awp;
      rest += -pd[i] * aad + 2.0 * w * (centrifugal_load_[i] * pd[i] + p[i] * awd);
      boom_momentum += ap * pd[i];
    }
    boom_momentum += w * (inertia - inertia_);
    double torque = torque_;
    if (xdot != nullptr || y != nullptr) {
      // The rope's pull on the tip in {U}: F_U = R^T F.
      const Vector3d pull = rope_.PullOnTip();
      const Vector3d F(c * pull.x() + s * pull.y(), -s * pull.x() + c * pull.y(), pull.z());
      for (int i = 0; i < m; ++i) {
        // The slew's terms: from k_eff_, c_eff_ and f_eff_ in the acceleration variant; in the
        // torque variant -(c_g + psi'' b_a + psi'^2 b_w) - psi'' A_a p - psi'^2 A_w p - psi' G p'
        // with b_a + A_a p = c and A_w p from the psi row.
        const double slew_load =
            torque_driven ? gravity_load_[i] + slew_.psi_ddot * coupling_[i] +
                                w * w * (centrifugal_load_[i] + centrifugal_p_[i])
                          : f_eff_[i];
        double acc = -slew_load + jacobian_(0, i) * F.x() + jacobian_(1, i) * F.y() +
                     jacobian_(2, i) * F.z();
        if (torque_driven) {
          for (int j = 0; j < m; ++j) {
            acc -= stiffness_(i, j) * p[j] + (modal_damping_(i, j) + w * gyroscopic_(i, j)) * pd[j];
          }
        } else {
          for (int j = 0; j < m; ++j) acc -= k_eff_(i, j) * p[j] + c_eff_(i, j) * pd[j];
        }
        acc_[i] = acc;  // p'' at psi'' = slew_.psi_ddot (0 while free)
      }
      const double drive = -damping_ * w + rest;  // the psi row's right side but M
      if (free_) {
        // p'' = acc - c psi'', c.p'' + J psi'' = M + drive: psi'' by the Schur complement.
        double c_acc = 0.0, c_c = 0.0;
        for (int i = 0; i < m; ++i) {
          c_acc += coupling_[i] * acc_[i];
          c_c += coupling_[i] * coupling_[i];
        }
        slew_.psi_ddot = (torque_ + drive - c_acc) / (inertia - c_c);
        for (int i = 0; i < m; ++i) acc_[i] -= coupling_[i] * slew_.psi_ddot;
      } else if (psi_row) {
        double c_acc = 0.0;
        for (int i = 0; i < m; ++i) c_acc += coupling_[i] * acc_[i];
        torque = c_acc + inertia * slew_.psi_ddot - drive;
      }
    }
    if (xdot != nullptr) {
      WriteSlewRates(xdot);
      for (int i = 0; i < m; ++i) {
        xdot[o + i] = pd[i];
        xdot[h + o + i] = acc_[i];
      }
      xdot[o + m] = rv.x();
      xdot[o + m + 1] = rv.y();
      xdot[o + m + 2] = rv.z();
      rope_.LoadAcceleration(xdot + h + o + m);
    }
    if (e != nullptr) {
      // The boom's Lagrangian (modal/spatial_modes.h): T = 1/2 p'.p' + psi' p'.(b_a + A_a p)
      // + 1/2 psi'^2 (I_0 - 2 b_w.p - p^T A_w p); V_g = V_g0 + c_g.p + 1/2 p^T K_g p; elastic
      // 1/2 p^T Lambda p.
      double kinetic = 0.5 * w * w * basis.slew_inertia, gravity = basis.gravity_energy;
      double elastic = 0.0;
      for (int i = 0; i < m; ++i) {
        double coupling = basis.euler_load[i], aw = 0.0, kg = 0.0;
        for (int j = 0; j < m; ++j) {
          coupling += basis.euler_stiffness(i, j) * p[j];
          aw += basis.centrifugal_stiffness(i, j) * p[j];
          kg += basis.gravity_stiffness(i, j) * p[j];
        }
        kinetic += 0.5 * pd[i] * pd[i] + w * pd[i] * coupling -
                   w * w * (basis.centrifugal_load[i] * p[i] + 0.5 * p[i] * aw);
        gravity += basis.gravity_load[i] * p[i] + 0.5 * p[i] * kg;
        elastic += 0.5 * basis.stiffness(i, i) * p[i] * p[i];
      }
      e[kKinetic] = rope_.LoadKinetic() + SlewKinetic() + kinetic;
      e[kGravity] = rope_.LoadGravity() + gravity;
      e[kRope] = rope_.Strain();
      e[kBoomElastic] = elastic;
    }
    if (y != nullptr) {
      rope_.WriteOutputs(slew_, y);
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) y[kDissipation] += pd[i] * modal_damping_(i, j) * pd[j];
      }
      // Along {U}'s lateral direction e_y, from the undeformed tip.
      y[kTipLateral] = tip_u.y() - undeformed_tip_.y();
      WriteSlewOutputs(torque, boom_momentum, y);
    }
  }

  // The number of modes, a compile-time constant unless M is Eigen::Dynamic.
  int Modes() const {
    if constexpr (M == Eigen::Dynamic) {
      return m_modes_;
    } else {
      return M;
    }
  }

  const modal::SlewingModalBasis* basis_;
  int m_modes_;
  Vector3d tip0_, undeformed_tip_;
  Mat stiffness_;  // Lambda + K_g
  // The basis' matrices the right-hand side reads, in M's fixed-size types.
  Mat modal_damping_, gyroscopic_, euler_stiffness_, centrifugal_stiffness_;
  Vec gravity_load_, euler_load_, centrifugal_load_;
  Eigen::Matrix<double, 3, M> tip_shapes_;
  std::array<Mat, 3> tip_curvature_;
  // At the slew's time: the stiffness, damping and load with the slew's terms (m x m, m x m, m),
  // cos and sin of psi.
  Mat k_eff_, c_eff_;
  Vec f_eff_;
  double cos_ = 1.0, sin_ = 0.0;
  GridSinCos psi_sincos_;
  Vec acc_, coupling_, centrifugal_p_;  // p'', c = b_a + A_a p and A_w p (m), scratch
  Eigen::Matrix<double, 3, M> jacobian_;  // J_T(p) (3 x m), scratch
};

}  // namespace

std::unique_ptr<System> TelescopicModel::MakeSystem() const {
  if (IsModal()) {
    return WithFixedModes(
        static_cast<int>(Modal()->modes.omega.size()),
        [&]<int M>() -> std::unique_ptr<System> {
          return std::make_unique<TelescopicModalSystem<M>>(*this);
        },
        [&]() -> std::unique_ptr<System> {
          return std::make_unique<TelescopicModalSystem<Eigen::Dynamic>>(*this);
        });
  }
  if (IsFull()) return std::make_unique<TelescopicFullSystem>(*this);
  return std::make_unique<TelescopicSystem>(*this);
}

}  // namespace rfekit::crane::telescopic
