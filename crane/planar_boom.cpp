#include "crane/planar_boom.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace rfekit::crane {

PlanarBoom::PlanarBoom(const rfe::RfeModel& model) {
  n_ = model.ElementCount();
  length_ = model.Length();
  for (const rfe::RigidElement& e : model.Rfes()) {
    lambda_.push_back(e.length);
    mass_.push_back(e.mass);
    a_.push_back(e.centroid);
    inertia_.push_back(e.inertia);
  }
  for (const rfe::SpringDampingElement& s : model.Sdes()) {
    c_.push_back(s.stiffness);
    d_.push_back(s.damping);
  }
  // The highest clamped-chain frequency bounds the explicit step (RK4: omega dt < 2.78).
  if (n_ > 0) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        model.StiffnessMatrix(), model.MassMatrix(), Eigen::EigenvaluesOnly);
    omega_max_ = std::sqrt(eig.eigenvalues().maxCoeff());
  }
}

PlanarBoom::Workspace::Workspace(int elements)
    : theta(elements + 1),
      omega(elements + 1),
      cos_t(elements + 1),
      sin_t(elements + 1),
      r(elements + 2),
      v(elements + 2),
      inertia(elements + 1),
      bias(elements + 1),
      U(elements + 1),
      D(elements + 1),
      u(elements + 1) {}

void PlanarBoom::Kinematics(double theta0, double theta0_dot, const double* phi,
                            const double* phi_dot, Workspace* ws, Eigen::Vector2d* r_tip,
                            Eigen::Vector2d* v_tip) const {
  double th = theta0;
  double om = theta0_dot;
  ws->r[0].setZero();
  ws->v[0].setZero();
  for (int i = 0; i <= n_; ++i) {
    if (i > 0) {
      th += phi[i - 1];
      om += phi_dot[i - 1];
    }
    const double c = std::cos(th);
    const double s = std::sin(th);
    ws->theta[i] = th;
    ws->omega[i] = om;
    ws->cos_t[i] = c;
    ws->sin_t[i] = s;
    // r_{i+1} = r_i + lambda_i e(theta_i), v_{i+1} = v_i + lambda_i theta_i' e_perp(theta_i).
    ws->r[i + 1] = ws->r[i] + lambda_[i] * Eigen::Vector2d(c, s);
    ws->v[i + 1] = ws->v[i] + lambda_[i] * om * Eigen::Vector2d(-s, c);
  }
  *r_tip = ws->r[n_ + 1];
  *v_tip = ws->v[n_ + 1];
}

