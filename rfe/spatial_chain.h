#pragma once
// Nonlinear spatial dynamics of an RFE chain in joint coordinates, exact in large rotations
// (docs/rfe-model.md sec. 14). Free functions on a constant rfe::SpatialChain and a caller-owned
// SpatialChainWorkspace (the model/data split of planar_chain.h): nothing allocates after the
// workspace is built, so the functions can sit in a right-hand side.
//
// Bodies (rfes) 0..n, joints (sdes) 1..n; joint k is the proximal point of body k and the distal
// point of body k - 1. Body frame i: origin at its proximal joint, x along the undeformed axis, y
// transverse in the luffing plane, z = x cross y. Body 0 is the foot piece: its motion is
// prescribed (clamped, or driven by a slewing upper structure: SpatialChainBase).
//
// Coordinates q (3n): per joint k the three angles phi_k = [phi1, phi2, phi3] (rad) of the ZYX
// Euler convention, R_{k-1,k} = R_z(phi3) R_y(phi2) R_x(phi1): phi1 torsion about x, phi2 lateral
// bending about y, phi3 luffing bending about z. The angles are the sde's deformation measure: its
// springs and dampers act on them directly, generalised torques -c phi - d phi' (elastic energy
// 1/2 sum c phi^2, dissipation power sum d phi'^2), as the planar sde acts on its single angle.
// The convention is singular at phi2 = +-pi/2 (gimbal lock), far beyond an elastic boom's
// deformation.
//
// Equations of motion: H(q) q'' + b(q, q', base) = tau, b the bias (velocity products, base
// motion, gravity, sde springs and dampers, minus the generalised point forces).

#include <span>
#include <vector>

#include <Eigen/Core>

namespace rfekit::rfe {

// One rigid body of the chain (an rfe), in its own frame.
struct SpatialChainBody {  // body frame: origin at its proximal joint, x along the undeformed axis,
  double length = 0.0;     // m, proximal joint -> distal joint (or tip) along body x, >= 0
  double mass = 0.0;       // kg, >= 0
  double centroid = 0.0;   // m, centre of mass on body x from the proximal joint
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  // kg m^2, principal centroidal inertias
                                                      // about body x, y, z, >= 0
};

// One spherical joint (an sde) with three rotational springs-dampers.
struct SpatialChainJoint {                              // at the proximal end of body k (k = 1..n)
  Eigen::Vector3d stiffness = Eigen::Vector3d::Zero();  // N m/rad about x (torsion), y (lateral
                                                        // bending), z (luffing bending), >= 0
  Eigen::Vector3d damping = Eigen::Vector3d::Zero();    // N m s/rad, >= 0
};

// A force applied at a point of the chain's axis.
struct SpatialPointForce {
  double x = 0.0;                                   // m, axial coordinate in [0, L] (tip: L)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N, world frame
};

// The prescribed motion of body 0 (the foot piece), world frame. Defaults: clamped, unrotated.
struct SpatialChainBase {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();          // -, R_W0 (body 0 axes in world)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();              // m, the foot point (joint 0)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      // rad/s, of body 0
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // rad/s^2, of body 0
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();              // m/s, of the foot point
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();          // m/s^2, of the foot point
                                                                   // (classical: d/dt of velocity)

  // A slewing upper structure: body 0 mounted with rotation `mount` (R_W0 at psi = 0) on a
  // turntable that turns about the world unit vector `axis` (e.g. vertical) by psi (rad), at
  // psi' (rad/s) and psi'' (rad/s^2), with the foot point at `position` on that axis.
  static SpatialChainBase Slewing(const Eigen::Matrix3d& mount, const Eigen::Vector3d& axis,
                                  double psi, double psi_dot, double psi_ddot,
                                  const Eigen::Vector3d& position = Eigen::Vector3d::Zero());
};

// A slewing turntable carrying body 0 (the foot piece): it turns by psi about the world unit
// vector `axis` through the world origin, body 0 mounted on it with rotation `mount` (R_W0 at
// psi = 0) and its proximal point at `foot` (world, at psi = 0; off the axis it moves on a
// circle). Prescribed (BaseAt) or free (SpatialChainForwardDynamicsOnTurntable: psi'' from the
// slewing torque, the turntable's own inertia and damping, and the chain's reaction).
struct SpatialTurntable {
  Eigen::Matrix3d mount = Eigen::Matrix3d::Identity();  // -, R_W0 at psi = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();      // -, unit, world
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();       // m, body 0's joint point at psi = 0
  double inertia = 0.0;  // kg m^2, the turntable's own moment of inertia about the axis (the
                         // chain's bodies, body 0 included, not in it), >= 0
  double damping = 0.0;  // N m s/rad, viscous torque -damping psi' on the turntable, >= 0

