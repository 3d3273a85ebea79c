#pragma once
// Nonlinear planar dynamics of the RFE chain in joint coordinates, exact in large rotations
// (docs/rfe-model.md sec. 4). Free functions on a constant rfe::RfeModel and a caller-owned
// PlanarChainWorkspace (Pinocchio's model/data split): nothing allocates after the workspace is
// built, so the functions can sit in a right-hand side.
//
// Coordinates q = [theta_0, phi_1..phi_n] (n + 1): theta_0 is the absolute angle of rfe 0 about
// the foot pin (fixed at a base point; e.g. the luffing angle), phi_k the relative rotation of
// sde k. Absolute angle of rfe i: theta_i = theta_0 + sum_{k<=i} phi_k. Joint i is the proximal
// point of rfe i (joint 0 = foot pin), joint n + 1 the tip:
//     r_{i+1} = r_i + lambda_i e(theta_i),  centroid r_Ci = r_i + a_i e(theta_i),
//     e(t) = [cos t, sin t], e_perp(t) = [-sin t, cos t]  (world frame, x horizontal, y up).
// Joint torques: tau_0 at the foot pin, tau_k at sde k, plus the sde torques -c_k phi_k -
// d_k phi_k' (c_k, d_k of rfe::SpringDampingElement). Forces act at axial coordinates x of the
// undeformed axis (on the rfe carrying x, rfe::RfeModel::RfeIndexAt), given in the world frame.
//
// Equations of motion: H(q) qdd + b(q, v) = tau, with b the bias (Coriolis/centrifugal, gravity,
// sde elastic and damping torques, minus the generalised point forces).

#include <span>
#include <vector>

#include <Eigen/Core>

#include "rfe/rfe_model.h"

namespace rfekit::rfe {

// A force applied at a point of the chain's axis.
struct PointForce {
  double x = 0.0;                                   // m, axial coordinate in [0, L] (tip: L)
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  // N, world frame
};

// Scratch and results of the chain algorithms, sized once from the model (n + 1 bodies).
// The kinematic fields hold what the last algorithm called computed (all of them refresh them).
struct PlanarChainWorkspace {
  explicit PlanarChainWorkspace(const RfeModel& model);
  int bodies = 0;  // n + 1

  // Kinematics (ChainKinematics; also refreshed by the other algorithms, then with base 0).
  std::vector<double> theta;                     // rad (n+1), absolute angles of the rfes
  std::vector<double> omega;                     // rad/s (n+1), absolute angular velocities
  std::vector<Eigen::Vector2d> joint;            // m (n+2), joint points, joint[n+1] = tip
  std::vector<Eigen::Vector2d> joint_velocity;   // m/s (n+2)
  std::vector<Eigen::Vector2d> centroid;         // m (n+1)
  std::vector<Eigen::Vector2d> centroid_velocity;  // m/s (n+1)
  // - (n+1), cos and sin of theta, with the positions (ChainKinematics and the algorithms that
  // compute positions; not ChainForwardDynamics, which works in body frames).
  std::vector<double> cos_theta, sin_theta;

  // Applied point forces gathered per body: resultant (N, world) and its moment about the
  // body's joint (N m).
  std::vector<Eigen::Vector2d> ext_force;
  std::vector<double> ext_moment;

  // Articulated-body scratch (body frames: origin at the joint, x along the rfe).
  std::vector<double> cos_q, sin_q;              // of the joint angle q_i
  std::vector<Eigen::Vector3d> velocity;         // spatial [omega, v_x, v_y]
  std::vector<Eigen::Vector3d> bias_acc;         // c_i = v_i x S qd_i
  std::vector<Eigen::Matrix3d> inertia_a;        // articulated inertia
  std::vector<Eigen::Vector3d> bias_force;       // articulated bias force
  std::vector<Eigen::Vector3d> u_vec;            // U_i = IA_i S
  std::vector<double> d_inv, u_scalar;           // 1 / D_i, u_i
  std::vector<Eigen::Vector3d> acc;              // spatial accelerations

