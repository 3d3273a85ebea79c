// The right-hand side of the onshore crane, written once for every boom form against
// crane::PlanarBoomBody (docs/onshore-crane.md): the luffing and hoist ropes act at the boom tip,
// the drum turns under the drive, the load hangs on the rope or rests on the heaving deck.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>

#include <Eigen/Core>

#include "crane/grid_sincos.h"
#include "crane/kept_derivative.h"
#include "crane/onshore/onshore_model.h"
#include "crane/reduced_boom.h"

namespace rfekit::crane::onshore {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

constexpr double kNoTime = std::numeric_limits<double>::quiet_NaN();

// Body: the boom's concrete class (ReducedBoom<M>, whose calls then inline into the right-hand
// side) or PlanarBoomBody (the full form, through its virtual interface).
template <class Body>
class OnshoreSystem final : public System {
  // The reduced forms (ReducedBoom<M>). The full form keeps every operation of the reference
  // (CVODE's adaptive steps move with the last bit).
  static constexpr bool kReduced = !std::is_same_v<Body, PlanarBoomBody>;
  // RK4 (the reduced forms) asks for the derivative where the outputs were just computed; CVODE
  // (the full form) does not, and there the copy would only cost.
  static constexpr bool kFuseOutputs = kReduced;

 public:
  OnshoreSystem(const OnshoreModel& model, std::unique_ptr<Body> boom)
      : model_(&model),
        p_(model.parts()),
        boom_(std::move(boom)),
        nq_(model.CoordinateCount()),
        newton_(nq_, model.Boom().DeformationCount(), true),
        inv_m_N_(1.0 / model.parts().m_N),
        inv_J_b_(1.0 / model.parts().winch.inertia) {}

  int StateSize() const override { return 2 * nq_; }
  std::string StateName(int i) const override { return model_->StateName(i); }
  std::string DomainMessage() const override {
    return "the hoist rope was wound up completely (l_u <= 0)";
  }
  void StartState(Eigen::Ref<VectorXd> x) override { x = model_->InitialState(); }
  void SetDrives(std::span<const optim::DriveFunction> drives) override {
    drives_ = drives;
    cursor_ = 0;
    time_ = kNoTime;  // the drive's value at time_ is stale
    kept_.Forget();
  }
  // The outputs of an accepted step are asked for at the point where RK4's next step starts:
  // Outputs computes the derivative there too, and Derivative reuses it (one evaluation of five
  // per step saved; the result is bit for bit the one Derivative computes).
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
    if (kFuseOutputs && kept_.Reuse(t, x.data(), xdot.data())) return true;
    return Evaluate(t, x, xdot.data(), nullptr, nullptr);
  }
  bool Outputs(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    if constexpr (!kFuseOutputs) return Evaluate(t, x, nullptr, values.data(), nullptr);
    kept_.Forget();
    if (!Evaluate(t, x, kept_.Slot(), values.data(), nullptr)) return false;
    kept_.Keep(t, x.data());
    return true;
  }
  void Energies(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    Evaluate(t, x, nullptr, nullptr, values.data());
  }
  // The full boom's O(n) Newton block for CVODE's Krylov solver (crane/boom.h).
  bool HasPreconditioner() const override { return boom_->HasNewtonSolver(); }
  bool PreconditionerSetup(double /*t*/, Eigen::Ref<const VectorXd> x, double gamma) override {
    boom_->SetState(x[0], x[nq_], x.data() + 4, x.data() + nq_ + 4);
    return newton_.Setup(*boom_, gamma);
  }
  bool PreconditionerSolve(Eigen::Ref<const VectorXd> r, Eigen::Ref<VectorXd> z) override {
    newton_.Solve(*boom_, r, z);
    return true;
  }

