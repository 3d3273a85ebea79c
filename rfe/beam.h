#pragma once
// Beam description: the data of a boom as read from the `[boom]` table of a model file
// (docs/model-files.md). Plain data; the RFE discretisation lives in rfe/rfe_model.h.

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace rfekit::rfe {

// Steel, for the default rotary inertia of a section (BeamSection::polar_inertia_per_length).
inline constexpr double kSteelDensity = 7850.0;  // kg/m^3
inline constexpr double kSteelModulus = 2.1e11;  // Pa

// One prismatic section of the beam, listed from the foot outwards. A telescopic boom lists its
// sections with their overlaps: section s starts `overlap` metres before the end of section s-1,
// and in the overlap both sections' stiffnesses and masses add (rfe/beam_profile.h,
// docs/rfe-model.md sec. 13).
struct BeamSection {
  double length = 0.0;                // m, > 0
  double EI = 0.0;                    // N m^2, bending stiffness in the luffing plane, > 0
  std::optional<double> EI_lateral;   // N m^2, bending stiffness in the slewing plane (spatial models)
  std::optional<double> GJ;           // N m^2, torsional stiffness (spatial models)
  std::optional<double> EA;           // N, axial stiffness; axial flexibility is off when absent
  double mass_per_length = 0.0;       // kg/m, >= 0
  int elements = 0;                   // segments of this section; 0 = its share of BeamSpec::elements
  // m, >= 0: how far this section reaches back into the previous one; 0 for the first section,
  // else less than both this section's and the previous section's length.
  double overlap = 0.0;
  // kg m, >= 0: rho J_0, the mass moment of inertia per length about the beam axis (torsion in
  // spatial models). When absent the spatial model takes the steel estimate
  // rho J_0 = (kSteelDensity / kSteelModulus) (EI + EI_lateral), exact for a steel section since
  // rho I = (rho / E) E I and J_0 = I_y + I_z.
  std::optional<double> polar_inertia_per_length;
};

// A point mass attached rigidly to the beam axis (e.g. the tip sheave and boom head).
struct PointMass {
  double position = 0.0;  // m, distance from the foot along the undeformed axis, in [0, L]
  double mass = 0.0;      // kg, >= 0
  double inertia = 0.0;   // kg m^2, moment of inertia about its own centre (luffing plane), >= 0
};

// How the sde damping is built (docs/rfe-model.md sec. 2 and 12). Every model damps the
// deformation only (the sde rates phi_1'..phi_n'), never the frame's rigid rotation.
enum class DampingModel {
  kStiffness,  // d_k = beta c_k (damping_ratio or sde_damping_time): mode k gets beta omega_k / 2
  kModal,      // the lowest modes' ratios given, every higher mode at most a given bound
  kRayleigh,   // D = alpha M + beta K through the ratios of two given modes
};

// The whole beam: clamped at its foot in its floating frame.
struct BeamSpec {
  int elements = 20;                    // primary division: segments over the whole beam, >= 1
  std::vector<BeamSection> sections;    // one or more, foot outwards
  std::vector<PointMass> point_masses;  // optional
  // Damping of the sdes, proportional to stiffness: d_k = beta c_k (Kelvin-Voigt,
  // docs/rfe-model.md sec. 2). Given either as the damping ratio of the first clamped bending mode
  // (beta = 2 zeta / omega_1) or directly as beta. When neither is set the beam is undamped.
  std::optional<double> damping_ratio;  // -, zeta_1 in [0, 1)
  std::optional<double> sde_damping_time;  // s, beta >= 0
  // The damping model; kStiffness (the default) uses the two keys above and nothing below.
  DampingModel damping_model = DampingModel::kStiffness;
  // kModal: zeta_1..zeta_r of the lowest r clamped modes (r >= 1, r <= n, each in [0, 1)), and
  // the bound zeta_h in [0, 1) on the ratio of every higher mode r+1..n (docs/rfe-model.md sec. 12).
  std::vector<double> modal_damping_ratios;  // -
  double higher_mode_damping_ratio = 0.0;    // -
  // kRayleigh: two clamped modes i < j (1-based, j <= n) and their damping ratios, each in [0, 1);
  // alpha and beta must come out >= 0 (zeta_i / zeta_j between omega_i / omega_j and omega_j / omega_i).
  std::array<int, 2> rayleigh_modes = {1, 2};                 // -
  std::array<double, 2> rayleigh_damping_ratios = {0.0, 0.0};  // -

  // m, the extended length: sum(length) - sum(overlap), accumulated as the end of each section
  // (its start = the previous end - overlap), the same arithmetic as rfe::BeamProfile, so that
  // without overlaps it is the plain sum of the lengths bit for bit.
  double Length() const {
    double end = 0.0;
    for (const auto& s : sections) end = (end - s.overlap) + s.length;
    return end;
  }
};

}  // namespace rfekit::rfe
