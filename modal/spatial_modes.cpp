// Modes of the clamped spatial RFE boom and its slewing-frame constants (docs/rfe-model.md
// sec. 15).
#include "modal/spatial_modes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

namespace rfekit::modal {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using rfe::SpatialAxis;

struct PlaneMode {
  double omega;
  SpatialAxis plane;
  int index;  // within its plane
};

// The torsion chain in the rfes' absolute twists theta_1..theta_n (rfe 0 clamped): mass
// diag(J_x,i), the springs c_x,k between rfes k - 1 and k; A = M^-1/2 K M^-1/2 is symmetric
// tridiagonal with the eigenvalues omega^2.
struct TorsionChain {
  VectorXd diagonal, sub, inv_sqrt_mass;
};

TorsionChain MakeTorsionChain(const rfe::SpatialRfeModel& beam) {
  const int n = beam.ElementCount();
  TorsionChain t;
  t.diagonal.resize(n);
  t.sub.resize(std::max(0, n - 1));
  t.inv_sqrt_mass.resize(n);
  for (int i = 1; i <= n; ++i) {
    t.inv_sqrt_mass[i - 1] = 1.0 / std::sqrt(beam.Rfes()[static_cast<size_t>(i)].inertia.x());
  }
  for (int i = 1; i <= n; ++i) {
    const double c_in = beam.Sdes()[static_cast<size_t>(i - 1)].stiffness.x();
    const double c_out = i < n ? beam.Sdes()[static_cast<size_t>(i)].stiffness.x() : 0.0;
    const double w = t.inv_sqrt_mass[i - 1];
    t.diagonal[i - 1] = (c_in + c_out) * w * w;
    if (i < n) t.sub[i - 1] = -c_out * w * t.inv_sqrt_mass[i];
  }
  return t;
}

// The eigenvector of the tridiagonal A for its eigenvalue lambda by inverse iteration: solves
// (A - sigma I) x = x_old with sigma just below lambda (Thomas' algorithm, O(n)), three times.
// Returns the unit vector; throws when its residual |A x - lambda x| exceeds 1e-8 lambda.
VectorXd TridiagonalEigenvector(const TorsionChain& t, double lambda) {
  const Eigen::Index n = t.diagonal.size();
  const double sigma = lambda * (1.0 - 1e-10) - 1e-300;
  VectorXd x = VectorXd::Ones(n) / std::sqrt(static_cast<double>(n));
  VectorXd c(n), d(n);
  for (int sweep = 0; sweep < 3; ++sweep) {
    // Forward elimination of (A - sigma I) x_new = x.
    double pivot = t.diagonal[0] - sigma;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (i > 0) pivot = t.diagonal[i] - sigma - t.sub[i - 1] * c[i - 1];
      if (pivot == 0.0) pivot = 1e-300;
      c[i] = i + 1 < n ? t.sub[i] / pivot : 0.0;
      d[i] = (x[i] - (i > 0 ? t.sub[i - 1] * d[i - 1] : 0.0)) / pivot;
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) x[i] = d[i] - (i + 1 < n ? c[i] * x[i + 1] : 0.0);
    x.normalize();
  }
  VectorXd r = (t.diagonal.array() - lambda).matrix().cwiseProduct(x);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    r[i] += t.sub[i] * x[i + 1];
    r[i + 1] += t.sub[i] * x[i];
  }
  if (!(r.norm() <= 1e-8 * lambda)) {
    throw std::runtime_error("inverse iteration for a torsion mode did not converge (residual " +
                             std::to_string(r.norm() / lambda) + ")");
  }
  return x;
}

// The foot piece on the turntable at psi = 0, turning at psi' = rate with psi'' = accel about
// {U}'s z axis through the origin; the foot point `foot` is off that axis, so it moves on a
// circle: v = omega x r, a = alpha x r + omega x (omega x r).
rfe::SpatialChainBase TurntableBase(const Eigen::Matrix3d& mount, const Vector3d& foot, double rate,
                                    double accel) {
  rfe::SpatialTurntable turntable;
  turntable.mount = mount;
  turntable.foot = foot;
  return turntable.BaseAt(0.0, rate, accel);
}

// Mass-normalises a chain-coordinate shape and fixes its sign (the sum of its rotations, the
// tip's slope or twist, positive).
void Normalise(const rfe::SpatialRfeModel& beam, Eigen::Ref<VectorXd> shape) {
  VectorXd m_shape(shape.size());
  beam.ApplyMass(shape, m_shape);
  const double scale = std::sqrt(shape.dot(m_shape));
  shape /= shape.sum() < 0.0 ? -scale : scale;
}

}  // namespace

