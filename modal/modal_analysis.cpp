// Modal analysis of the clamped RFE boom and the floating-frame modal basis
// (docs/rfe-model.md sec. 6).
#include "modal/modal_analysis.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Spectra/SymEigsSolver.h>

#include "rfe/clamped_modes.h"

namespace rfekit::modal {
namespace {

// u (columns, eigenvectors of A for mu = 1/omega^2, descending mu) -> ascending omega, v = K^-1/2
// u rescaled to v^T M v = 1 (computed, not assumed, so that round-off in u does not leak), sign
// fixed so that the tip displacement t^T v > 0.
void Finish(const rfe::RfeModel& model, const Eigen::VectorXd& k_isqrt,
            const Eigen::VectorXd& mu, const Eigen::MatrixXd& u, ModalResult* result) {
  const int n = static_cast<int>(u.rows());
  const int k = static_cast<int>(mu.size());
  const Eigen::VectorXd tip = model.TransverseInfluence(model.Length());
  result->omega.resize(k);
  result->shapes.resize(n, k);
  Eigen::VectorXd mv(n);
  for (int j = 0; j < k; ++j) {
    result->omega[j] = 1.0 / std::sqrt(mu[j]);
    Eigen::VectorXd v = u.col(j).cwiseProduct(k_isqrt);
    model.ApplyMass(v, mv);
    v /= std::sqrt(v.dot(mv));
    double t = tip.dot(v);
    if (t == 0.0) {  // tip at a node of the mode: fall back to the largest component
      Eigen::Index imax;
      v.cwiseAbs().maxCoeff(&imax);
      t = v[imax];
    }
    if (t < 0.0) v = -v;
    result->shapes.col(j) = v;
  }
}

void CheckArguments(const rfe::RfeModel& model, int k, int min_k, const ModalOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const int n = model.ElementCount();
  if (k < min_k || k > n) {
    throw std::invalid_argument("modes must be in [" + std::to_string(min_k) + ", n = " +
                                std::to_string(n) + "], got " + std::to_string(k));
  }
}

}  // namespace

bool ModalOptions::IsValid(std::string* error) const {
  std::ostringstream os;
  if (dense_threshold < 0) {
    os << "ModalOptions.dense_threshold must be >= 0, got " << dense_threshold;
  } else if (!(tolerance > 0.0 && tolerance <= 1e-2)) {
    os << "ModalOptions.tolerance must be in (0, 1e-2], got " << tolerance;
  } else if (max_iterations < 1) {
    os << "ModalOptions.max_iterations must be >= 1, got " << max_iterations;
  } else if (lanczos_vectors < 0) {
    os << "ModalOptions.lanczos_vectors must be >= 0 (0 = automatic), got " << lanczos_vectors;
  } else {
    return true;
  }
  if (error != nullptr) *error = os.str();
  return false;
}

ModalResult ModalAnalysis(const rfe::RfeModel& model, int k, const ModalOptions& options) {
  CheckArguments(model, k, 1, options);
  const int n = model.ElementCount();
  Eigen::VectorXd k_isqrt(n);
  for (int j = 0; j < n; ++j) k_isqrt[j] = 1.0 / std::sqrt(model.Sdes()[j].stiffness);

  bool dense = options.method == EigenMethod::kDense ||
               (options.method == EigenMethod::kAuto && n <= options.dense_threshold);
  // Lanczos needs k < ncv <= n; the few smallest models go dense whatever was asked.
  const int ncv = options.lanczos_vectors > 0
                      ? std::min(n, options.lanczos_vectors)
                      : std::min(n, std::max(2 * k + 1, k + 20));
  if (ncv <= k) dense = true;

  ModalResult result;
  if (dense) {
    result.method = "dense";
    const Eigen::MatrixXd a = k_isqrt.asDiagonal() * model.MassMatrix() * k_isqrt.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a);
    if (es.info() != Eigen::Success) {
      result.status = ModalStatus::kNumericalIssue;
      result.message = "dense eigen-solver failed (Eigen::SelfAdjointEigenSolver)";
      return result;
    }
    // Eigen sorts ascending: the largest mu (lowest omega) are the last columns.
    Eigen::VectorXd mu(k);
    Eigen::MatrixXd u(n, k);
    for (int j = 0; j < k; ++j) {
      mu[j] = es.eigenvalues()[n - 1 - j];
      u.col(j) = es.eigenvectors().col(n - 1 - j);
    }
    Finish(model, k_isqrt, mu, u, &result);
  } else {
    result.method = "sparse";
    // A = K^-1/2 M K^-1/2 applied in O(n) (RfeModel::ApplyMass), the operator of rfe's own
    // Lanczos path (rfe/clamped_modes.h).
    rfe::ClampedInverseOperator op(model, k_isqrt);
    Spectra::SymEigsSolver<rfe::ClampedInverseOperator> eigs(op, k, ncv);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestAlge, options.max_iterations, options.tolerance,
                 Spectra::SortRule::LargestAlge);
    result.iterations = static_cast<int>(eigs.num_iterations());
    result.operator_products = static_cast<int>(eigs.num_operations());
    if (eigs.info() != Spectra::CompInfo::Successful) {
      result.status = eigs.info() == Spectra::CompInfo::NotConverging
                          ? ModalStatus::kNotConverged
                          : ModalStatus::kNumericalIssue;
      result.message = "Lanczos (Spectra::SymEigsSolver) did not converge for " +
                       std::to_string(k) + " modes in " + std::to_string(result.iterations) +
                       " restarts (n = " + std::to_string(n) + ", ncv = " + std::to_string(ncv) +
                       "); raise ModalOptions.max_iterations or lanczos_vectors";
      return result;
    }
    Finish(model, k_isqrt, eigs.eigenvalues(), eigs.eigenvectors(), &result);
  }
  result.status = ModalStatus::kSuccess;
  result.message = "converged";
  return result;
}

