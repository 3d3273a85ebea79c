#pragma once
// The boom as every crane kind sees it, in any of its forms (docs/architecture.md; the equations in
// docs/rfe-model.md and docs/onshore-crane.md):
//
//   BoomModel       constant: the RFE discretisation of the model file's [boom] and, for the
//                   modal form, its modal basis (m clamped modes with the floating-frame coupling
//                   constants). One per CraneModel.
//   PlanarBoomBody  per System (owns its workspace): the boom's kinematics at a configuration
//                   (the tip: where sheave and ropes act), its forward dynamics under the force the
//                   crane applies at the tip and gravity, its energies and its static forces.
//
// The boom's frame is pinned at the foot, at the origin of the crane's frame, and turned by the
// angle theta (rad, from the horizontal x axis, counter-clockwise; the onshore luffing angle
// phi). Its coordinates are theta plus the deformation coordinates: none (rigid), the modal
// coordinates p_1..p_m (modal), or the relative sde rotations phi_1..phi_n (full). The crane
// assembly (ropes, drum, load) is written once against this interface and works on every form,
// which is what makes the verification of a reduced optimum on the full model one call.
//
// Planar, gravity along -y. The foot is fixed at the origin (the onshore crane) or moves with a
// prescribed translation (SetBase: a hinge on a heaving, pitching vessel), and the frame angle is
// free (the onshore luffing angle, held by its rope: Accelerations) or prescribed (the A-frame,
// driven by its cylinders: PrescribedAccelerations). A moving foot's inertial force enters as the
// field g - a_foot in the foot's translating frame. The spatial boom (telescopic crane) extends it.

#include <functional>
#include <memory>

#include <Eigen/Core>

#include "crane/crane_model.h"
#include "modal/modal_basis.h"
#include "rfe/beam.h"
#include "rfe/rfe_model.h"

namespace rfekit::crane {

struct BoomModel {
  // Discretises `spec` (with `elements` > 0 overriding its primary division, re-shared among its
  // sections) and, for kModal, computes `modes` clamped modes. Throws std::invalid_argument when
  // modes exceed the elements or the spec is not physical.
  static BoomModel Build(const rfe::BeamSpec& spec, BoomForm form, int modes, int elements);

  BoomForm form = BoomForm::kRigid;
  rfe::RfeModel rfe;          // every form: the full form integrates it, the others are built from it
  modal::ModalBasis basis;    // m modes for kModal; m = 0 (J_O and S_1 only) otherwise
  // 1/s, the fastest rate of the linearised boom, for the RK4 stability check: the spectral
  // radius of the pinned, damped modal boom (>= omega_m; modal), the clamped chain's highest
  // frequency (full; CVODE integrates it), 0 (rigid).
  double highest_frequency = 0.0;
  // 1/s, the same with the boom's angle prescribed (the A-frame's cylinders): the spectral
  // radius of the clamped, damped modal boom (modal); as highest_frequency otherwise.
  double highest_frequency_clamped = 0.0;

  // Deformation coordinates of the form: 0 (rigid), m (modal), n (full).
  int DeformationCount() const;
  // m as reported: 0 (rigid), m (modal), n (full).
  int Modes() const;
};

// The foot's translation in the crane's frame (m, m/s, m/s^2).
struct PlanarBase {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();
};

// Energies of the boom alone (J).
struct BoomEnergies {
  double kinetic = 0.0;
  double gravity = 0.0;  // m g y of its mass, foot pin at y = 0
  double elastic = 0.0;  // sdes or modes
};

class PlanarBoomBody {
 public:
  virtual ~PlanarBoomBody() = default;

  int DeformationCount() const { return deformation_count_; }

  // Moves the foot (before SetState); a body whose base was never set has its foot at rest at the
  // origin. Positions, velocities and energies are then in the crane's (inertial) frame.
  void SetBase(const PlanarBase& base) {
    base_ = base;
    moving_base_ = true;
  }

  // Sets the configuration (theta in rad, theta_dot in rad/s, deformation coordinates and their
  // rates: DeformationCount() values each, unused when 0) and computes the tip kinematics.
  // Allocates nothing.
  virtual void SetState(double theta, double theta_dot, const double* q, const double* q_dot) = 0;
  const Eigen::Vector2d& TipPosition() const { return tip_position_; }  // m, crane frame
  const Eigen::Vector2d& TipVelocity() const { return tip_velocity_; }  // m/s
  // Transverse tip displacement in the boom frame (m): the boom's deflection at the sheave.
  virtual double TipDeflection() const = 0;

