#pragma once
// The effective properties along the axis of a (telescopic) beam: piecewise constant between
// consecutive section starts and ends (docs/rfe-model.md sec. 13). Where sections overlap their
// stiffnesses and masses per length add, as two nested tubes bending together would. Without
// overlaps the intervals are the sections themselves.

#include <optional>
#include <vector>

#include "rfe/beam.h"

namespace rfekit::rfe {

// One interval of constant properties, [x_begin, x_end] along the undeformed axis.
struct ProfileInterval {
  double x_begin = 0.0;  // m
  double x_end = 0.0;    // m
  // m, x_end - x_begin; the section's own `length` when the interval is one whole section (so
  // that a beam without overlaps divides exactly as it did when the division went by section).
  double length = 0.0;
  // The sections covering it are first_section..last_section (contiguous: the section starts
  // and ends both increase outwards).
  int first_section = 0;
  int last_section = 0;
  double EI = 0.0;               // N m^2, luffing-plane bending, summed over the covering sections
  double mass_per_length = 0.0;  // kg/m, summed
  // Summed where every covering section has the value, else absent.
  std::optional<double> EI_lateral;  // N m^2
  std::optional<double> GJ;          // N m^2
  std::optional<double> EA;          // N
  // kg m, rho J_0 summed; a section without the key contributes its steel estimate
  // (kSteelDensity / kSteelModulus)(EI + EI_lateral), and one with neither key makes it absent.
  std::optional<double> polar_inertia_per_length;

  bool SingleSection() const { return first_section == last_section; }
};

class BeamProfile {
 public:
  // The intervals of `spec` (sections already validated: positive lengths, overlaps below both
  // neighbours' lengths, rfe/rfe_model.cpp). Intervals of zero length (two boundaries at the
  // same x) are left out.
  static BeamProfile Of(const BeamSpec& spec);

  const std::vector<ProfileInterval>& Intervals() const { return intervals_; }
  // m, where section s starts and ends along the axis.
  double SectionStart(int s) const { return starts_[s]; }
  double SectionEnd(int s) const { return ends_[s]; }
  double Length() const { return ends_.empty() ? 0.0 : ends_.back(); }  // m, extended length
  bool HasOverlap() const { return has_overlap_; }

 private:
  std::vector<ProfileInterval> intervals_;
  std::vector<double> starts_;
  std::vector<double> ends_;
  bool has_overlap_ = false;
};

// kg m, rho J_0 of one section: its polar_inertia_per_length or, without it, the steel estimate
// (needs EI_lateral); absent when neither is there.
std::optional<double> PolarInertiaPerLength(const BeamSection& section);

}  // namespace rfekit::rfe