ModalBasis ComputeModalBasis(const rfe::RfeModel& model, int m, const ModalOptions& options) {
  CheckArguments(model, m, 0, options);
  const int n = model.ElementCount();
  ModalBasis basis;
  basis.modes = m;
  basis.elements = n;
  basis.length = model.Length();
  basis.mass = model.TotalMass();
  basis.J_O = model.FootInertia();
  basis.S_1 = model.FirstMoment();
  if (m == 0) {
    basis.omega.resize(0);
    basis.shapes.resize(n, 0);
    basis.h.resize(0);
    basis.d.resize(0);
    basis.psi_tip.resize(0);
    basis.damping.resize(0, 0);
    return basis;
  }
  ModalResult modes = ModalAnalysis(model, m, options);
  if (!modes.Ok()) throw std::runtime_error("ComputeModalBasis: " + modes.message);
  basis.omega = modes.omega;
  basis.shapes = std::move(modes.shapes);
  const Eigen::MatrixXd& v = basis.shapes;
  basis.h = v.transpose() * model.RotationCoupling();
  basis.d = v.transpose() * model.GravityCoupling();
  basis.psi_tip = v.transpose() * model.TransverseInfluence(model.Length());
  if (model.Damping().model == rfe::DampingModel::kStiffness) {
    Eigen::VectorXd dk(n);
    for (int j = 0; j < n; ++j) dk[j] = model.Sdes()[j].damping;
    basis.damping = v.transpose() * dk.asDiagonal() * v;
  } else {
    // Modal and Rayleigh damping are diagonal in the clamped modes (rfe/damping_model.h):
    // C_p = diag(2 zeta_k omega_k), exactly, instead of a projection whose off-diagonal entries
    // would be round-off.
    basis.damping = Eigen::MatrixXd::Zero(m, m);
    for (int k = 0; k < m; ++k) {
      basis.damping(k, k) = model.Damping().ModalCoefficient(k, basis.omega[k]);
    }
  }
  return basis;
}

Eigen::VectorXd SdeAngles(const ModalBasis& basis, const Eigen::Ref<const Eigen::VectorXd>& p) {
  if (p.size() != basis.modes) {
    throw std::logic_error("SdeAngles: p has " + std::to_string(p.size()) +
                                " entries, the basis " + std::to_string(basis.modes) + " modes");
  }
  return basis.shapes * p;
}

double TransverseDeflection(const rfe::RfeModel& model, const ModalBasis& basis,
                            const Eigen::Ref<const Eigen::VectorXd>& p, double x) {
  model.RfeIndexAt(x);  // range check with its message
  return model.TransverseInfluence(x).dot(SdeAngles(basis, p));
}

double TipDeflection(const ModalBasis& basis, const Eigen::Ref<const Eigen::VectorXd>& p) {
  if (p.size() != basis.modes) {
    throw std::logic_error("TipDeflection: p has " + std::to_string(p.size()) +
                                " entries, the basis " + std::to_string(basis.modes) + " modes");
  }
  return basis.psi_tip.dot(p);
}

}  // namespace rfekit::modal
