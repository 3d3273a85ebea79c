#pragma once
// The rigid finite element model of a spatial beam (docs/rfe-model.md sec. 13): the planar
// model's divisions (rfe::RfeModel, which it holds) with three rotational sde coefficients and
// three principal inertias per rfe, and the linearised clamped model in joint coordinates. Built
// once from a BeamSpec and never mutated; a nonlinear spatial chain consumes Rfes() and Sdes().
//
// Body axes of every rfe, in the undeformed beam: x along the beam axis (foot to tip), y
// transverse in the luffing plane (up when the boom is horizontal), z = x cross y (lateral,
// horizontal). Rotation about
//   x: torsion, GJ, c_x = GJ / Delta;
//   y: lateral bending (slewing plane: the axis moves along z), c_y = EI_lateral / Delta;
//   z: luffing bending (the axis moves along y), c_z = EI / Delta.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "rfe/beam.h"
#include "rfe/rfe_model.h"
#include "rfe/spatial_chain.h"

namespace rfekit::rfe {

// Which relative rotation of an sde a joint coordinate is: its body axis (0, 1, 2 = x, y, z).
enum class SpatialAxis : int { kTorsion = 0, kLateral = 1, kLuffing = 2 };

// One rfe of the spatial model, in the beam's undeformed frame and its own body axes.
struct SpatialRigidElement {
  double x_begin = 0.0;   // m, axial position of its proximal joint (0 for rfe 0)
  double length = 0.0;    // m, lambda_i, proximal joint to distal joint (or the tip)
  double mass = 0.0;      // kg, beam mass of its length (overlaps summed) plus its point masses
  double centroid = 0.0;  // m, a_i: centre of mass along x from the proximal joint
  // kg m^2, principal moments of inertia about the centre of mass, in body axes [J_x, J_y, J_z]:
  // J_x = int rho J_0 dx + point masses' own inertia (torsion); J_y = J_z = int (x - x_C)^2 dm
  // + point masses' own inertia (the rigid bar's m lambda^2 / 12 when uniform; the sections'
  // bending rotary inertia rho I lambda is left out as in the planar model, so J_z is
  // RigidElement::inertia). The mass lies on the axis, so the products of inertia vanish.
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();
};

// One sde of the spatial model: three rotational springs and dampers about the body axes.
struct SpatialSpringDampingElement {
  double x = 0.0;               // m, axial position (segment middle)
  double segment_length = 0.0;  // m, Delta
  // N m/rad, [c_x, c_y, c_z] = [GJ, EI_lateral, EI] / Delta (the profile interval's sums).
  Eigen::Vector3d stiffness = Eigen::Vector3d::Zero();
  Eigen::Vector3d damping = Eigen::Vector3d::Zero();  // N m s/rad, beta * stiffness
  int section = 0;                                    // as SpringDampingElement::section
  int interval = 0;                                   // its BeamProfile interval
};

class SpatialRfeModel {
 public:
  // Discretises `spec` like RfeModel::Build (same sdes and rfes; its errors first), then needs
  // EI_lateral and GJ on every section and the stiffness damping model (beta from the first
  // clamped luffing mode, applied to all three axes); throws std::invalid_argument naming the
  // field otherwise, or when the tip rfe has no polar inertia (singular torsional mass).
  static SpatialRfeModel Build(const BeamSpec& spec);

  int ElementCount() const { return static_cast<int>(sdes_.size()); }  // n sdes; n + 1 rfes
  int CoordinateCount() const { return 3 * ElementCount(); }
  // Position of the coordinate of sde k (1-based) about `axis` in the linear model's vectors:
  // per sde [phi_x, phi_y, phi_z] = [torsion, lateral, luffing].
  static int Index(int k, SpatialAxis axis) { return 3 * (k - 1) + static_cast<int>(axis); }

  // The rfes (0..n) and sdes (1..n as 0..n-1) for a spatial chain to consume.
  const std::vector<SpatialRigidElement>& Rfes() const { return rfes_; }
  const std::vector<SpatialSpringDampingElement>& Sdes() const { return sdes_; }
  // The planar model of the same beam: its luffing-plane block is this model's.
  const RfeModel& Planar() const { return planar_; }
  const BeamSpec& Spec() const { return planar_.Spec(); }
  double Length() const { return planar_.Length(); }            // m, extended
  double DampingBeta() const { return planar_.DampingBeta(); }  // s, d = beta c on every axis

  // Linearised about the undeformed straight beam, clamped at the foot, coordinates per sde
  // [phi_x, phi_y, phi_z] (3n). The three planes decouple (docs/rfe-model.md sec. 13): the
  // luffing and lateral blocks are RfeModel::MassMatrix (the rfe masses and J_y = J_z are the
  // same in both planes), the torsion block is M_jk = sum_{i >= max(j,k)} J_x,i.
  Eigen::MatrixXd MassMatrix() const;
  Eigen::MatrixXd StiffnessMatrix() const;  // diag(c_x,1, c_y,1, c_z,1, ...)
  Eigen::MatrixXd DampingMatrix() const;    // diag(d), d = beta c
  // 3 n^2 entries: the three dense blocks, nothing between them.
  Eigen::SparseMatrix<double> SparseMassMatrix() const;
  Eigen::SparseMatrix<double> SparseStiffnessMatrix() const;
  Eigen::SparseMatrix<double> SparseDampingMatrix() const;
  // y = M x in O(n) without forming M; x and y (both 3n) must not alias. Allocates nothing.
  void ApplyMass(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const;

 private:
  RfeModel planar_;
  std::vector<SpatialRigidElement> rfes_;
  std::vector<SpatialSpringDampingElement> sdes_;
};

// The discretised beam as a nonlinear spatial chain (docs/rfe-model.md sec. 14): rfe i is body
// i (length, mass, centroid and the three principal inertias carried over), sde k is joint k
// (the three stiffnesses and dampings about body x, y, z). The axes of the two agree (x along the
// axis, y in the luffing plane, z = x cross y) and so does the joint convention's order of the
// angles [torsion, lateral, luffing], so at phi = 0 the chain's linearisation is this model's
// MassMatrix, StiffnessMatrix and DampingMatrix.
SpatialChain SpatialChainOf(const SpatialRfeModel& model);

}  // namespace rfekit::rfe
