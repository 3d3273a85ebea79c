// Spatial RFE chain: kinematics, articulated-body forward dynamics in 6-D spatial algebra,
// composite-rigid-body mass matrix, Newton-Euler inverse dynamics, energies and the linearisation
// (spatial_chain.h; docs/rfe-model.md sec. 14).
#include "rfe/spatial_chain.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace rfekit::rfe {
namespace {

// The sizes of the chain algorithms' arguments are the caller's invariants, not user input: a
// mismatch is a programming error (std::logic_error), as in planar_chain.cpp.
void CheckSize(const char* what, Eigen::Index got, Eigen::Index want) {
  if (got != want) {
    throw std::logic_error(std::string("spatial chain: ") + what + " has " + std::to_string(got) +
                           " entries, expected 3n = " + std::to_string(want));
  }
}

void CheckNonNegative(const char* what, int index, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    throw std::invalid_argument(std::string("SpatialChain: ") + what + " of " +
                                std::to_string(index) + " is " + std::to_string(value) +
                                ", expected a finite value >= 0");
  }
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

// S' phi' for the ZYX joint (body-k axes): the time derivative of S(phi) phi' at fixed phi'.
// With (a, b) = (phi1, phi2), S = [[1, 0, -sin b], [0, cos a, sin a cos b],
// [0, -sin a, cos a cos b]]; S depends on a and b only.
Eigen::Vector3d SubspaceRate(double ca, double sa, double cb, double sb,
                             const Eigen::Vector3d& rate) {
  const double ad = rate.x(), bd = rate.y(), cd = rate.z();
  return {-cb * bd * cd, -sa * ad * bd + ca * cb * ad * cd - sa * sb * bd * cd,
          -ca * ad * bd - sa * cb * ad * cd - ca * sb * bd * cd};
}

// The joint of body k: relative rotation, S and S' phi' into ws.
void JointTerms(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Vector3d& rate, int k,
                SpatialChainWorkspace& ws) {
  const double a = q[3 * (k - 1)], b = q[3 * (k - 1) + 1], c = q[3 * (k - 1) + 2];
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
  const double cc = std::cos(c), sc = std::sin(c);
  // R_z(c) R_y(b) R_x(a), written out.
  Eigen::Matrix3d& r = ws.rel_rotation[k];
  r << cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa,  //
      sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa,   //
      -sb, cb * sa, cb * ca;
  Eigen::Matrix3d& s = ws.subspace[k];
  s << 1.0, 0.0, -sb, 0.0, ca, sa * cb, 0.0, -sa, ca * cb;
  ws.subspace_rate[k] = SubspaceRate(ca, sa, cb, sb, rate);
  // S^-1 in closed form (det S = cos b; the ZYX singularity at b = +-pi/2 makes it infinite):
  // rows [1, sa tb, ca tb], [0, ca, -sa], [0, sa / cb, ca / cb].
  const double inv_cb = 1.0 / cb, tb = sb * inv_cb;
  ws.subspace_inv[k] << 1.0, sa * tb, ca * tb, 0.0, ca, -sa, 0.0, sa * inv_cb, ca * inv_cb;
}

Eigen::Vector3d Rate(const Eigen::Ref<const Eigen::VectorXd>& v, int k) {
  return v.segment<3>(3 * (k - 1));
}

// World-frame kinematics; velocities when v != nullptr (else only the base's motion).
void Kinematics(const SpatialChain& chain, const SpatialChainBase& base,
                const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>* v, SpatialChainWorkspace& ws) {
  CheckSize("q", q.size(), chain.Dofs());
  if (v != nullptr) CheckSize("v", v->size(), chain.Dofs());
  const std::vector<SpatialChainBody>& bodies = chain.Bodies();
  ws.joint[0] = base.position;
  ws.joint_velocity[0] = base.velocity;
  for (int i = 0; i < ws.bodies; ++i) {
    if (i == 0) {
      ws.rotation[0] = base.rotation;
      ws.omega[0] = base.angular_velocity;
    } else {
      const Eigen::Vector3d rate = v != nullptr ? Rate(*v, i) : Eigen::Vector3d::Zero();
      JointTerms(q, rate, i, ws);
      ws.rotation[i] = ws.rotation[i - 1] * ws.rel_rotation[i];
      ws.omega[i] = ws.omega[i - 1] + ws.rotation[i] * (ws.subspace[i] * rate);
    }
    const Eigen::Vector3d axis = ws.rotation[i].col(0);
    const SpatialChainBody& body = bodies[i];
    ws.centroid[i] = ws.joint[i] + body.centroid * axis;
    ws.centroid_velocity[i] = ws.joint_velocity[i] + ws.omega[i].cross(body.centroid * axis);
    ws.joint[i + 1] = ws.joint[i] + body.length * axis;
    ws.joint_velocity[i + 1] = ws.joint_velocity[i] + ws.omega[i].cross(body.length * axis);
  }
}

// Point forces per body: world resultant and moment about the body's joint (kinematics in ws).
void GatherForces(const SpatialChain& chain, std::span<const SpatialPointForce> forces,
                  SpatialChainWorkspace& ws) {
  for (int i = 0; i < ws.bodies; ++i) {
    ws.ext_force[i].setZero();
    ws.ext_moment[i].setZero();
  }
  for (const SpatialPointForce& f : forces) {
    const int i = chain.BodyIndexAt(f.x);
    const double s = f.x - chain.BodyStart(i);
    ws.ext_force[i] += f.force;
    ws.ext_moment[i] += (s * ws.rotation[i].col(0)).cross(f.force);
  }
}

// Rigid-body spatial inertia of body i about its joint, body axes, centroid at (a, 0, 0):
//   [[I_C + m (|c|^2 1 - c c^T), m c x], [m (c x)^T, m 1]],  c x = a [e_x x].
Matrix6d BodyInertia(const SpatialChainBody& body) {
  const double m = body.mass, a = body.centroid, ma = m * a;
  Matrix6d inertia = Matrix6d::Zero();
  inertia(0, 0) = body.inertia.x();
  inertia(1, 1) = body.inertia.y() + ma * a;
  inertia(2, 2) = body.inertia.z() + ma * a;
  // m c x with c = (a, 0, 0): rows (0, 0, 0), (0, 0, -ma), (0, ma, 0).
  inertia(1, 5) = -ma;
  inertia(2, 4) = ma;
  inertia(5, 1) = -ma;
  inertia(4, 2) = ma;
  inertia.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  return inertia;
}

// Motion transform from the parent's frame to body k's: E = R_{k-1,k}^T, the origin shifted by
// p = (lambda_{k-1}, 0, 0) along the parent's x: X = [[E, 0], [-E p x, E]].
Matrix6d MotionTransform(const Eigen::Matrix3d& rel_rotation, double parent_length) {
  const Eigen::Matrix3d e = rel_rotation.transpose();
  Matrix6d x = Matrix6d::Zero();
  x.topLeftCorner<3, 3>() = e;
  x.bottomRightCorner<3, 3>() = e;
  x.bottomLeftCorner<3, 3>() = -e * Skew(Eigen::Vector3d(parent_length, 0.0, 0.0));
  return x;
}

// X m for a motion vector m: [E w; E (v + w x p)].
Vector6d ApplyMotion(const Eigen::Matrix3d& rel_rotation, double parent_length, const Vector6d& m) {
  const Eigen::Vector3d w = m.head<3>();
  Eigen::Vector3d lin = m.tail<3>();
  // w x (lambda, 0, 0) = (0, lambda w_z, -lambda w_y).
  lin.y() += parent_length * w.z();
  lin.z() -= parent_length * w.y();
  Vector6d out;
  out.head<3>().noalias() = rel_rotation.transpose() * w;
  out.tail<3>().noalias() = rel_rotation.transpose() * lin;
  return out;
}

// X^T f for a force vector f (child frame -> parent frame): [E^T n + p x (E^T f); E^T f].
Vector6d ApplyForceTransposed(const Eigen::Matrix3d& rel_rotation, double parent_length,
                              const Vector6d& f) {
  Vector6d out;
  out.head<3>().noalias() = rel_rotation * f.head<3>();
  out.tail<3>().noalias() = rel_rotation * f.tail<3>();
  // (lambda, 0, 0) x f = (0, -lambda f_z, lambda f_y).
  out[1] -= parent_length * out[5];
  out[2] += parent_length * out[4];
  return out;
}

Vector6d CrossMotion(const Vector6d& v, const Vector6d& m) {
  const Eigen::Vector3d w = v.head<3>(), vl = v.tail<3>();
  Vector6d out;
  out.head<3>() = w.cross(m.head<3>());
  out.tail<3>() = w.cross(m.tail<3>()) + vl.cross(m.head<3>());
  return out;
}

Vector6d CrossForce(const Vector6d& v, const Vector6d& f) {
  const Eigen::Vector3d w = v.head<3>(), vl = v.tail<3>();
  Vector6d out;
  out.head<3>() = w.cross(f.head<3>()) + vl.cross(f.tail<3>());
  out.tail<3>() = w.cross(f.tail<3>());
  return out;
}

Vector6d Angular(const Eigen::Vector3d& w) {
  Vector6d out;
  out << w, Eigen::Vector3d::Zero();
  return out;
}

}  // namespace

