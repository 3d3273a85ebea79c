// Right-hand sides of the onshore crane: the reduced form (rigid or floating-frame modal boom,
// MODELS.md 3.2, templated on the number of modes so that m <= 6 runs on fixed-size Eigen types)
// and the full form (the RFE chain of rfe/planar_chain.h in joint coordinates, O(n)
// articulated-body recursion).
#include <array>
#include <cmath>
#include <memory>

#include <Eigen/Core>

#include "crane/onshore_forces.h"
#include "crane/onshore_impl.h"
#include "rfe/planar_chain.h"

namespace rfekit::crane::internal {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

// Outputs shared by both forms once the tip, the forces and the drum acceleration are known.
void FillCommonOutputs(const CraneConstants& c, double t, Eigen::Ref<const VectorXd> x, int nq,
                       const Vector2d& r_T, const CraneForces& f, double drive,
                       double alpha_ddot, CraneOutputs* out) {
  out->t = t;
  out->phi = x[0];
  out->phi_dot = x[nq];
  out->alpha = x[1];
  out->alpha_dot = x[nq + 1];
  out->alpha_ddot = alpha_ddot;
  out->x_N = x[2];
  out->y_N = x[3];
  out->x_N_dot = x[nq + 2];
  out->y_N_dot = x[nq + 3];
  out->x_T = r_T.x();
  out->y_T = r_T.y();
  out->y_d = f.y_d;
  out->y_d_dot = f.y_d_dot;
  out->rope_force = f.S;
  out->rope_elongation = f.dl;
  out->rope_elongation_rate = f.dl_dot;
  out->rope_stiffness = f.k_r;
  out->rope_unstretched = f.l_u;
  out->elongation_ratio = f.k_r * f.dl / (c.m_N * c.g);
  out->luffing_force = f.S_L;
  out->contact_force = f.F_c;
  out->friction_force = f.F_f;
  out->torque = DrumTorque(c, drive, f.S, x[nq + 1]);
  out->drive_power = out->torque * x[nq + 1];
  out->deck_power = f.F_c * f.y_d_dot;
  out->rope_stiffness_power =
      f.dl > 0.0 ? 0.5 * f.dl * f.dl * c.EA * c.r_b * x[nq + 1] / (f.l_u * f.l_u) : 0.0;
}

// Energies of the parts outside the boom: drum, load, ropes, contact.
void AddCommonEnergies(const CraneConstants& c, Eigen::Ref<const VectorXd> x, int nq,
                       const CraneForces& f, CraneEnergies* e) {
  e->kinetic += 0.5 * c.J_b * x[nq + 1] * x[nq + 1] +
                0.5 * c.m_N * (x[nq + 2] * x[nq + 2] + x[nq + 3] * x[nq + 3]);
  e->gravity += c.m_N * c.g * x[3];
  const double sL = std::max(0.0, f.l_L - c.l_L0);
  e->luffing_rope = 0.5 * c.k_L * sL * sL;
  const double dl = std::max(0.0, f.dl);
  e->hoist_rope = 0.5 * f.k_r * dl * dl;
  const double delta = std::max(0.0, f.y_d - x[3]);
  e->contact = 0.5 * c.k_c * delta * delta;
}

// The OnshoreSystem entry points of both forms, on top of Derived::Evaluate(t, x, xdot, outputs,
// energies), which computes what is asked for (null pointers: not asked for).
template <class Derived>
class SystemBase : public OnshoreSystem {
 public:
  SystemBase(const OnshoreCrane& crane, const Drive& drive) : crane_(&crane), drive_(&drive) {}
  std::string StateName(int i) const override { return crane_->StateName(i); }
  void SetDrive(const Drive& drive) override { drive_ = &drive; }
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
    return Self().Evaluate(t, x, xdot.data(), nullptr, nullptr);
  }
  bool Outputs(double t, Eigen::Ref<const VectorXd> x, CraneOutputs* out) override {
    return Self().Evaluate(t, x, nullptr, out, nullptr);
  }
  CraneEnergies Energies(double t, Eigen::Ref<const VectorXd> x) override {
    CraneEnergies e;
    Self().Evaluate(t, x, nullptr, nullptr, &e);
    return e;
  }

 protected:
  Derived& Self() { return static_cast<Derived&>(*this); }
  const OnshoreCrane* crane_;
  const Drive* drive_;
};

template <int M>
class ReducedSystem final : public SystemBase<ReducedSystem<M>> {
 public:
  using Vec = Eigen::Matrix<double, M, 1>;
  using Mat = Eigen::Matrix<double, M, M>;

  ReducedSystem(const OnshoreCrane& crane, const Drive& drive)
      : SystemBase<ReducedSystem<M>>(crane, drive), c_(crane.impl().constants) {
    const modal::ModalBasis& b = crane.impl().basis;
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
    r_p_.resize(m_);
  }

