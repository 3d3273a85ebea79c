#pragma once
// Beam description: the data of a boom as read from the `[boom]` table of a model file
// (docs/model-files.md). Plain data; the RFE discretisation lives in rfe/rfe_model.h.

#include <optional>
#include <string>
#include <vector>

namespace rfekit::rfe {

// One prismatic section of the beam, listed from the foot outwards.
struct BeamSection {
  double length = 0.0;                // m, > 0
  double EI = 0.0;                    // N m^2, bending stiffness in the luffing plane, > 0
  std::optional<double> EI_lateral;   // N m^2, bending stiffness in the slewing plane (spatial models)
  std::optional<double> GJ;           // N m^2, torsional stiffness (spatial models)
  std::optional<double> EA;           // N, axial stiffness; axial flexibility is off when absent
  double mass_per_length = 0.0;       // kg/m, >= 0
  int elements = 0;                   // segments of this section; 0 = its share of BeamSpec::elements
};

// A point mass attached rigidly to the beam axis (e.g. the tip sheave and boom head).
struct PointMass {
  double position = 0.0;  // m, distance from the foot along the undeformed axis, in [0, L]
  double mass = 0.0;      // kg, >= 0
  double inertia = 0.0;   // kg m^2, moment of inertia about its own centre (luffing plane), >= 0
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

  double Length() const {
    double l = 0.0;
    for (const auto& s : sections) l += s.length;
    return l;
  }
};

}  // namespace rfekit::rfe