  // The prescribed foot motion at (psi, psi', psi''): R_W0 = Rot(axis, psi) mount, the foot
  // point r = Rot(axis, psi) foot, omega = psi' axis, alpha = psi'' axis, r' = omega x r,
  // r'' = alpha x r + omega x (omega x r).
  SpatialChainBase BaseAt(double psi, double psi_dot, double psi_ddot) const;
};

// The constant chain: bodies 0..n and joints 1..n, validated once and never mutated.
class SpatialChain {
 public:
  // bodies: n + 1 >= 1; joints: n (joints[k - 1] sits at the proximal end of body k). Throws
  // std::invalid_argument naming the field, its value and the rule when the input is not
  // physical (negative or non-finite length, mass, inertia, stiffness or damping; wrong count;
  // a body k >= 1 without rotational inertia about some axis through its joint: I_x = 0 or
  // I_y + m a^2 = 0 or I_z + m a^2 = 0).
  SpatialChain(std::vector<SpatialChainBody> bodies, std::vector<SpatialChainJoint> joints);

  int BodyCount() const { return static_cast<int>(bodies_.size()); }   // n + 1
  int JointCount() const { return static_cast<int>(joints_.size()); }  // n
  int Dofs() const { return 3 * JointCount(); }                        // 3n
  const std::vector<SpatialChainBody>& Bodies() const { return bodies_; }
  const std::vector<SpatialChainJoint>& Joints() const { return joints_; }
  double Length() const { return length_; }  // m, sum of the body lengths
  // m, axial position of body i's proximal joint on the undeformed axis (0 for body 0).
  double BodyStart(int i) const { return start_[i]; }
  // Index of the body carrying the axis point x in [0, L] (a point at a joint belongs to the
  // distal body, x = L to body n; zero-length bodies carry none). Throws std::invalid_argument
  // outside [0, L].
  int BodyIndexAt(double x) const;

 private:
  std::vector<SpatialChainBody> bodies_;
  std::vector<SpatialChainJoint> joints_;
  std::vector<double> start_;
  double length_ = 0.0;
};

// The ZYX joint: relative rotation R_{k-1,k}(phi) = R_z(phi3) R_y(phi2) R_x(phi1), and its motion
// subspace S(phi) (3 x 3, body-k axes): the relative angular velocity of body k, in body k's axes,
// is S(phi) phi'. S = I at phi = 0.
Eigen::Matrix3d SpatialJointRotation(const Eigen::Vector3d& phi);
Eigen::Matrix3d SpatialJointSubspace(const Eigen::Vector3d& phi);

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Scratch and results of the chain algorithms, sized once from the chain. The kinematic fields
// hold what the last algorithm called computed (every algorithm refreshes those it uses).
struct SpatialChainWorkspace {
  explicit SpatialChainWorkspace(const SpatialChain& chain);
  int bodies = 0;  // n + 1

  // Kinematics (SpatialChainKinematics; world frame).
  std::vector<Eigen::Matrix3d> rotation;           // -, R_Wi (n+1)
  std::vector<Eigen::Vector3d> omega;              // rad/s (n+1), absolute angular velocities
  std::vector<Eigen::Vector3d> joint;              // m (n+2), joint points, joint[n+1] = tip
  std::vector<Eigen::Vector3d> joint_velocity;     // m/s (n+2)
  std::vector<Eigen::Vector3d> centroid;           // m (n+1)
  std::vector<Eigen::Vector3d> centroid_velocity;  // m/s (n+1)

  // Per joint k, stored at index k (index 0 unused): R_{k-1,k}, S_k, S_k^-1 and S_k' phi_k'
  // (rad/s^2, body k axes; the derivative of S along the motion times the rates).
  std::vector<Eigen::Matrix3d> rel_rotation;
  std::vector<Eigen::Matrix3d> subspace;
  std::vector<Eigen::Matrix3d> subspace_inv;  // S_k^-1
  std::vector<Eigen::Vector3d> subspace_rate;

  // Applied point forces gathered per body: resultant (N) and moment about the body's joint
  // (N m), world frame.
  std::vector<Eigen::Vector3d> ext_force, ext_moment;

  // Articulated-body scratch (body frames, spatial vectors [angular; linear] at the joint).
  std::vector<Vector6d> velocity;    // [omega; v] of body i
  std::vector<Vector6d> bias_acc;    // c_i = [S' phi'; 0] + v_i x_m [S phi'; 0]
  std::vector<Vector6d> bias_force;  // articulated bias force p^A_i
  std::vector<Vector6d> acc;         // spatial accelerations
  std::vector<Matrix6d> inertia_a;   // articulated (or, in the mass matrix, composite) inertia
  // With I^A_i = [[A, B], [B^T, C]] (A rotational, about the joint):
  std::vector<Eigen::Matrix3d> a_inv_b;   // A^-1 B (1/m)
  std::vector<Eigen::Matrix3d> a_inv;     // A^-1 (1/(kg m^2))
  std::vector<Eigen::Vector3d> moment_u;  // N m, m_i - p_rot: the joint moment S^-T Q_i less the
                                          // rotational bias force

