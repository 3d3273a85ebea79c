// The right-hand sides of the telescopic crane (docs/telescopic-crane.md). Rigid boom: the
// prescribed slew moves the tip sheave on a circle; the load swings on the elastic rope below it.
// Modal form: the boom's spatial modes in the turning frame move the tip. Full form: the slew
// prescribes the foot piece of the spatial RFE chain, whose tip carries the rope; the chain's
// forward dynamics (O(n)) gives phi''. The rope and the load are the same on every form
// (RopeAndLoad).
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "crane/telescopic/telescopic_model.h"
#include "modal/spatial_modes.h"
#include "rfe/spatial_chain.h"

namespace rfekit::crane::telescopic {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kNoTime = std::numeric_limits<double>::quiet_NaN();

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
  TelescopicSystemBase(const TelescopicModel& model, bool reject_non_finite)
      : model_(&model),
        rope_(model),
        t_end_(model.Params().motion.T),
        reject_non_finite_(reject_non_finite) {}

  int StateSize() const override { return model_->StateSize(); }
  std::string StateName(int i) const override { return model_->StateName(i); }
  void StartState(Eigen::Ref<VectorXd> x) override { x = model_->InitialState(); }
  void SetDrives(std::span<const optim::DriveFunction> drives) override {
    drives_ = drives;
    cursor_ = 0;
    time_ = kNoTime;
  }
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
    if (reject_non_finite_ && !x.allFinite()) return false;
    Evaluate(t, x, xdot.data(), nullptr, nullptr);
    return true;
  }
  bool Outputs(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    Evaluate(t, x, nullptr, values.data(), nullptr);
    return true;
  }
  void Energies(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    Evaluate(t, x, nullptr, nullptr, values.data());
  }

 protected:
  virtual void Evaluate(double t, const Eigen::Ref<const VectorXd>& x, double* xdot, double* y,
                        double* e) = 0;
  // The form's part of a new time: the slew_ is already SlewAt(t).
  virtual void OnNewTime() = 0;
  // The slew at t (SlewAt), kept for the next call at the same t (RK4's middle stages share
  // their time).
  void Slew(double t) {
    if (t == time_) return;
    time_ = t;
    slew_ = SlewAt(drives_, t, t_end_, &cursor_);
    OnNewTime();
  }

  const TelescopicModel* model_;
  RopeAndLoad rope_;
  SlewState slew_;

 private:
  double t_end_;
  bool reject_non_finite_;
  std::span<const optim::DriveFunction> drives_;
  int cursor_ = 0;
  double time_ = kNoTime;
};

// The rigid boom: the tip turns with the upper structure, r_T = R_z(psi) r_T(0); the state is the
// load's.
class TelescopicSystem final : public TelescopicSystemBase {
 public:
  explicit TelescopicSystem(const TelescopicModel& model)
      : TelescopicSystemBase(model, false), tip0_(TipAtZero(model.Params())) {}

 private:
  void OnNewTime() override {
    const double c = std::cos(slew_.psi), s = std::sin(slew_.psi);
    // r_T = R_z(psi) r_T(0), v_T = psi' e_z x r_T (tip0_ has y = 0 in {U}).
    tip_ = Vector3d(c * tip0_.x() - s * tip0_.y(), s * tip0_.x() + c * tip0_.y(), tip0_.z());
    tip_velocity_ = slew_.psi_dot * Vector3d(-tip_.y(), tip_.x(), 0.0);
  }

  void Evaluate(double t, const Eigen::Ref<const VectorXd>& x, double* xdot, double* y,
                double* e) override {
    Slew(t);
    const Vector3d r(x[0], x[1], x[2]);
    const Vector3d v(x[3], x[4], x[5]);
    rope_.Update(r, v, tip_, tip_velocity_);
    if (xdot != nullptr) {
      xdot[0] = v.x();
      xdot[1] = v.y();
      xdot[2] = v.z();
      rope_.LoadAcceleration(xdot + 3);
    }
    if (e != nullptr) {
      e[kKinetic] = rope_.LoadKinetic();
      e[kGravity] = rope_.LoadGravity();
      e[kRope] = rope_.Strain();
      e[kBoomElastic] = 0.0;  // the rigid boom stores none
    }
    if (y != nullptr) {
      rope_.WriteOutputs(slew_, y);
      y[kTipLateral] = 0.0;
    }
  }

  Vector3d tip0_;
  Vector3d tip_ = Vector3d::Zero(), tip_velocity_ = Vector3d::Zero();  // at the slew's time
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
        newton_(*model.Chain()),
        armature_(VectorXd::Zero(model.Chain()->Dofs())),
        newton_rhs_(VectorXd::Zero(model.Chain()->Dofs())),
        newton_w_(VectorXd::Zero(model.Chain()->Dofs())) {
    forces_[0].x = chain_->Length();
    turntable_.mount = mount_;
    turntable_.foot = model.Params().slewing.foot;
  }

