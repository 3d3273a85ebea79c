#pragma once
// Closed-form Euler–Bernoulli references for `rfekit modes` (docs/rfe-model.md sec. 10): natural
// frequencies of a uniform cantilever, omega_k = (beta_k L)^2 sqrt(EI / (rho A L^4)), with beta_k L
// the roots of 1 + cos(beta L) cosh(beta L) = 0.

#include <vector>

namespace rfekit::study {

// The first k roots beta_k L of 1 + cos x cosh x = 0 (1.8751040687, 4.6940911330, ...), solved
// by bisection and Newton to machine precision.
std::vector<double> CantileverRoots(int k);

// Natural frequencies (rad/s) of a uniform cantilever: length (m), EI (N m^2), mass per length (kg/m).
std::vector<double> CantileverFrequencies(int k, double length, double EI, double mass_per_length);

}  // namespace rfekit::study