  // Newton-Euler scratch (world frame).
  std::vector<Eigen::Vector3d> alpha;      // rad/s^2 (n+1), absolute angular accelerations
  std::vector<Eigen::Vector3d> joint_acc;  // m/s^2 (n+2), classical joint accelerations
};

// Rotations, angular velocities, joint points (the tip as joint[n+1]), centroids and their
// velocities for q, v (3n each) and the base motion.
void SpatialChainKinematics(const SpatialChain& chain, const SpatialChainBase& base,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, SpatialChainWorkspace& ws);

// Position (m) and velocity (m/s) of the axis point at axial coordinate x, from the kinematics
// last computed in ws.
Eigen::Vector3d SpatialChainPointPosition(const SpatialChain& chain,
                                          const SpatialChainWorkspace& ws, double x);
Eigen::Vector3d SpatialChainPointVelocity(const SpatialChain& chain,
                                          const SpatialChainWorkspace& ws, double x);

// q'' (rad/s^2, 3n) by the O(n) articulated-body algorithm in 6-D spatial algebra (Featherstone,
// Rigid Body Dynamics Algorithms, 2008, Table 7.1), its multi-freedom joint step written in the
// form a spherical joint allows (S square: the joint passes no moment beyond the sde torques;
// docs/rfe-model.md sec. 14 for why), including the sde torques; the base motion and gravity
// enter as body 0's spatial acceleration. gravity: m/s^2, world; tau: N m, 3n extra joint torques
// (generalised forces conjugate to the angles), or empty for none. Allocates nothing.
void SpatialChainForwardDynamics(
    const SpatialChain& chain, SpatialChainWorkspace& ws, const SpatialChainBase& base,
    const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
    const Eigen::Vector3d& gravity, std::span<const SpatialPointForce> forces,
    const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Ref<Eigen::VectorXd> qdd);

// The chain on a free turntable (docs/rfe-model.md sec. 17): psi is a coordinate, driven by the
// slewing torque `torque` (N m, about the axis) against the turntable's inertia and damping and
// the chain's reaction. One articulated-body pass with the turntable as a revolute root joint:
// q'' (rad/s^2, 3n) into qdd, psi'' (rad/s^2) returned. Forces on body 0 act (it moves with
// psi). Arguments otherwise as SpatialChainForwardDynamics. Allocates nothing.
double SpatialChainForwardDynamicsOnTurntable(
    const SpatialChain& chain, SpatialChainWorkspace& ws, const SpatialTurntable& turntable,
    double psi, double psi_dot, double torque, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Vector3d& gravity,
    std::span<const SpatialPointForce> forces, const Eigen::Ref<const Eigen::VectorXd>& tau,
    Eigen::Ref<Eigen::VectorXd> qdd);

// Angular momentum (N m s, world) of the chain's bodies about the world origin,
// sum_i m_i r_Ci x v_Ci + R_i I_Ci R_i^T omega_i, from the kinematics of (q, v, base). With a
// free turntable, axis . (this + J_s psi' axis) is conserved when no torque acts about the axis.
Eigen::Vector3d SpatialChainAngularMomentum(const SpatialChain& chain, SpatialChainWorkspace& ws,
                                            const SpatialChainBase& base,
                                            const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& v);

// tau = H(q) a + b(q, v, base) (N m, 3n) by the recursive Newton-Euler equations in the world
// frame (an independent route from the articulated-body algorithm), O(n). Allocates nothing.
void SpatialChainInverseDynamics(
    const SpatialChain& chain, SpatialChainWorkspace& ws, const SpatialChainBase& base,
    const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
    const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Vector3d& gravity,
    std::span<const SpatialPointForce> forces, Eigen::Ref<Eigen::VectorXd> tau);

// Bias b(q, v, base) = SpatialChainInverseDynamics with a = 0 (N m, 3n).
void SpatialChainBiasForces(const SpatialChain& chain, SpatialChainWorkspace& ws,
                            const SpatialChainBase& base,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v,
                            const Eigen::Vector3d& gravity,
                            std::span<const SpatialPointForce> forces,
                            Eigen::Ref<Eigen::VectorXd> b);

// Joint-space mass matrix H(q) (3n x 3n, kg m^2, dense, blocks per joint [phi1, phi2, phi3]) by
// the composite-rigid-body algorithm (Featherstone 2008, ch. 6), O(n^2). Independent of the
// base motion.
void SpatialChainMassMatrix(const SpatialChain& chain, SpatialChainWorkspace& ws,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            Eigen::Ref<Eigen::MatrixXd> h);

// Kinetic energy (J) = sum_i 1/2 (m_i |v_Ci|^2 + omega_i^T I_Ci omega_i), absolute (the base's
// motion included).
double SpatialChainKineticEnergy(const SpatialChain& chain, SpatialChainWorkspace& ws,
                                 const SpatialChainBase& base,
                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& v);
// Gravity potential (J) = -sum_i m_i g . r_Ci (body 0 included: a constant for a clamped base).
double SpatialChainGravityEnergy(const SpatialChain& chain, SpatialChainWorkspace& ws,
                                 const SpatialChainBase& base,
                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Vector3d& gravity);
// Elastic energy of the sde springs (J) = 1/2 sum_k sum_a c_ka phi_ka^2.
double SpatialChainElasticEnergy(const SpatialChain& chain,
                                 const Eigen::Ref<const Eigen::VectorXd>& q);
// Power dissipated by the sde dampers (W) = sum_k sum_a d_ka phi_ka'^2 (>= 0).
double SpatialChainDissipationPower(const SpatialChain& chain,
                                    const Eigen::Ref<const Eigen::VectorXd>& v);

// The chain linearised about its undeformed straight shape (phi = 0) with body 0 clamped and
// without gravity: M q'' + D q' + K q = tau (3n x 3n, dense, blocks per joint [phi1, phi2, phi3]).
// M in closed form (docs/rfe-model.md sec. 14): at phi = 0 the three axes decouple, torsion
// carries the axial inertias, the two bendings the planar sums of sec. 5. K = diag(c), D = diag(d).
// Gravity's geometric stiffness is not included (as in sec. 5).
struct SpatialChainLinearisation {
  Eigen::MatrixXd mass;       // kg m^2
  Eigen::MatrixXd stiffness;  // N m/rad
  Eigen::MatrixXd damping;    // N m s/rad
};
SpatialChainLinearisation LinearizeSpatialChain(const SpatialChain& chain);

// The articulated-body factorisation of H(q) + diag(armature) (3n square, kg m^2): the joint-space
// mass matrix of SpatialChainMassMatrix with an "armature" a added to every angle, the matrix of
// an implicit integrator's reduced Newton system (H + gamma D + gamma^2 K) y = r with
// a = gamma d + gamma^2 c per angle (docs/rfe-model.md sec. 16). The spherical joint's step with
// the armature mapped into body axes, N = S^-T diag(a_k) S^-1, and W = (A + N)^-1 passes the
// parent [[A W N, N W B], [B^T W N, C - B^T W B]] (A, B, C the blocks of the articulated inertia
// about the joint), a form without the cancellation of IA - U D^-1 U^T when a is small. O(n); body
// 0 is held (the prescribed foot). SpatialChainArmatureFactorize runs the inertia pass once per
// (q, a), SpatialChainArmatureSolve the bias and acceleration passes per right-hand side. Sized
// once from the chain; nothing allocates afterwards.
struct SpatialChainArmatureFactor {
  explicit SpatialChainArmatureFactor(const SpatialChain& chain);
  int bodies = 0;                       // n + 1
  SpatialChainWorkspace ws;             // rel_rotation, subspace_inv of the last q
  std::vector<Matrix6d> inertia_a;      // articulated inertias with the armature (body axes)
  std::vector<Eigen::Matrix3d> w;       // W_k = (A_k + N_k)^-1
  std::vector<Vector6d> bias;           // solve scratch: articulated bias forces
  std::vector<Eigen::Vector3d> moment;  // solve scratch: S^-T r_k - p_rot
};

// Factorises H(q) + diag(armature) (q: rad, armature: kg m^2, 3n each, armature >= 0). Returns
// false when some A + N is not positive definite (a non-physical armature or a singular joint,
// cos phi2 = 0); allocates nothing.
bool SpatialChainArmatureFactorize(const SpatialChain& chain,
                                   const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& armature,
                                   SpatialChainArmatureFactor& factor);

// y = (H(q) + diag(armature))^-1 r (r: N m, y: rad/s^2, 3n each) with the factor of the last
// SpatialChainArmatureFactorize. y may alias r. Allocates nothing.
void SpatialChainArmatureSolve(const SpatialChain& chain, SpatialChainArmatureFactor& factor,
                               const Eigen::Ref<const Eigen::VectorXd>& r,
                               Eigen::Ref<Eigen::VectorXd> y);

}  // namespace rfekit::rfe