const char* PlaneName(SpatialAxis plane) {
  switch (plane) {
    case SpatialAxis::kTorsion:
      return "torsion";
    case SpatialAxis::kLateral:
      return "lateral";
    case SpatialAxis::kLuffing:
      return "luffing";
  }
  return "?";
}

SpatialModeSet SpatialModalAnalysis(const rfe::SpatialRfeModel& beam, int m,
                                    const ModalOptions& options) {
  const int n = beam.ElementCount();
  if (m < 1 || m > 3 * n) {
    throw std::invalid_argument("spatial modes: m = " + std::to_string(m) + " must be in [1, " +
                                std::to_string(3 * n) + "] (three per sde)");
  }
  const int k = std::min(m, n);
  // Luffing: the planar division itself; lateral: the same division with EI_lateral for EI (the
  // rfes' masses and bending inertias are the same in both planes).
  const ModalResult luffing = ModalAnalysis(beam.Planar(), k, options);
  rfe::BeamSpec lateral_spec = beam.Spec();
  for (rfe::BeamSection& s : lateral_spec.sections) s.EI = s.EI_lateral.value_or(s.EI);
  const ModalResult lateral = ModalAnalysis(rfe::RfeModel::Build(lateral_spec), k, options);
  for (const ModalResult* r : {&luffing, &lateral}) {
    if (!r->Ok()) throw std::runtime_error("spatial modes: " + r->message);
  }
  const TorsionChain torsion = MakeTorsionChain(beam);
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig;
  eig.computeFromTridiagonal(torsion.diagonal, torsion.sub, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) {
    throw std::runtime_error("spatial modes: the torsion eigenvalues did not converge");
  }

  std::vector<PlaneMode> all;
  for (int i = 0; i < k; ++i) {
    all.push_back({luffing.omega[i], SpatialAxis::kLuffing, i});
    all.push_back({lateral.omega[i], SpatialAxis::kLateral, i});
    all.push_back({std::sqrt(std::max(0.0, eig.eigenvalues()[i])), SpatialAxis::kTorsion, i});
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const PlaneMode& a, const PlaneMode& b) { return a.omega < b.omega; });
  all.resize(static_cast<size_t>(m));

  SpatialModeSet set;
  set.omega.resize(m);
  set.shapes = MatrixXd::Zero(3 * n, m);
  for (int j = 0; j < m; ++j) {
    const PlaneMode& mode = all[static_cast<size_t>(j)];
    set.omega[j] = mode.omega;
    set.plane.push_back(mode.plane);
    auto shape = set.shapes.col(j);
    const int axis = static_cast<int>(mode.plane);
    if (mode.plane == SpatialAxis::kTorsion) {
      const VectorXd u = TridiagonalEigenvector(torsion, eig.eigenvalues()[mode.index]);
      double previous = 0.0;  // theta_0 = 0: the foot piece is clamped
      for (int i = 0; i < n; ++i) {
        const double theta = torsion.inv_sqrt_mass[i] * u[i];
        shape[3 * i + axis] = theta - previous;  // the sde's relative twist
        previous = theta;
      }
    } else {
      const MatrixXd& v = mode.plane == SpatialAxis::kLuffing ? luffing.shapes : lateral.shapes;
      for (int i = 0; i < n; ++i) shape[3 * i + axis] = v(i, mode.index);
    }
    Normalise(beam, shape);
  }
  return set;
}

