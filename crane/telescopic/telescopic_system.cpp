// The right-hand sides of the telescopic crane (docs/telescopic-crane.md). Rigid boom: the
// prescribed slew moves the tip sheave on a circle; the load swings on the elastic rope below it.
// Full form: the slew prescribes the foot piece of the spatial RFE chain, whose tip carries the
// rope; the chain's forward dynamics (O(n)) gives phi''.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include <Eigen/Core>

#include "crane/telescopic/telescopic_model.h"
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

class TelescopicSystem final : public System {
 public:
  explicit TelescopicSystem(const TelescopicModel& model)
      : model_(&model),
        tip0_(TipAtZero(model.Params())),
        equilibrium_(model.EquilibriumAt(model.Params().slewing.target)),
        k_(model.RopeStiffness()),
        b_(model.Params().rope.damping_time * model.RopeStiffness()),
        m_(model.Params().load.mass),
        inv_m_(1.0 / model.Params().load.mass),
        g_(model.Params().gravity),
        c_a_(model.Params().load.air_damping),
        l_u_(model.Params().rope.length),
        t_end_(model.Params().motion.T),
        energy_zero_(model.EquilibriumEnergy()) {}

  int StateSize() const override { return 6; }
  std::string StateName(int i) const override { return model_->StateName(i); }
  void StartState(Eigen::Ref<VectorXd> x) override { x = model_->InitialState(); }
  void SetDrives(std::span<const optim::DriveFunction> drives) override {
    drives_ = drives;
    cursor_ = 0;
    time_ = kNoTime;
  }
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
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

 private:
  // The slew at t (SlewAt) and the tip it moves, kept for the next call at the same t (RK4's
  // middle stages share their time).
  void Slew(double t) {
    if (t == time_) return;
    time_ = t;
    const SlewState slew = SlewAt(drives_, t, t_end_, &cursor_);
    psi_ = slew.psi;
    psi_dot_ = slew.psi_dot;
    psi_ddot_ = slew.psi_ddot;
    const double c = std::cos(psi_), s = std::sin(psi_);
    // r_T = R_z(psi) r_T(0), v_T = psi' e_z x r_T (tip0_ has y = 0 in {U}).
    tip_ = Vector3d(c * tip0_.x() - s * tip0_.y(), s * tip0_.x() + c * tip0_.y(), tip0_.z());
    tip_velocity_ = psi_dot_ * Vector3d(-tip_.y(), tip_.x(), 0.0);
  }

  // Computes what is asked for (null pointers: not asked for).
  void Evaluate(double t, Eigen::Ref<const VectorXd> x, double* xdot, double* y, double* e) {
    Slew(t);
    const Vector3d r(x[0], x[1], x[2]);
    const Vector3d v(x[3], x[4], x[5]);
    // The rope from the sheave T to the load N: tension-only, elastic, damped.
    const Vector3d d = r - tip_;
    const double l = d.norm();
    const Vector3d u = d / l;  // e_TN
    const double dl = l - l_u_;
    const double dl_dot = u.dot(v - tip_velocity_);
    const double S = dl > 0.0 ? std::max(0.0, k_ * dl + b_ * dl_dot) : 0.0;
    if (xdot != nullptr) {
      xdot[0] = v.x();
      xdot[1] = v.y();
      xdot[2] = v.z();
      const Vector3d a = (-S * u - c_a_ * v) * inv_m_;
      xdot[3] = a.x();
      xdot[4] = a.y();
      xdot[5] = a.z() - g_;
    }
    if (y == nullptr && e == nullptr) return;
    const double strain = dl > 0.0 ? 0.5 * k_ * dl * dl : 0.0;
    const double kinetic = 0.5 * m_ * v.squaredNorm();
    const double gravity = m_ * g_ * r.z();
    if (e != nullptr) {
      e[kKinetic] = kinetic;
      e[kGravity] = gravity;
      e[kRope] = strain;
      e[kBoomElastic] = 0.0;  // the rigid boom stores none
    }
    if (y == nullptr) return;
    y[kPsi] = psi_;
    y[kPsiDot] = psi_dot_;
    y[kPsiDdot] = psi_ddot_;
    for (int i = 0; i < 3; ++i) {
      y[kXN + i] = r[i];
      y[kXNDot + i] = v[i];
      y[kXT + i] = tip_[i];
    }
    y[kSway] = std::hypot(r.x() - equilibrium_.x(), r.y() - equilibrium_.y());
    y[kSwing] = std::hypot(d.x(), d.y());
    y[kRopeForce] = S;
    y[kRopeElongation] = dl;
    y[kResidualEnergy] = kinetic + gravity + strain - energy_zero_;
    // d/dt (kinetic + gravity + strain) = sheave power - dissipation (docs/telescopic-crane.md).
    y[kSheavePower] = -S * u.dot(tip_velocity_);
    y[kDissipation] = (dl > 0.0 ? (S - k_ * dl) * dl_dot : 0.0) + c_a_ * v.squaredNorm();
    y[kTipLateral] = 0.0;
  }

