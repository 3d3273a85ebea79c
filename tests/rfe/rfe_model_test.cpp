// RfeModel: primary/secondary division, sde coefficients, rfe inertia and the linear clamped
// matrices, against closed forms (docs/rfe-model.md sec. 10) and an independent
// Hermite-cubic FE beam.
#include "rfe/rfe_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/hermite_beam.h"

namespace rfekit::rfe {
namespace {

// Euler-Bernoulli clamped-free (beta_n L)^2 (docs/rfe-model.md sec. 10).
constexpr double kClampedFree[4] = {3.516015, 22.034492, 61.697214, 120.901916};
// Table values are printed to 6 significant digits.
constexpr double kTableTolerance = 2e-6;
// Closed forms that the RFE chain satisfies exactly: only round-off remains.
constexpr double kExact = 1e-12;

BeamSpec Uniform(int n, double length = 1.0, double ei = 1.0, double mu = 1.0) {
  BeamSpec spec;
  spec.elements = n;
  BeamSection s;
  s.length = length;
  s.EI = ei;
  s.mass_per_length = mu;
  spec.sections = {s};
  return spec;
}

// Lowest `k` omega of K v = omega^2 M v for diagonal K > 0, via K^-1/2 M K^-1/2 (the low modes
// are its largest eigenvalues: accurate whatever omega_max / omega_1).
Eigen::VectorXd Frequencies(const Eigen::MatrixXd& m, const Eigen::VectorXd& c, int k) {
  const Eigen::VectorXd s = c.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd a = s.asDiagonal() * m * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
  const int n = static_cast<int>(c.size());
  Eigen::VectorXd w(k);
  for (int j = 0; j < k; ++j) w[j] = 1.0 / std::sqrt(es.eigenvalues()[n - 1 - j]);
  return w;
}

Eigen::VectorXd Stiffness(const RfeModel& model) { return model.StiffnessMatrix().diagonal(); }

Eigen::VectorXd ClampedFrequencies(const RfeModel& model, int k) {
  return Frequencies(model.MassMatrix(), Stiffness(model), k);
}

// Pinned-free: theta_0 free, no stiffness on it; eliminating theta_0'' = -M0.phi''/J_O leaves
// the Schur complement M - M0 M0^T / J_O as the mass of the flexible modes.
Eigen::VectorXd PinnedFreeFrequencies(const RfeModel& model, int k) {
  const Eigen::VectorXd m0 = model.RotationCoupling();
  const Eigen::MatrixXd m = model.MassMatrix() - m0 * m0.transpose() / model.FootInertia();
  return Frequencies(m, Stiffness(model), k);
}

double Relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(RfeModel, UniformCantileverMatchesTheConvergenceTable) {
  // docs/rfe-model.md sec. 10, n = 20 (L = EI = rhoA = 1).
  const Eigen::VectorXd w = ClampedFrequencies(RfeModel::Build(Uniform(20)), 4);
  const double table[4] = {3.51803, 22.07845, 61.89879, 121.45115};
  const double error_percent[3] = {0.057, 0.199, 0.327};
  for (int j = 0; j < 4; ++j) EXPECT_LT(Relative(w[j], table[j]), kTableTolerance) << j;
  for (int j = 0; j < 3; ++j) {
    const double e = (w[j] - kClampedFree[j]) / kClampedFree[j];
    EXPECT_NEAR(100.0 * e, error_percent[j], 0.0006) << j;  // table rounded to 0.001 %
    EXPECT_GT(e, 0.0);
    EXPECT_LT(e, 0.0035);  // docs/rfe-model.md sec. 10: within 0.35 % for modes 1-3 at n = 20
  }
}

TEST(RfeModel, FrequenciesConvergeFromAboveAtSecondOrder) {
  // Error ratio when n doubles tends to 4 for O(1/n^2); the band allows the O(1/n^4) term at
  // n = 10 (measured ratios 3.98-4.03).
  constexpr double kRatioBand = 0.1;
  Eigen::VectorXd previous;
  for (int n : {10, 20, 40, 80}) {
    const Eigen::VectorXd w = ClampedFrequencies(RfeModel::Build(Uniform(n)), 3);
    Eigen::VectorXd err(3);
    for (int j = 0; j < 3; ++j) err[j] = w[j] / kClampedFree[j] - 1.0;
    EXPECT_GT(err.minCoeff(), 0.0) << n;
    if (previous.size() > 0) {
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(previous[j] / err[j], 4.0, kRatioBand) << n << j;
    }
    previous = err;
  }
}

TEST(RfeModel, StaticTipLoadDeflectionIsTheMidpointRule) {
  // delta = t^T K^-1 t P = (P L^3 / 3EI)(1 - 1/(4 n^2)) (docs/rfe-model.md sec. 10).
  const double length = 30.0, ei = 1.5e9, p = 1e5;
  for (int n : {1, 2, 3, 5, 10, 20}) {
    const RfeModel model = RfeModel::Build(Uniform(n, length, ei, 297.0));
    const Eigen::VectorXd t = model.TransverseInfluence(length);
    const double delta = p * t.cwiseQuotient(Stiffness(model)).dot(t);
    const double expected = p * std::pow(length, 3) / (3 * ei) * (1.0 - 1.0 / (4.0 * n * n));
    EXPECT_LT(Relative(delta, expected), kExact) << n;
  }
}

TEST(RfeModel, UniformLoadDeflectionMatchesClosedForm) {
  // Self weight q = g rhoA: generalised sde loads g D1, delta = t^T K^-1 g D1
  // = (q L^4 / 8EI)(1 - 1/(2 n^2)) (docs/rfe-model.md sec. 10).
  const double length = 30.0, ei = 1.5e9, mu = 297.0, g = 9.81;
  for (int n : {1, 2, 3, 5, 10, 20}) {
    const RfeModel model = RfeModel::Build(Uniform(n, length, ei, mu));
    const Eigen::VectorXd phi = (g * model.GravityCoupling()).cwiseQuotient(Stiffness(model));
    const double delta = model.TransverseInfluence(length).dot(phi);
    const double expected = g * mu * std::pow(length, 4) / (8 * ei) * (1.0 - 0.5 / (n * n));
    EXPECT_LT(Relative(delta, expected), kExact) << n;
  }
}

TEST(RfeModel, TipMassCantileverMatchesReferenceErrors) {
  // mu = M_t / (rho A L) = 1: (beta_1 L)^2 = 1.557298; RFE errors n = 5/10/20/40 from
  // docs/rfe-model.md sec. 10 (printed to 0.001 %).
  const double exact = 1.557298;
  const int ns[4] = {5, 10, 20, 40};
  const double error_percent[4] = {0.579, 0.144, 0.036, 0.009};
  for (int q = 0; q < 4; ++q) {
    BeamSpec spec = Uniform(ns[q]);
    spec.point_masses = {PointMass{1.0, 1.0, 0.0}};
    const Eigen::VectorXd w = ClampedFrequencies(RfeModel::Build(spec), 1);
    EXPECT_NEAR(100.0 * (w[0] / exact - 1.0), error_percent[q], 0.0006) << ns[q];
  }
}

TEST(RfeModel, PinnedFreeBeamConvergesFromBelow) {
  // docs/rfe-model.md sec. 10: exact (beta L)^2 = 15.41821, 49.96486, 104.2477.
  const double n5[3] = {15.4148, 49.8310, 102.33};
  const double n20[3] = {15.4182, 49.9643, 104.243};
  const Eigen::VectorXd w5 = PinnedFreeFrequencies(RfeModel::Build(Uniform(5)), 3);
  const Eigen::VectorXd w20 = PinnedFreeFrequencies(RfeModel::Build(Uniform(20)), 3);
  const double exact[3] = {15.41821, 49.96486, 104.2477};
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(w5[j], n5[j], j < 2 ? 1e-4 : 1e-2) << j;  // table digits
    EXPECT_NEAR(w20[j], n20[j], j < 2 ? 1e-4 : 1e-3) << j;
    EXPECT_LT(w20[j], exact[j]);
  }
  EXPECT_LT(Relative(w20[0], exact[0]), 2e-4);  // within 0.02 % for mode 1 (docs/rfe-model.md)
}

TEST(RfeModel, AxialChainMatchesLumpedClosedForm) {
  // omega_k = 2 n sin((2k-1) pi / (4n)) sqrt(E/rho) / L (docs/rfe-model.md sec. 10).
  const double length = 2.0, ea = 4e8, mu = 80.0;  // E/rho = EA / rhoA
  for (int n : {5, 10, 20}) {
    BeamSpec spec = Uniform(n, length, 1e6, mu);
    spec.sections[0].EA = ea;
    const RfeModel model = RfeModel::Build(spec);
    ASSERT_TRUE(model.HasAxial());
    const Eigen::VectorXd w = Frequencies(model.AxialMassMatrix(),
                                          model.AxialStiffnessMatrix().diagonal(), 3);
    for (int k = 1; k <= 3; ++k) {
      const double expected =
          2.0 * n * std::sin((2 * k - 1) * M_PI / (4.0 * n)) * std::sqrt(ea / mu) / length;
      EXPECT_LT(Relative(w[k - 1], expected), 1e-11) << n << " " << k;
    }
  }
  const Eigen::VectorXd w5 = Frequencies(RfeModel::Build([] {
                                           BeamSpec s = Uniform(5);
                                           s.sections[0].EA = 1.0;
                                           return s;
                                         }())
                                             .AxialMassMatrix(),
                                         Eigen::VectorXd::Constant(5, 5.0), 3);
  EXPECT_NEAR(w5[0], 1.56434, 1e-5);
  EXPECT_NEAR(w5[1], 4.53990, 1e-5);
  EXPECT_NEAR(w5[2], 7.07107, 1e-5);
  EXPECT_THROW(RfeModel::Build(Uniform(3)).AxialMassMatrix(), std::logic_error);
}

BeamSpec Stepped(int elements) {
  BeamSpec spec;
  spec.elements = elements;
  spec.sections = {BeamSection{12.0, 4e8, {}, {}, {}, 300.0, 0, 0.0, {}},
                   BeamSection{10.0, 2e8, {}, {}, {}, 220.0, 0, 0.0, {}},
                   BeamSection{8.0, 8e7, {}, {}, {}, 150.0, 0, 0.0, {}}};
  spec.point_masses = {PointMass{12.0, 250.0, 40.0}, PointMass{30.0, 400.0, 25.0}};
  return spec;
}

TEST(RfeModel, MassFirstMomentAndFootInertiaAreExact) {
  const RfeModel model = RfeModel::Build(Stepped(17));  // odd count: uneven division
  double m = 0, s = 0, j = 0, x0 = 0;
  for (const BeamSection& sec : model.Spec().sections) {
    const double x1 = x0 + sec.length;
    m += sec.mass_per_length * sec.length;
    s += sec.mass_per_length * (x1 * x1 - x0 * x0) / 2;
    j += sec.mass_per_length * (x1 * x1 * x1 - x0 * x0 * x0) / 3;
    x0 = x1;
  }
  for (const PointMass& pm : model.Spec().point_masses) {
    m += pm.mass;
    s += pm.mass * pm.position;
    j += pm.mass * pm.position * pm.position + pm.inertia;
  }
  EXPECT_LT(Relative(model.TotalMass(), m), kExact);
  EXPECT_LT(Relative(model.FirstMoment(), s), kExact);
  EXPECT_LT(Relative(model.FootInertia(), j), kExact);
}

TEST(RfeModel, MassMatrixIsSymmetricPositiveDefiniteAndApplyMassAgrees) {
  const RfeModel model = RfeModel::Build(Stepped(40));
  const Eigen::MatrixXd m = model.MassMatrix();
  EXPECT_EQ((m - m.transpose()).norm(), 0.0);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(m).info(), Eigen::Success);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(40);
  Eigen::VectorXd y(40);
  model.ApplyMass(x, y);
  EXPECT_LT((y - m * x).norm(), kExact * (m * x).norm());
  EXPECT_LT((Eigen::MatrixXd(model.SparseMassMatrix()) - m).norm(), kExact * m.norm());
  EXPECT_EQ(model.SparseStiffnessMatrix().nonZeros(), 40);
  // Kinetic energy of the rigid rfes for the velocity field phi' = x, element by element.
  double t = 0.0;
  double theta = 0.0, w = 0.0;
  for (int i = 1; i <= 40; ++i) {
    const RigidElement& r = model.Rfes()[i];
    theta += x[i - 1];
    const double wc = w + theta * r.centroid;
    t += 0.5 * (r.mass * wc * wc + r.inertia * theta * theta);
    w += theta * r.length;
  }
  EXPECT_LT(Relative(0.5 * x.dot(m * x), t), kExact);
}

