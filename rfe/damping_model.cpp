// The damping models of the boom's deformation (docs/rfe-model.md sec. 12): their coefficients
// from the clamped modes, and the non-diagonal damping torques of the full chain.
#include "rfe/damping_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "rfe/clamped_modes.h"
#include "rfe/rfe_model.h"

namespace rfekit::rfe {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// The clamped modes K v = omega^2 M v, ascending, M-normalised, solved densely (n <=
// kClampedDenseThreshold) in the inverse symmetric form A u = mu u, A = K^-1/2 M K^-1/2, mu =
// 1/omega^2, v = omega K^-1/2 u (as the dense path of modal/modal_analysis.h): the lowest modes
// are the largest, well-separated mu, so their accuracy does not suffer from omega_n / omega_1.
struct ClampedModes {
  Eigen::VectorXd omega;   // rad/s (n), ascending
  Eigen::MatrixXd shapes;  // rad (n x n), V^T M V = I (only when vectors were asked for)
};

ClampedModes SolveClampedModes(const Eigen::MatrixXd& mass, const Eigen::VectorXd& stiffness,
                               bool vectors) {
  const Eigen::Index n = stiffness.size();
  const Eigen::VectorXd k_isqrt = stiffness.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd a = k_isqrt.asDiagonal() * mass * k_isqrt.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      a, vectors ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0)) {
    throw std::invalid_argument(
        "boom: the clamped eigenproblem of the damping model failed (mass matrix not positive "
        "definite)");
  }
  ClampedModes modes;
  modes.omega.resize(n);
  if (vectors) modes.shapes.resize(n, n);
  // Eigen sorts mu ascending: mode k (omega ascending) is column n - 1 - k.
  for (Eigen::Index k = 0; k < n; ++k) {
    const double mu = eig.eigenvalues()[n - 1 - k];
    modes.omega[k] = 1.0 / std::sqrt(mu);
    if (vectors) {
      modes.shapes.col(k) = modes.omega[k] * k_isqrt.cwiseProduct(eig.eigenvectors().col(n - 1 - k));
    }
  }
  return modes;
}

}  // namespace

double DampingTerms::ModalCoefficient(int k, double omega_k) const {
  if (k < CorrectedModes()) return 2.0 * target_ratios[k] * omega[k];
  return alpha + beta * omega_k * omega_k;
}