  // After SetState: the accelerations of a boom whose angle is free (pinned foot), under the force
  // `tip_force` (N, crane frame) at the tip, gravity and the boom's own elastic and damping
  // forces. Writes the deformation accelerations to q_ddot and returns theta_ddot (rad/s^2).
  virtual double Accelerations(const Eigen::Vector2d& tip_force, double* q_ddot) = 0;
  // After SetState: the accelerations of a boom whose angle is prescribed (theta'' = theta_ddot,
  // rad/s^2): writes the deformation accelerations to q_ddot and returns the moment about the
  // foot (N m) that the drive of the angle exerts on the boom.
  virtual double PrescribedAccelerations(double theta_ddot, const Eigen::Vector2d& tip_force,
                                         double* q_ddot) = 0;
  // After SetState: the boom's energies.
  virtual BoomEnergies Energies() = 0;
  // After SetState (rates ignored): the generalised forces at rest [Q_theta, Q_q]
  // (1 + DeformationCount() values) of gravity, the elastic forces and the force at the tip,
  // which may depend on where the tip is (a rope to a fixed anchor): tip_force(r_T) is called
  // with the tip position (the foot where SetBase put it; its motion is ignored). Zero at a
  // static equilibrium. For the static problems of the initial
  // state, not for a right-hand side.
  virtual void StaticForces(const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& tip_force,
                            Eigen::Ref<Eigen::VectorXd> forces) = 0;
  // Typical size of one deformation coordinate (its unit), for Newton steps and convergence
  // tests: 1e-3 rad (sde rotations), 1 (modal coordinates, sqrt(kg) m).
  virtual double DeformationScale() const = 0;

  // Implicit integration (docs/rfe-model.md sec. 11): the boom's block of the Newton matrix
  // I - gamma df/dx of x = [q; q'], q = [theta, deformation], with df/dx taken as the boom's
  // inertia against its own joint stiffness and damping, [0 I; -H^-1 K, -H^-1 D]. Provided by the
  // full form (an O(n) articulated-body solve); the reduced forms have none (CVODE's dense
  // solver is cheap for them).
  virtual bool HasNewtonSolver() const { return false; }
  // After SetState (rates ignored): prepares NewtonSolve for gamma (s). angle_prescribed: theta
  // is not free (the A-frame's cylinders): its rows are the kinematic identity and the
  // deformation block is solved with theta held. Returns false when not provided. Allocates
  // nothing.
  virtual bool NewtonSetup(double /*gamma*/, bool /*angle_prescribed*/) { return false; }
  // z = P^-1 r for the boom's block: r_q, r_v, z_q, z_v of 1 + DeformationCount() entries each
  // ([theta, deformation] and their rates). Allocates nothing.
  virtual void NewtonSolve(const double* /*r_q*/, const double* /*r_v*/, double* /*z_q*/,
                           double* /*z_v*/) {}

 protected:
  explicit PlanarBoomBody(int deformation_count) : deformation_count_(deformation_count) {}
  Eigen::Vector2d tip_position_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d tip_velocity_ = Eigen::Vector2d::Zero();
  PlanarBase base_;
  bool moving_base_ = false;

 private:
  int deformation_count_ = 0;
};

// A body of `model`'s form under gravity g (m/s^2, along -y). `model` must outlive it.
std::unique_ptr<PlanarBoomBody> MakePlanarBoomBody(const BoomModel& model, double gravity);

// The preconditioner of a crane System (rfe::OdeSystem::PreconditionerSetup/Solve) whose state
// is x = [q; q'] with q = [boom angle, three other coordinates, boom deformation] (the onshore
// crane: phi, alpha, x_N, y_N; the A-frame: gamma, alpha, x_N, z_N): the boom's block by its
// NewtonSolve, every other coordinate by the kinematic rows alone (z_v = r_v,
// z_q = r_q + gamma z_v). The ropes, the drum and the load couple to the boom through its tip, a
// low-rank correction that the Krylov iterations supply. angle_free: the boom angle is the
// boom's theta (onshore); else it is prescribed (A-frame) and joins the other coordinates.
class BoomNewtonPreconditioner {
 public:
  BoomNewtonPreconditioner(int coordinates, int deformation, bool angle_free);
  // After boom.SetState at the state CVODE gives; false when the boom has no Newton solver.
  bool Setup(PlanarBoomBody& boom, double gamma);
  void Solve(PlanarBoomBody& boom, Eigen::Ref<const Eigen::VectorXd> r,
             Eigen::Ref<Eigen::VectorXd> z);

 private:
  int nq_, n_def_;
  bool angle_free_;
  double gamma_ = 0.0;
  Eigen::VectorXd r_q_, r_v_, z_q_, z_v_;  // the boom's block, 1 + n_def_ each
};

}  // namespace rfekit::crane