  int StateSize() const override { return 2 * (4 + m_); }

 private:
  friend class SystemBase<ReducedSystem<M>>;
  bool Evaluate(double t, Eigen::Ref<const VectorXd> x, double* xdot, CraneOutputs* out,
                CraneEnergies* energies) {
    const int nq = 4 + m_;
    const double phi = x[0];
    const double phi_dot = x[nq];
    const Eigen::Map<const Vec> p(x.data() + 4, m_);
    const Eigen::Map<const Vec> p_dot(x.data() + nq + 4, m_);
    const Vector2d r_N(x[2], x[3]);
    const Vector2d v_N(x[nq + 2], x[nq + 3]);
    const double cs = std::cos(phi);
    const double sn = std::sin(phi);
    // Tip r_T = R(phi) [L, w_T], w_T = psi_T . p (MODELS 3.2).
    const double w_T = psi_.dot(p);
    const double w_T_dot = psi_.dot(p_dot);
    const Vector2d r_T(cs * L_ - sn * w_T, sn * L_ + cs * w_T);
    const Vector2d dT_dphi(-cs * w_T - sn * L_, -sn * w_T + cs * L_);  // R [-w_T, L]
    const Vector2d e_n(-sn, cs);                                        // R [0, 1]
    const Vector2d v_T = phi_dot * dT_dphi + w_T_dot * e_n;
    CraneForces f;
    if (!ComputeForces(c_, t, r_T, v_T, x[1], x[nq + 1], r_N, v_N, &f)) return false;
    const double drive = this->drive_->Value(t);
    const double alpha_ddot = DrumAcceleration(c_, drive, f.S, x[nq + 1]);
    if (out != nullptr) {
      FillCommonOutputs(c_, t, x, nq, r_T, f, drive, alpha_ddot, out);
      out->tip_deflection = w_T;
    }
    if (energies != nullptr) {
      const double pp = p.squaredNorm();
      energies->kinetic = 0.5 * ((J_O_ + pp) * phi_dot * phi_dot +
                                 2.0 * phi_dot * h_.dot(p_dot) + p_dot.squaredNorm());
      energies->gravity = c_.g * (S_1_ * sn + cs * d_.dot(p));
      energies->boom_elastic = 0.5 * omega2_.dot(p.cwiseProduct(p));
      AddCommonEnergies(c_, x, nq, f, energies);
    }
    if (xdot == nullptr) return true;
    // Floating-frame equations (MODELS 3.2) with the tip force as generalised forces:
    //   (J_O + p.p) phi'' + h.p'' = -2 phi' p.p' - g (S_1 cos - sin d.p) + F.dr_T/dphi
    //   h phi'' + p''             = phi'^2 p - Omega^2 p - C_p p' - g cos d + psi_T F.R[0,1]
    // solved by the Schur complement of the identity block.
    const double Q_phi = f.F_tip.dot(dT_dphi);
    const double Q_n = f.F_tip.dot(e_n);
    const double r_phi =
        -2.0 * phi_dot * p.dot(p_dot) - c_.g * (S_1_ * cs - sn * d_.dot(p)) + Q_phi;
    r_p_.noalias() = -(C_ * p_dot);
    r_p_ += (phi_dot * phi_dot) * p - omega2_.cwiseProduct(p) - (c_.g * cs) * d_ + Q_n * psi_;
    const double phi_ddot = (r_phi - h_.dot(r_p_)) / (J_O_ + p.squaredNorm() - hh_);
    Eigen::Map<VectorXd>(xdot, nq) = x.segment(nq, nq);
    xdot[nq] = phi_ddot;
    xdot[nq + 1] = alpha_ddot;
    xdot[nq + 2] = f.F_load.x() / c_.m_N;
    xdot[nq + 3] = f.F_load.y() / c_.m_N - c_.g;
    Eigen::Map<Vec>(xdot + nq + 4, m_) = r_p_ - h_ * phi_ddot;
    return true;
  }

  CraneConstants c_;
  int m_ = 0;
  double L_ = 0.0, J_O_ = 0.0, S_1_ = 0.0, hh_ = 0.0;
  Vec h_, d_, psi_, omega2_, r_p_;
  Mat C_;
};

// The full form: the boom is rfe's planar chain with q_chain = [phi, phi_1..phi_n] (the luffing
// angle is theta_0 of rfe 0), foot pin at the origin O, the rope forces as one point force at the
// tip x = L. The crane state keeps [phi, alpha, x_N, y_N, phi_1..phi_n] (then the rates), so the
// chain coordinates are gathered into q_, v_ and the accelerations scattered back.
class FullSystem final : public SystemBase<FullSystem> {
 public:
  FullSystem(const OnshoreCrane& crane, const Drive& drive)
      : SystemBase<FullSystem>(crane, drive),
        c_(crane.impl().constants),
        model_(&crane.impl().model),
        n_(model_->ElementCount()),
        ws_(*model_),
        q_(n_ + 1),
        v_(n_ + 1),
        qdd_(n_ + 1),
        gravity_(0.0, -c_.g) {
    tip_[0].x = model_->Length();
  }