SpatialChainBase SpatialChainBase::Slewing(const Eigen::Matrix3d& mount,
                                           const Eigen::Vector3d& axis, double psi, double psi_dot,
                                           double psi_ddot, const Eigen::Vector3d& position) {
  SpatialChainBase base;
  const Eigen::Vector3d unit = axis.normalized();
  base.rotation = Eigen::AngleAxisd(psi, unit).toRotationMatrix() * mount;
  base.position = position;
  base.angular_velocity = psi_dot * unit;
  base.angular_acceleration = psi_ddot * unit;
  return base;  // the foot on the axis: no velocity, no acceleration
}

SpatialChainBase SpatialTurntable::BaseAt(double psi, double psi_dot, double psi_ddot) const {
  SpatialChainBase base;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(psi, axis).toRotationMatrix();
  base.rotation = turn * mount;
  base.position = turn * foot;
  base.angular_velocity = psi_dot * axis;
  base.angular_acceleration = psi_ddot * axis;
  base.velocity = base.angular_velocity.cross(base.position);
  base.acceleration =
      base.angular_acceleration.cross(base.position) + base.angular_velocity.cross(base.velocity);
  return base;
}

SpatialChain::SpatialChain(std::vector<SpatialChainBody> bodies,
                           std::vector<SpatialChainJoint> joints)
    : bodies_(std::move(bodies)), joints_(std::move(joints)) {
  if (bodies_.empty() || joints_.size() + 1 != bodies_.size()) {
    throw std::invalid_argument("SpatialChain: " + std::to_string(bodies_.size()) + " bodies and " +
                                std::to_string(joints_.size()) +
                                " joints, expected n + 1 >= 1 bodies and n joints (joint k at "
                                "the proximal end of body k)");
  }
  start_.resize(bodies_.size());
  for (int i = 0; i < BodyCount(); ++i) {
    const SpatialChainBody& b = bodies_[i];
    CheckNonNegative("bodies.length", i, b.length);
    CheckNonNegative("bodies.mass", i, b.mass);
    for (int a = 0; a < 3; ++a) CheckNonNegative("bodies.inertia", i, b.inertia[a]);
    if (!std::isfinite(b.centroid)) {
      throw std::invalid_argument("SpatialChain: bodies.centroid of " + std::to_string(i) +
                                  " is not finite");
    }
    // Bodies beyond the foot need rotational inertia about every axis through their joint, so
    // that the articulated inertia A of each spherical joint is positive definite.
    if (i > 0 && !(b.inertia.x() > 0.0 && b.inertia.y() + b.mass * b.centroid * b.centroid > 0.0 &&
                   b.inertia.z() + b.mass * b.centroid * b.centroid > 0.0)) {
      throw std::invalid_argument(
          "SpatialChain: bodies.inertia of " + std::to_string(i) +
          " gives no rotational inertia about some axis through its joint (I_x = " +
          std::to_string(b.inertia.x()) +
          "): a body on a spherical joint needs I_x > 0 and I_y + m a^2, I_z + m a^2 > 0; give a "
          "slender rfe at least its section's polar inertia about x");
    }
    start_[i] = length_;
    length_ += b.length;
  }
  for (int k = 0; k < JointCount(); ++k) {
    for (int a = 0; a < 3; ++a) {
      CheckNonNegative("joints.stiffness", k, joints_[k].stiffness[a]);
      CheckNonNegative("joints.damping", k, joints_[k].damping[a]);
    }
  }
}

