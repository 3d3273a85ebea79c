#pragma once
// The checks a user relies on when reading a study's result (docs/optimisation.md, "Checks and
// exit code 3"): a run that finished but fails one of them must never look like a good result.
// `rfekit optimize` / `verify` write their outputs and then exit with code 3, naming each failed
// check in stderr, summary.json ("result_checks") and the report's first lines.
//
//   optimum_feasible         the optimum satisfies every constraint on the reduced model
//   verification_feasible    replayed on the full RFE model it still satisfies every constraint
//   verification_agreement   the full model's objective lies within the tolerance (default 5 %)
//                            of the reduced model's: |full - reduced| / scale, the scale the
//                            larger of |reduced| and the reduction |initial - reduced| the
//                            optimisation made (so that an optimum driven to near zero, a
//                            residual sway of a millimetre after metres, is judged by how well
//                            the full model confirms the reduction, not by the ratio of two
//                            millimetres; CaseResult::agreement)
//
// A failed check says by how much, and its likely cause where one can be read off the result:
// the drive nodes that sit at their bounds (the optimum is limited by a drive's range), the
// constraints that are violated with their values, limits and units.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/functional.h"
#include "optim/drive_parameterisation.h"

namespace rfekit::study {

struct CaseResult;

struct FailedCheck {
  std::string check;    // "optimum_feasible", "verification_feasible", "verification_agreement"
  std::string message;  // what failed, by how much
  std::string cause;    // the likely cause and what to change ("" when none is known)
};

inline constexpr double kDefaultVerifyTolerance = 0.05;

// The constraints of `constraints` that are violated, one clause each:
// "final_height = 25.6 m, limit >= 30 m (short by 4.4 m)".
std::vector<std::string> ViolatedConstraints(const std::vector<crane::ConstraintValue>& constraints);

// Where a full nodal decision sits at its channels' bounds, one clause per channel that does:
// "drive 'torque' is at its upper bound 1.8 m_N g r_b at 6 of 13 nodes (t = 2.0 ... 4.5 s)".
// A node counts when it lies within 1e-6 of the channel's range from the bound.
std::vector<std::string> ActiveDriveBounds(const optim::DriveParameterisation& parameterisation,
                                           const Eigen::VectorXd& decision);

// The failed checks of one case (none when everything holds). The verification checks apply only
// when the case was verified.
std::vector<FailedCheck> CheckCase(const CaseResult& result,
                                   double verify_tolerance = kDefaultVerifyTolerance);

// The checks of a replay of a given drive (`rfekit verify`): its constraints on the full model.
std::vector<FailedCheck> CheckReplay(const std::vector<crane::ConstraintValue>& constraints,
                                     const std::string& model);

}  // namespace rfekit::study