DampingTerms BuildDampingTerms(const BeamSpec& spec, const RfeModel& model,
                               double beta_stiffness) {
  DampingTerms terms;
  terms.model = spec.damping_model;
  const int n = model.ElementCount();
  const bool dense = n <= kClampedDenseThreshold;
  Eigen::VectorXd stiffness(n);
  for (int k = 0; k < n; ++k) stiffness[k] = model.Sdes()[static_cast<size_t>(k)].stiffness;
  switch (spec.damping_model) {
    case DampingModel::kStiffness:
      terms.beta = beta_stiffness;
      return terms;

    case DampingModel::kRayleigh: {
      // zeta(omega) = alpha / (2 omega) + beta omega / 2 through (omega_i, zeta_i), (omega_j,
      // zeta_j). Between the two modes the ratio stays below max(zeta_i, zeta_j) (it is convex in
      // omega); above mode j it grows like beta omega / 2.
      const int i = spec.rayleigh_modes[0];
      const int j = spec.rayleigh_modes[1];
      if (!(i >= 1 && i < j && j <= n)) {
        throw std::invalid_argument("boom.rayleigh_modes must be two clamped modes i < j in [1, n = " +
                                    std::to_string(n) + "], got [" + std::to_string(i) + ", " +
                                    std::to_string(j) + "]");
      }
      double wi = 0.0;
      double wj = 0.0;
      if (dense) {
        const ClampedModes modes = SolveClampedModes(model.MassMatrix(), stiffness, false);
        wi = modes.omega[i - 1];
        wj = modes.omega[j - 1];
      } else {
        // Any two modes, up to j = n, in O(n) each (bisection: relative width 1e-12).
        wi = BisectClampedFrequency(model, i).Value();
        wj = BisectClampedFrequency(model, j).Value();
      }
      const double zi = spec.rayleigh_damping_ratios[0];
      const double zj = spec.rayleigh_damping_ratios[1];
      const double den = wj * wj - wi * wi;
      terms.alpha = 2.0 * wi * wj * (zi * wj - zj * wi) / den;
      terms.beta = 2.0 * (zj * wj - zi * wi) / den;
      if (terms.alpha < 0.0 || terms.beta < 0.0) {
        throw std::invalid_argument(
            "boom.rayleigh_damping_ratios [" + Num(zi) + ", " + Num(zj) + "] of modes " +
            std::to_string(i) + " and " + std::to_string(j) + " (omega = " + Num(wi) + ", " +
            Num(wj) + " rad/s) need a negative " +
            (terms.alpha < 0.0 ? "mass-proportional coefficient alpha = " + Num(terms.alpha)
                               : "stiffness-proportional coefficient beta = " + Num(terms.beta)) +
            ": zeta_i / zeta_j must lie in [omega_i / omega_j, omega_j / omega_i] = [" +
            Num(wi / wj) + ", " + Num(wj / wi) + "]");
      }
      return terms;
    }

    case DampingModel::kModal: {
      const int r = static_cast<int>(spec.modal_damping_ratios.size());
      if (!(r >= 1 && r <= n)) {
        throw std::invalid_argument("boom.modal_damping_ratios must list between 1 and n = " +
                                    std::to_string(n) + " ratios (one per clamped mode), got " +
                                    std::to_string(r));
      }
      // omega_1..omega_{r+1} and the shapes of the lowest r; omega_n (when r < n).
      Eigen::VectorXd low_omega;
      Eigen::MatrixXd shapes;
      double top = 0.0;
      // Lanczos needs r + 1 < n; a spec that lists (nearly) every mode is dense whatever n (its
      // W = M Phi_r is n x r anyway).
      if (dense || r + 1 >= n) {
        const Eigen::MatrixXd mass = model.MassMatrix();
        ClampedModes modes = SolveClampedModes(mass, stiffness, true);
        low_omega = modes.omega.head(std::min(r + 1, n));
        top = modes.omega[n - 1];
        terms.mass_modes = mass * modes.shapes.leftCols(r);
      } else {
        LowestClampedModesResult low = LowestClampedModes(model, r + 1, true);
        if (!low.converged) throw std::runtime_error("boom.modal_damping_ratios: " + low.message);
        low_omega = low.omega;
        shapes = std::move(low.shapes);
        // The bracket's upper end: omega_n to 1e-12, and never below it, so that the band's
        // bound zeta_h holds for mode n too.
        top = BisectClampedFrequency(model, n).upper;
        terms.mass_modes.resize(n, r);
        Eigen::VectorXd mv(n);
        for (int k = 0; k < r; ++k) {
          model.ApplyMass(shapes.col(k), mv);
          terms.mass_modes.col(k) = mv;
        }
      }
      // Modes r+1..n: a Rayleigh band through (omega_{r+1}, zeta_h) and (omega_n, zeta_h), so
      // that (zeta convex in omega) every higher mode has a ratio in [zeta_min, zeta_h], zeta_min =
      // zeta_h 2 sqrt(omega_{r+1} omega_n) / (omega_{r+1} + omega_n) at their geometric mean.
      if (r < n) {
        const double wa = low_omega[r];
        const double wb = top;
        const double zh = spec.higher_mode_damping_ratio;
        terms.alpha = 2.0 * zh * wa * wb / (wa + wb);
        terms.beta = 2.0 * zh / (wa + wb);
      }
      // Modes 1..r: the low-rank part sets 2 zeta_k omega_k exactly; delta_k may be negative
      // (D stays positive semi-definite: Phi^T D Phi is diagonal with entries >= 0).
      terms.omega = low_omega.head(r);
      terms.target_ratios = Eigen::Map<const Eigen::VectorXd>(spec.modal_damping_ratios.data(), r);
      terms.modal_correction.resize(r);
      for (int k = 0; k < r; ++k) {
        const double w = terms.omega[k];
        terms.modal_correction[k] = 2.0 * terms.target_ratios[k] * w - terms.alpha -
                                    terms.beta * w * w;
      }
      return terms;
    }
  }
  throw std::logic_error("BuildDampingTerms: unknown damping model");
}

DampingWorkspace::DampingWorkspace(const RfeModel& model)
    : mass_rate(Eigen::VectorXd::Zero(model.ElementCount())),
      modal_rate(Eigen::VectorXd::Zero(model.Damping().CorrectedModes())) {}

void AddDeformationDampingTorques(const RfeModel& model,
                                  const Eigen::Ref<const Eigen::VectorXd>& phi_dot,
                                  Eigen::Ref<Eigen::VectorXd> tau, DampingWorkspace& ws) {
  const DampingTerms& d = model.Damping();
  if (!d.HasNonDiagonalPart()) return;
  if (d.alpha != 0.0) {
    model.ApplyMass(phi_dot, ws.mass_rate);
    tau -= d.alpha * ws.mass_rate;
  }
  if (d.CorrectedModes() > 0) {
    ws.modal_rate.noalias() = d.mass_modes.transpose() * phi_dot;
    ws.modal_rate.array() *= d.modal_correction.array();
    tau.noalias() -= d.mass_modes * ws.modal_rate;
  }
}

}  // namespace rfekit::rfe