  // Composite-rigid-body / Newton-Euler scratch (world frame).
  std::vector<double> comp_mass, comp_inertia;
  std::vector<Eigen::Vector2d> comp_first;
  std::vector<double> alpha;                     // rad/s^2, absolute angular accelerations
  std::vector<Eigen::Vector2d> joint_acc;        // m/s^2 (n+2)
};

// Absolute angles, joint points, centroids and their velocities for q, v (n + 1 each), with the
// foot pin at `base` (m, world).
void ChainKinematics(const RfeModel& model, const Eigen::Vector2d& base,
                     const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, PlanarChainWorkspace& ws);

// Position (m), velocity (m/s) and Jacobian d r / d q (2 x (n+1), m/rad) of the axis point at
// axial coordinate x, from the kinematics last computed in ws.
Eigen::Vector2d ChainPointPosition(const RfeModel& model, const PlanarChainWorkspace& ws, double x);
Eigen::Vector2d ChainPointVelocity(const RfeModel& model, const PlanarChainWorkspace& ws, double x);
void ChainPointJacobian(const RfeModel& model, const PlanarChainWorkspace& ws, double x,
                        Eigen::Ref<Eigen::MatrixXd> jacobian);

// qdd (rad/s^2, n + 1) by the O(n) planar articulated-body algorithm (Featherstone, Rigid Body
// Dynamics Algorithms, 2008, Table 7.1; gravity as a base acceleration -g), including the sde
// torques. gravity: m/s^2, world (e.g. (0, -9.81)); tau: N m, n + 1 extra joint torques, or empty
// for none. Allocates nothing.
void ChainForwardDynamics(const RfeModel& model, PlanarChainWorkspace& ws,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v,
                          const Eigen::Vector2d& gravity, std::span<const PointForce> forces,
                          const Eigen::Ref<const Eigen::VectorXd>& tau,
                          Eigen::Ref<Eigen::VectorXd> qdd);

// The same qdd as ChainForwardDynamics, reusing the angles of a preceding
// ChainKinematics(model, base, q, v, ws) with the same q (any base): no trigonometric function is
// evaluated again (the joint angles' cos and sin follow from those of the absolute angles by the
// difference formulas). For a right-hand side that needs the chain's points before its forces.
// The caller guarantees that ws holds that kinematics; nothing else in ws is needed.
void ChainForwardDynamicsAfterKinematics(const RfeModel& model, PlanarChainWorkspace& ws,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& v,
                                         const Eigen::Vector2d& gravity,
                                         std::span<const PointForce> forces,
                                         const Eigen::Ref<const Eigen::VectorXd>& tau,
                                         Eigen::Ref<Eigen::VectorXd> qdd);

// The same with joint 0 prescribed (a boom luffed kinematically, e.g. by its cylinders): qdd[0] =
// qdd0 (rad/s^2) is given and qdd[1..n] solved by the same O(n) recursion, after a
// ChainKinematics of the same q. Returns the extra torque at joint 0 (N m) that the prescription
// needs beyond tau[0] (the moment the drive exerts on rfe 0). A base that translates with
// acceleration a_B (a hinge on a moving vessel) enters as gravity - a_B: the chain is written in
// the base's translating frame.
double ChainForwardDynamicsPrescribedAfterKinematics(
    const RfeModel& model, PlanarChainWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& v, double qdd0, const Eigen::Vector2d& gravity,
    std::span<const PointForce> forces, const Eigen::Ref<const Eigen::VectorXd>& tau,
    Eigen::Ref<Eigen::VectorXd> qdd);

// Joint-space mass matrix H(q) ((n+1) x (n+1), kg m^2) by composite rigid bodies, O(n^2):
// H_jk = J_k + (r_k - r_j) . S_k (k = max(j, k)), J_k, S_k the inertia and first moment of the
// rfes k..n about joint k.
void ChainMassMatrix(const RfeModel& model, PlanarChainWorkspace& ws,
                     const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> h);

// Joint torques tau = H(q) a + b(q, v) (N m, n + 1) by the recursive Newton-Euler equations in
// the world frame (an independent route from ChainForwardDynamics), O(n).
void ChainInverseDynamics(const RfeModel& model, PlanarChainWorkspace& ws,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v,
                          const Eigen::Ref<const Eigen::VectorXd>& a,
                          const Eigen::Vector2d& gravity, std::span<const PointForce> forces,
                          Eigen::Ref<Eigen::VectorXd> tau);

// Bias b(q, v) = ChainInverseDynamics with a = 0 (N m, n + 1).
void ChainBiasForces(const RfeModel& model, PlanarChainWorkspace& ws,
                     const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Vector2d& gravity,
                     std::span<const PointForce> forces, Eigen::Ref<Eigen::VectorXd> b);

// Kinetic energy (J) = sum_i 1/2 (m_i |v_Ci|^2 + I_Ci theta_i'^2).
double ChainKineticEnergy(const RfeModel& model, PlanarChainWorkspace& ws,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v);
// Potential energy (J): gravity -sum_i m_i g . r_Ci (foot pin at base) plus sde elastic
// 1/2 sum_k c_k phi_k^2.
double ChainPotentialEnergy(const RfeModel& model, PlanarChainWorkspace& ws,
                            const Eigen::Vector2d& base, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Vector2d& gravity);

// The articulated-body factorisation of the joint-space matrix H(q) + diag(armature) (n + 1
// square, kg m^2): the joint-space mass matrix of ChainMassMatrix with an "armature" a_i added to
// joint i, the matrix of the implicit integrator's reduced Newton system
// (H + gamma D + gamma^2 K) y = r with a = gamma d + gamma^2 c (docs/rfe-model.md sec. 11).
// Featherstone's articulated-body recursion (Rigid Body Dynamics Algorithms, 2008, sec. 7.3, the
// joint's D_i = S^T I^A_i S + a_i) at zero velocity, without bias forces and gravity, solves it
// exactly in O(n): ChainArmatureFactorize runs the inertia pass (tip to foot) once per q and a,
// ChainArmatureSolve the bias and acceleration passes per right-hand side. Sized once from the
// model; nothing allocates afterwards.
struct ChainArmatureFactor {
  explicit ChainArmatureFactor(const RfeModel& model);
  int bodies = 0;             // n + 1
  bool lock_joint0 = false;   // joint 0 held (y_0 = 0): solves the deformation block alone
  std::vector<double> cos_q, sin_q;           // of the joint angles q_i
  std::vector<Eigen::Matrix3d> inertia_a;     // articulated inertias I^A_i (body frames)
  std::vector<Eigen::Vector3d> u_vec;         // U_i = I^A_i S
  std::vector<double> d_inv;                  // 1 / (U_i[0] + a_i)
  std::vector<Eigen::Vector3d> bias;          // solve scratch: articulated bias forces
  std::vector<double> u_scalar;               // solve scratch
};

// Factorises H(q) + diag(armature) (armature: kg m^2, n + 1 entries, >= 0). lock_joint0: joint 0
// is held, so that ChainArmatureSolve solves the lower-right n x n block (the chain with its
// angle prescribed: the A-frame) and returns y_0 = 0; armature[0] and r[0] are then unused.
// Allocates nothing.
void ChainArmatureFactorize(const RfeModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& armature, bool lock_joint0,
                            ChainArmatureFactor& factor);

// y = (H(q) + diag(armature))^-1 r (r: N m, y: rad/s^2, n + 1 each) with the factor of the last
// ChainArmatureFactorize. y may alias r. Allocates nothing.
void ChainArmatureSolve(const RfeModel& model, ChainArmatureFactor& factor,
                        const Eigen::Ref<const Eigen::VectorXd>& r, Eigen::Ref<Eigen::VectorXd> y);

}  // namespace rfekit::rfe