void PlanarBoom::ForwardDynamics(const double* phi, const double* phi_dot,
                                 const Eigen::Vector2d& F_tip, double g, Workspace* ws,
                                 double* theta0_dd, double* phi_dd) const {
  // Spatial (planar) vectors [omega, v_x, v_y] / [moment, f_x, f_y], world-aligned, referred to
  // the proximal joint r_i of each element. Inertia of element i at r_i with centroid offset c:
  // [[I + m c.c, -m c_y, m c_x], [-m c_y, m, 0], [m c_x, 0, m]]; with classical accelerations its
  // velocity-product force is [0, -m omega^2 c] (centripetal).
  for (int i = 0; i <= n_; ++i) {
    const double cx = a_[i] * ws->cos_t[i];
    const double cy = a_[i] * ws->sin_t[i];
    const double m = mass_[i];
    Eigen::Matrix3d& I = ws->inertia[i];
    I << inertia_[i] + m * (cx * cx + cy * cy), -m * cy, m * cx,  //
        -m * cy, m, 0.0,                                          //
        m * cx, 0.0, m;
    const double w2 = ws->omega[i] * ws->omega[i];
    ws->bias[i] = Eigen::Vector3d(0.0, -m * w2 * cx, -m * w2 * cy);
  }
  {
    // The tip force acts on element n at rho = lambda_n e(theta_n) from r_n.
    const double rx = lambda_[n_] * ws->cos_t[n_];
    const double ry = lambda_[n_] * ws->sin_t[n_];
    ws->bias[n_] -= Eigen::Vector3d(rx * F_tip.y() - ry * F_tip.x(), F_tip.x(), F_tip.y());
  }
  // Inward pass.
  for (int i = n_; i >= 0; --i) {
    const Eigen::Matrix3d& I = ws->inertia[i];
    const double tau = i > 0 ? -c_[i - 1] * phi[i - 1] - d_[i - 1] * phi_dot[i - 1] : 0.0;
    ws->U[i] = I.col(0);
    ws->D[i] = I(0, 0);
    ws->u[i] = tau - ws->bias[i](0);
    if (i == 0) break;
    const Eigen::Matrix3d Ia = I - ws->U[i] * ws->U[i].transpose() / ws->D[i];
    // r = r_i - r_{i-1}; zeta = [0, -omega_{i-1}^2 r] (centripetal acceleration of joint i).
    const double rx = lambda_[i - 1] * ws->cos_t[i - 1];
    const double ry = lambda_[i - 1] * ws->sin_t[i - 1];
    const double w2 = ws->omega[i - 1] * ws->omega[i - 1];
    const Eigen::Vector3d zeta(0.0, -w2 * rx, -w2 * ry);
    const Eigen::Vector3d pa = ws->bias[i] + Ia * zeta + ws->U[i] * (ws->u[i] / ws->D[i]);
    // X maps parent-joint motion to this joint: [w, v + w x r]; forces go back with X^T.
    Eigen::Matrix3d X;
    X << 1.0, 0.0, 0.0, -ry, 1.0, 0.0, rx, 0.0, 1.0;
    ws->inertia[i - 1].noalias() += X.transpose() * Ia * X;
    ws->bias[i - 1].noalias() += X.transpose() * pa;
  }
  // Outward pass; gravity as an upward acceleration of the base (Featherstone 2008, 5.3).
  Eigen::Vector3d A(0.0, 0.0, g);
  for (int i = 0; i <= n_; ++i) {
    if (i > 0) {
      const double rx = lambda_[i - 1] * ws->cos_t[i - 1];
      const double ry = lambda_[i - 1] * ws->sin_t[i - 1];
      const double w2 = ws->omega[i - 1] * ws->omega[i - 1];
      A = Eigen::Vector3d(A(0), A(1) - ry * A(0) - w2 * rx, A(2) + rx * A(0) - w2 * ry);
    }
    const double qdd = (ws->u[i] - ws->U[i].dot(A)) / ws->D[i];
    A(0) += qdd;
    if (i == 0) {
      *theta0_dd = qdd;
    } else {
      phi_dd[i - 1] = qdd;
    }
  }
}

double PlanarBoom::KineticEnergy(const Workspace& ws) const {
  double T = 0.0;
  for (int i = 0; i <= n_; ++i) {
    const Eigen::Vector2d vc =
        ws.v[i] + a_[i] * ws.omega[i] * Eigen::Vector2d(-ws.sin_t[i], ws.cos_t[i]);
    T += 0.5 * mass_[i] * vc.squaredNorm() + 0.5 * inertia_[i] * ws.omega[i] * ws.omega[i];
  }
  return T;
}

double PlanarBoom::GravityEnergy(double g, const Workspace& ws) const {
  double V = 0.0;
  for (int i = 0; i <= n_; ++i) V += mass_[i] * g * (ws.r[i].y() + a_[i] * ws.sin_t[i]);
  return V;
}

double PlanarBoom::ElasticEnergy(const double* phi) const {
  double V = 0.0;
  for (int k = 0; k < n_; ++k) V += 0.5 * c_[k] * phi[k] * phi[k];
  return V;
}

void PlanarBoom::StaticForces(const double* phi, const Eigen::Vector2d& F_tip, double g,
                              const Workspace& ws, double* q) const {
  // Q_k = moment about joint k of every force on elements k..n, minus c_k phi_k.
  // Accumulate the force sum F and its moment about the origin M from the tip inwards.
  const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  Eigen::Vector2d F = F_tip;
  double M = cross(ws.r[n_ + 1], F_tip);
  for (int i = n_; i >= 0; --i) {
    const Eigen::Vector2d rc = ws.r[i] + a_[i] * Eigen::Vector2d(ws.cos_t[i], ws.sin_t[i]);
    const Eigen::Vector2d W(0.0, -mass_[i] * g);
    F += W;
    M += cross(rc, W);
    q[i] = M - cross(ws.r[i], F) - (i > 0 ? c_[i - 1] * phi[i - 1] : 0.0);
  }
}

}  // namespace rfekit::crane