  // The preconditioner of CVODE's Newton-Krylov iteration (docs/rfe-model.md sec. 16): the
  // chain's stiff part, its sde springs and dampers, solved exactly in O(n) by the armature
  // recursion at the state's angles; the load's rows kinematic (z_v = r_v, z_q = r_q + gamma
  // z_v). The rope, the slewing foot's and the velocity terms are the low-rank and small rest
  // that the Krylov iterations supply.
  bool HasPreconditioner() const override { return true; }
  bool PreconditionerSetup(double /*t*/, Eigen::Ref<const VectorXd> x, double gamma) override {
    gamma_ = gamma;
    const std::vector<rfe::SpatialChainJoint>& joints = chain_->Joints();
    for (int k = 0; k < chain_->JointCount(); ++k) {
      armature_.segment<3>(3 * k) = gamma * joints[static_cast<size_t>(k)].damping +
                                    (gamma * gamma) * joints[static_cast<size_t>(k)].stiffness;
    }
    return rfe::SpatialChainArmatureFactorize(*chain_, x.head(nq_), armature_, newton_);
  }
  bool PreconditionerSolve(Eigen::Ref<const VectorXd> r, Eigen::Ref<VectorXd> z) override {
    const int n3 = nq_, half = nq_ + 3;
    const double g = gamma_;
    // Every coordinate by its kinematic rows; the chain's then by its Newton block:
    // (H + diag(a)) w = -gamma (D r_v + K (r_q + gamma r_v)), z_v = r_v + w, z_q = r_q + gamma z_v.
    z.tail(half) = r.tail(half);
    z.head(half) = r.head(half) + g * r.tail(half);
    const std::vector<rfe::SpatialChainJoint>& joints = chain_->Joints();
    for (int k = 0; k < chain_->JointCount(); ++k) {
      const rfe::SpatialChainJoint& joint = joints[static_cast<size_t>(k)];
      const auto r_q = r.segment<3>(3 * k);
      const auto r_v = r.segment<3>(half + 3 * k);
      newton_rhs_.segment<3>(3 * k) =
          -g * (joint.damping.cwiseProduct(r_v) + joint.stiffness.cwiseProduct(r_q + g * r_v));
    }
    rfe::SpatialChainArmatureSolve(*chain_, newton_, newton_rhs_, newton_w_);
    z.segment(half, n3) = r.segment(half, n3) + newton_w_;
    z.head(n3) = r.head(n3) + g * z.segment(half, n3);
    return true;
  }

 private:
  // The prescribed motion of body 0 (the foot piece) the slew makes (rfe::SpatialTurntable):
  // R_W0 = R_z(psi) R_luff, omega = psi' e_z, alpha = psi'' e_z, the foot point r_A = R_z(psi) A
  // with r_A' = omega x r_A and r_A'' = alpha x r_A + omega x (omega x r_A).
  void OnNewTime() override {
    base_ = turntable_.BaseAt(slew_.psi, slew_.psi_dot, slew_.psi_ddot);
    rotation_ = base_.rotation * mount_.transpose();  // R_z(psi)
  }

  void Evaluate(double t, const Eigen::Ref<const VectorXd>& x, double* xdot, double* y,
                double* e) override {
    Slew(t);
    const int n3 = nq_;
    const auto q = x.segment(0, n3);
    const auto v = x.segment(n3 + 3, n3);
    const Vector3d r = x.segment<3>(n3);
    const Vector3d rv = x.segment<3>(2 * n3 + 3);
    // The tip (the sheave) from the chain's kinematics: joint n + 1.
    rfe::SpatialChainKinematics(*chain_, base_, q, v, ws_);
    const Vector3d tip = ws_.joint[tip_index_];
    rope_.Update(r, rv, tip, ws_.joint_velocity[tip_index_]);
    if (xdot != nullptr) {
      Eigen::Map<VectorXd> xd(xdot, 2 * (n3 + 3));
      forces_[0].force = rope_.PullOnTip();
      rfe::SpatialChainForwardDynamics(*chain_, ws_, base_, q, v, gravity_, forces_, no_tau_,
                                       qdd_);
      xd.segment(0, n3) = v;
      xd.segment<3>(n3) = rv;
      xd.segment(n3 + 3, n3) = qdd_;
      rope_.LoadAcceleration(xdot + 2 * n3 + 3);
    }
    if (e != nullptr) {
      // The chain's energies recompute its kinematics: the tip above is no longer needed.
      e[kKinetic] =
          rope_.LoadKinetic() + rfe::SpatialChainKineticEnergy(*chain_, ws_, base_, q, v);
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
    }
  }

  const rfe::SpatialChain* chain_;
  rfe::SpatialChainWorkspace ws_;
  int nq_, tip_index_;
  Eigen::Matrix3d mount_;
  rfe::SpatialTurntable turntable_;  // about e_z, the foot at A
  Vector3d tip0_, gravity_;
  VectorXd qdd_;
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
// R_z(psi) into the world. Small loops over m (a few modes): no Eigen temporaries, no
// allocation.
class TelescopicModalSystem final : public TelescopicSystemBase {
 public:
  explicit TelescopicModalSystem(const TelescopicModel& model)
      : TelescopicSystemBase(model, false),
        basis_(model.Modal()),
        m_modes_(static_cast<int>(model.Modal()->modes.omega.size())),
        tip0_(model.Modal()->tip),
        undeformed_tip_(TipAtZero(model.Params())),
        stiffness_(model.Modal()->stiffness + model.Modal()->gravity_stiffness),
        k_eff_(stiffness_),
        c_eff_(model.Modal()->damping),
        f_eff_(model.Modal()->gravity_load),
        jacobian_(3, model.Modal()->modes.omega.size()) {}

