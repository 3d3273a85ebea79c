// Piecewise-constant effective properties of a telescopic beam (docs/rfe-model.md sec. 13).
#include "rfe/beam_profile.h"

#include <algorithm>

namespace rfekit::rfe {
namespace {

// Sum of an optional property over sections first..last: present only if every one has it.
template <typename Get>
std::optional<double> SumIfAll(const std::vector<BeamSection>& sections, int first, int last,
                               Get get) {
  double sum = 0.0;
  for (int s = first; s <= last; ++s) {
    const std::optional<double> v = get(sections[s]);
    if (!v) return std::nullopt;
    sum += *v;
  }
  return sum;
}

ProfileInterval MakeInterval(const std::vector<BeamSection>& sections, double a, double b,
                             int first, int last) {
  ProfileInterval in;
  in.x_begin = a;
  in.x_end = b;
  in.length = b - a;
  in.first_section = first;
  in.last_section = last;
  for (int s = first; s <= last; ++s) {
    in.EI += sections[s].EI;
    in.mass_per_length += sections[s].mass_per_length;
  }
  in.EI_lateral =
      SumIfAll(sections, first, last, [](const BeamSection& s) { return s.EI_lateral; });
  in.GJ = SumIfAll(sections, first, last, [](const BeamSection& s) { return s.GJ; });
  in.EA = SumIfAll(sections, first, last, [](const BeamSection& s) { return s.EA; });
  in.polar_inertia_per_length = SumIfAll(sections, first, last, PolarInertiaPerLength);
  return in;
}

}  // namespace

std::optional<double> PolarInertiaPerLength(const BeamSection& section) {
  if (section.polar_inertia_per_length) return section.polar_inertia_per_length;
  // rho I = (rho / E) E I for each bending axis, and J_0 = I_y + I_z about the axis.
  if (section.EI_lateral) return kSteelDensity / kSteelModulus * (section.EI + *section.EI_lateral);
  return std::nullopt;
}

BeamProfile BeamProfile::Of(const BeamSpec& spec) {
  BeamProfile p;
  const int ns = static_cast<int>(spec.sections.size());
  // Section s starts where s-1 ends, less its overlap (the same arithmetic as BeamSpec::Length).
  double end = 0.0;
  for (const BeamSection& sec : spec.sections) {
    const double start = end - sec.overlap;
    end = start + sec.length;
    p.starts_.push_back(start);
    p.ends_.push_back(end);
    if (sec.overlap != 0.0) p.has_overlap_ = true;
  }
  std::vector<double> cuts = p.starts_;
  cuts.insert(cuts.end(), p.ends_.begin(), p.ends_.end());
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  // Between two consecutive cuts the covering sections are those that start at or before the
  // interval and end at or after it; starts and ends both increase, so they are contiguous.
  int first = 0;
  for (size_t c = 0; c + 1 < cuts.size(); ++c) {
    const double a = cuts[c];
    const double b = cuts[c + 1];
    while (first < ns && p.ends_[first] <= a) ++first;
    int last = first;
    while (last + 1 < ns && p.starts_[last + 1] <= a) ++last;
    ProfileInterval in = MakeInterval(spec.sections, a, b, first, last);
    if (in.SingleSection() && a == p.starts_[first] && b == p.ends_[first]) {
      in.length = spec.sections[first].length;
    }
    p.intervals_.push_back(in);
  }
  return p;
}

}  // namespace rfekit::rfe