TEST(RfeModel, SteppedBeamMatchesHermiteFiniteElements) {
  // Reference: 3 x 40 Hermite-cubic elements (O(h^4): ~1e-10 on modes 1-3). The RFE error must
  // be positive (from above) and fall by ~4 when n doubles (O(1/n^2)).
  const Eigen::VectorXd ref = test::HermiteCantileverFrequencies(Stepped(0), 40, 3);
  const Eigen::VectorXd w60 = ClampedFrequencies(RfeModel::Build(Stepped(60)), 3);
  const Eigen::VectorXd w120 = ClampedFrequencies(RfeModel::Build(Stepped(120)), 3);
  for (int j = 0; j < 3; ++j) {
    const double e60 = w60[j] / ref[j] - 1.0;
    const double e120 = w120[j] / ref[j] - 1.0;
    EXPECT_GT(e120, 0.0) << j;
    EXPECT_LT(e120, 2e-4) << j;  // 0.02 % at 40 elements per 10 m
    EXPECT_NEAR(e60 / e120, 4.0, 0.1) << j;
  }
}

TEST(RfeModel, DivisionSharesElementsByLengthWithLargestRemainder) {
  BeamSpec spec = Stepped(60);
  EXPECT_EQ(DistributeElements(spec), (std::vector<int>{24, 20, 16}));
  spec.elements = 10;  // ideal 4, 3.33, 2.67
  EXPECT_EQ(DistributeElements(spec), (std::vector<int>{4, 3, 3}));
  spec.elements = 2;  // at least one each
  EXPECT_EQ(DistributeElements(spec), (std::vector<int>{1, 1, 1}));
  spec.elements = 20;
  spec.sections[0].elements = 5;  // own count; the rest (15) shared 10 : 8
  EXPECT_EQ(DistributeElements(spec), (std::vector<int>{5, 8, 7}));
  BeamSpec tie = Uniform(10);
  tie.sections = {tie.sections[0], tie.sections[0], tie.sections[0]};
  EXPECT_EQ(DistributeElements(tie), (std::vector<int>{4, 3, 3}));
}