 private:
  // The modal matrices the slew sets at a new time.
  void OnNewTime() override {
    cos_ = std::cos(slew_.psi);
    sin_ = std::sin(slew_.psi);
    const modal::SlewingModalBasis& b = *basis_;
    const double a = slew_.psi_ddot, w2 = slew_.psi_dot * slew_.psi_dot;
    const int m = m_modes_;
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < m; ++i) {
        k_eff_(i, j) = stiffness_(i, j) + a * b.euler_stiffness(i, j) +
                       w2 * b.centrifugal_stiffness(i, j);
        c_eff_(i, j) = b.damping(i, j) + slew_.psi_dot * b.gyroscopic(i, j);
      }
      f_eff_[j] = b.gravity_load[j] + a * b.euler_load[j] + w2 * b.centrifugal_load[j];
    }
  }

  void Evaluate(double t, const Eigen::Ref<const VectorXd>& x, double* xdot, double* y,
                double* e) override {
    Slew(t);
    const modal::SlewingModalBasis& basis = *basis_;
    const int m = m_modes_;
    const double* p = x.data();
    const double* pd = x.data() + m + 3;
    const Vector3d r(x[m], x[m + 1], x[m + 2]);
    const Vector3d rv(x[2 * m + 3], x[2 * m + 4], x[2 * m + 5]);
    // The tip in {U}: r_T0 + T p + 1/2 [p^T G_a p]; its Jacobian J_T = T + [(G_a p)^T].
    Vector3d tip_u = tip0_, tip_rate_u = Vector3d::Zero();
    for (int a = 0; a < 3; ++a) {
      const Eigen::MatrixXd& G = basis.tip_curvature[static_cast<size_t>(a)];
      double position = 0.0, rate = 0.0;
      for (int j = 0; j < m; ++j) {
        double gp = 0.0;
        for (int i = 0; i < m; ++i) gp += G(i, j) * p[i];
        const double jac = basis.tip_shapes(a, j) + gp;
        jacobian_(a, j) = jac;
        position += (basis.tip_shapes(a, j) + 0.5 * gp) * p[j];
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
    if (xdot != nullptr) {
      // The rope's pull on the tip in {U}: F_U = R^T F.
      const Vector3d pull = rope_.PullOnTip();
      const Vector3d F(c * pull.x() + s * pull.y(), -s * pull.x() + c * pull.y(), pull.z());
      for (int i = 0; i < m; ++i) {
        double acc = -f_eff_[i] + jacobian_(0, i) * F.x() + jacobian_(1, i) * F.y() +
                     jacobian_(2, i) * F.z();
        for (int j = 0; j < m; ++j) acc -= k_eff_(i, j) * p[j] + c_eff_(i, j) * pd[j];
        xdot[i] = pd[i];
        xdot[m + 3 + i] = acc;
      }
      xdot[m] = rv.x();
      xdot[m + 1] = rv.y();
      xdot[m + 2] = rv.z();
      rope_.LoadAcceleration(xdot + 2 * m + 3);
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
      e[kKinetic] = rope_.LoadKinetic() + kinetic;
      e[kGravity] = rope_.LoadGravity() + gravity;
      e[kRope] = rope_.Strain();
      e[kBoomElastic] = elastic;
    }
    if (y != nullptr) {
      rope_.WriteOutputs(slew_, y);
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) y[kDissipation] += pd[i] * basis.damping(i, j) * pd[j];
      }
      // Along {U}'s lateral direction e_y, from the undeformed tip.
      y[kTipLateral] = tip_u.y() - undeformed_tip_.y();
    }
  }

  const modal::SlewingModalBasis* basis_;
  int m_modes_;
  Vector3d tip0_, undeformed_tip_;
  Eigen::MatrixXd stiffness_;  // Lambda + K_g
  // At the slew's time: the stiffness, damping and load with the slew's terms (m x m, m x m, m),
  // cos and sin of psi.
  Eigen::MatrixXd k_eff_, c_eff_;
  VectorXd f_eff_;
  double cos_ = 1.0, sin_ = 0.0;
  Eigen::Matrix3Xd jacobian_;  // J_T(p) (3 x m), scratch
};

}  // namespace

std::unique_ptr<System> TelescopicModel::MakeSystem() const {
  if (IsModal()) return std::make_unique<TelescopicModalSystem>(*this);
  if (IsFull()) return std::make_unique<TelescopicFullSystem>(*this);
  return std::make_unique<TelescopicSystem>(*this);
}

}  // namespace rfekit::crane::telescopic
