// The damping models in the crane's boom bodies (crane/boom.h; docs/rfe-model.md sec. 12): the
// full form's linearised clamped boom, differentiated numerically through
// PlanarBoomBody::PrescribedAccelerations, has the requested damping ratios; the modal form's
// C_p is exactly diag(2 zeta_k omega_k); the modal form with every mode kept has the full form's
// damped clamped modes.
#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "crane/boom.h"
#include "crane/onshore/onshore_params.h"

namespace rfekit::crane {
namespace {

// Ratios from the eigenvalues of a 2n x 2n non-symmetric state matrix (n = 20) whose entries
// span omega_n^2 / omega_1^2 ~ 2e5; the central differences below cancel the chain's
// rate-quadratic terms exactly, so the damping columns carry round-off only. 1e-6 on a ratio
// (5e-5 of the 2 % requested) bounds both with a wide margin.
constexpr double kRatioTolerance = 1e-6;

rfe::BeamSpec ModalDampedBoom() {
  rfe::BeamSpec spec = onshore::OnshoreCraneParams{}.boom;  // the built-in boom, 20 elements
  spec.damping_ratio.reset();
  spec.damping_model = rfe::DampingModel::kModal;
  spec.modal_damping_ratios = {0.02, 0.02, 0.03};
  spec.higher_mode_damping_ratio = 0.05;
  return spec;
}

std::vector<std::pair<double, double>> OmegaZeta(const Eigen::MatrixXd& a) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  std::vector<std::pair<double, double>> out;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const std::complex<double> l = es.eigenvalues()[i];
    if (l.imag() > 0.0) out.emplace_back(std::abs(l), -l.real() / std::abs(l));
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(BoomDamping, FullBoomLinearisedClampedHasTheRequestedRatios) {
  const BoomModel model = BoomModel::Build(ModalDampedBoom(), BoomForm::kFull, 0, 0);
  const int n = model.rfe.ElementCount();
  auto body = MakePlanarBoomBody(model, 0.0);  // no gravity: the straight boom is at rest
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  // d(phi'')/d(phi') at phi = 0 (angle prescribed, theta'' = 0) = -M^-1 D, by central
  // differences (the velocity-product terms are even in the rates and cancel).
  constexpr double kRate = 1e-4;  // rad/s
  Eigen::MatrixXd jv(n, n);
  Eigen::VectorXd plus(n), minus(n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd rate = Eigen::VectorXd::Zero(n);
    rate[j] = kRate;
    body->SetState(0.0, 0.0, zero.data(), rate.data());
    body->PrescribedAccelerations(0.0, Eigen::Vector2d::Zero(), plus.data());
    rate[j] = -kRate;
    body->SetState(0.0, 0.0, zero.data(), rate.data());
    body->PrescribedAccelerations(0.0, Eigen::Vector2d::Zero(), minus.data());
    jv.col(j) = (plus - minus) / (2.0 * kRate);
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -model.rfe.MassMatrix().inverse() * model.rfe.StiffnessMatrix();
  a.bottomRightCorner(n, n) = jv;
  const auto modes = OmegaZeta(a);
  ASSERT_EQ(static_cast<int>(modes.size()), n);
  EXPECT_NEAR(modes[0].second, 0.02, kRatioTolerance);
  EXPECT_NEAR(modes[1].second, 0.02, kRatioTolerance);
  EXPECT_NEAR(modes[2].second, 0.03, kRatioTolerance);
  for (size_t k = 3; k < modes.size(); ++k) {
    EXPECT_LE(modes[k].second, 0.05 + kRatioTolerance) << "mode " << k + 1;
  }
}

TEST(BoomDamping, ModalFormIsDiagonalAndMatchesTheFullLinearModel) {
  const rfe::BeamSpec spec = ModalDampedBoom();
  const BoomModel m3 = BoomModel::Build(spec, BoomForm::kModal, 3, 0);
  const Eigen::MatrixXd& c = m3.basis.damping;
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) {
      if (j != k) {
        EXPECT_EQ(c(j, k), 0.0);
      }
    }
  }
  const double ratios[3] = {0.02, 0.02, 0.03};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c(k, k), 2.0 * ratios[k] * m3.basis.omega[k], 1e-10 * c(k, k)) << "mode " << k;
  }
  // All 20 modes kept: C_p = V^T D V with the dense D of the full linear model (the modal
  // form is the full one in another basis), to the round-off of the projection.
  const BoomModel all = BoomModel::Build(spec, BoomForm::kModal, 20, 0);
  const Eigen::MatrixXd& v = all.basis.shapes;
  const Eigen::MatrixXd projected = v.transpose() * all.rfe.DampingMatrix() * v;
  EXPECT_LE((projected - all.basis.damping).cwiseAbs().maxCoeff(),
            1e-8 * all.basis.damping.cwiseAbs().maxCoeff());
}

TEST(BoomDamping, StiffnessDefaultProjectionIsUnchanged) {
  // The default model's C_p is V^T diag(d_k) V as before the damping models (bit for bit).
  const BoomModel m3 = BoomModel::Build(onshore::OnshoreCraneParams{}.boom, BoomForm::kModal, 3, 0);
  Eigen::VectorXd dk(m3.rfe.ElementCount());
  for (int j = 0; j < dk.size(); ++j) dk[j] = m3.rfe.Sdes()[static_cast<size_t>(j)].damping;
  const Eigen::MatrixXd& v = m3.basis.shapes;
  const Eigen::MatrixXd expected = v.transpose() * dk.asDiagonal() * v;
  EXPECT_EQ(m3.basis.damping, expected);
  // And its ratios grow like omega_k / omega_1 (12.8 % for mode 2, docs/rfe-model.md sec. 6).
  EXPECT_NEAR(m3.basis.damping(1, 1) / (2.0 * m3.basis.omega[1]), 0.02 * m3.basis.omega[1] /
                                                                        m3.basis.omega[0],
              1e-9);
}

}  // namespace
}  // namespace rfekit::crane
