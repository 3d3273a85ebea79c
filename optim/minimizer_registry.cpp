#include "optim/minimizer_registry.h"

#include <sstream>
#include <stdexcept>

#include "optim/hooke_jeeves.h"
#include "optim/nlopt_minimizer.h"
#include "optim/slsqp_minimizer.h"

namespace rfekit::optim {
namespace {

constexpr NloptAlgorithm kNloptAlgorithms[] = {NloptAlgorithm::kCobyla,     NloptAlgorithm::kAuglagBobyqa,
                                               NloptAlgorithm::kAuglagSbplx, NloptAlgorithm::kSbplx,
                                               NloptAlgorithm::kNelderMead,  NloptAlgorithm::kBobyqa};

}  // namespace

bool MinimizerOptions::IsValid(std::string* error) const {
  HookeJeevesOptions hj;
  hj.max_evaluations = max_evaluations;
  hj.initial_step_fraction = initial_step_fraction;
  hj.step_tolerance = step_tolerance;
  hj.threads = threads;
  std::string e;
  if (hj.IsValid(&e)) return true;
  if (error != nullptr) {
    // Same fields, same rules; name the struct the caller filled in.
    *error = "MinimizerOptions" + e.substr(e.find(':'));
  }
  return false;
}

std::vector<std::string> MinimizerNames() {
  std::vector<std::string> names{"hooke-jeeves"};
  for (NloptAlgorithm a : kNloptAlgorithms) names.emplace_back(NloptAlgorithmName(a));
  names.emplace_back("slsqp");
  return names;
}

std::unique_ptr<Minimizer> MakeMinimizer(const std::string& method, const MinimizerOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (method == "hooke-jeeves") {
    HookeJeevesOptions hj;
    hj.max_evaluations = options.max_evaluations;
    hj.initial_step_fraction = options.initial_step_fraction;
    hj.step_tolerance = options.step_tolerance;
    hj.threads = options.threads;
    hj.record_history = options.record_history;
    return std::make_unique<HookeJeeves>(hj);
  }
  if (method == "slsqp") {
    SlsqpOptions sq;
    sq.max_evaluations = options.max_evaluations;
    sq.threads = options.threads;
    sq.record_history = options.record_history;
    return std::make_unique<SlsqpMinimizer>(sq);
  }
  for (NloptAlgorithm a : kNloptAlgorithms) {
    if (method != NloptAlgorithmName(a)) continue;
    NloptOptions nl;
    nl.algorithm = a;
    nl.max_evaluations = options.max_evaluations;
    nl.initial_step_fraction = options.initial_step_fraction;
    nl.x_tolerance = options.step_tolerance;
    nl.record_history = options.record_history;
    return std::make_unique<NloptMinimizer>(nl);
  }
  std::ostringstream msg;
  msg << "unknown optimisation method '" << method << "'; valid methods are:";
  for (const std::string& name : MinimizerNames()) msg << " " << name;
  throw std::invalid_argument(msg.str());
}

}  // namespace rfekit::optim
