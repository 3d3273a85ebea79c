// Planar RFE chain: kinematics, articulated-body forward dynamics, composite-rigid-body mass
// matrix, Newton-Euler inverse dynamics and energies (planar_chain.h; docs/rfe-model.md sec. 4).
#include "rfe/planar_chain.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rfekit::rfe {
namespace {

Eigen::Vector2d E(double t) { return {std::cos(t), std::sin(t)}; }
Eigen::Vector2d EPerp(double t) { return {-std::sin(t), std::cos(t)}; }
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The sizes of the chain algorithms' arguments are the caller's invariants (a model's own state
// layout), not user input: a mismatch is a programming error (std::logic_error).
void CheckSize(const char* what, Eigen::Index got, int want) {
  if (got != want) {
    throw std::logic_error(std::string("planar chain: ") + what + " has " +
                                std::to_string(got) + " entries, expected n + 1 = " +
                                std::to_string(want));
  }
}

// Absolute angles, joints, centroids; velocities when v != nullptr (else zero).
void Kinematics(const RfeModel& model, const Eigen::Vector2d& base,
                const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>* v, PlanarChainWorkspace& ws) {
  const int nb = ws.bodies;
  CheckSize("q", q.size(), nb);
  if (v != nullptr) CheckSize("v", v->size(), nb);
  const std::vector<RigidElement>& rfes = model.Rfes();
  double theta = 0.0;
  double omega = 0.0;
  ws.joint[0] = base;
  ws.joint_velocity[0].setZero();
  for (int i = 0; i < nb; ++i) {
    theta += q[i];
    omega += v != nullptr ? (*v)[i] : 0.0;
    ws.theta[i] = theta;
    ws.omega[i] = omega;
    const Eigen::Vector2d e = E(theta);
    ws.cos_theta[i] = e.x();
    ws.sin_theta[i] = e.y();
    const Eigen::Vector2d ep(-e.y(), e.x());
    const RigidElement& r = rfes[i];
    ws.centroid[i] = ws.joint[i] + r.centroid * e;
    ws.centroid_velocity[i] = ws.joint_velocity[i] + (r.centroid * omega) * ep;
    ws.joint[i + 1] = ws.joint[i] + r.length * e;
    ws.joint_velocity[i + 1] = ws.joint_velocity[i] + (r.length * omega) * ep;
  }
}

// Gathers the point forces per body (world resultant and moment about the body's joint) from
// the kinematics in ws.
void GatherForces(const RfeModel& model, std::span<const PointForce> forces,
                  PlanarChainWorkspace& ws) {
  for (int i = 0; i < ws.bodies; ++i) {
    ws.ext_force[i].setZero();
    ws.ext_moment[i] = 0.0;
  }
  for (const PointForce& f : forces) {
    const int i = model.RfeIndexAt(f.x);
    const double s = f.x - model.Rfes()[i].x_begin;
    ws.ext_force[i] += f.force;
    ws.ext_moment[i] += Cross(s * E(ws.theta[i]), f.force);
  }
}

// Sde torque on joint i (none at the foot pin, i = 0).
double SdeTorque(const RfeModel& model, int i, double qi, double vi) {
  if (i == 0) return 0.0;
  const SpringDampingElement& sde = model.Sdes()[i - 1];
  return -sde.stiffness * qi - sde.damping * vi;
}

}  // namespace

PlanarChainWorkspace::PlanarChainWorkspace(const RfeModel& model)
    : bodies(model.ElementCount() + 1),
      theta(bodies),
      omega(bodies),
      joint(bodies + 1),
      joint_velocity(bodies + 1),
      centroid(bodies),
      centroid_velocity(bodies),
      cos_theta(bodies),
      sin_theta(bodies),
      ext_force(bodies),
      ext_moment(bodies),
      cos_q(bodies),
      sin_q(bodies),
      velocity(bodies),
      bias_acc(bodies),
      inertia_a(bodies),
      bias_force(bodies),
      u_vec(bodies),
      d_inv(bodies),
      u_scalar(bodies),
      acc(bodies),
      comp_mass(bodies + 1),
      comp_inertia(bodies + 1),
      comp_first(bodies + 1),
      alpha(bodies),
      joint_acc(bodies + 1) {}

void ChainKinematics(const RfeModel& model, const Eigen::Vector2d& base,
                     const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, PlanarChainWorkspace& ws) {
  Kinematics(model, base, q, &v, ws);
}

Eigen::Vector2d ChainPointPosition(const RfeModel& model, const PlanarChainWorkspace& ws,
                                   double x) {
  const int i = model.RfeIndexAt(x);
  return ws.joint[i] + (x - model.Rfes()[i].x_begin) * E(ws.theta[i]);
}

Eigen::Vector2d ChainPointVelocity(const RfeModel& model, const PlanarChainWorkspace& ws,
                                   double x) {
  const int i = model.RfeIndexAt(x);
  return ws.joint_velocity[i] + ((x - model.Rfes()[i].x_begin) * ws.omega[i]) * EPerp(ws.theta[i]);
}

void ChainPointJacobian(const RfeModel& model, const PlanarChainWorkspace& ws, double x,
                        Eigen::Ref<Eigen::MatrixXd> jacobian) {
  if (jacobian.rows() != 2 || jacobian.cols() != ws.bodies) {
    throw std::logic_error("ChainPointJacobian: jacobian must be 2 x (n + 1)");
  }
  const int i = model.RfeIndexAt(x);
  const Eigen::Vector2d r = ChainPointPosition(model, ws, x);
  // d r / d q_k = e_z x (r - r_k) for k <= i (a rotation about joint k), 0 beyond.
  for (int k = 0; k < ws.bodies; ++k) {
    if (k <= i) {
      const Eigen::Vector2d d = r - ws.joint[k];
      jacobian(0, k) = -d.y();
      jacobian(1, k) = d.x();
    } else {
      jacobian.col(k).setZero();
    }
  }
}

namespace {

// The articulated-body passes of ChainForwardDynamics; kAfterKinematics: the cos and sin of the
// absolute angles come from a preceding ChainKinematics of the same q (ws.cos_theta, sin_theta).
// A template parameter, so that neither variant pays for the other's branch in its loops.
// prescribed_qdd0 (may be null): joint 0's acceleration is given, not solved; *joint0_torque then
// receives the extra torque at joint 0 that makes it so.
template <bool kAfterKinematics>
void ForwardDynamics(const RfeModel& model, PlanarChainWorkspace& ws,
                     const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Vector2d& gravity,
                     std::span<const PointForce> forces,
                     const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Ref<Eigen::VectorXd> qdd,
                     const double* prescribed_qdd0 = nullptr, double* joint0_torque = nullptr) {
  const int nb = ws.bodies;
  CheckSize("q", q.size(), nb);
  CheckSize("v", v.size(), nb);
  CheckSize("qdd", qdd.size(), nb);
  if (tau.size() != 0) CheckSize("tau", tau.size(), nb);
  const std::vector<RigidElement>& rfes = model.Rfes();

  // Spatial planar algebra in body frames (Featherstone 2008, sec. 2.16 planar vectors):
  // motion [omega, v_x, v_y], force [n, f_x, f_y]. Body i's frame sits at joint i, rotated by q_i
  // and shifted by lambda_{i-1} along the parent's x axis: with c, s of q_i,
  //   X_i = [[1, 0, 0], [s lambda, c, s], [c lambda, -s, c]]  (parent -> child motion).
  // Pass 1: velocities, velocity-product accelerations, rigid inertias and bias forces.
  double theta = 0.0;
  Eigen::Vector3d vp = Eigen::Vector3d::Zero();
  for (int i = 0; i < nb; ++i) {
    double c, s;
    if constexpr (kAfterKinematics) {
      // q_i = theta_i - theta_{i-1} (theta_{-1} = 0): cos(a - b), sin(a - b) by the difference
      // formulas.
      const double ct = ws.cos_theta[i];
      const double st = ws.sin_theta[i];
      const double cp = i == 0 ? 1.0 : ws.cos_theta[i - 1];
      const double sp = i == 0 ? 0.0 : ws.sin_theta[i - 1];
      c = ct * cp + st * sp;
      s = st * cp - ct * sp;
    } else {
      c = std::cos(q[i]);
      s = std::sin(q[i]);
      theta += q[i];
      ws.theta[i] = theta;
    }
    ws.cos_q[i] = c;
    ws.sin_q[i] = s;
    const double lp = i == 0 ? 0.0 : rfes[i - 1].length;
    const double px = vp[1];
    const double py = vp[2] + vp[0] * lp;
    Eigen::Vector3d vi(vp[0] + v[i], c * px + s * py, -s * px + c * py);
    ws.velocity[i] = vi;
    // c_i = v_i x_m (S qd_i), S = [1, 0, 0].
    ws.bias_acc[i] = Eigen::Vector3d(0.0, vi[2] * v[i], -vi[1] * v[i]);
    // Rigid-body inertia about the joint, centroid at (a, 0):
    //   I = [[I_C + m a^2, 0, m a], [0, m, 0], [m a, 0, m]], momentum h = I v.
    const RigidElement& r = rfes[i];
    const double m = r.mass;
    const double ma = m * r.centroid;
    const double io = r.inertia + ma * r.centroid;
    Eigen::Matrix3d& inertia = ws.inertia_a[i];
    inertia << io, 0.0, ma, 0.0, m, 0.0, ma, 0.0, m;
    const Eigen::Vector3d h(io * vi[0] + ma * vi[2], m * vi[1], ma * vi[0] + m * vi[2]);
    // v x_f h = [v_x h_y - v_y h_x, -omega h_y, omega h_x].
    ws.bias_force[i] =
        Eigen::Vector3d(vi[1] * h[2] - vi[2] * h[1], -vi[0] * h[2], vi[0] * h[1]);
    vp = vi;
  }
  // Applied point forces, converted to body frames (moment about the joint is frame-invariant).
  for (int i = 0; i < nb; ++i) {
    ws.ext_force[i].setZero();
    ws.ext_moment[i] = 0.0;
  }
  for (const PointForce& f : forces) {
    const int i = model.RfeIndexAt(f.x);
    const double sx = f.x - rfes[i].x_begin;
    const double ct = kAfterKinematics ? ws.cos_theta[i] : std::cos(ws.theta[i]);
    const double st = kAfterKinematics ? ws.sin_theta[i] : std::sin(ws.theta[i]);
    const Eigen::Vector2d local(ct * f.force.x() + st * f.force.y(),
                                -st * f.force.x() + ct * f.force.y());
    ws.bias_force[i] -= Eigen::Vector3d(sx * local.y(), local.x(), local.y());
  }

  // Pass 2 (tip to foot): articulated inertias and bias forces.
  for (int i = nb - 1; i >= 0; --i) {
    const Eigen::Matrix3d& ia = ws.inertia_a[i];
    const Eigen::Vector3d u_vec = ia.col(0);
    const double d_inv = 1.0 / ia(0, 0);
    const double torque = (tau.size() != 0 ? tau[i] : 0.0) + SdeTorque(model, i, q[i], v[i]);
    const double u = torque - ws.bias_force[i][0];
    ws.u_vec[i] = u_vec;
    ws.d_inv[i] = d_inv;
    ws.u_scalar[i] = u;
    if (i == 0) break;
    // Ia = IA - U U^T / D has a zero first row and column (Ia S = 0): only its lower 2 x 2
    // block B is needed. With X = [[1, 0], [E p, E]], p = [0, lambda_{i-1}] and B' = E^T B E,
    //   X^T Ia X = [[lambda^2 B'_11, lambda B'_01, lambda B'_11], [., B'], [., B']],
    //   X^T f    = [f_0 + lambda (E^T f_lin)_y, E^T f_lin].
    Eigen::Matrix2d b;
    b(0, 0) = ia(1, 1) - d_inv * u_vec[1] * u_vec[1];
    b(0, 1) = ia(1, 2) - d_inv * u_vec[1] * u_vec[2];
    b(1, 0) = b(0, 1);
    b(1, 1) = ia(2, 2) - d_inv * u_vec[2] * u_vec[2];
    const Eigen::Vector3d& pb = ws.bias_force[i];
    const Eigen::Vector3d& ci = ws.bias_acc[i];  // [0, c_x, c_y]
    const Eigen::Vector2d pa_lin = pb.tail<2>() + b * ci.tail<2>() + (u * d_inv) * u_vec.tail<2>();
    const double pa0 = pb[0] + u;  // U_0 u / D = u
    const double c = ws.cos_q[i];
    const double s = ws.sin_q[i];
    const double lp = rfes[i - 1].length;
    Eigen::Matrix2d et;  // E^T = R(q_i)
    et << c, -s, s, c;
    const Eigen::Matrix2d bp = et * b * et.transpose();
    Eigen::Matrix3d& parent = ws.inertia_a[i - 1];
    parent(0, 0) += lp * lp * bp(1, 1);
    parent(0, 1) += lp * bp(0, 1);
    parent(1, 0) += lp * bp(0, 1);
    parent(0, 2) += lp * bp(1, 1);
    parent(2, 0) += lp * bp(1, 1);
    parent.bottomRightCorner<2, 2>() += bp;
    const Eigen::Vector2d g = et * pa_lin;
    ws.bias_force[i - 1] += Eigen::Vector3d(pa0 + lp * g.y(), g.x(), g.y());
  }

  // Pass 3 (foot to tip): accelerations; gravity enters as the base acceleration -g.
  Eigen::Vector3d ap(0.0, -gravity.x(), -gravity.y());
  for (int i = 0; i < nb; ++i) {
    const double c = ws.cos_q[i];
    const double s = ws.sin_q[i];
    const double lp = i == 0 ? 0.0 : rfes[i - 1].length;
    const double px = ap[1];
    const double py = ap[2] + ap[0] * lp;
    Eigen::Vector3d ai(ap[0], c * px + s * py, -s * px + c * py);
    ai += ws.bias_acc[i];
    double qddi;
    if (i == 0 && prescribed_qdd0 != nullptr) {
      // The torque that gives joint 0 its acceleration: D qdd = u + tau_extra - U . a.
      qddi = *prescribed_qdd0;
      *joint0_torque = qddi / ws.d_inv[0] - ws.u_scalar[0] + ws.u_vec[0].dot(ai);
    } else {
      qddi = (ws.u_scalar[i] - ws.u_vec[i].dot(ai)) * ws.d_inv[i];
    }
    qdd[i] = qddi;
    ai[0] += qddi;
    ws.acc[i] = ai;
    ap = ai;
  }
}

}  // namespace

void ChainForwardDynamics(const RfeModel& model, PlanarChainWorkspace& ws,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v,
                          const Eigen::Vector2d& gravity, std::span<const PointForce> forces,
                          const Eigen::Ref<const Eigen::VectorXd>& tau,
                          Eigen::Ref<Eigen::VectorXd> qdd) {
  ForwardDynamics<false>(model, ws, q, v, gravity, forces, tau, qdd);
}

void ChainForwardDynamicsAfterKinematics(const RfeModel& model, PlanarChainWorkspace& ws,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& v,
                                         const Eigen::Vector2d& gravity,
                                         std::span<const PointForce> forces,
                                         const Eigen::Ref<const Eigen::VectorXd>& tau,
                                         Eigen::Ref<Eigen::VectorXd> qdd) {
  ForwardDynamics<true>(model, ws, q, v, gravity, forces, tau, qdd);
}

double ChainForwardDynamicsPrescribedAfterKinematics(
    const RfeModel& model, PlanarChainWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& v, double qdd0, const Eigen::Vector2d& gravity,
    std::span<const PointForce> forces, const Eigen::Ref<const Eigen::VectorXd>& tau,
    Eigen::Ref<Eigen::VectorXd> qdd) {
  double torque = 0.0;
  ForwardDynamics<true>(model, ws, q, v, gravity, forces, tau, qdd, &qdd0, &torque);
  return torque;
}

void ChainMassMatrix(const RfeModel& model, PlanarChainWorkspace& ws,
                     const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> h) {
  const int nb = ws.bodies;
  if (h.rows() != nb || h.cols() != nb) {
    throw std::logic_error("ChainMassMatrix: h must be (n + 1) x (n + 1)");
  }
  Kinematics(model, Eigen::Vector2d::Zero(), q, nullptr, ws);
  const std::vector<RigidElement>& rfes = model.Rfes();
  // Composites of rfes k..n about joint k, by the backward recursion.
  ws.comp_mass[nb] = 0.0;
  ws.comp_inertia[nb] = 0.0;
  ws.comp_first[nb].setZero();
  for (int k = nb - 1; k >= 0; --k) {
    const Eigen::Vector2d d = ws.joint[k + 1] - ws.joint[k];
    const Eigen::Vector2d rc = ws.centroid[k] - ws.joint[k];
    const RigidElement& r = rfes[k];
    ws.comp_inertia[k] = ws.comp_inertia[k + 1] + 2.0 * d.dot(ws.comp_first[k + 1]) +
                         ws.comp_mass[k + 1] * d.squaredNorm() + r.mass * rc.squaredNorm() +
                         r.inertia;
    ws.comp_first[k] = ws.comp_first[k + 1] + ws.comp_mass[k + 1] * d + r.mass * rc;
    ws.comp_mass[k] = ws.comp_mass[k + 1] + r.mass;
  }
  for (int k = 0; k < nb; ++k) {
    for (int j = 0; j <= k; ++j) {
      const double value = ws.comp_inertia[k] + (ws.joint[k] - ws.joint[j]).dot(ws.comp_first[k]);
      h(j, k) = value;
      h(k, j) = value;
    }
  }
}

void ChainInverseDynamics(const RfeModel& model, PlanarChainWorkspace& ws,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v,
                          const Eigen::Ref<const Eigen::VectorXd>& a,
                          const Eigen::Vector2d& gravity, std::span<const PointForce> forces,
                          Eigen::Ref<Eigen::VectorXd> tau) {
  const int nb = ws.bodies;
  CheckSize("a", a.size(), nb);
  CheckSize("tau", tau.size(), nb);
  Kinematics(model, Eigen::Vector2d::Zero(), q, &v, ws);
  GatherForces(model, forces, ws);
  const std::vector<RigidElement>& rfes = model.Rfes();
  // Forward: absolute angular accelerations and joint accelerations (docs/rfe-model.md sec. 4:
  // r'' = ... + lambda (alpha e_perp - omega^2 e)).
  double alpha = 0.0;
  ws.joint_acc[0].setZero();
  for (int i = 0; i < nb; ++i) {
    alpha += a[i];
    ws.alpha[i] = alpha;
    const Eigen::Vector2d e = E(ws.theta[i]);
    const Eigen::Vector2d tangential = alpha * Eigen::Vector2d(-e.y(), e.x()) -
                                       ws.omega[i] * ws.omega[i] * e;
    ws.joint_acc[i + 1] = ws.joint_acc[i] + rfes[i].length * tangential;
  }
  // Backward: force f and moment n (about joint k) transmitted into the subtree k..n.
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  double n = 0.0;
  for (int k = nb - 1; k >= 0; --k) {
    const RigidElement& r = rfes[k];
    const Eigen::Vector2d e = E(ws.theta[k]);
    const Eigen::Vector2d acc_c =
        ws.joint_acc[k] + r.centroid * (ws.alpha[k] * Eigen::Vector2d(-e.y(), e.x()) -
                                        ws.omega[k] * ws.omega[k] * e);
    const Eigen::Vector2d inertial = r.mass * (acc_c - gravity);
    const Eigen::Vector2d d = ws.joint[k + 1] - ws.joint[k];
    n += Cross(d, f) + Cross(ws.centroid[k] - ws.joint[k], inertial) + r.inertia * ws.alpha[k] -
         ws.ext_moment[k];
    f += inertial - ws.ext_force[k];
    tau[k] = n - SdeTorque(model, k, q[k], v[k]);
  }
}

void ChainBiasForces(const RfeModel& model, PlanarChainWorkspace& ws,
                     const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Vector2d& gravity,
                     std::span<const PointForce> forces, Eigen::Ref<Eigen::VectorXd> b) {
  // a = 0 without a temporary: alpha and joint accelerations then reduce to the centripetal ones.
  CheckSize("b", b.size(), ws.bodies);
  b.setZero();
  ChainInverseDynamics(model, ws, q, v, b, gravity, forces, b);
}

double ChainKineticEnergy(const RfeModel& model, PlanarChainWorkspace& ws,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v) {
  Kinematics(model, Eigen::Vector2d::Zero(), q, &v, ws);
  double t = 0.0;
  for (int i = 0; i < ws.bodies; ++i) {
    const RigidElement& r = model.Rfes()[i];
    t += 0.5 * (r.mass * ws.centroid_velocity[i].squaredNorm() +
                r.inertia * ws.omega[i] * ws.omega[i]);
  }
  return t;
}

double ChainPotentialEnergy(const RfeModel& model, PlanarChainWorkspace& ws,
                            const Eigen::Vector2d& base, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Vector2d& gravity) {
  Kinematics(model, base, q, nullptr, ws);
  double u = 0.0;
  for (int i = 0; i < ws.bodies; ++i) {
    u -= model.Rfes()[i].mass * gravity.dot(ws.centroid[i]);
    if (i > 0) u += 0.5 * model.Sdes()[i - 1].stiffness * q[i] * q[i];
  }
  return u;
}


ChainArmatureFactor::ChainArmatureFactor(const RfeModel& model)
    : bodies(model.ElementCount() + 1),
      cos_q(bodies),
      sin_q(bodies),
      inertia_a(bodies),
      u_vec(bodies),
      d_inv(bodies),
      bias(bodies),
      u_scalar(bodies) {}

namespace {

// Motion transform from body i's parent frame to body i's (ChainForwardDynamics' X_i), as a
// 3 x 3 matrix on [omega, v_x, v_y].
Eigen::Matrix3d MotionTransform(double c, double s, double parent_length) {
  Eigen::Matrix3d x;
  x << 1.0, 0.0, 0.0, s * parent_length, c, s, c * parent_length, -s, c;
  return x;
}

}  // namespace

void ChainArmatureFactorize(const RfeModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& armature, bool lock_joint0,
                            ChainArmatureFactor& f) {
  const int nb = f.bodies;
  CheckSize("q", q.size(), nb);
  CheckSize("armature", armature.size(), nb);
  const std::vector<RigidElement>& rfes = model.Rfes();
  f.lock_joint0 = lock_joint0;
  for (int i = 0; i < nb; ++i) {
    f.cos_q[i] = std::cos(q[i]);
    f.sin_q[i] = std::sin(q[i]);
    // Rigid-body inertia about the joint, centroid at (a, 0) (as in ChainForwardDynamics).
    const RigidElement& r = rfes[i];
    const double m = r.mass;
    const double ma = m * r.centroid;
    const double io = r.inertia + ma * r.centroid;
    f.inertia_a[i] << io, 0.0, ma, 0.0, m, 0.0, ma, 0.0, m;
  }
  // Tip to foot: I^A_parent += X^T (I^A - U U^T / D) X. With an armature, I^a S = U (1 - U_0 / D)
  // is not zero, so the whole 3 x 3 is carried (not only the lower block as in the dynamics).
  for (int i = nb - 1; i >= 0; --i) {
    const Eigen::Matrix3d& ia = f.inertia_a[i];
    f.u_vec[i] = ia.col(0);
    const double d = ia(0, 0) + armature[i];
    f.d_inv[i] = 1.0 / d;
    if (i == 0) break;
    const Eigen::Matrix3d ia_art = ia - (f.d_inv[i] * f.u_vec[i]) * f.u_vec[i].transpose();
    const Eigen::Matrix3d x = MotionTransform(f.cos_q[i], f.sin_q[i], rfes[i - 1].length);
    f.inertia_a[i - 1].noalias() += x.transpose() * ia_art * x;
  }
}

void ChainArmatureSolve(const RfeModel& model, ChainArmatureFactor& f,
                        const Eigen::Ref<const Eigen::VectorXd>& r, Eigen::Ref<Eigen::VectorXd> y) {
  const int nb = f.bodies;
  CheckSize("r", r.size(), nb);
  CheckSize("y", y.size(), nb);
  const std::vector<RigidElement>& rfes = model.Rfes();
  for (int i = 0; i < nb; ++i) f.bias[i].setZero();
  // Tip to foot: u_i = r_i - S^T p_i, p_parent += X^T (p_i + U_i u_i / D_i) (no velocity terms).
  for (int i = nb - 1; i >= 0; --i) {
    const double u = r[i] - f.bias[i][0];
    f.u_scalar[i] = u;
    if (i == 0) break;
    const Eigen::Vector3d pa = f.bias[i] + (u * f.d_inv[i]) * f.u_vec[i];
    const Eigen::Matrix3d x = MotionTransform(f.cos_q[i], f.sin_q[i], rfes[i - 1].length);
    f.bias[i - 1].noalias() += x.transpose() * pa;
  }
  // Foot to tip: a'_i = X_i a_parent, y_i = (u_i - U_i . a'_i) / D_i, a_i = a'_i + S y_i; the
  // foot at rest (no gravity: the matrix alone).
  Eigen::Vector3d ap = Eigen::Vector3d::Zero();
  for (int i = 0; i < nb; ++i) {
    const double lp = i == 0 ? 0.0 : rfes[i - 1].length;
    Eigen::Vector3d ai = MotionTransform(f.cos_q[i], f.sin_q[i], lp) * ap;
    const double yi =
        (i == 0 && f.lock_joint0) ? 0.0 : (f.u_scalar[i] - f.u_vec[i].dot(ai)) * f.d_inv[i];
    y[i] = yi;
    ai[0] += yi;
    ap = ai;
  }
}

}  // namespace rfekit::rfe
