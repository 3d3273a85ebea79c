#pragma once
// The rigid finite element (RFE) model of a planar beam (docs/rfe-model.md): primary division
// into segments with one spring-damping element (sde) at the middle of each, secondary division
// into rigid finite elements (rfe) between the sdes (half-length at the ends). Built once from a
// BeamSpec and never mutated (Pinocchio's Model/Data split: scratch lives in workspaces).
//
// Coordinates of the clamped beam (floating frame at the foot, x along the undeformed axis):
// the relative sde rotations phi_1..phi_n (joint coordinates). rfe 0 is the piece between the
// foot and sde 1; it belongs to the large-motion body.

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "rfe/beam.h"
#include "rfe/beam_profile.h"
#include "rfe/damping_model.h"

namespace rfekit::rfe {

// One rigid finite element (secondary division), in the beam's undeformed frame.
struct RigidElement {
  double x_begin = 0.0;   // m, axial position of its proximal joint (0 for rfe 0, else x_k of sde k)
  double length = 0.0;    // m, lambda_i: from its proximal joint to its distal joint (or the tip)
  double mass = 0.0;      // kg, beam mass of its length (overlaps summed) plus its point masses
  double centroid = 0.0;  // m, a_i: centre of mass measured from its proximal joint along its axis
  double inertia = 0.0;   // kg m^2, moment of inertia about its centre of mass (luffing plane)
};

// One spring-damping element (primary division), at the middle of its segment.
struct SpringDampingElement {
  double x = 0.0;                 // m, axial position (segment middle)
  double segment_length = 0.0;    // m, Delta of its segment
  double stiffness = 0.0;         // N m/rad, c_k = EI / Delta (luffing-plane bending)
  double damping = 0.0;           // N m s/rad, d_k = beta c_k
  double axial_stiffness = 0.0;   // N/m, EA / Delta (0 when the section has no EA)
  double axial_damping = 0.0;     // N s/m, beta EA / Delta
  // Spatial models (ZYX angles per sde; docs/rfe-model.md): stored, unused by the planar model.
  double lateral_stiffness = 0.0;    // N m/rad, EI_lateral / Delta (0 when the section has none)
  double lateral_damping = 0.0;      // N m s/rad, beta EI_lateral / Delta
  double torsional_stiffness = 0.0;  // N m/rad, GJ / Delta (0 when the section has no GJ)
  double torsional_damping = 0.0;    // N m s/rad, beta GJ / Delta
  // Index of the BeamSection it belongs to; in an overlap (docs/rfe-model.md sec. 13) the
  // foot-most of the covering sections, which `interval` lists in full.
  int section = 0;
  int interval = 0;               // index of its BeamProfile interval (= section without overlaps)
};

class RfeModel {
 public:
  // Discretises `spec` (docs/rfe-model.md sec. 1-3; a telescopic boom through its profile,
  // sec. 13). Throws std::invalid_argument naming the field when the spec is not physical (no
  // section, non-positive length or EI, negative mass, an overlap too long, ...).
  static RfeModel Build(const BeamSpec& spec);

  int ElementCount() const { return static_cast<int>(sdes_.size()); }  // n sdes; n + 1 rfes
  const std::vector<RigidElement>& Rfes() const { return rfes_; }
  const std::vector<SpringDampingElement>& Sdes() const { return sdes_; }
  const BeamSpec& Spec() const { return spec_; }
  double Length() const { return length_; }
  double TotalMass() const;      // kg
  double FirstMoment() const;    // kg m, S_1 about the foot (undeformed)
  double FootInertia() const;    // kg m^2, J_O about the foot (undeformed), rfe inertias included
  double DampingBeta() const { return beta_; }  // s, d_k = beta c_k
  // The whole damping model: beta plus, for the modal and Rayleigh models, the non-diagonal part
  // alpha M + W diag(delta) W^T that rfe::AddDeformationDampingTorques applies (damping_model.h).
  const DampingTerms& Damping() const { return damping_terms_; }
  bool HasAxial() const;         // every section has EA