  int StateSize() const override { return 2 * (4 + n_); }

 private:
  friend class SystemBase<FullSystem>;
  bool Evaluate(double t, Eigen::Ref<const VectorXd> x, double* xdot, CraneOutputs* out,
                CraneEnergies* energies) {
    const int nq = 4 + n_;
    q_[0] = x[0];
    v_[0] = x[nq];
    q_.tail(n_) = x.segment(4, n_);
    v_.tail(n_) = x.segment(nq + 4, n_);
    rfe::ChainKinematics(*model_, Vector2d::Zero(), q_, v_, ws_);
    const Vector2d r_T = ws_.joint[n_ + 1];  // = ChainPointPosition(x = L)
    const Vector2d v_T = ws_.joint_velocity[n_ + 1];
    CraneForces f;
    if (!ComputeForces(c_, t, r_T, v_T, x[1], x[nq + 1], Vector2d(x[2], x[3]),
                       Vector2d(x[nq + 2], x[nq + 3]), &f)) {
      return false;
    }
    const double drive = drive_->Value(t);
    const double alpha_ddot = DrumAcceleration(c_, drive, f.S, x[nq + 1]);
    if (out != nullptr) {
      FillCommonOutputs(c_, t, x, nq, r_T, f, drive, alpha_ddot, out);
      // Transverse tip displacement in the frame of rfe 0 (rotated by phi).
      out->tip_deflection = -std::sin(x[0]) * r_T.x() + std::cos(x[0]) * r_T.y();
    }
    if (energies != nullptr) {
      // Elastic part alone: the chain's potential without gravity (1/2 sum c_k phi_k^2).
      const double elastic =
          rfe::ChainPotentialEnergy(*model_, ws_, Vector2d::Zero(), q_, Vector2d::Zero());
      energies->kinetic = rfe::ChainKineticEnergy(*model_, ws_, q_, v_);
      energies->gravity =
          rfe::ChainPotentialEnergy(*model_, ws_, Vector2d::Zero(), q_, gravity_) - elastic;
      energies->boom_elastic = elastic;
      AddCommonEnergies(c_, x, nq, f, energies);
    }
    if (xdot == nullptr) return true;
    tip_[0].force = f.F_tip;
    // ws_ holds the angles of q_ (from ChainKinematics, or the energy functions on the same q_):
    // the articulated-body pass reuses their cos and sin.
    rfe::ChainForwardDynamicsAfterKinematics(*model_, ws_, q_, v_, gravity_, tip_, no_torque_,
                                             qdd_);
    Eigen::Map<VectorXd>(xdot, nq) = x.segment(nq, nq);
    xdot[nq] = qdd_[0];
    xdot[nq + 1] = alpha_ddot;
    xdot[nq + 2] = f.F_load.x() / c_.m_N;
    xdot[nq + 3] = f.F_load.y() / c_.m_N - c_.g;
    Eigen::Map<VectorXd>(xdot + nq + 4, n_) = qdd_.tail(n_);
    return true;
  }

  CraneConstants c_;
  const rfe::RfeModel* model_;
  int n_;
  rfe::PlanarChainWorkspace ws_;
  VectorXd q_, v_, qdd_;                  // rad, rad/s, rad/s^2: chain coordinates (n + 1)
  VectorXd no_torque_;                    // empty: no joint torques beyond the sdes'
  Vector2d gravity_;                      // m/s^2, (0, -g)
  std::array<rfe::PointForce, 1> tip_;   // N, the rope forces on the tip
};

}  // namespace

std::unique_ptr<OnshoreSystem> MakeOnshoreSystem(const OnshoreCrane& crane, const Drive& drive) {
  if (crane.Options().form == BoomForm::kFull) return std::make_unique<FullSystem>(crane, drive);
  switch (crane.impl().basis.modes) {
    case 0: return std::make_unique<ReducedSystem<0>>(crane, drive);
    case 1: return std::make_unique<ReducedSystem<1>>(crane, drive);
    case 2: return std::make_unique<ReducedSystem<2>>(crane, drive);
    case 3: return std::make_unique<ReducedSystem<3>>(crane, drive);
    case 4: return std::make_unique<ReducedSystem<4>>(crane, drive);
    case 5: return std::make_unique<ReducedSystem<5>>(crane, drive);
    case 6: return std::make_unique<ReducedSystem<6>>(crane, drive);
    default: return std::make_unique<ReducedSystem<Eigen::Dynamic>>(crane, drive);
  }
}

}  // namespace rfekit::crane::internal
