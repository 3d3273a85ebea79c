#include "tools/study/checks.h"

#include <cmath>

#include "crane/parameter_table.h"
#include "tools/study/solve.h"

namespace rfekit::study {
namespace {

std::string Number(double value) { return crane::FormatNumber(value, 4); }

std::string WithUnit(double value, const std::string& unit) {
  return unit.empty() || unit == "-" ? Number(value) : Number(value) + " " + unit;
}

std::string Join(const std::vector<std::string>& clauses, const char* separator) {
  std::string out;
  for (const auto& c : clauses) out += (out.empty() ? "" : separator) + c;
  return out;
}

// The cause of an infeasible or disagreeing result that can be read off it.
std::string CauseOf(const CaseResult& r, const std::vector<std::string>& violated) {
  std::vector<std::string> parts;
  const std::vector<std::string> bounds = ActiveDriveBounds(r.parameterisation, r.optimal.decision);
  if (!bounds.empty()) {
    parts.push_back(Join(bounds, "; ") +
                    ": the optimum is limited by the drive's range; widen that bound in the "
                    "model file or relax the violated constraint");
  }
  if (!violated.empty() && bounds.empty()) {
    parts.push_back("no drive sits at its bounds: more evaluations (--max-evaluations), more "
                    "starts (--starts) or another --method may find a feasible drive; if none "
                    "exists, relax the constraint");
  }
  return Join(parts, "; ");
}

}  // namespace

std::vector<std::string> ViolatedConstraints(const std::vector<crane::ConstraintValue>& constraints) {
  std::vector<std::string> out;
  for (const auto& c : constraints) {
    if (c.satisfied) continue;
    std::string clause = c.name + " = " + WithUnit(c.value, c.unit) + ", limit " +
                         (c.upper ? "<= " : ">= ") + WithUnit(c.limit, c.unit);
    if (std::isfinite(c.value)) {
      clause += std::string(" (") + (c.upper ? "over" : "short") + " by " +
                WithUnit(std::abs(c.value - c.limit), c.unit) + ")";
    }
    out.push_back(clause);
  }
  return out;
}

std::vector<std::string> ActiveDriveBounds(const optim::DriveParameterisation& p,
                                           const Eigen::VectorXd& decision) {
  std::vector<std::string> out;
  if (decision.size() != p.FullSize()) return out;
  for (int k = 0; k < p.ChannelCount(); ++k) {
    const auto& channel = p.channel(k);
    const Eigen::VectorXd nodes =
        channel.layout->DecisionToNodes(p.ChannelDecision(k, decision));
    const Eigen::VectorXd times = channel.layout->NodeTimes();
    const double tol = 1e-6 * (channel.upper - channel.lower);
    for (const bool upper : {true, false}) {
      const double bound = upper ? channel.upper : channel.lower;
      int count = 0;
      double first = 0.0, last = 0.0;
      for (Eigen::Index i = 0; i < nodes.size(); ++i) {
        if (std::abs(nodes[i] - bound) > tol) continue;
        if (count == 0) first = times[i];
        last = times[i];
        ++count;
      }
      if (count == 0) continue;
      std::string clause = "drive '" + channel.name + "' is at its " + (upper ? "upper" : "lower") +
                           " bound " + WithUnit(bound, channel.unit) + " at " +
                           std::to_string(count) + " of " + std::to_string(nodes.size()) +
                           " nodes (t = " + Number(first);
      if (count > 1) clause += " ... " + Number(last);
      out.push_back(clause + " s)");
    }
  }
  return out;
}

std::vector<FailedCheck> CheckCase(const CaseResult& r, double verify_tolerance) {
  std::vector<FailedCheck> failed;
  const std::string& name = r.criteria.objective_name;
  if (r.optimal.result.ok && !r.optimal.result.feasible) {
    const std::vector<std::string> violated = ViolatedConstraints(r.optimal.result.constraints);
    failed.push_back({"optimum_feasible",
                      "the optimum on " + r.optimal.model + " is infeasible: " +
                          Join(violated, "; "),
                      CauseOf(r, violated)});
  }
  if (!r.verification.name.empty() && r.verification.result.ok) {
    if (!r.verification.result.feasible) {
      const std::vector<std::string> violated =
          ViolatedConstraints(r.verification.result.constraints);
      std::string cause = "the optimum is already infeasible on the reduced model";
      if (r.optimal.result.feasible) {
        cause = "the reduced model " + r.optimal.model +
                " misses what the full model shows: a larger constraint margin, more modes "
                "(--modes) or optimising nearer the limits' tolerances may help";
      }
      failed.push_back({"verification_feasible",
                        "replayed on " + r.verification.model + ", the optimum violates " +
                            Join(violated, "; "),
                        cause});
    }
    if (!(r.agreement <= verify_tolerance)) {
      const bool by_reduction =
          r.agreement_scale > std::abs(r.optimal.result.objective);  // an optimum near zero
      failed.push_back(
          {"verification_agreement",
           name + " on " + r.verification.model + " is " +
               crane::FormatNumber(r.verification.result.objective, 7) + " against " +
               crane::FormatNumber(r.optimal.result.objective, 7) + " on " + r.optimal.model +
               ": difference " + Number(100.0 * r.agreement) + " % of " +
               (by_reduction ? "the reduction from the initial drive (" +
                                   crane::FormatNumber(r.agreement_scale, 7) + ")"
                             : "the reduced model's value") +
               ", above the tolerance " + Number(100.0 * verify_tolerance) + " %",
           r.optimal.model == "rigid"
               ? "the rigid boom leaves out the elasticity that matters for this drive: optimise "
                 "on a modal form (--boom modal --modes m) where the crane kind has one, or "
                 "accept the difference with --verify-tolerance"
               : "the reduced model does not represent the full one for this drive: use more "
                 "modes (--modes; rfekit reduction shows how many are needed) or "
                 "--verify-tolerance if the difference is acceptable"});
    }
  }
  return failed;
}

std::vector<FailedCheck> CheckReplay(const std::vector<crane::ConstraintValue>& constraints,
                                     const std::string& model) {
  const std::vector<std::string> violated = ViolatedConstraints(constraints);
  if (violated.empty()) return {};
  return {{"verification_feasible",
           "replayed on " + model + ", the drive violates " + Join(violated, "; "), ""}};
}

}  // namespace rfekit::study
