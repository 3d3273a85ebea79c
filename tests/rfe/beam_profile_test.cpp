// BeamProfile: the piecewise-constant properties of a telescopic beam, checked against the
// intervals and sums worked out by hand for the boom of issue 12 and a three-fold overlap.
#include "rfe/beam_profile.h"

#include <vector>

#include <gtest/gtest.h>

namespace rfekit::rfe {
namespace {

BeamSection Section(double length, double ei, double mu, double overlap) {
  BeamSection s;
  s.length = length;
  s.EI = ei;
  s.mass_per_length = mu;
  s.overlap = overlap;
  return s;
}

// 10.5, 9, 8, 7 m with 1.5 m overlaps: sections at [0, 10.5], [9, 18], [16.5, 24.5], [23, 30].
BeamSpec Telescopic() {
  BeamSpec spec;
  spec.sections = {Section(10.5, 2.4e9, 230, 0.0), Section(9.0, 1.5e9, 180, 1.5),
                   Section(8.0, 0.9e9, 140, 1.5), Section(7.0, 0.5e9, 110, 1.5)};
  const double lateral[4] = {1.6e9, 1.0e9, 0.6e9, 0.33e9};
  for (int s = 0; s < 4; ++s) {
    spec.sections[s].EI_lateral = lateral[s];
    spec.sections[s].GJ = 1e8 * (s + 1);
  }
  spec.sections[2].polar_inertia_per_length = 50.0;
  return spec;
}

TEST(BeamProfile, OverlapsAddTheSectionsProperties) {
  const BeamSpec spec = Telescopic();
  EXPECT_EQ(spec.Length(), 30.0);  // 34.5 - 4.5, every term exact in binary
  const BeamProfile profile = BeamProfile::Of(spec);
  ASSERT_TRUE(profile.HasOverlap());
  const std::vector<ProfileInterval>& in = profile.Intervals();
  ASSERT_EQ(in.size(), 7u);
  const double cuts[8] = {0.0, 9.0, 10.5, 16.5, 18.0, 23.0, 24.5, 30.0};
  const int first[7] = {0, 0, 1, 1, 2, 2, 3};
  const int last[7] = {0, 1, 1, 2, 2, 3, 3};
  const double ei[7] = {2.4e9, 3.9e9, 1.5e9, 2.4e9, 0.9e9, 1.4e9, 0.5e9};
  const double mu[7] = {230, 410, 180, 320, 140, 250, 110};
  const double gj[7] = {1e8, 3e8, 2e8, 5e8, 3e8, 7e8, 4e8};
  for (int v = 0; v < 7; ++v) {
    EXPECT_EQ(in[v].x_begin, cuts[v]) << v;
    EXPECT_EQ(in[v].x_end, cuts[v + 1]) << v;
    EXPECT_DOUBLE_EQ(in[v].length, cuts[v + 1] - cuts[v]) << v;
    EXPECT_EQ(in[v].first_section, first[v]) << v;
    EXPECT_EQ(in[v].last_section, last[v]) << v;
    EXPECT_DOUBLE_EQ(in[v].EI, ei[v]) << v;
    EXPECT_DOUBLE_EQ(in[v].mass_per_length, mu[v]) << v;
    EXPECT_DOUBLE_EQ(*in[v].GJ, gj[v]) << v;
    EXPECT_FALSE(in[v].EA.has_value()) << v;  // no section has EA
  }
  // rho J_0: the steel estimate (7850 / 2.1e11)(EI + EI_lateral) except section 2's own 50 kg m.
  const double steel = 7850.0 / 2.1e11;
  EXPECT_DOUBLE_EQ(*in[0].polar_inertia_per_length, steel * (2.4e9 + 1.6e9));
  EXPECT_DOUBLE_EQ(*in[3].polar_inertia_per_length, steel * (1.5e9 + 1.0e9) + 50.0);
  EXPECT_DOUBLE_EQ(*in[4].polar_inertia_per_length, 50.0);
  EXPECT_EQ(profile.SectionStart(2), 16.5);
  EXPECT_EQ(profile.SectionEnd(2), 24.5);
}

TEST(BeamProfile, OptionalPropertiesNeedEveryCoveringSection) {
  BeamSpec spec = Telescopic();
  spec.sections[1].EA = 1e9;
  spec.sections[2].EA = 2e9;
  spec.sections[1].EI_lateral.reset();  // and so no steel estimate for section 1
  const std::vector<ProfileInterval> in = BeamProfile::Of(spec).Intervals();
  EXPECT_FALSE(in[1].EA.has_value());  // [9, 10.5]: section 0 has none
  EXPECT_DOUBLE_EQ(*in[2].EA, 1e9);
  EXPECT_DOUBLE_EQ(*in[3].EA, 3e9);
  EXPECT_FALSE(in[2].EI_lateral.has_value());
  EXPECT_FALSE(in[2].polar_inertia_per_length.has_value());
  EXPECT_DOUBLE_EQ(*in[4].EI_lateral, 0.6e9);
}

TEST(BeamProfile, WithoutOverlapTheIntervalsAreTheSections) {
  BeamSpec spec;
  spec.sections = {Section(12.0, 4e8, 300, 0.0), Section(10.1, 2e8, 220, 0.0),
                   Section(8.3, 8e7, 150, 0.0)};
  const BeamProfile profile = BeamProfile::Of(spec);
  EXPECT_FALSE(profile.HasOverlap());
  ASSERT_EQ(profile.Intervals().size(), 3u);
  double x0 = 0.0;
  for (int s = 0; s < 3; ++s) {
    const ProfileInterval& in = profile.Intervals()[s];
    EXPECT_EQ(in.x_begin, x0);
    EXPECT_EQ(in.length, spec.sections[s].length);  // the section's own number, bit for bit
    EXPECT_EQ(in.EI, spec.sections[s].EI);
    EXPECT_TRUE(in.SingleSection());
    x0 += spec.sections[s].length;
  }
  EXPECT_EQ(spec.Length(), x0);
}

TEST(BeamProfile, ThreeSectionsCanOverlapAShortMiddleOne) {
  // 4, 2, 4 m, overlaps 1.5: sections at [0, 4], [2.5, 4.5], [3, 7]; [3, 4] is under all three.
  BeamSpec spec;
  spec.sections = {Section(4.0, 1.0, 1.0, 0.0), Section(2.0, 2.0, 2.0, 1.5),
                   Section(4.0, 4.0, 4.0, 1.5)};
  const std::vector<ProfileInterval> in = BeamProfile::Of(spec).Intervals();
  ASSERT_EQ(in.size(), 5u);
  EXPECT_EQ(in[2].x_begin, 3.0);
  EXPECT_EQ(in[2].x_end, 4.0);
  EXPECT_EQ(in[2].first_section, 0);
  EXPECT_EQ(in[2].last_section, 2);
  EXPECT_EQ(in[2].EI, 7.0);
  EXPECT_EQ(in[3].EI, 6.0);  // [4, 4.5]
  EXPECT_EQ(spec.Length(), 7.0);
}

}  // namespace
}  // namespace rfekit::rfe
