#pragma once
// Adaptive embedded Runge-Kutta of Dormand & Prince, order 5(4) (J. Comput. Appl. Math. 6 (1980)
// 19-26), as in Hairer's DOPRI5 (Hairer, Norsett & Wanner, Solving ODEs I, section II.5 and
// II.6): 7 stages with FSAL (6 evaluations per accepted step), local extrapolation (the step is
// advanced with the 5th-order solution), error estimate from the embedded 4th-order one, and the
// 4th-order dense output of Shampine (1986) / DOPRI5's CONTD5 for the observers.
//
// Error control (Hairer II.4, eq. 4.10-4.13): with sc_i = atol_i + rtol_i max(|x_i|, |x_i+|),
// err = sqrt(1/n sum ((x5_i - x4_i) / sc_i)^2); the step is accepted when err <= 1. Step-size
// controller: standard h+ = h safety err^(-1/5), or the PI controller of Gustafsson (1988) as in
// DOPRI5, h+ = h safety err^(-(1/5 - 0.75 beta)) err_prev^beta, clamped to [min, max] factors.
// A right-hand-side failure (Derivative() returns false) or a non-finite error rejects the step
// and retries with h * min_factor.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>

#include "rfe/integrator.h"

namespace rfekit::rfe {

enum class StepController {
  kStandard,  // h+ = h safety err^(-1/5)                       (Hairer I, eq. II.4.13)
  kPI,        // Gustafsson's PI controller as in DOPRI5 (beta = pi_beta)   (Hairer II, IV.2)
};

struct DormandPrinceOptions {
  double rtol = 1e-6;  // relative tolerance (scalar); > 0 (or 0 if atol > 0)
  double atol = 1e-9;  // absolute tolerance, state units (scalar); >= 0
  // Per-component tolerances; empty = use the scalars. If set, size = StateSize(), entries >= 0.
  Eigen::VectorXd rtol_vector;
  Eigen::VectorXd atol_vector;
  double initial_step = 0.0;  // s; 0 = automatic (Hairer's HINIT, II.4); >= 0
  double max_step = std::numeric_limits<double>::infinity();  // s; > 0
  // s; a step that must become smaller than max(min_step, 16 eps |t|) ends the integration with
  // kStepSizeTooSmall; >= 0.
  double min_step = 0.0;
  std::int64_t max_steps = 1'000'000;  // accepted + rejected steps; >= 1
  StepController controller = StepController::kPI;
  double safety = 0.9;       // factor on the optimal step, in (0, 1)
  double min_factor = 0.2;   // lower bound of h+/h, in (0, 1)
  double max_factor = 10.0;  // upper bound of h+/h, > 1
  double pi_beta = 0.04;     // PI controller's beta (DOPRI5's default), in [0, 0.2)

  bool IsValid(std::string* error) const;
};

class DormandPrinceIntegrator final : public Integrator {
 public:
  // Throws std::invalid_argument if !options.IsValid().
  explicit DormandPrinceIntegrator(const DormandPrinceOptions& options = DormandPrinceOptions());

  const DormandPrinceOptions& Options() const { return options_; }

  // Throws std::invalid_argument also when a tolerance vector's size differs from the state size.
  IntegrationSummary Integrate(OdeSystem& system, double t0, double t_end,
                               Eigen::Ref<Eigen::VectorXd> x,
                               IntegrationObserver* observer = nullptr) override;

 private:
  class Dense;
  void Reserve(int n);
  // Hairer's RMS error norm of `v` with weights sc_i = atol_i + rtol_i max(|a_i|, |b_i|).
  double ErrorNorm(const Eigen::VectorXd& v, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                   int* worst) const;
  double InitialStep(OdeSystem& system, double t0, double t_end, const Eigen::VectorXd& x,
                     IntegrationSummary* summary);

  DormandPrinceOptions options_;
  Eigen::VectorXd rtol_, atol_;  // per component
  // workspace
  Eigen::VectorXd x_, x_new_, stage_, error_, k1_, k2_, k3_, k4_, k5_, k6_, k7_, cont_;
};

}  // namespace rfekit::rfe