TEST(RfeModel, NoSegmentStraddlesASectionChange) {
  const RfeModel model = RfeModel::Build(Stepped(10));
  const double ends[3] = {12.0, 22.0, 30.0};
  const double starts[3] = {0.0, 12.0, 22.0};
  for (const SpringDampingElement& sde : model.Sdes()) {
    const int s = sde.section;
    EXPECT_NEAR(sde.segment_length, (ends[s] - starts[s]) / model.SectionElements()[s], 1e-12);
    EXPECT_GE(sde.x - sde.segment_length / 2, starts[s] - 1e-12);
    EXPECT_LE(sde.x + sde.segment_length / 2, ends[s] + 1e-12);
    EXPECT_DOUBLE_EQ(sde.stiffness, model.Spec().sections[s].EI / sde.segment_length);
  }
  // rfes tile [0, L]; the one across x = 12 integrates both sections' mass.
  double x = 0;
  for (const RigidElement& r : model.Rfes()) {
    EXPECT_NEAR(r.x_begin, x, 1e-12);
    x += r.length;
  }
  EXPECT_NEAR(x, 30.0, 1e-12);
  const int across = model.RfeIndexAt(12.0);
  const RigidElement& r = model.Rfes()[across];
  const double left = 12.0 - r.x_begin, right = r.x_begin + r.length - 12.0;
  EXPECT_NEAR(r.mass, 300.0 * left + 220.0 * right + 250.0, 1e-9);
}