  const TelescopicModel* model_;
  Vector3d tip0_, equilibrium_;
  double k_, b_, m_, inv_m_, g_, c_a_, l_u_, t_end_, energy_zero_;
  std::span<const optim::DriveFunction> drives_;
  int cursor_ = 0;
  // The slew at time_ (rad, rad/s, rad/s^2) and the tip there (m, m/s).
  double time_ = kNoTime, psi_ = 0.0, psi_dot_ = 0.0, psi_ddot_ = 0.0;
  Vector3d tip_ = Vector3d::Zero(), tip_velocity_ = Vector3d::Zero();
};


class TelescopicFullSystem final : public System {
 public:
  explicit TelescopicFullSystem(const TelescopicModel& model)
      : model_(&model),
        chain_(model.Chain()),
        ws_(*model.Chain()),
        nq_(model.Chain()->Dofs()),
        tip_index_(model.Chain()->BodyCount()),
        mount_(LuffingRotation(model.Params())),
        foot_(model.Params().slewing.foot),
        tip0_(TipAtZero(model.Params())),
        equilibrium_(model.EquilibriumAt(model.Params().slewing.target)),
        gravity_(0.0, 0.0, -model.Params().gravity),
        k_(model.RopeStiffness()),
        b_(model.Params().rope.damping_time * model.RopeStiffness()),
        m_(model.Params().load.mass),
        inv_m_(1.0 / model.Params().load.mass),
        g_(model.Params().gravity),
        c_a_(model.Params().load.air_damping),
        l_u_(model.Params().rope.length),
        t_end_(model.Params().motion.T),
        energy_zero_(model.EquilibriumEnergy()),
        qdd_(VectorXd::Zero(model.Chain()->Dofs())) {
    forces_[0].x = chain_->Length();
  }

