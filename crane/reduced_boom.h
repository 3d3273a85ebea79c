#pragma once
// The reduced boom behind PlanarBoomBody: rigid (m = 0) or floating-frame modal (m modes;
// docs/rfe-model.md sec. 6 and docs/onshore-crane.md), templated on the number of modes so that
// m <= 6 runs on fixed-size Eigen types. In a header so that a crane's right-hand side can hold
// the concrete ReducedBoom<M> (a final class) and have its calls inlined instead of dispatched
// (crane/onshore/onshore_system.cpp); MakePlanarBoomBody (crane/boom.h) hands out the same class.

#include <cmath>
#include <functional>
#include <memory>
#include <utility>

#include <Eigen/Core>

#include "crane/boom.h"
#include "crane/crane_model.h"
#include "crane/grid_sincos.h"

namespace rfekit::crane {

// Floating-frame modal boom (m = 0: rigid). Kinematics: tip r_T = R(theta) [L, w_T],
// w_T = psi_T . p. Equations (Schur complement of the identity block):
//   (J_O + p.p) theta'' + h.p'' = -2 theta' p.p' - g (S_1 cos - sin d.p) + F.dr_T/dtheta
//   h theta'' + p''             = theta'^2 p - Omega^2 p - C_p p' - g cos d + psi_T F.R[0,1]
template <int M>
class ReducedBoom final : public PlanarBoomBody {
 public:
  using Vector2d = Eigen::Vector2d;
  using VectorXd = Eigen::VectorXd;
  using Vec = Eigen::Matrix<double, M, 1>;
  using Mat = Eigen::Matrix<double, M, M>;

  ReducedBoom(const BoomModel& model, double gravity)
      : PlanarBoomBody(model.basis.modes), basis_(&model.basis), g_(gravity) {
    const modal::ModalBasis& b = model.basis;
    gravity_ = Vector2d(0.0, -gravity);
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
    h_psi_ = h_.dot(psi_);
    mass_ = b.mass;
    r_p_.resize(m_);
  }

  [[gnu::always_inline]] void SetState(double theta, double theta_dot, const double* q, const double* q_dot) override {
    q_ = q;
    q_dot_ = q_dot;
    theta_dot_ = theta_dot;
    const Eigen::Map<const Vec> p(q, m_);
    const Eigen::Map<const Vec> p_dot(q_dot, m_);
    // theta changes little between calls: its sin and cos from a grid point's (no libm call).
    // The two unit vectors of the boom frame, R [1, 0] and R [0, 1], and what is built from them
    // with whole-vector operations, so that each is kept as one 16-byte vector: a vector read
    // right after two scalar stores would wait for them (a store-forwarding stall on the
    // right-hand side's critical path).
    Vector2d e_a, e_n;
    sincos_.Evaluate(theta, &e_a, &e_n);
    cs_ = e_a.x();
    sn_ = e_a.y();
    w_T_ = psi_.dot(p);
    const double w_T_dot = psi_.dot(p_dot);
    const Vector2d dT = L_ * e_n - w_T_ * e_a;  // R [-w_T, L]
    tip_position_ = L_ * e_a + w_T_ * e_n;      // R [L, w_T]
    e_n_ = e_n;
    // The rows of [dr_T/dtheta, e_n]^T by column, for TipProjection.
    projection_x_ = Vector2d(dT.x(), e_n.x());
    projection_y_ = Vector2d(dT.y(), e_n.y());
    tip_velocity_ = theta_dot * dT + w_T_dot * e_n;
    if (moving_base_) {
      tip_position_ += base_.position;
      tip_velocity_ += base_.velocity;
    }
  }

  double TipDeflection() const override { return w_T_; }

  [[gnu::always_inline]] double Accelerations(const Vector2d& tip_force, double* q_ddot) override {
    return AccelerationsUnderTipLoad(TipProjection(tip_force), q_ddot);
  }

  // After SetState: the generalised forces Q = (Q_theta, Q_n) = (F . dr_T/dtheta, F . e_n) of a
  // tip force F. Linear in F: a crane whose tip force is a sum of tensions along known directions,
  // F = sum S_i d_i, takes Q = sum S_i TipProjection(d_i) with the projections computed from the
  // positions alone, and the tensions, known last, pass through two operations to Q.
  [[gnu::always_inline]] Vector2d TipProjection(const Vector2d& force) const {
    Vector2d q = force.x() * projection_x_;
    q += force.y() * projection_y_;
    return q;
  }

  // Accelerations(F) for the F whose TipProjection is Q.
  [[gnu::always_inline]] double AccelerationsUnderTipLoad(const Vector2d& Q, double* q_ddot) {
    const Eigen::Map<const Vec> p(q_, m_);
    if (moving_base_) {
      const double r_theta = GeneralisedForces(Q);
      const double theta_ddot = (r_theta - h_.dot(r_p_)) / (J_O_ + p.squaredNorm() - hh_);
      Eigen::Map<Vec>(q_ddot, m_) = r_p_ - h_ * theta_ddot;
      return theta_ddot;
    }
    const Eigen::Map<const Vec> p_dot(q_dot_, m_);
    // The state's part of r_theta and r_p and the tip force's part (Q_theta, Q_n psi_T) kept
    // apart, and 1/den ahead:
    //   theta'' = a0 + Q_theta / den - Q_n h.psi_T / den,  a0 = (r0_theta - h.r0_p) / den,
    //   p''     = r0_p + Q_n psi_T - h theta''
    //           = (r0_p - h a0) + Q_n (psi_T + h h.psi_T / den) - Q_theta h / den,
    // so that from Q on, theta'' and p'' are two products and a sum each, apart.
    const double inv_den = 1.0 / (J_O_ + p.squaredNorm() - hh_);
    const double r0_theta = -2.0 * theta_dot_ * p.dot(p_dot) - g_ * (S_1_ * cs_ - sn_ * d_.dot(p));
    r_p_.noalias() = -(C_ * p_dot);
    r_p_ += (theta_dot_ * theta_dot_) * p - omega2_.cwiseProduct(p) - (g_ * cs_) * d_;
    const double a0 = (r0_theta - h_.dot(r_p_)) * inv_den;
    const double c_n = h_psi_ * inv_den;
    const double Q_theta = Q.x();
    const double Q_n = Q.y();
    // One expression, evaluated element by element: no temporaries (none allocated for m > 6).
    Eigen::Map<Vec>(q_ddot, m_) =
        (r_p_ - h_ * a0) + (Q_n * (psi_ + h_ * c_n) - Q_theta * (h_ * inv_den));
    return a0 + (Q_theta * inv_den - Q_n * c_n);
  }

