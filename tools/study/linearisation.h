#pragma once
// Linearisation of crane models by finite differences (reduction studies, RK4 stability limits):
// the Jacobian of a right-hand side, its spectral radius, and the crane-level natural
// frequencies about a static operating point a crane kind proposes.

#include <string>

#include <Eigen/Core>

#include "crane/crane_definition.h"
#include "crane/crane_model.h"
#include "rfe/dynamic_system.h"

namespace rfekit::study {

// Central-difference Jacobian d xdot / d x of system.Derivative at (t, x), step
// 1e-7 (1 + |x_j|) per component (error O(h^2) + O(eps / h)). Throws std::runtime_error when the
// right-hand side fails.
Eigen::MatrixXd FiniteDifferenceJacobian(rfe::OdeSystem& system, double t,
                                         const Eigen::VectorXd& x);

// Spectral radius (1/s) of that Jacobian: max |lambda|, the stiffness an explicit step must resolve.
double JacobianSpectralRadius(rfe::OdeSystem& system, double t, const Eigen::VectorXd& x);

struct LinearisationOptions {
  int max_iterations = 50;   // Newton iterations, >= 1
  double tolerance = 1e-9;   // relative: max |acceleration| / (9.81 m/s^2) at the equilibrium
};

// A model linearised about a static equilibrium.
struct Linearisation {
  bool ok = false;
  std::string message = "Linearise was not called";
  Eigen::VectorXd state;           // x = [q, q'] at the equilibrium (q' = 0)
  Eigen::VectorXd outputs;         // the output channels there
  Eigen::VectorXd frequencies;     // rad/s, ascending: |lambda| of the oscillatory eigenvalues
  Eigen::VectorXd damping_ratios;  // -, -Re(lambda) / |lambda| of the same
  int newton_iterations = 0;
  double residual = 0.0;           // m/s^2 or rad/s^2, max |q''| of the free coordinates
};

// The static equilibrium near `point` (the free coordinates solved by Newton on their
// accelerations with a finite-difference Jacobian, the others held, drives zero), then the
// eigenvalues of the finite-difference Jacobian of the right-hand side with the held
// coordinates and their rates removed. `model` must have been built in the definition's
// LinearisationVariant().
Linearisation Linearise(const crane::CraneModel& model, const crane::OperatingPoint& point,
                        const LinearisationOptions& options = {});

}  // namespace rfekit::study
