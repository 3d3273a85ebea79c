// The right-hand side of the A-frame crane, written once for every boom form against
// crane::PlanarBoomBody (docs/aframe-crane.md): the vessel carries the hinge and the winch, the
// cylinders prescribe the A-frame's angle, the winch the drum's, the rope runs from the drum over
// the sheave at the A-frame's top to the load.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/Core>

#include "crane/aframe/aframe_model.h"
#include "crane/grid_sincos.h"
#include "crane/kept_derivative.h"
#include "crane/reduced_boom.h"

namespace rfekit::crane::aframe {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

// Body: the boom's concrete class (ReducedBoom<M>, whose calls then inline into the right-hand
// side) or PlanarBoomBody (the full form, through its virtual interface).
template <class Body>
class AFrameSystem final : public System {
 public:
  AFrameSystem(const AFrameModel& model, std::unique_ptr<Body> boom)
      : model_(&model),
        p_(model.parts()),
        boom_(std::move(boom)),
        nq_(model.CoordinateCount()),
        n_def_(model.Boom().DeformationCount()),
        newton_(nq_, n_def_, false) {}

  int StateSize() const override { return 2 * nq_; }
  std::string StateName(int i) const override { return model_->StateName(i); }
  std::string DomainMessage() const override {
    return "the rope was wound up completely (l_u <= 0)";
  }
  void SetDrives(std::span<const optim::DriveFunction> drives) override {
    drives_ = drives;
    kept_.Forget();
    vessel_time_ = std::numeric_limits<double>::quiet_NaN();  // drive_ is stale
  }

  // With free initial rates the drives set gamma'(0) and alpha'(0), and the load starts with the
  // rope's end: the sheave's velocity plus the rate at which the free rope lengthens.
  void StartState(Eigen::Ref<VectorXd> x) override {
    x = model_->InitialState();
    if (!p_.free_rates || drives_.size() < 4) return;
    const double gamma_rate = drives_[2].Value(0.0);
    const double alpha_rate = drives_[3].Value(0.0);
    x[nq_] = gamma_rate;
    x[nq_ + 1] = alpha_rate;
    const VesselMotion::State v = p_.vessel.At(0.0);
    const PointMotion hinge = VesselPoint(v, p_.hinge);
    const PointMotion drum = VesselPoint(v, p_.drum);
    boom_->SetBase({hinge.position, hinge.velocity, hinge.acceleration});
    vessel_time_ = std::numeric_limits<double>::quiet_NaN();  // the base above is t = 0's
    boom_->SetState(FrameAngle(v.theta, x[0]), v.theta_dot - gamma_rate, x.data() + 4,
                    x.data() + nq_ + 4);
    const Vector2d& sheave = boom_->TipPosition();
    const Vector2d e_ws = (sheave - drum.position).normalized();
    const Vector2d e_sn = (Vector2d(x[2], x[3]) - sheave).normalized();
    const double free_rate =
        -p_.rope.drum_radius * alpha_rate - e_ws.dot(boom_->TipVelocity() - drum.velocity);
    const Vector2d v_load = boom_->TipVelocity() + free_rate * e_sn;
    x[nq_ + 2] = v_load.x();
    x[nq_ + 3] = v_load.y();
  }

  // The outputs of an accepted step are asked for at the point where RK4's next step starts:
  // Outputs computes the derivative there too, and Derivative reuses it (one evaluation of five
  // per step saved).
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
    if (kept_.Reuse(t, x.data(), xdot.data())) return true;
    return Evaluate(t, x, xdot.data(), nullptr, nullptr);
  }
  bool Outputs(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    kept_.Forget();
    if (!Evaluate(t, x, kept_.Slot(), values.data(), nullptr)) return false;
    kept_.Keep(t, x.data());
    return true;
  }
  void Energies(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> values) override {
    Evaluate(t, x, nullptr, nullptr, values.data());
  }
  // The full boom's O(n) Newton block for CVODE's Krylov solver (crane/boom.h), the frame angle
  // held (prescribed by the cylinders). The block depends on the relative sde angles alone, so
  // the frame angle passed here needs no vessel motion.
  bool HasPreconditioner() const override { return boom_->HasNewtonSolver(); }
  bool PreconditionerSetup(double /*t*/, Eigen::Ref<const VectorXd> x, double gamma) override {
    boom_->SetState(x[0], 0.0, x.data() + 4, x.data() + nq_ + 4);
    return newton_.Setup(*boom_, gamma);
  }
  bool PreconditionerSolve(Eigen::Ref<const VectorXd> r, Eigen::Ref<VectorXd> z) override {
    newton_.Solve(*boom_, r, z);
    return true;
  }

 private:
  double Drive(int k, double t) const {
    return drives_.empty() ? 0.0 : drives_[static_cast<size_t>(k)].Value(t, &cursor_[k]);
  }