SlewingModalBasis ComputeSlewingModalBasis(const rfe::SpatialChain& chain, SpatialModeSet modes,
                                           const Eigen::Matrix3d& mount,
                                           const Eigen::Vector3d& foot,
                                           const Eigen::Vector3d& gravity) {
  const int nq = chain.Dofs();
  const MatrixXd& phi = modes.shapes;
  if (phi.rows() != nq) {
    throw std::invalid_argument("slewing modal basis: the modes have " +
                                std::to_string(phi.rows()) + " coordinates, the chain " +
                                std::to_string(nq));
  }
  const int m = static_cast<int>(phi.cols());
  rfe::SpatialChainWorkspace ws(chain);
  const VectorXd zero = VectorXd::Zero(nq);
  VectorXd b(nq);

  // The chain's bias b(q, v) with the turntable at psi = 0 turning at `rate` and `accel`, under
  // `g`, with `tip_force` on the tip, projected on the modes: Phi^T b (m).
  const auto projected_bias = [&](const VectorXd& q, const VectorXd& v, double rate, double accel,
                                  const Vector3d& g, const Vector3d& tip_force) -> VectorXd {
    const rfe::SpatialChainBase base = TurntableBase(mount, foot, rate, accel);
    const rfe::SpatialPointForce force{chain.Length(), tip_force};
    rfe::SpatialChainBiasForces(chain, ws, base, q, v, g,
                                std::span<const rfe::SpatialPointForce>(&force, 1), b);
    return phi.transpose() * b;
  };
  // d(Phi^T b)/dp at p = 0 (m x m) by central differences along each mode, minus Lambda (the
  // sde springs in b).
  const VectorXd lambda = modes.omega.array().square();
  const auto stiffness = [&](double rate, double accel, const Vector3d& g,
                             const Vector3d& tip_force) {
    MatrixXd s(m, m);
    for (int k = 0; k < m; ++k) {
      const double h = 1e-5 / phi.col(k).cwiseAbs().maxCoeff();
      const VectorXd plus = h * phi.col(k), minus = -h * phi.col(k);
      s.col(k) = (projected_bias(plus, zero, rate, accel, g, tip_force) -
                  projected_bias(minus, zero, rate, accel, g, tip_force)) /
                 (2.0 * h);
    }
    s.diagonal() -= lambda;
    return s;
  };
  const auto symmetric = [](const MatrixXd& a) -> MatrixXd { return 0.5 * (a + a.transpose()); };
  const Vector3d none = Vector3d::Zero();

  SlewingModalBasis basis;
  basis.stiffness = lambda.asDiagonal();
  VectorXd d(nq);
  for (int k = 1; k <= chain.JointCount(); ++k) {
    d.segment<3>(3 * (k - 1)) = chain.Joints()[static_cast<size_t>(k - 1)].damping;
  }
  basis.damping = phi.transpose() * d.asDiagonal() * phi;
  basis.gravity_load = projected_bias(zero, zero, 0.0, 0.0, gravity, none);
  basis.gravity_stiffness = symmetric(stiffness(0.0, 0.0, gravity, none));
  basis.euler_load = projected_bias(zero, zero, 0.0, 1.0, none, none);
  basis.euler_stiffness = stiffness(0.0, 1.0, none, none);
  basis.centrifugal_load = projected_bias(zero, zero, 1.0, 0.0, none, none);
  basis.centrifugal_stiffness = symmetric(stiffness(1.0, 0.0, none, none));
  // Coriolis: b(0, v; psi' = 1) - b(0, v; 0) - b(0, 0; psi' = 1) = G v exactly (b is quadratic
  // in (psi', v) jointly; the velocity products and the dampers cancel).
  basis.gyroscopic.resize(m, m);
  for (int k = 0; k < m; ++k) {
    const VectorXd v = phi.col(k);
    basis.gyroscopic.col(k) = projected_bias(zero, v, 1.0, 0.0, none, none) -
                              projected_bias(zero, v, 0.0, 0.0, none, none) -
                              basis.centrifugal_load;
  }
  basis.tip_shapes.resize(3, m);
  for (int a = 0; a < 3; ++a) {
    const Vector3d unit = Vector3d::Unit(a);
    // b holds -J_T^T F: the tip's shape T^T e_a = -Phi^T b(F = e_a).
    basis.tip_shapes.row(a) = -projected_bias(zero, zero, 0.0, 0.0, none, unit).transpose();
    basis.tip_curvature[static_cast<size_t>(a)] = -symmetric(stiffness(0.0, 0.0, none, unit));
  }
  const rfe::SpatialChainBase rest = TurntableBase(mount, foot, 0.0, 0.0);
  rfe::SpatialChainKinematics(chain, rest, zero, zero, ws);
  basis.tip = ws.joint[chain.BodyCount()];
  const rfe::SpatialChainBase spin = TurntableBase(mount, foot, 1.0, 0.0);
  basis.slew_inertia = 2.0 * rfe::SpatialChainKineticEnergy(chain, ws, spin, zero, zero);
  basis.gravity_energy = rfe::SpatialChainGravityEnergy(chain, ws, rest, zero, gravity);
  basis.modes = std::move(modes);
  return basis;
}

}  // namespace rfekit::modal