int SpatialChain::BodyIndexAt(double x) const {
  if (!(x >= 0.0 && x <= length_)) {
    throw std::invalid_argument("SpatialChain: axial coordinate x = " + std::to_string(x) +
                                " m is outside the chain [0, " + std::to_string(length_) + "] m");
  }
  // The last body whose start is <= x and that has a length (x = L: the last such body).
  int found = 0;
  for (int i = 0; i < BodyCount(); ++i) {
    if (start_[i] <= x && bodies_[i].length > 0.0) found = i;
  }
  return found;
}

Eigen::Matrix3d SpatialJointRotation(const Eigen::Vector3d& phi) {
  return (Eigen::AngleAxisd(phi.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(phi.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d SpatialJointSubspace(const Eigen::Vector3d& phi) {
  const double ca = std::cos(phi.x()), sa = std::sin(phi.x());
  const double cb = std::cos(phi.y()), sb = std::sin(phi.y());
  Eigen::Matrix3d s;
  s << 1.0, 0.0, -sb, 0.0, ca, sa * cb, 0.0, -sa, ca * cb;
  return s;
}

SpatialChainWorkspace::SpatialChainWorkspace(const SpatialChain& chain)
    : bodies(chain.BodyCount()),
      rotation(bodies),
      omega(bodies),
      joint(bodies + 1),
      joint_velocity(bodies + 1),
      centroid(bodies),
      centroid_velocity(bodies),
      rel_rotation(bodies, Eigen::Matrix3d::Identity()),
      subspace(bodies, Eigen::Matrix3d::Identity()),
      subspace_inv(bodies, Eigen::Matrix3d::Identity()),
      subspace_rate(bodies, Eigen::Vector3d::Zero()),
      ext_force(bodies),
      ext_moment(bodies),
      velocity(bodies),
      bias_acc(bodies),
      bias_force(bodies),
      acc(bodies),
      inertia_a(bodies),
      a_inv_b(bodies),
      a_inv(bodies),
      moment_u(bodies),
      alpha(bodies),
      joint_acc(bodies + 1) {}

void SpatialChainKinematics(const SpatialChain& chain, const SpatialChainBase& base,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, SpatialChainWorkspace& ws) {
  Kinematics(chain, base, q, &v, ws);
}

Eigen::Vector3d SpatialChainPointPosition(const SpatialChain& chain,
                                          const SpatialChainWorkspace& ws, double x) {
  const int i = chain.BodyIndexAt(x);
  return ws.joint[i] + (x - chain.BodyStart(i)) * ws.rotation[i].col(0);
}

Eigen::Vector3d SpatialChainPointVelocity(const SpatialChain& chain,
                                          const SpatialChainWorkspace& ws, double x) {
  const int i = chain.BodyIndexAt(x);
  return ws.joint_velocity[i] + ws.omega[i].cross((x - chain.BodyStart(i)) * ws.rotation[i].col(0));
}

namespace {

// The turntable's part of a free-turntable forward dynamics (null: body 0 prescribed).
struct FreeTurntable {
  const SpatialTurntable* turntable;
  double psi_dot, torque;
};

// The articulated-body algorithm; with `free` the turntable is a revolute root joint whose psi''
// it returns (else 0).
double ForwardDynamics(const SpatialChain& chain, SpatialChainWorkspace& ws,
                       const SpatialChainBase& base, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Vector3d& gravity,
                       std::span<const SpatialPointForce> forces,
                       const Eigen::Ref<const Eigen::VectorXd>& tau,
                       Eigen::Ref<Eigen::VectorXd> qdd, const FreeTurntable* free) {
  const int nb = ws.bodies;
  CheckSize("q", q.size(), chain.Dofs());
  CheckSize("v", v.size(), chain.Dofs());
  CheckSize("qdd", qdd.size(), chain.Dofs());
  if (tau.size() != 0) CheckSize("tau", tau.size(), chain.Dofs());
  const std::vector<SpatialChainBody>& bodies = chain.Bodies();
  const std::vector<SpatialChainJoint>& joints = chain.Joints();

  // Body 0: prescribed. Spatial velocity [omega; v_O] and spatial acceleration
  // [alpha; a_O - omega x v_O] (Featherstone's spatial acceleration of the body point at the
  // origin), in body-0 axes; gravity as the base acceleration -g (no body needs a weight force).
  const Eigen::Matrix3d rt0 = base.rotation.transpose();
  ws.rotation[0] = base.rotation;
  ws.velocity[0] << rt0 * base.angular_velocity, rt0 * base.velocity;
  ws.acc[0] << rt0 * base.angular_acceleration,
      rt0 * (base.acceleration - base.angular_velocity.cross(base.velocity) - gravity);

  // With a free turntable body 0 is articulated too: its rigid inertia and bias force start its
  // articulated ones (the prescribed foot carries whatever acts on body 0).
  if (free != nullptr) {
    ws.inertia_a[0] = BodyInertia(bodies[0]);
    ws.bias_force[0] = CrossForce(ws.velocity[0], ws.inertia_a[0] * ws.velocity[0]);
  }
  // Pass 1 (foot to tip): joint terms, velocities, velocity-product accelerations, bias forces.
  for (int i = 1; i < nb; ++i) {
    const Eigen::Vector3d rate = Rate(v, i);
    JointTerms(q, rate, i, ws);
    ws.rotation[i] = ws.rotation[i - 1] * ws.rel_rotation[i];
    const Eigen::Vector3d w_joint = ws.subspace[i] * rate;  // relative angular velocity
    Vector6d vi = ApplyMotion(ws.rel_rotation[i], bodies[i - 1].length, ws.velocity[i - 1]);
    vi.head<3>() += w_joint;
    ws.velocity[i] = vi;
    // c_i = [S' phi'; 0] + v_i x_m [S phi'; 0] (Featherstone 2008, Table 7.1, with c_J = S' phi').
    ws.bias_acc[i] = Angular(ws.subspace_rate[i]) + CrossMotion(vi, Angular(w_joint));
    ws.inertia_a[i] = BodyInertia(bodies[i]);
    ws.bias_force[i] = CrossForce(vi, ws.inertia_a[i] * vi);
  }
  // Applied point forces into body axes: [s e_x x f; f] (forces on body 0 are carried by the
  // prescribed base).
  for (const SpatialPointForce& f : forces) {
    const int i = chain.BodyIndexAt(f.x);
    if (i == 0 && free == nullptr) continue;
    const double s = f.x - chain.BodyStart(i);
    const Eigen::Vector3d local = ws.rotation[i].transpose() * f.force;
    Vector6d fs;
    fs << 0.0, -s * local.z(), s * local.y(), local;
    ws.bias_force[i] -= fs;
  }

  // Pass 2 (tip to foot): articulated inertias and bias forces. The spherical joint's S is
  // square and invertible, so the general multi-freedom step of Featherstone's Table 7.1
  // (IA - U D^-1 U^T with U = IA [S; 0], D = S^T A S) reduces to a form in which S does not appear: with
  // IA = [[A, B], [B^T, C]] (A rotational, about the joint) the joint passes no moment beyond
  // its sde torques, and
  //   Ia = [[0, 0], [0, C - B^T A^-1 B]],   pa = [m; p_lin + Ia_lin c_lin + (A^-1 B)^T (m - p_rot)]
  // with m = S^-T (tau - c phi - d phi') the joint moment in body axes (the generalised force
  // conjugate to phi is S^T m). Written this way the rotational rows of Ia are zero exactly: the
  // general form leaves round-off there, which the recursion amplified from body to body (a
  // relative residual of 1e-2 at n = 20 and O(1) at n = 25 on random bent chains;
  // docs/rfe-model.md sec. 14).
  for (int i = nb - 1; i >= 1; --i) {
    const Matrix6d& ia = ws.inertia_a[i];
    const Eigen::Matrix3d a_rot = ia.topLeftCorner<3, 3>();
    // A is symmetric positive definite: body i alone has diag(I_x, I_y + m a^2, I_z + m a^2)
    // about the joint, all > 0 (checked by SpatialChain), and the articulated rest adds a
    // positive semidefinite part.
    const Eigen::LLT<Eigen::Matrix3d> llt(a_rot);
    ws.a_inv[i] = llt.solve(Eigen::Matrix3d::Identity());  // A^-1
    const Eigen::Matrix3d k_mat = llt.solve(Eigen::Matrix3d(ia.topRightCorner<3, 3>()));
    ws.a_inv_b[i] = k_mat;
    const SpatialChainJoint& joint = joints[i - 1];
    const Eigen::Vector3d rate = Rate(v, i);
    const Eigen::Vector3d phi = q.segment<3>(3 * (i - 1));
    Eigen::Vector3d generalised =
        -joint.stiffness.cwiseProduct(phi) - joint.damping.cwiseProduct(rate);
    if (tau.size() != 0) generalised += tau.segment<3>(3 * (i - 1));
    // m = S^-T Q (the joint moment whose generalised force is Q = S^T m).
    const Eigen::Vector3d moment = ws.subspace_inv[i].transpose() * generalised;
    ws.moment_u[i] = moment - ws.bias_force[i].head<3>();  // m - p_rot
    if (i == 1 && free == nullptr) continue;  // body 0 is prescribed: nothing to pass on
    Eigen::Matrix3d lin = ia.bottomRightCorner<3, 3>() - ia.bottomLeftCorner<3, 3>() * k_mat;
    lin = 0.5 * (lin + lin.transpose()).eval();
    Vector6d pa;
    pa.head<3>() = moment;
    pa.tail<3>() = ws.bias_force[i].tail<3>() + lin * ws.bias_acc[i].tail<3>() +
                   k_mat.transpose() * ws.moment_u[i];
    // Parent += X^T [[0, 0], [0, L]] X with X = [[E, 0], [-E p x, E]]: with L' = E^T L E and
    // P = p x, the blocks are [[-P L' P, P L'], [-L' P, L']].
    const Eigen::Matrix3d& r = ws.rel_rotation[i];  // E^T
    const Eigen::Matrix3d lp = r * lin * r.transpose();
    const Eigen::Matrix3d px = Skew(Eigen::Vector3d(bodies[i - 1].length, 0.0, 0.0));
    const Eigen::Matrix3d lpx = lp * px;
    Matrix6d& parent = ws.inertia_a[i - 1];
    parent.topLeftCorner<3, 3>() -= px * lpx;
    parent.topRightCorner<3, 3>() += px * lp;
    parent.bottomLeftCorner<3, 3>() -= lpx;
    parent.bottomRightCorner<3, 3>() += lp;
    ws.bias_force[i - 1] += ApplyForceTransposed(r, bodies[i - 1].length, pa);
  }

  // The turntable, a revolute root joint: its motion subspace in body-0 axes at the joint point
  // is s = [R_W0^T u; R_W0^T (u x r_A)] (a turn about u through the origin moves the point r_A at
  // u x r_A), constant in body 0's axes, so the joint adds no velocity-product acceleration (and
  // body 0's spatial velocity is s psi'). With U = I^A_0 s and the provisional acceleration
  // a'_0 = [0; -R_W0^T g] of ws.acc[0]:
  //   psi'' = (M - b psi' - s . p^A_0 - U . a'_0) / (s . U + J_s),   a_0 = a'_0 + s psi''.
  double psi_ddot = 0.0;
  if (free != nullptr) {
    const SpatialTurntable& t = *free->turntable;
    Vector6d s_root;
    s_root << rt0 * t.axis, rt0 * t.axis.cross(base.position);
    const Vector6d u_root = ws.inertia_a[0] * s_root;
    const double d = s_root.dot(u_root) + t.inertia;
    psi_ddot = (free->torque - t.damping * free->psi_dot - s_root.dot(ws.bias_force[0]) -
                u_root.dot(ws.acc[0])) /
               d;
    ws.acc[0] += psi_ddot * s_root;
  }

  // Pass 3 (foot to tip): a' = X a_parent + c, the body's angular acceleration from its
  // rotational balance alpha = A^-1 (m - p_rot) - A^-1 B a'_lin, then q'' = S^-1 (alpha - a'_rot).
  for (int i = 1; i < nb; ++i) {
    Vector6d ai = ApplyMotion(ws.rel_rotation[i], bodies[i - 1].length, ws.acc[i - 1]);
    ai += ws.bias_acc[i];
    const Eigen::Vector3d alpha =
        ws.a_inv[i] * ws.moment_u[i] - ws.a_inv_b[i] * ai.tail<3>();
    qdd.segment<3>(3 * (i - 1)) = ws.subspace_inv[i] * (alpha - ai.head<3>());
    ai.head<3>() = alpha;
    ws.acc[i] = ai;
  }
  return psi_ddot;
}

}  // namespace

void SpatialChainForwardDynamics(
    const SpatialChain& chain, SpatialChainWorkspace& ws, const SpatialChainBase& base,
    const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
    const Eigen::Vector3d& gravity, std::span<const SpatialPointForce> forces,
    const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Ref<Eigen::VectorXd> qdd) {
  ForwardDynamics(chain, ws, base, q, v, gravity, forces, tau, qdd, nullptr);
}

double SpatialChainForwardDynamicsOnTurntable(
    const SpatialChain& chain, SpatialChainWorkspace& ws, const SpatialTurntable& turntable,
    double psi, double psi_dot, double torque, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Vector3d& gravity,
    std::span<const SpatialPointForce> forces, const Eigen::Ref<const Eigen::VectorXd>& tau,
    Eigen::Ref<Eigen::VectorXd> qdd) {
  // The base at psi'' = 0: body 0's velocity is exact, its acceleration the provisional one.
  const SpatialChainBase base = turntable.BaseAt(psi, psi_dot, 0.0);
  const FreeTurntable free{&turntable, psi_dot, torque};
  return ForwardDynamics(chain, ws, base, q, v, gravity, forces, tau, qdd, &free);
}

Eigen::Vector3d SpatialChainAngularMomentum(const SpatialChain& chain, SpatialChainWorkspace& ws,
                                            const SpatialChainBase& base,
                                            const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& v) {
  Kinematics(chain, base, q, &v, ws);
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int i = 0; i < ws.bodies; ++i) {
    const SpatialChainBody& b = chain.Bodies()[i];
    const Eigen::Matrix3d& r = ws.rotation[i];
    h += b.mass * ws.centroid[i].cross(ws.centroid_velocity[i]) +
         r * b.inertia.asDiagonal() * (r.transpose() * ws.omega[i]);
  }
  return h;
}

void SpatialChainInverseDynamics(
    const SpatialChain& chain, SpatialChainWorkspace& ws, const SpatialChainBase& base,
    const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
    const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Vector3d& gravity,
    std::span<const SpatialPointForce> forces, Eigen::Ref<Eigen::VectorXd> tau) {
  const int nb = ws.bodies;
  CheckSize("a", a.size(), chain.Dofs());
  CheckSize("tau", tau.size(), chain.Dofs());
  Kinematics(chain, base, q, &v, ws);
  GatherForces(chain, forces, ws);
  const std::vector<SpatialChainBody>& bodies = chain.Bodies();
  // Forward: absolute angular accelerations, d/dt (R_k S_k phi') = omega_k x (R_k S phi')
  // + R_k (S phi'' + S' phi'), and classical joint accelerations
  // r_{k+1}'' = r_k'' + alpha_k x d_k + omega_k x (omega_k x d_k), d_k = lambda_k R_k e_x.
  ws.alpha[0] = base.angular_acceleration;
  ws.joint_acc[0] = base.acceleration;
  for (int i = 0; i < nb; ++i) {
    if (i > 0) {
      const Eigen::Vector3d w_joint = ws.rotation[i] * (ws.subspace[i] * Rate(v, i));
      ws.alpha[i] =
          ws.alpha[i - 1] + ws.omega[i].cross(w_joint) +
          ws.rotation[i] * (ws.subspace[i] * a.segment<3>(3 * (i - 1)) + ws.subspace_rate[i]);
    }
    const Eigen::Vector3d d = ws.joint[i + 1] - ws.joint[i];
    ws.joint_acc[i + 1] =
        ws.joint_acc[i] + ws.alpha[i].cross(d) + ws.omega[i].cross(ws.omega[i].cross(d));
  }
  // Backward: the force f and the moment n about joint k that the subtree k..n needs from its
  // parent; tau_k = (R_k S_k)^T n_k + c phi + d phi' (the sde torques moved to the left).
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (int k = nb - 1; k >= 1; --k) {
    const SpatialChainBody& body = bodies[k];
    const Eigen::Matrix3d& r = ws.rotation[k];
    const Eigen::Vector3d c = ws.centroid[k] - ws.joint[k];
    const Eigen::Vector3d acc_c =
        ws.joint_acc[k] + ws.alpha[k].cross(c) + ws.omega[k].cross(ws.omega[k].cross(c));
    const Eigen::Vector3d inertial = body.mass * (acc_c - gravity);
    const Eigen::Matrix3d inertia_w = r * body.inertia.asDiagonal() * r.transpose();
    const Eigen::Vector3d d = ws.joint[k + 1] - ws.joint[k];
    n += d.cross(f) + c.cross(inertial) + inertia_w * ws.alpha[k] +
         ws.omega[k].cross(inertia_w * ws.omega[k]) - ws.ext_moment[k];
    f += inertial - ws.ext_force[k];
    const SpatialChainJoint& joint = chain.Joints()[k - 1];
    tau.segment<3>(3 * (k - 1)) = (r * ws.subspace[k]).transpose() * n +
                                  joint.stiffness.cwiseProduct(q.segment<3>(3 * (k - 1))) +
                                  joint.damping.cwiseProduct(Rate(v, k));
  }
}

void SpatialChainBiasForces(const SpatialChain& chain, SpatialChainWorkspace& ws,
                            const SpatialChainBase& base,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v,
                            const Eigen::Vector3d& gravity,
                            std::span<const SpatialPointForce> forces,
                            Eigen::Ref<Eigen::VectorXd> b) {
  // a = 0 without a temporary: b is written only after the forward pass has read a.
  CheckSize("b", b.size(), chain.Dofs());
  b.setZero();
  SpatialChainInverseDynamics(chain, ws, base, q, v, b, gravity, forces, b);
}

void SpatialChainMassMatrix(const SpatialChain& chain, SpatialChainWorkspace& ws,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            Eigen::Ref<Eigen::MatrixXd> h) {
  const int nb = ws.bodies;
  const int dofs = chain.Dofs();
  CheckSize("q", q.size(), dofs);
  if (h.rows() != dofs || h.cols() != dofs) {
    throw std::logic_error("SpatialChainMassMatrix: h must be 3n x 3n");
  }
  const std::vector<SpatialChainBody>& bodies = chain.Bodies();
  for (int i = 1; i < nb; ++i) {
    JointTerms(q, Eigen::Vector3d::Zero(), i, ws);
    ws.inertia_a[i] = BodyInertia(bodies[i]);
  }
  // Composite inertias tip to foot; H_kk = S^T Ic_k S, then the force F = Ic_k S carried to each
  // ancestor j gives H_jk = S_j^T F (F's angular rows: S has no linear part).
  for (int k = nb - 1; k >= 1; --k) {
    Eigen::Matrix<double, 6, 3> force = ws.inertia_a[k].leftCols<3>() * ws.subspace[k];
    const int ck = 3 * (k - 1);
    h.block<3, 3>(ck, ck) = ws.subspace[k].transpose() * force.topRows<3>();
    for (int j = k; j > 1; --j) {
      for (int col = 0; col < 3; ++col) {
        force.col(col) =
            ApplyForceTransposed(ws.rel_rotation[j], bodies[j - 1].length, force.col(col));
      }
      const int cj = 3 * (j - 2);
      h.block<3, 3>(cj, ck) = ws.subspace[j - 1].transpose() * force.topRows<3>();
      h.block<3, 3>(ck, cj) = h.block<3, 3>(cj, ck).transpose();
    }
    if (k > 1) {
      const Matrix6d x = MotionTransform(ws.rel_rotation[k], bodies[k - 1].length);
      ws.inertia_a[k - 1].noalias() += x.transpose() * ws.inertia_a[k] * x;
    }
  }
}

double SpatialChainKineticEnergy(const SpatialChain& chain, SpatialChainWorkspace& ws,
                                 const SpatialChainBase& base,
                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& v) {
  Kinematics(chain, base, q, &v, ws);
  double t = 0.0;
  for (int i = 0; i < ws.bodies; ++i) {
    const SpatialChainBody& body = chain.Bodies()[i];
    const Eigen::Vector3d w_body = ws.rotation[i].transpose() * ws.omega[i];
    t += 0.5 * (body.mass * ws.centroid_velocity[i].squaredNorm() +
                w_body.dot(body.inertia.cwiseProduct(w_body)));
  }
  return t;
}

double SpatialChainGravityEnergy(const SpatialChain& chain, SpatialChainWorkspace& ws,
                                 const SpatialChainBase& base,
                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Vector3d& gravity) {
  Kinematics(chain, base, q, nullptr, ws);
  double u = 0.0;
  for (int i = 0; i < ws.bodies; ++i) u -= chain.Bodies()[i].mass * gravity.dot(ws.centroid[i]);
  return u;
}

double SpatialChainElasticEnergy(const SpatialChain& chain,
                                 const Eigen::Ref<const Eigen::VectorXd>& q) {
  CheckSize("q", q.size(), chain.Dofs());
  double u = 0.0;
  for (int k = 1; k <= chain.JointCount(); ++k) {
    const Eigen::Vector3d phi = q.segment<3>(3 * (k - 1));
    u += 0.5 * phi.dot(chain.Joints()[k - 1].stiffness.cwiseProduct(phi));
  }
  return u;
}

double SpatialChainDissipationPower(const SpatialChain& chain,
                                    const Eigen::Ref<const Eigen::VectorXd>& v) {
  CheckSize("v", v.size(), chain.Dofs());
  double p = 0.0;
  for (int k = 1; k <= chain.JointCount(); ++k) {
    const Eigen::Vector3d rate = Rate(v, k);
    p += rate.dot(chain.Joints()[k - 1].damping.cwiseProduct(rate));
  }
  return p;
}

SpatialChainLinearisation LinearizeSpatialChain(const SpatialChain& chain) {
  const int n = chain.JointCount();
  const int dofs = chain.Dofs();
  const std::vector<SpatialChainBody>& bodies = chain.Bodies();
  SpatialChainLinearisation lin{Eigen::MatrixXd::Zero(dofs, dofs),
                                Eigen::MatrixXd::Zero(dofs, dofs),
                                Eigen::MatrixXd::Zero(dofs, dofs)};
  // Straight chain along body 0's x, S = I: a rate phi_ja' turns the bodies i >= j rigidly about
  // axis a through joint j. Torsion moves no axis point, so it meets only the axial inertias;
  // bending about y or z moves the centroid x_Ci by (x_Ci - x_j) transversely (along -z or +y),
  // so for m = max(j, k):
  //   M_xx(j, k) = sum_{i>=m} Ix_i,
  //   M_yy(j, k) = sum_{i>=m} [m_i (x_Ci - x_j)(x_Ci - x_k) + Iy_i], M_zz likewise with Iz_i,
  // and the three axes do not couple (their transverse displacements are orthogonal).
  // Suffix sums over the bodies i >= k make it O(n^2): with x_C = x_Ci,
  //   sum m (x_C - x_j)(x_C - x_k) = S2_m - (x_j + x_k) S1_m + x_j x_k S0_m.
  std::vector<double> s0(n + 2, 0.0), s1(n + 2, 0.0), s2(n + 2, 0.0);
  std::vector<Eigen::Vector3d> si(n + 2, Eigen::Vector3d::Zero());
  for (int i = n; i >= 1; --i) {
    const SpatialChainBody& b = bodies[i];
    const double xc = chain.BodyStart(i) + b.centroid;
    s0[i] = s0[i + 1] + b.mass;
    s1[i] = s1[i + 1] + b.mass * xc;
    s2[i] = s2[i + 1] + b.mass * xc * xc;
    si[i] = si[i + 1] + b.inertia;
  }
  for (int j = 1; j <= n; ++j) {
    for (int k = j; k <= n; ++k) {
      const double xj = chain.BodyStart(j), xk = chain.BodyStart(k);
      const double arm = s2[k] - (xj + xk) * s1[k] + xj * xk * s0[k];
      const Eigen::Vector3d sum(si[k].x(), arm + si[k].y(), arm + si[k].z());
      for (int a = 0; a < 3; ++a) {
        lin.mass(3 * (j - 1) + a, 3 * (k - 1) + a) = sum[a];
        lin.mass(3 * (k - 1) + a, 3 * (j - 1) + a) = sum[a];
      }
    }
    lin.stiffness.diagonal().segment<3>(3 * (j - 1)) = chain.Joints()[j - 1].stiffness;
    lin.damping.diagonal().segment<3>(3 * (j - 1)) = chain.Joints()[j - 1].damping;
  }
  return lin;
}

SpatialChainArmatureFactor::SpatialChainArmatureFactor(const SpatialChain& chain)
    : bodies(chain.BodyCount()),
      ws(chain),
      inertia_a(bodies, Matrix6d::Zero()),
      w(bodies, Eigen::Matrix3d::Zero()),
      bias(bodies, Vector6d::Zero()),
      moment(bodies, Eigen::Vector3d::Zero()) {}

bool SpatialChainArmatureFactorize(const SpatialChain& chain,
                                   const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& armature,
                                   SpatialChainArmatureFactor& f) {
  const int nb = f.bodies;
  CheckSize("q", q.size(), chain.Dofs());
  CheckSize("armature", armature.size(), chain.Dofs());
  const std::vector<SpatialChainBody>& bodies = chain.Bodies();
  for (int i = 1; i < nb; ++i) {
    JointTerms(q, Eigen::Vector3d::Zero(), i, f.ws);
    f.inertia_a[i] = BodyInertia(bodies[i]);
  }
  // Tip to foot. The general step would pass IA - U D^-1 U^T with U = IA [S; 0] and
  // D = S^T A S + diag(a). With N = S^-T diag(a) S^-1 (the armature in body axes),
  // S D^-1 S^T = (A + N)^-1 = W, so the rotational block A - A W A = A W N, the mixed one
  // B - A W B = N W B and the linear one C - B^T W B: no difference of nearly equal terms when the
  // armature is small (where the general form leaves round-off in rows that should be ~N).
  for (int i = nb - 1; i >= 1; --i) {
    const Matrix6d& ia = f.inertia_a[i];
    const Eigen::Matrix3d& s_inv = f.ws.subspace_inv[i];
    const Eigen::Vector3d a = armature.segment<3>(3 * (i - 1));
    const Eigen::Matrix3d n_mat = s_inv.transpose() * a.asDiagonal() * s_inv;
    const Eigen::LLT<Eigen::Matrix3d> llt(ia.topLeftCorner<3, 3>() + n_mat);
    if (llt.info() != Eigen::Success || !std::isfinite(n_mat.sum())) return false;
    f.w[i] = llt.solve(Eigen::Matrix3d::Identity());
    if (i == 1) continue;  // body 0 is held: nothing to pass on
    const Eigen::Matrix3d& w = f.w[i];
    const Eigen::Matrix3d b = ia.topRightCorner<3, 3>();
    const Eigen::Matrix3d wn = w * n_mat;
    Matrix6d reduced;
    Eigen::Matrix3d rot = ia.topLeftCorner<3, 3>() * wn;
    reduced.topLeftCorner<3, 3>() = 0.5 * (rot + rot.transpose());
    reduced.topRightCorner<3, 3>() = wn.transpose() * b;  // N W B
    reduced.bottomLeftCorner<3, 3>() = reduced.topRightCorner<3, 3>().transpose();
    Eigen::Matrix3d lin = ia.bottomRightCorner<3, 3>() - b.transpose() * w * b;
    reduced.bottomRightCorner<3, 3>() = 0.5 * (lin + lin.transpose());
    const Matrix6d x = MotionTransform(f.ws.rel_rotation[i], bodies[i - 1].length);
    f.inertia_a[i - 1].noalias() += x.transpose() * reduced * x;
  }
  return true;
}

void SpatialChainArmatureSolve(const SpatialChain& chain, SpatialChainArmatureFactor& f,
                               const Eigen::Ref<const Eigen::VectorXd>& r,
                               Eigen::Ref<Eigen::VectorXd> y) {
  const int nb = f.bodies;
  CheckSize("r", r.size(), chain.Dofs());
  CheckSize("y", y.size(), chain.Dofs());
  const std::vector<SpatialChainBody>& bodies = chain.Bodies();
  for (int i = 0; i < nb; ++i) f.bias[i].setZero();
  // Tip to foot: the joint moment less the bias, m_k = S^-T r_k - p_rot; with U D^-1 u =
  // [A W m; B^T W m] the parent receives X^T (p + [A W m; B^T W m]) (no velocity terms).
  for (int i = nb - 1; i >= 1; --i) {
    const Eigen::Vector3d m =
        f.ws.subspace_inv[i].transpose() * r.segment<3>(3 * (i - 1)) - f.bias[i].head<3>();
    f.moment[i] = m;
    if (i == 1) continue;
    const Eigen::Vector3d wm = f.w[i] * m;
    Vector6d pa = f.bias[i];
    pa.head<3>() += f.inertia_a[i].topLeftCorner<3, 3>() * wm;
    pa.tail<3>() += f.inertia_a[i].topRightCorner<3, 3>().transpose() * wm;
    f.bias[i - 1] += ApplyForceTransposed(f.ws.rel_rotation[i], bodies[i - 1].length, pa);
  }
  // Foot to tip, body 0 at rest: a' = X a_parent, y_k = S^-1 W (m - A a'_rot - B a'_lin) and
  // a_k = a' + [S y_k; 0]. Read every r_k before y overwrites it (tip to foot above).
  Vector6d ap = Vector6d::Zero();
  for (int i = 1; i < nb; ++i) {
    Vector6d ai = ApplyMotion(f.ws.rel_rotation[i], bodies[i - 1].length, ap);
    const Matrix6d& ia = f.inertia_a[i];
    const Eigen::Vector3d turn = f.w[i] * (f.moment[i] - ia.topLeftCorner<3, 3>() * ai.head<3>() -
                                           ia.topRightCorner<3, 3>() * ai.tail<3>());
    y.segment<3>(3 * (i - 1)) = f.ws.subspace_inv[i] * turn;
    ai.head<3>() += turn;
    ap = ai;
  }
}

}  // namespace rfekit::rfe