TEST(RfeModel, PointMassAtAnSdeBelongsToTheDistalRfe) {
  BeamSpec spec = Uniform(4);  // sdes at 0.125, 0.375, 0.625, 0.875
  spec.point_masses = {PointMass{0.375, 2.0, 0.0}, PointMass{1.0, 3.0, 0.5}};
  const RfeModel model = RfeModel::Build(spec);
  EXPECT_NEAR(model.Rfes()[2].mass, 0.25 + 2.0, 1e-15);
  EXPECT_NEAR(model.Rfes()[1].mass, 0.25, 1e-15);
  EXPECT_NEAR(model.Rfes()[4].mass, 0.125 + 3.0, 1e-15);
  EXPECT_EQ(model.RfeIndexAt(0.375), 2);
  EXPECT_EQ(model.RfeIndexAt(0.0), 0);
  EXPECT_EQ(model.RfeIndexAt(1.0), 4);
  // Tip rfe: length 1/8, centroid between the beam piece and the tip mass, own inertia added.
  const RigidElement& tip = model.Rfes()[4];
  const double xc = (0.125 * 0.0625 + 3.0 * 0.125) / 3.125;
  EXPECT_NEAR(tip.centroid, xc, 1e-15);
  const double ic = 0.125 * 0.125 * 0.125 / 12 + 0.125 * std::pow(0.0625 - xc, 2) +
                    3.0 * std::pow(0.125 - xc, 2) + 0.5;
  EXPECT_NEAR(tip.inertia, ic, 1e-14);
}

