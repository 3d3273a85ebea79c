#pragma once
// Optimisers by name: "hooke-jeeves", "cobyla", "auglag-bobyqa", "auglag-sbplx", "sbplx",
// "nelder-mead", "bobyqa", "slsqp".

#include <memory>
#include <string>
#include <vector>

#include "optim/minimizer.h"

namespace rfekit::optim {

// The settings every method understands (mapped onto HookeJeevesOptions / NloptOptions).
struct MinimizerOptions {
  int max_evaluations = 1000;          // evaluation budget; >= 1
  double initial_step_fraction = 0.1;  // initial step as a fraction of Variable::StepRange(); (0, 1]
  double step_tolerance = 1e-3;        // stop at max step / initial step < this; (0, 1)
  int threads = 1;                     // Hooke-Jeeves' parallel poll, SLSQP's parallel differences; >= 1
  bool record_history = true;          // keep per-iteration records

  bool IsValid(std::string* error) const;
};

// Valid method names, in a fixed order.
std::vector<std::string> MinimizerNames();

// The optimiser called `method`. Throws std::invalid_argument for an unknown name (the message
// lists the valid names) or invalid options (the message names the field).
std::unique_ptr<Minimizer> MakeMinimizer(const std::string& method, const MinimizerOptions& options = {});

}  // namespace rfekit::optim