  // Linearised about the undeformed shape, clamped at the foot; coordinates phi_1..phi_n
  // (bending only). M is the exact kinetic energy of the rigid rfes (rotary inertia included).
  Eigen::MatrixXd MassMatrix() const;
  Eigen::MatrixXd StiffnessMatrix() const;   // diag(c_k)
  // diag(d_k), plus alpha M + W diag(delta) W^T for the modal and Rayleigh models (dense).
  Eigen::MatrixXd DampingMatrix() const;
  // M is dense in joint coordinates: SparseMassMatrix holds n^2 entries. For large n use
  // ApplyMass (O(n), the nested suffix-sum structure of M) instead.
  Eigen::SparseMatrix<double> SparseMassMatrix() const;
  Eigen::SparseMatrix<double> SparseStiffnessMatrix() const;
  Eigen::SparseMatrix<double> SparseDampingMatrix() const;  // n^2 entries when not diagonal

  // y = M x in O(n) without forming M (M_jk = sum_{i >= max(j,k)} [...], docs/rfe-model.md
  // sec. 5), by a forward pass for the rfe displacements and a backward pass for the moments
  // about the sdes. x and y (both n) must not alias. Allocates nothing.
  void ApplyMass(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const;

  // Floating-frame coupling vectors (docs/rfe-model.md sec. 6), n each, sums over the rfes:
  // M0_j = sum_{i>=j} [m_i x_Ci (x_Ci - x_j) + I_Ci] (frame rotation - deformation, kg m^2),
  // D1_j = sum_{i>=j} m_i (x_Ci - x_j) (gravity, kg m), and the transverse displacement of the
  // axis point at x per unit sde rotation, t_j(x) = max(0, x - x_j) (m/rad; the tip: x = L).
  Eigen::VectorXd RotationCoupling() const;
  Eigen::VectorXd GravityCoupling() const;
  Eigen::VectorXd TransverseInfluence(double x) const;

  // Index of the rfe carrying the axis point x in [0, L] (a point at an sde belongs to the distal
  // rfe, x = L to rfe n). Throws std::invalid_argument outside [0, L].
  int RfeIndexAt(double x) const;

  // omega_1 of the undamped clamped model (rad/s), by power iteration on K^-1/2 M K^-1/2 with
  // ApplyMass: O(n) per iteration, converging as (omega_1/omega_2)^2.
  double FirstClampedFrequency() const;

  // Axial (extension) model of the lumped chain, coordinates = sde extensions s_1..s_n (m):
  // M_jk = sum_{i >= max(j,k)} m_i, K = diag(EA / Delta). Throws std::logic_error without EA.
  Eigen::MatrixXd AxialMassMatrix() const;
  Eigen::MatrixXd AxialStiffnessMatrix() const;

  // Segments per section after the primary division (docs/rfe-model.md sec. 1); in a telescopic
  // boom a segment in an overlap counts for both sections.
  const std::vector<int>& SectionElements() const { return section_elements_; }
  // The effective properties along the axis and the segments of each of its intervals
  // (docs/rfe-model.md sec. 13); without overlaps they are the sections and SectionElements.
  const BeamProfile& Profile() const { return profile_; }
  const std::vector<int>& IntervalElements() const { return interval_elements_; }

 private:
  BeamSpec spec_;
  std::vector<RigidElement> rfes_;
  std::vector<SpringDampingElement> sdes_;
  std::vector<int> section_elements_;
  BeamProfile profile_;
  std::vector<int> interval_elements_;
  double length_ = 0.0;
  double beta_ = 0.0;
  DampingTerms damping_terms_;
};

// Primary division of `spec` (validated by the caller): segments per section. A section with its
// own `elements` keeps it; the others share what is left of spec.elements in proportion to their
// length, at least one each, rounded to the total by largest remainders (ties to the foot side).
std::vector<int> DistributeElements(const BeamSpec& spec);

// Primary division of a beam with its profile: segments per profile interval. Without overlaps
// this is DistributeElements(spec); with overlaps spec.elements is shared among the intervals by
// the same rule (every section's own count must be 0, checked by RfeModel::Build).
std::vector<int> DistributeElements(const BeamSpec& spec, const BeamProfile& profile);

// The sharing rule of DistributeElements for pieces of the given lengths (m): a piece with
// fixed[s] > 0 keeps it, the others share what is left of `elements`.
std::vector<int> ShareByLength(int elements, const std::vector<double>& lengths,
                               const std::vector<int>& fixed);

}  // namespace rfekit::rfe