  int StateSize() const override { return 2 * (nq_ + 3); }
  std::string StateName(int i) const override { return model_->StateName(i); }
  void StartState(Eigen::Ref<VectorXd> x) override { x = model_->InitialState(); }
  void SetDrives(std::span<const optim::DriveFunction> drives) override {
    drives_ = drives;
    cursor_ = 0;
    time_ = kNoTime;
  }
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
    if (!x.allFinite()) return false;
    Evaluate(t, x, &xdot, nullptr, nullptr);
    return true;
  }
  bool Outputs(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    Evaluate(t, x, nullptr, values.data(), nullptr);
    return true;
  }
  void Energies(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    Evaluate(t, x, nullptr, nullptr, values.data());
  }

 private:
  // The slew at t and the prescribed motion of body 0 (the foot piece) it makes: R_W0 =
  // R_z(psi) R_luff, omega = psi' e_z, alpha = psi'' e_z, the foot point r_A = R_z(psi) A with
  // r_A' = omega x r_A and r_A'' = alpha x r_A + omega x (omega x r_A).
  void Slew(double t) {
    if (t == time_) return;
    time_ = t;
    slew_ = SlewAt(drives_, t, t_end_, &cursor_);
    const double c = std::cos(slew_.psi), s = std::sin(slew_.psi);
    Eigen::Matrix3d rz;
    rz << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
    rotation_ = rz;
    const Vector3d ez = Vector3d::UnitZ();
    base_.rotation = rz * mount_;
    base_.angular_velocity = slew_.psi_dot * ez;
    base_.angular_acceleration = slew_.psi_ddot * ez;
    base_.position = rz * foot_;
    base_.velocity = base_.angular_velocity.cross(base_.position);
    base_.acceleration = base_.angular_acceleration.cross(base_.position) +
                         base_.angular_velocity.cross(base_.velocity);
  }

  // Computes what is asked for (null pointers: not asked for).
  void Evaluate(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd>* xdot, double* y,
                double* e) {
    Slew(t);
    const int n3 = nq_;
    const auto q = x.segment(0, n3);
    const auto v = x.segment(n3 + 3, n3);
    const Vector3d r = x.segment<3>(n3);
    const Vector3d rv = x.segment<3>(2 * n3 + 3);
    // The tip (the sheave) from the chain's kinematics: joint n + 1.
    rfe::SpatialChainKinematics(*chain_, base_, q, v, ws_);
    const Vector3d tip = ws_.joint[tip_index_];
    const Vector3d tip_velocity = ws_.joint_velocity[tip_index_];
    // The rope from T to N, as on the rigid boom.
    const Vector3d d = r - tip;
    const double l = d.norm();
    const Vector3d u = d / l;  // e_TN
    const double dl = l - l_u_;
    const double dl_dot = u.dot(rv - tip_velocity);
    const double S = dl > 0.0 ? std::max(0.0, k_ * dl + b_ * dl_dot) : 0.0;
    if (xdot != nullptr) {
      Eigen::Ref<VectorXd>& xd = *xdot;
      // The rope pulls the tip towards the load: +S e_TN at x = L.
      forces_[0].force = S * u;
      rfe::SpatialChainForwardDynamics(*chain_, ws_, base_, q, v, gravity_, forces_, no_tau_,
                                       qdd_);
      xd.segment(0, n3) = v;
      xd.segment<3>(n3) = rv;
      xd.segment(n3 + 3, n3) = qdd_;
      const Vector3d a = (-S * u - c_a_ * rv) * inv_m_;
      xd.segment<3>(2 * n3 + 3) = a - g_ * Vector3d::UnitZ();
    }
    if (y == nullptr && e == nullptr) return;
    const double strain = dl > 0.0 ? 0.5 * k_ * dl * dl : 0.0;
    const double kinetic_load = 0.5 * m_ * rv.squaredNorm();
    const double gravity_load = m_ * g_ * r.z();
    if (e != nullptr) {
      // The chain's energies recompute its kinematics: the tip above is no longer needed.
      e[kKinetic] = kinetic_load + rfe::SpatialChainKineticEnergy(*chain_, ws_, base_, q, v);
      e[kGravity] = gravity_load + rfe::SpatialChainGravityEnergy(*chain_, ws_, base_, q, gravity_);
      e[kRope] = strain;
      e[kBoomElastic] = rfe::SpatialChainElasticEnergy(*chain_, q);
    }
    if (y == nullptr) return;
    y[kPsi] = slew_.psi;
    y[kPsiDot] = slew_.psi_dot;
    y[kPsiDdot] = slew_.psi_ddot;
    for (int i = 0; i < 3; ++i) {
      y[kXN + i] = r[i];
      y[kXNDot + i] = rv[i];
      y[kXT + i] = tip[i];
    }
    y[kSway] = std::hypot(r.x() - equilibrium_.x(), r.y() - equilibrium_.y());
    y[kSwing] = std::hypot(d.x(), d.y());
    y[kRopeForce] = S;
    y[kRopeElongation] = dl;
    y[kResidualEnergy] = kinetic_load + gravity_load + strain - energy_zero_;
    // The power the moving sheave puts into the rope and the load (as on the rigid boom).
    y[kSheavePower] = -S * u.dot(tip_velocity);
    y[kDissipation] = (dl > 0.0 ? (S - k_ * dl) * dl_dot : 0.0) + c_a_ * rv.squaredNorm() +
                      rfe::SpatialChainDissipationPower(*chain_, v);
    // Along the upper structure's lateral direction R_z(psi) e_y, from the undeformed tip.
    y[kTipLateral] = (rotation_ * Vector3d::UnitY()).dot(tip - rotation_ * tip0_);
  }

  const TelescopicModel* model_;
  const rfe::SpatialChain* chain_;
  rfe::SpatialChainWorkspace ws_;
  int nq_, tip_index_;
  Eigen::Matrix3d mount_;
  Vector3d foot_, tip0_, equilibrium_, gravity_;
  double k_, b_, m_, inv_m_, g_, c_a_, l_u_, t_end_, energy_zero_;
  VectorXd qdd_;
  VectorXd no_tau_;  // no extra joint torques
  rfe::SpatialPointForce forces_[1];  // the rope at the tip
  std::span<const optim::DriveFunction> drives_;
  int cursor_ = 0;
  double time_ = kNoTime;
  SlewState slew_;
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();  // R_z(psi)
  rfe::SpatialChainBase base_;
};

}  // namespace

std::unique_ptr<System> TelescopicModel::MakeSystem() const {
  if (IsFull()) return std::make_unique<TelescopicFullSystem>(*this);
  return std::make_unique<TelescopicSystem>(*this);
}

}  // namespace rfekit::crane::telescopic