  bool Evaluate(double t, Eigen::Ref<const VectorXd> x, double* xdot, double* y, double* e) {
    const int nq = nq_;
    // The vessel's kinematics depend on t alone: RK4's middle stages and a step's last and the
    // next step's first stage share their times.
    if (t != vessel_time_) {
      vessel_time_ = t;
      vessel_ = p_.vessel.At(t, &wt_sincos_, &pitch_sincos_);
      hinge_ = VesselPoint(vessel_, p_.hinge);
      drum_ = VesselPoint(vessel_, p_.drum);
      // The boom keeps its base: set once per time, apart from the reads of the right-hand side
      // (a vector read right after the copy's scalar stores would stall).
      boom_->SetBase({hinge_.position, hinge_.velocity, hinge_.acceleration});
      drive_[0] = Drive(0, t);  // the drives depend on t alone too
      drive_[1] = Drive(1, t);
    }
    const VesselMotion::State& v = vessel_;
    const PointMotion& drum = drum_;
    const double gamma_ddot = drive_[0];
    const double alpha_ddot = drive_[1];
    // The A-frame's frame angle (from the crane's x axis) and its rates.
    const double theta = FrameAngle(v.theta, x[0]);
    const double theta_dot = v.theta_dot - x[nq];
    const double theta_ddot = v.theta_ddot - gamma_ddot;
    boom_->SetState(theta, theta_dot, x.data() + 4, x.data() + nq + 4);
    const Vector2d& r_S = boom_->TipPosition();
    const Vector2d& v_S = boom_->TipVelocity();
    const Vector2d r_N(x[2], x[3]);
    const Vector2d v_N(x[nq + 2], x[nq + 3]);
    HoistRopeState rope;
    if (!EvaluateHoistRope(p_.rope, drum.position, drum.velocity, r_S, v_S, x[1], x[nq + 1], r_N,
                           v_N, &rope)) {
      return false;
    }
    const Vector2d F_load = rope.force_on_load - p_.drag * v_N;
    double moment = 0.0;
    // The rigid A-frame has no deformation to integrate: its moment is an output only.
    if (y != nullptr || (xdot != nullptr && n_def_ > 0)) {
      // The deformation's accelerations and the cylinders' moment (rigid: the whole moment of
      // the A-frame's inertia, weight and rope force about the hinge).
      moment = boom_->PrescribedAccelerations(theta_ddot, rope.force_on_sheave,
                                              xdot != nullptr ? xdot + nq + 4 : scratch_.data());
    }
    if (y != nullptr) {
      // The drum turns with the vessel: its absolute angular acceleration is alpha'' + theta_v''.
      const double torque = p_.winch.Torque(alpha_ddot + v.theta_ddot, rope.tension, x[nq + 1]);
      const Vector2d d = r_N - model_->Equilibrium().load;
      y[kGamma] = x[0];
      y[kGammaDot] = x[nq];
      y[kGammaDdot] = gamma_ddot;
      y[kAlpha] = x[1];
      y[kAlphaDot] = x[nq + 1];
      y[kAlphaDdot] = alpha_ddot;
      y[kRopeSpeed] = p_.rope.drum_radius * x[nq + 1];
      y[kXN] = r_N.x();
      y[kZN] = r_N.y();
      y[kXNDot] = v_N.x();
      y[kZNDot] = v_N.y();
      y[kDxN] = d.x();
      y[kDzN] = d.y();
      y[kDisplacement] = d.norm();
      y[kXS] = r_S.x();
      y[kZS] = r_S.y();
      y[kZV] = v.z;
      y[kThetaV] = v.theta;
      y[kRopeForce] = rope.tension;
      y[kRopeElongation] = rope.elongation;
      y[kRopeUnstretched] = rope.unstretched;
      y[kTorque] = torque;
      // The boom body returns the moment on the boom frame's angle theta = pi/2 + theta_v - gamma;
      // the cylinders' moment in the sense of gamma is its opposite.
      y[kFrameMoment] = -moment;
      y[kTipDeflection] = boom_->TipDeflection();
    }
    if (e != nullptr) {
      const BoomEnergies boom = boom_->Energies();
      const double spin = x[nq + 1] + v.theta_dot;  // the drum's absolute angular speed
      e[kKinetic] = boom.kinetic + 0.5 * p_.winch.inertia * spin * spin + 0.5 * p_.m_N * v_N.squaredNorm();
      e[kGravity] = boom.gravity + p_.m_N * p_.g * r_N.y();
      e[kBoomElastic] = boom.elastic;
      const double dl = std::max(0.0, rope.elongation);
      e[kRope] = 0.5 * rope.stiffness * dl * dl;
    }
    if (xdot == nullptr) return true;
    Eigen::Map<VectorXd>(xdot, nq) = x.segment(nq, nq);
    xdot[nq] = gamma_ddot;
    xdot[nq + 1] = alpha_ddot;
    xdot[nq + 2] = F_load.x() / p_.m_N;
    xdot[nq + 3] = F_load.y() / p_.m_N - p_.g;
    return true;
  }

  const AFrameModel* model_;
  const AFrameModel::Parts& p_;
  std::unique_ptr<Body> boom_;
  int nq_, n_def_;
  BoomNewtonPreconditioner newton_;
  std::span<const optim::DriveFunction> drives_;
  mutable int cursor_[4] = {0, 0, 0, 0};  // interval search hints of the drive functions
  double vessel_time_ = std::numeric_limits<double>::quiet_NaN();  // of the cached kinematics
  double drive_[2] = {0.0, 0.0};  // gamma'' and alpha'' (rad/s^2) at vessel_time_
  GridSinCos wt_sincos_, pitch_sincos_;  // of w t and of the pitch angle (crane/grid_sincos.h)
  KeptDerivative kept_{2 * nq_};  // the derivative at the last Outputs call
  VesselMotion::State vessel_;
  PointMotion hinge_, drum_;
  VectorXd scratch_ = VectorXd::Zero(std::max(1, n_def_));  // deformation accelerations (outputs)
};

}  // namespace

std::unique_ptr<System> AFrameModel::MakeSystem() const {
  return MakeFormSystem<AFrameSystem>(*this, Boom(), parts().g);
}

}  // namespace rfekit::crane::aframe