TEST(RfeModel, DampingFromRatioOrTime) {
  BeamSpec spec = Stepped(30);
  spec.damping_ratio = 0.02;
  const RfeModel model = RfeModel::Build(spec);
  const double w1 = ClampedFrequencies(model, 1)[0];
  EXPECT_LT(Relative(model.FirstClampedFrequency(), w1), 1e-12);
  EXPECT_LT(Relative(model.DampingBeta(), 2 * 0.02 / w1), 1e-12);
  for (const SpringDampingElement& sde : model.Sdes()) {
    EXPECT_DOUBLE_EQ(sde.damping, model.DampingBeta() * sde.stiffness);
  }
  spec.damping_ratio.reset();
  spec.sde_damping_time = 0.003;
  EXPECT_DOUBLE_EQ(RfeModel::Build(spec).Sdes()[3].damping,
                   0.003 * RfeModel::Build(spec).Sdes()[3].stiffness);
  spec.sde_damping_time.reset();
  EXPECT_EQ(RfeModel::Build(spec).DampingMatrix().norm(), 0.0);
}

TEST(RfeModel, SpatialCoefficientsAreStored) {
  BeamSpec spec = Uniform(4, 2.0);
  spec.sections[0].EI_lateral = 3.0;
  spec.sections[0].GJ = 5.0;
  spec.sde_damping_time = 0.1;
  const SpringDampingElement sde = RfeModel::Build(spec).Sdes()[1];
  EXPECT_DOUBLE_EQ(sde.lateral_stiffness, 6.0);
  EXPECT_DOUBLE_EQ(sde.torsional_stiffness, 10.0);
  EXPECT_DOUBLE_EQ(sde.torsional_damping, 1.0);
}

void ExpectMessage(const BeamSpec& spec, const std::string& message) {
  try {
    RfeModel::Build(spec);
    ADD_FAILURE() << "no exception, expected: " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(message));
  }
}

TEST(RfeModel, BadSpecsThrowNamingTheField) {
  BeamSpec spec = Stepped(20);
  spec.sections[2].EI = -1;
  ExpectMessage(spec, "boom.section[2].EI must be > 0, got -1");
  spec = Stepped(20);
  spec.sections[1].length = 0;
  ExpectMessage(spec, "boom.section[1].length must be > 0, got 0");
  spec = Stepped(20);
  spec.sections[0].mass_per_length = -3;
  ExpectMessage(spec, "boom.section[0].mass_per_length must be >= 0, got -3");
  spec = Stepped(20);
  spec.sections[0].EA = 0.0;
  ExpectMessage(spec, "boom.section[0].EA must be > 0");
  spec = Stepped(0);
  ExpectMessage(spec, "boom.elements must be >= 1, got 0");
  spec = Stepped(20);
  spec.point_masses[1].position = 31;
  ExpectMessage(spec, "boom.point_mass[1].position must be in [0, L = 30] m, got 31");
  spec = Stepped(20);
  spec.damping_ratio = 1.2;
  ExpectMessage(spec, "boom.damping_ratio must be in [0, 1), got 1.2");
  spec.sde_damping_time = 0.1;
  ExpectMessage(spec, "exclusive");
  spec = Stepped(20);
  spec.sections.clear();
  ExpectMessage(spec, "boom.section must list at least one section");
  spec = Uniform(3, 1.0, 1.0, 0.0);
  ExpectMessage(spec, "has no mass");
}

}  // namespace
}  // namespace rfekit::rfe
