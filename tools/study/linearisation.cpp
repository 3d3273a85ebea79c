#include "tools/study/linearisation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace rfekit::study {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Central finite difference step for a state component of magnitude |v| (units of v): about
// the cube root of the machine epsilon relative to the scale (central differences, error
// O(h^2) + O(eps / h)), with an absolute floor for components that are zero.
double DifferenceStep(double v) { return 1e-7 * (1.0 + std::abs(v)); }

// Reference acceleration of the equilibrium tolerance (m/s^2).
constexpr double kGravity = 9.81;

}  // namespace

MatrixXd FiniteDifferenceJacobian(rfe::OdeSystem& system, double t, const VectorXd& x) {
  const Eigen::Index nx = x.size();
  MatrixXd A(nx, nx);
  VectorXd xp(nx), xm(nx), fp(nx), fm(nx);
  for (Eigen::Index j = 0; j < nx; ++j) {
    const double h = DifferenceStep(x[j]);
    xp = x;
    xm = x;
    xp[j] += h;
    xm[j] -= h;
    if (!system.Derivative(t, xp, fp) || !system.Derivative(t, xm, fm)) {
      throw std::runtime_error("FiniteDifferenceJacobian: the right-hand side failed at t = " +
                               std::to_string(t) + " s, component " + std::to_string(j));
    }
    A.col(j) = (fp - fm) / (2.0 * h);
  }
  return A;
}

double JacobianSpectralRadius(rfe::OdeSystem& system, double t, const VectorXd& x) {
  const MatrixXd A = FiniteDifferenceJacobian(system, t, x);
  Eigen::EigenSolver<MatrixXd> eig(A, false);
  if (eig.info() != Eigen::Success) {
    throw std::runtime_error("JacobianSpectralRadius: the eigen-solver failed");
  }
  return eig.eigenvalues().cwiseAbs().maxCoeff();
}

Linearisation Linearise(const crane::CraneModel& model, const crane::OperatingPoint& point,
                        const LinearisationOptions& options) {
  Linearisation lin;
  auto system = model.MakeSystem();  // no drives: every drive is 0 (held)
  const int nx = model.StateSize();
  const int nq = nx / 2;
  const double t = model.StartTime();
  VectorXd x = point.state;
  if (x.size() != nx) throw std::invalid_argument("Linearise: the operating point has the wrong size");
  const std::vector<int>& free = point.free_coordinates;
  const int nf = static_cast<int>(free.size());
  VectorXd xdot(nx), xp(nx), xm(nx), r(nf);
  auto residual = [&](const VectorXd& state, VectorXd* out) {
    if (!system->Derivative(t, state, xdot)) return false;
    for (int i = 0; i < nf; ++i) (*out)[i] = xdot[nq + free[static_cast<size_t>(i)]];
    return out->allFinite();
  };
  if (!residual(x, &r)) {
    lin.message = "the right-hand side failed at the initial guess";
    return lin;
  }
  MatrixXd J(nf, nf);
  VectorXd rp(nf), rm(nf), trial(nx), r_trial(nf);
  const double target = options.tolerance * kGravity;
  int it = 0;
  for (; it < options.max_iterations && r.cwiseAbs().maxCoeff() > target; ++it) {
    for (int j = 0; j < nf; ++j) {
      const int c = free[static_cast<size_t>(j)];
      const double h = DifferenceStep(x[c]);
      xp = x;
      xm = x;
      xp[c] += h;
      xm[c] -= h;
      if (!residual(xp, &rp) || !residual(xm, &rm)) {
        lin.message = "the right-hand side failed while differencing";
        return lin;
      }
      J.col(j) = (rp - rm) / (2.0 * h);
    }
    const VectorXd step = J.colPivHouseholderQr().solve(-r);
    // Backtracking: halve the step until the residual decreases.
    double lambda = 1.0;
    bool improved = false;
    for (int k = 0; k < 30; ++k, lambda *= 0.5) {
      trial = x;
      for (int i = 0; i < nf; ++i) trial[free[static_cast<size_t>(i)]] += lambda * step[i];
      if (residual(trial, &r_trial) && r_trial.cwiseAbs().maxCoeff() < r.cwiseAbs().maxCoeff()) {
        improved = true;
        break;
      }
    }
    if (!improved) break;  // round-off floor reached
    x = trial;
    r = r_trial;
  }
  lin.newton_iterations = it;
  lin.residual = r.cwiseAbs().maxCoeff();
  lin.state = x;
  // Accept a round-off floor up to 1e3 times the target (the O(n) recursions of the full model
  // accumulate round-off over the chain).
  if (lin.residual > 1e3 * target) {
    lin.message = "no static equilibrium near " + point.description + ": max |q''| = " +
                  std::to_string(lin.residual) + " after " + std::to_string(it) + " iterations";
    return lin;
  }
  lin.outputs.resize(model.Outputs().size());
  system->Outputs(t, x, lin.outputs);
  if (point.check) {
    const std::string problem = point.check(lin.outputs);
    if (!problem.empty()) {
      lin.message = problem;
      return lin;
    }
  }

  // Jacobian of the whole right-hand side, then the held coordinates and their rates removed.
  MatrixXd A;
  try {
    A = FiniteDifferenceJacobian(*system, t, x);
  } catch (const std::runtime_error& e) {
    lin.message = e.what();
    return lin;
  }
  std::vector<int> keep;
  for (int c : free) keep.push_back(c);
  for (int c : free) keep.push_back(nq + c);
  std::sort(keep.begin(), keep.end());
  const int nk = static_cast<int>(keep.size());
  MatrixXd Ar(nk, nk);
  for (int i = 0; i < nk; ++i) {
    for (int j = 0; j < nk; ++j) Ar(i, j) = A(keep[static_cast<size_t>(i)], keep[static_cast<size_t>(j)]);
  }
  Eigen::EigenSolver<MatrixXd> eig(Ar, false);
  if (eig.info() != Eigen::Success) {
    lin.message = "the eigen-solver failed on the linearised crane";
    return lin;
  }
  std::vector<std::pair<double, double>> modes;  // (|lambda|, zeta)
  for (const auto& lambda : eig.eigenvalues()) {
    const double magnitude = std::abs(lambda);
    // Oscillatory eigenvalues come in conjugate pairs: keep the one with Im > 0.
    if (lambda.imag() > 1e-9 * magnitude && magnitude > 0.0) {
      modes.emplace_back(magnitude, -lambda.real() / magnitude);
    }
  }
  std::sort(modes.begin(), modes.end());
  lin.frequencies.resize(static_cast<Eigen::Index>(modes.size()));
  lin.damping_ratios.resize(static_cast<Eigen::Index>(modes.size()));
  for (size_t i = 0; i < modes.size(); ++i) {
    lin.frequencies[static_cast<Eigen::Index>(i)] = modes[i].first;
    lin.damping_ratios[static_cast<Eigen::Index>(i)] = modes[i].second;
  }
  lin.ok = true;
  lin.message = "ok";
  return lin;
}

}  // namespace rfekit::study
