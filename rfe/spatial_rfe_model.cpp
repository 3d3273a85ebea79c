// The spatial RFE beam (docs/rfe-model.md sec. 13): the planar divisions with per-axis sde
// coefficients and rfe inertias, and the decoupled linear clamped matrices.
#include "rfe/spatial_rfe_model.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/SparseCore>

namespace rfekit::rfe {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// The keys the planar model may go without but the spatial one needs.
void ValidateSpatial(const BeamSpec& spec) {
  for (size_t s = 0; s < spec.sections.size(); ++s) {
    const BeamSection& sec = spec.sections[s];
    const std::string p = "boom.section[" + std::to_string(s) + "].";
    if (!sec.EI_lateral) {
      throw std::invalid_argument(p + "EI_lateral (N m^2, bending in the slewing plane) is " +
                                  "required by the spatial beam model, got none");
    }
    if (!sec.GJ) {
      throw std::invalid_argument(p + "GJ (N m^2, torsion) is required by the spatial beam " +
                                  "model, got none");
    }
  }
  if (spec.damping_model != DampingModel::kStiffness) {
    throw std::invalid_argument(
        "boom.damping_model: the spatial beam model supports only \"stiffness\" (d = beta c on "
        "the three axes, beta from boom.damping_ratio or boom.sde_damping_time); the modal and "
        "Rayleigh models are planar only");
  }
}

// kg m^2, int_a^b rho J_0 dx over the profile (overlaps summed).
double PolarInertia(const BeamProfile& profile, double a, double b) {
  double j = 0.0;
  for (const ProfileInterval& in : profile.Intervals()) {
    const double p = std::max(a, in.x_begin);
    const double q = std::min(b, in.x_end);
    // Present on every interval: ValidateSpatial required EI_lateral (the steel estimate).
    if (q > p) j += *in.polar_inertia_per_length * (q - p);
  }
  return j;
}

Eigen::SparseMatrix<double> Diagonal(const Eigen::VectorXd& d) {
  const int n = static_cast<int>(d.size());
  Eigen::SparseMatrix<double> s(n, n);
  s.reserve(Eigen::VectorXi::Constant(n, 1));
  for (int k = 0; k < n; ++k) s.insert(k, k) = d[k];
  s.makeCompressed();
  return s;
}

}  // namespace

SpatialRfeModel SpatialRfeModel::Build(const BeamSpec& spec) {
  SpatialRfeModel model;
  model.planar_ = RfeModel::Build(spec);
  ValidateSpatial(spec);
  const RfeModel& planar = model.planar_;
  const int n = planar.ElementCount();

  // The rfes: the planar mass, centroid and bar inertia (J_z, and J_y: the same mass
  // distribution along x), plus the polar inertia J_x of the section and the point masses'
  // own inertia (PointMass has one value, taken about every axis).
  model.rfes_.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    const RigidElement& r = planar.Rfes()[i];
    SpatialRigidElement& sr = model.rfes_[i];
    sr.x_begin = r.x_begin;
    sr.length = r.length;
    sr.mass = r.mass;
    sr.centroid = r.centroid;
    sr.inertia = Eigen::Vector3d(PolarInertia(planar.Profile(), r.x_begin, r.x_begin + r.length),
                                 r.inertia, r.inertia);
  }
  for (const PointMass& pm : spec.point_masses) {
    // RfeIndexAt uses the rule of RfeModel::Build: at an sde the distal rfe, the tip rfe n.
    model.rfes_[planar.RfeIndexAt(pm.position)].inertia.x() += pm.inertia;
  }
  if (!(model.rfes_[n].inertia.x() > 0.0)) {
    throw std::invalid_argument(
        "boom: the tip rfe [" + Num(model.rfes_[n].x_begin) + ", " + Num(planar.Length()) +
        "] m has no polar inertia (polar_inertia_per_length of the last section and the point "
        "masses' inertia are all 0), so the torsional mass matrix is singular");
  }

  // The sdes: the planar model's coefficients, GJ / Delta, EI_lateral / Delta, EI / Delta of the
  // profile interval, all damped with the planar beta (docs/rfe-model.md sec. 2 and 13).
  model.sdes_.resize(n);
  for (int k = 0; k < n; ++k) {
    const SpringDampingElement& s = planar.Sdes()[k];
    SpatialSpringDampingElement& ss = model.sdes_[k];
    ss.x = s.x;
    ss.segment_length = s.segment_length;
    ss.stiffness = Eigen::Vector3d(s.torsional_stiffness, s.lateral_stiffness, s.stiffness);
    ss.damping = Eigen::Vector3d(s.torsional_damping, s.lateral_damping, s.damping);
    ss.section = s.section;
    ss.interval = s.interval;
  }
  return model;
}

Eigen::MatrixXd SpatialRfeModel::MassMatrix() const {
  const int n = ElementCount();
  // Bending: one planar matrix for both planes, since the rfe masses, centroids and J_y = J_z
  // are the same (the lateral displacement is w_z = -(x - x_j) phi_y, whose sign the quadratic
  // kinetic energy does not see).
  const Eigen::MatrixXd bending = planar_.MassMatrix();
  // Torsion: rfe i turns by sum_{j <= i} phi_x,j, so T = 1/2 sum_i J_x,i (sum_{j<=i} phi_x,j')^2
  // and M_jk = sum_{i >= max(j,k)} J_x,i = t_max(j,k), a suffix sum.
  std::vector<double> suffix(n + 2, 0.0);
  for (int i = n; i >= 1; --i) suffix[i] = suffix[i + 1] + rfes_[i].inertia.x();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (int j = 1; j <= n; ++j) {
    for (int k = 1; k <= n; ++k) {
      m(Index(j, SpatialAxis::kTorsion), Index(k, SpatialAxis::kTorsion)) = suffix[std::max(j, k)];
      m(Index(j, SpatialAxis::kLateral), Index(k, SpatialAxis::kLateral)) = bending(j - 1, k - 1);
      m(Index(j, SpatialAxis::kLuffing), Index(k, SpatialAxis::kLuffing)) = bending(j - 1, k - 1);
    }
  }
  return m;
}