 private:
  // Computes what is asked for (null pointers: not asked for). q = [phi, alpha, x_N, y_N, boom
  // deformation], x = [q, q'].
  bool Evaluate(double t, Eigen::Ref<const VectorXd> x, double* xdot, double* y, double* e) {
    const int nq = nq_;
    // What depends on t alone (the deck's heave and the drive) is kept for the next call: RK4's
    // two middle stages share their time, and so do a step's last stage and the outputs and
    // first stage of the next step (two evaluations of it per step instead of five).
    if (!(t == time_)) {
      time_ = t;
      // The deck's heave (15), y_d = mean + r_d sin(omega t + beta). The reduced forms take the
      // sine and cosine from the nearest grid angle's (crane/grid_sincos.h); the full form keeps
      // libm's, so that CVODE's adaptive steps, which a change in the last bit can move, stay
      // those of the reference.
      const Heave& deck = p_.deck;
      if constexpr (std::is_same_v<Body, PlanarBoomBody>) {
        y_d_ = deck.Position(t);
        y_d_dot_ = deck.Velocity(t);
      } else {
        double sin_phase = 0.0, cos_phase = 1.0;
        deck_sincos_.Evaluate(deck.frequency * t + deck.phase, &sin_phase, &cos_phase);
        y_d_ = deck.mean + deck.amplitude * sin_phase;
        y_d_dot_ = deck.amplitude * deck.frequency * cos_phase;
      }
      drive_ = drives_.empty() ? 0.0 : p_.drive_scale * drives_.front().Value(t, &cursor_);
    }
    boom_->SetState(x[0], x[nq], x.data() + 4, x.data() + nq + 4);
    const Vector2d& r_T = boom_->TipPosition();
    const Vector2d& v_T = boom_->TipVelocity();
    const Vector2d r_N(x[2], x[3]);
    const Vector2d v_N(x[nq + 2], x[nq + 3]);
    // Luffing rope P_L - T, hoist rope D -> T -> N, deck (15) and its contact with the load.
    const LinkState luffing = EvaluateLink(p_.luffing, r_T, v_T);
    HoistRopeState rope;
    if (!EvaluateHoistRope(p_.hoist, r_T, v_T, x[1], x[nq + 1], r_N, v_N, &rope)) return false;
    const double y_d = y_d_;
    const double y_d_dot = y_d_dot_;
    const ContactForces contact = EvaluateContact(p_.contact, y_d, y_d_dot, r_N, v_N);
    const Vector2d F_load = Vector2d(contact.friction, contact.normal) + rope.force_on_load;
    const double drive = drive_;
    // The reduced forms multiply by 1/J_b (the division cost the m = 3 lift 2 %: docs/
    // benchmarks.md, session 11); the full form keeps the reference's division.
    const double alpha_ddot = kReduced
                                  ? p_.winch.Acceleration(drive, rope.tension, x[nq + 1], inv_J_b_)
                                  : p_.winch.Acceleration(drive, rope.tension, x[nq + 1]);

    if (y != nullptr) {
      const double alpha_dot = x[nq + 1];
      y[kPhi] = x[0];
      y[kPhiDot] = x[nq];
      y[kAlpha] = x[1];
      y[kAlphaDot] = alpha_dot;
      y[kAlphaDdot] = alpha_ddot;
      y[kXN] = x[2];
      y[kYN] = x[3];
      y[kXNDot] = x[nq + 2];
      y[kYNDot] = x[nq + 3];
      y[kXT] = r_T.x();
      y[kYT] = r_T.y();
      y[kYD] = y_d;
      y[kYDDot] = y_d_dot;
      y[kRopeForce] = rope.tension;
      y[kRopeElongation] = rope.elongation;
      y[kRopeElongationRate] = rope.elongation_rate;
      y[kRopeStiffness] = rope.stiffness;
      y[kRopeUnstretched] = rope.unstretched;
      y[kElongationRatio] = rope.stiffness * rope.elongation / (p_.m_N * p_.g);
      y[kRopeSpeed] = p_.winch.radius * alpha_dot;
      y[kLuffingForce] = luffing.tension;
      y[kContactForce] = contact.normal;
      y[kFrictionForce] = contact.friction;
      y[kTorque] = p_.winch.Torque(drive, rope.tension, alpha_dot);
      y[kTipDeflection] = boom_->TipDeflection();
      // Powers for energy balances: of the drive on the drum (M alpha'), of the moving deck on
      // the contact spring (F_c y_d'), and of the change of the rope stiffness with the paid-out
      // length (1/2 dl^2 dk_r/dt, dk_r/dt = EA r_b alpha' / l_u^2).
      y[kDrivePower] = y[kTorque] * alpha_dot;
      y[kDeckPower] = contact.normal * y_d_dot;
      y[kRopeStiffnessPower] = rope.elongation > 0.0
                                   ? 0.5 * rope.elongation * rope.elongation * p_.hoist.EA *
                                         p_.hoist.drum_radius * alpha_dot /
                                         (rope.unstretched * rope.unstretched)
                                   : 0.0;
    }
    if (e != nullptr) {
      // Potentials: gravity (y up, foot pin at the origin), boom elastic, luffing rope
      // 1/2 k_L max(0, l_L - l_L0)^2, hoist rope 1/2 k_r max(0, dl)^2 with the current k_r,
      // deck contact 1/2 k_c max(0, y_d - y_N)^2.
      const BoomEnergies boom = boom_->Energies();
      e[kKinetic] = boom.kinetic + (0.5 * p_.winch.inertia * x[nq + 1] * x[nq + 1] +
                                    0.5 * p_.m_N * (x[nq + 2] * x[nq + 2] + x[nq + 3] * x[nq + 3]));
      e[kGravity] = boom.gravity + p_.m_N * p_.g * x[3];
      e[kBoomElastic] = boom.elastic;
      const double sL = std::max(0.0, luffing.length - p_.luffing.unstretched);
      e[kLuffingRope] = 0.5 * p_.luffing.stiffness * sL * sL;
      const double dl = std::max(0.0, rope.elongation);
      e[kHoistRope] = 0.5 * rope.stiffness * dl * dl;
      const double delta = std::max(0.0, y_d - x[3]);
      e[kContact] = 0.5 * p_.contact.stiffness * delta * delta;
    }
    if (xdot == nullptr) return true;
    const double* rates = x.data() + nq;
    for (int i = 0; i < nq; ++i) xdot[i] = rates[i];
    if constexpr (kReduced) {
      // The reduced forms: the tip force's generalised forces from the two tensions, along
      // directions whose projections depend on the positions alone (ReducedBoom::TipProjection).
      Vector2d Q = luffing.tension * boom_->TipProjection(luffing.direction);
      Q += rope.tension * boom_->TipProjection(rope.sheave_direction);
      xdot[nq] = boom_->AccelerationsUnderTipLoad(Q, xdot + nq + 4);
    } else {
      xdot[nq] = boom_->Accelerations(luffing.force + rope.force_on_sheave, xdot + nq + 4);
    }
    xdot[nq + 1] = alpha_ddot;
    if constexpr (kReduced) {  // the reduced forms: a multiplication
      xdot[nq + 2] = F_load.x() * inv_m_N_;
      xdot[nq + 3] = F_load.y() * inv_m_N_ - p_.g;
    } else {  // the full form: bit for bit the reference's (CVODE's steps move with the last bit)
      xdot[nq + 2] = F_load.x() / p_.m_N;
      xdot[nq + 3] = F_load.y() / p_.m_N - p_.g;
    }
    return true;
  }

  const OnshoreModel* model_;
  const OnshoreModel::Parts& p_;
  std::unique_ptr<Body> boom_;
  int nq_;
  BoomNewtonPreconditioner newton_;
  double inv_m_N_;  // 1/kg: a multiplication instead of a division per right-hand side
  double inv_J_b_;  // 1/(kg m^2): the same for the drum's inertia
  std::span<const optim::DriveFunction> drives_;
  int cursor_ = 0;  // interval search hint of the drive function
  // The values at time_ of what depends on t alone: the deck (m, m/s) and the drive (SI).
  double time_ = kNoTime, y_d_ = 0.0, y_d_dot_ = 0.0, drive_ = 0.0;
  GridSinCos deck_sincos_;
  KeptDerivative kept_{2 * nq_};  // the derivative at the last Outputs call
};

}  // namespace

std::unique_ptr<System> OnshoreModel::MakeSystem() const {
  return MakeFormSystem<OnshoreSystem>(*this, boom_, parts_.g);
}

}  // namespace rfekit::crane::onshore