  // The angle prescribed: p'' = r_p - h theta''; the drive's moment closes the theta equation
  // (J_O + p.p) theta'' + h.p'' = r_theta + M.
  [[gnu::always_inline]] double PrescribedAccelerations(double theta_ddot,
                                                        const Vector2d& tip_force,
                                                        double* q_ddot) override {
    const Eigen::Map<const Vec> p(q_, m_);
    const double r_theta = GeneralisedForces(TipProjection(tip_force));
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
  // field f = g - a_foot acts on every mass, under the tip force F of TipProjection Q: returns
  // r_theta and fills r_p_,
  //   r_theta = -2 theta' p.p' + f . d(first moment)/dtheta + F . dr_T/dtheta,
  //   r_p     = theta'^2 p - Omega^2 p - C_p p' + (f . e_n) d + (F . e_n) psi_T.
  [[gnu::always_inline]] double GeneralisedForces(const Vector2d& Q) {
    const Eigen::Map<const Vec> p(q_, m_);
    const Eigen::Map<const Vec> p_dot(q_dot_, m_);
    // gravity_ kept as a vector: (0, -g) built here from scalars would be read back as a vector
    // right after two scalar stores (a store-forwarding stall).
    const Vector2d f = moving_base_ ? Vector2d(gravity_ - base_.acceleration) : gravity_;
    const double dp = d_.dot(p);
    const double field_theta = f.x() * (-sn_ * S_1_ - cs_ * dp) + f.y() * (cs_ * S_1_ - sn_ * dp);
    r_p_.noalias() = -(C_ * p_dot);
    r_p_ +=
        (theta_dot_ * theta_dot_) * p - omega2_.cwiseProduct(p) + f.dot(e_n_) * d_ + Q.y() * psi_;
    return -2.0 * theta_dot_ * p.dot(p_dot) + field_theta + Q.x();
  }

  const modal::ModalBasis* basis_;
  double g_;
  Vector2d gravity_ = Vector2d::Zero();  // m/s^2, (0, -g)
  int m_ = 0;
  double L_ = 0.0, J_O_ = 0.0, S_1_ = 0.0, hh_ = 0.0, h_psi_ = 0.0, mass_ = 0.0;
  Vec h_, d_, psi_, omega2_, r_p_;
  Mat C_;
  // State of the last SetState.
  const double* q_ = nullptr;
  const double* q_dot_ = nullptr;
  double theta_dot_ = 0.0, cs_ = 1.0, sn_ = 0.0, w_T_ = 0.0;
  Vector2d e_n_ = Vector2d::Zero();
  Vector2d projection_x_ = Vector2d::Zero(), projection_y_ = Vector2d::Zero();
  GridSinCos sincos_;
};

// The largest mode count with a fixed-size ReducedBoom<M>; more modes run on ReducedBoom<Dynamic>.
inline constexpr int kMaxFixedModes = 6;

// Calls `fixed.template operator()<M>()` with M = `modes` as a compile-time constant when
// 0 <= modes <= kMaxFixedModes, else `other()`, and returns what it returns: the one place that
// turns a model's mode count into ReducedBoom<M> (a crane's MakeSystem, MakePlanarBoomBody).
template <class Fixed, class Other>
auto WithFixedModes(int modes, Fixed&& fixed, Other&& other) {
  return [&]<int... M>(std::integer_sequence<int, M...>) {
    decltype(other()) result{};
    const bool found = ((modes == M && (result = fixed.template operator()<M>(), true)) || ...);
    return found ? std::move(result) : other();
  }(std::make_integer_sequence<int, kMaxFixedModes + 1>{});
}

// A crane kind's System on its boom's form: Kind<ReducedBoom<M>> (the boom's calls inlined into
// the kind's right-hand side) for the rigid and modal forms with up to kMaxFixedModes modes,
// Kind<PlanarBoomBody> for the full form and more modes. Kind<Body> is constructed from
// (model, std::unique_ptr<Body>); a kind's MakeSystem is this one call.
template <template <class> class Kind, class Model>
std::unique_ptr<System> MakeFormSystem(const Model& model, const BoomModel& boom, double gravity) {
  const auto planar = [&]() -> std::unique_ptr<System> {
    return std::make_unique<Kind<PlanarBoomBody>>(model, MakePlanarBoomBody(boom, gravity));
  };
  if (boom.form == BoomForm::kFull) return planar();
  return WithFixedModes(
      boom.basis.modes,
      [&]<int M>() -> std::unique_ptr<System> {
        return std::make_unique<Kind<ReducedBoom<M>>>(
            model, std::make_unique<ReducedBoom<M>>(boom, gravity));
      },
      planar);
}

}  // namespace rfekit::crane