Eigen::MatrixXd SpatialRfeModel::StiffnessMatrix() const {
  Eigen::VectorXd c(CoordinateCount());
  for (int k = 0; k < ElementCount(); ++k) c.segment<3>(3 * k) = sdes_[k].stiffness;
  return c.asDiagonal();
}

Eigen::MatrixXd SpatialRfeModel::DampingMatrix() const {
  Eigen::VectorXd d(CoordinateCount());
  for (int k = 0; k < ElementCount(); ++k) d.segment<3>(3 * k) = sdes_[k].damping;
  return d.asDiagonal();
}

Eigen::SparseMatrix<double> SpatialRfeModel::SparseMassMatrix() const {
  // From the blocks, without the dense 3n x 3n matrix (9 n^2 doubles, 6 n^2 of them zero).
  const int n = ElementCount();
  const Eigen::MatrixXd bending = planar_.MassMatrix();
  std::vector<double> suffix(n + 2, 0.0);
  for (int i = n; i >= 1; --i) suffix[i] = suffix[i + 1] + rfes_[i].inertia.x();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(3 * static_cast<size_t>(n) * n);
  for (int j = 1; j <= n; ++j) {
    for (int k = 1; k <= n; ++k) {
      entries.emplace_back(Index(j, SpatialAxis::kTorsion), Index(k, SpatialAxis::kTorsion),
                           suffix[std::max(j, k)]);
      entries.emplace_back(Index(j, SpatialAxis::kLateral), Index(k, SpatialAxis::kLateral),
                           bending(j - 1, k - 1));
      entries.emplace_back(Index(j, SpatialAxis::kLuffing), Index(k, SpatialAxis::kLuffing),
                           bending(j - 1, k - 1));
    }
  }
  Eigen::SparseMatrix<double> s(3 * n, 3 * n);
  s.setFromTriplets(entries.begin(), entries.end());
  return s;
}

Eigen::SparseMatrix<double> SpatialRfeModel::SparseStiffnessMatrix() const {
  return Diagonal(StiffnessMatrix().diagonal());
}

Eigen::SparseMatrix<double> SpatialRfeModel::SparseDampingMatrix() const {
  return Diagonal(DampingMatrix().diagonal());
}

void SpatialRfeModel::ApplyMass(const Eigen::Ref<const Eigen::VectorXd>& x,
                                Eigen::Ref<Eigen::VectorXd> y) const {
  const int n = ElementCount();
  // Bending, each plane as RfeModel::ApplyMass (docs/rfe-model.md sec. 5): forward, the rfe
  // rotations (kept in y) and joint displacements; backward, the moments about each sde of the
  // inertia forces of the rfes beyond it.
  for (const SpatialAxis axis : {SpatialAxis::kLateral, SpatialAxis::kLuffing}) {
    const int a = static_cast<int>(axis);
    double theta = 0.0;
    double w = 0.0;
    for (int i = 1; i <= n; ++i) {
      theta += x[Index(i, axis)];
      y[Index(i, axis)] = theta;
      w += theta * rfes_[i].length;
    }
    double f = 0.0;
    double mom = 0.0;
    for (int i = n; i >= 1; --i) {
      const SpatialRigidElement& r = rfes_[i];
      const double th = y[Index(i, axis)];
      w -= th * r.length;
      const double force = r.mass * (w + th * r.centroid);
      mom += r.length * f + r.centroid * force + r.inertia[a] * th;
      f += force;
      y[Index(i, axis)] = mom;
    }
  }
  // Torsion: y_k = sum_{i >= k} J_x,i theta_i with theta_i = sum_{j <= i} x_j.
  double theta = 0.0;
  for (int i = 1; i <= n; ++i) {
    theta += x[Index(i, SpatialAxis::kTorsion)];
    y[Index(i, SpatialAxis::kTorsion)] = theta;
  }
  double moment = 0.0;
  for (int i = n; i >= 1; --i) {
    moment += rfes_[i].inertia.x() * y[Index(i, SpatialAxis::kTorsion)];
    y[Index(i, SpatialAxis::kTorsion)] = moment;
  }
}

SpatialChain SpatialChainOf(const SpatialRfeModel& model) {
  std::vector<SpatialChainBody> bodies;
  bodies.reserve(model.Rfes().size());
  for (const SpatialRigidElement& r : model.Rfes()) {
    bodies.push_back({r.length, r.mass, r.centroid, r.inertia});
  }
  std::vector<SpatialChainJoint> joints;
  joints.reserve(model.Sdes().size());
  for (const SpatialSpringDampingElement& s : model.Sdes()) {
    joints.push_back({s.stiffness, s.damping});
  }
  return SpatialChain(std::move(bodies), std::move(joints));
}

}  // namespace rfekit::rfe
