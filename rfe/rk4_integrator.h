#pragma once
// Fixed-step classical 4th-order Runge-Kutta (the paper's integrator; Hairer, Norsett & Wanner,
// Solving ODEs I, table II.1.2, "the" Runge-Kutta method):
//   k1 = f(t, x),  k2 = f(t + h/2, x + h/2 k1),  k3 = f(t + h/2, x + h/2 k2),  k4 = f(t + h, x + h
//   k3) x+ = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
// Deterministic: step k starts at t0 + k h (computed, not accumulated), and the last step ends
// exactly on t_end (it is shortened when (t_end - t0)/h is not an integer). Stability limit on the
// imaginary axis: h omega_max <= 2 sqrt(2) ~ 2.83 (real axis 2.785).
//
// Built for the optimiser's hot loop: construct one Rk4Integrator per thread and call Integrate()
// for every candidate; the workspace is sized at the first call (or by Reserve()) and nothing is
// allocated per step or per call afterwards (unless the state size changes).
//
// Dense output: the free continuous extension of RK4 (Hairer et al., II.6, order 3), no extra
// right-hand-side evaluation.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "rfe/integrator.h"

namespace rfekit::rfe {

struct Rk4Options {
  double step = 1e-3;                    // s, h; > 0 and finite
  std::int64_t max_steps = 100'000'000;  // upper bound on ceil((t_end - t0) / h); >= 1
  // Tolerance, relative to h, within which (t_end - t0)/h counts as an integer (so that 10 s at
  // 1 ms gives exactly 10000 equal steps despite round-off); in [0, 0.5).
  double integer_tolerance = 1e-9;

  // Ceres style: false with a message naming the field, its value and the rule broken.
  bool IsValid(std::string* error) const;
};

class Rk4Integrator final : public Integrator {
 public:
  // Throws std::invalid_argument if !options.IsValid().
  explicit Rk4Integrator(const Rk4Options& options = Rk4Options());

  const Rk4Options& Options() const { return options_; }
  // Changes the step (s); throws std::invalid_argument if the options become invalid.
  void SetStep(double step);
  // Sizes the workspace for `state_size` now (otherwise done at the first Integrate()).
  void Reserve(int state_size);

  // Number of steps and size of the regular step Integrate() uses on [t0, t_end].
  std::int64_t StepCount(double t0, double t_end) const;

  IntegrationSummary Integrate(OdeSystem& system, double t0, double t_end,
                               Eigen::Ref<Eigen::VectorXd> x,
                               IntegrationObserver* observer = nullptr) override;

 private:
  class Dense;
  Rk4Options options_;
  Eigen::VectorXd k1_, k2_, k3_, k4_, stage_, x_old_;  // workspace
};

}  // namespace rfekit::rfe
