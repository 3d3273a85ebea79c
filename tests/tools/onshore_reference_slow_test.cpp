// The onshore numbers of rfekit before the crane-kind refactor (issue 10), reproduced by the
// refactored code: simulate (rigid, modal 3, full; both variants; both example models) and the
// study (both variants, m = 3 and m = 0, COBYLA and Hooke-Jeeves). The references were recorded
// with the rfekit binary of commit 0c77e2c into tests/data/reference/onshore_numbers.json; they
// are this code's own earlier results, so the test guards the refactor, while the physics is
// checked against independent references in tests/crane/.
//
// Tolerance: 1e-9 relative. The refactor keeps every floating-point operation of the right-hand
// sides, the functionals and the optimisers in the same order, so the numbers are in fact
// bit-identical; 1e-9 leaves room only for a different summation order in a library, never for a
// change of a model or an optimiser path.
//
// The full model's runs were recorded with CVODE's dense difference-quotient solver, which is the
// reference path now (crane::CvodeSolverKind::kDense): simulate replays them on it, bit for bit.
// The study's full-model verification runs on the default solver since 15 Dec 2026 (GMRES with
// the boom's O(n) Newton block, docs/rfe-model.md sec. 11), which integrates the same equations
// to the same tolerances but takes other steps: its objective is held to kIntegration, the bound
// that tests/crane/implicit_full_boom_test.cpp holds the two solvers to (200 rtol).

#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "crane/simulator.h"
#include "tools/io/model_file.h"
#include "tools/study/solve.h"

namespace rfekit {
namespace {

constexpr double kRelative = 1e-9;
constexpr double kIntegration = 200.0 * 1e-6;  // 200 x the simulator's rtol

nlohmann::json References() {
  std::ifstream in(std::string(RFEKIT_TEST_DATA_DIR) + "/reference/onshore_numbers.json");
  return nlohmann::json::parse(in);
}

io::LoadedModel Model(const std::string& relative) {
  return io::LoadModel(std::string(RFEKIT_SOURCE_DIR) + "/" + relative);
}

::testing::AssertionResult Close(double value, double reference, const std::string& what,
                                 double relative = kRelative) {
  if (std::abs(value - reference) <= relative * std::abs(reference)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << what << ": " << value << " (reference " << reference
                                       << ", relative difference "
                                       << std::abs(value - reference) / std::abs(reference) << ")";
}

TEST(OnshoreReference, SimulateReproducesTheRecordedObjectives) {
  const nlohmann::json refs = References();
  ASSERT_EQ(refs["simulate"].size(), 12u);
  for (const auto& r : refs["simulate"]) {
    const io::LoadedModel file = Model(r["model"]);
    crane::ModelOptions o;
    const std::string boom = r["boom"];
    o.form = boom == "rigid" ? crane::BoomForm::kRigid
             : boom == "full" ? crane::BoomForm::kFull
                              : crane::BoomForm::kModal;
    o.modes = r["modes"].get<int>() > 0 ? r["modes"].get<int>() : 3;
    o.variant = r["variant"];
    const auto model = file.crane->Build(o);
    const crane::DriveProblem problem = file.crane->Problem(*model);
    const auto drives = problem.parameterisation.Build(problem.initial_decision);
    crane::Simulator simulator(*model, problem.criteria);
    crane::SimulationOptions options;
    options.cvode_solver = crane::CvodeSolverKind::kDense;  // as recorded
    const crane::SimulationResult result = simulator.Run(drives, options);
    const std::string what = r["model"].get<std::string>() + " " + boom + " " + o.variant;
    ASSERT_TRUE(result.ok) << what << ": " << result.BriefReport();
    EXPECT_TRUE(Close(result.objective, r["objective"], what));
    EXPECT_EQ(result.feasible, r["feasible"].get<bool>()) << what;
    EXPECT_EQ(result.steps, r["steps"].get<std::int64_t>()) << what;
  }
}

TEST(OnshoreReference, OptimizeReproducesTheRecordedStudies) {
  const nlohmann::json refs = References();
  ASSERT_EQ(refs["optimize"].size(), 10u);
  for (const auto& r : refs["optimize"]) {
    const io::LoadedModel file = Model(r["model"]);
    study::StudyOptions options;
    options.variant = r["variant"];
    options.boom = r["modes"].get<int>() == 0 ? crane::BoomForm::kRigid : crane::BoomForm::kModal;
    options.modes = r["modes"].get<int>() > 0 ? r["modes"].get<int>() : 3;
    options.method = r["method"];
    options.threads = 2;
    study::StudySummary s;
    study::Solve(options, study::Study{file.crane.get(), std::nullopt}, &s);
    const std::string what = r["model"].get<std::string>() + " " + options.variant + " m = " +
                             std::to_string(r["modes"].get<int>()) + " " + options.method;
    ASSERT_TRUE(s.ok) << what << ": " << s.message;
    EXPECT_TRUE(Close(s.main.initial.result.objective, r["objective_initial"], what + " initial"));
    EXPECT_TRUE(Close(s.main.optimal.result.objective, r["objective_optimal"], what + " optimal"));
    // The recorded summaries counted the optimisation twice on the rigid boom (m = 0), where the
    // curve-II optimisation is the main one; summary.json now counts it once.
    const int recorded = r["evaluations"].get<int>();
    const int separate_rigid =
        options.boom == crane::BoomForm::kRigid ? 0 : s.rigid_optimisation.total_evaluations;
    EXPECT_EQ(s.main.optimisation.total_evaluations + separate_rigid,
              options.boom == crane::BoomForm::kRigid ? recorded / 2 : recorded)
        << what;
    EXPECT_TRUE(Close(s.main.verification.result.objective, r["verification_objective"],
                      what + " verification", kIntegration));
    if (!r["rigid_optimal_objective"].is_null()) {
      EXPECT_TRUE(Close(s.rigid_optimal.result.objective, r["rigid_optimal_objective"],
                        what + " rigid optimum"));
    }
    const auto& decision = r["decision"];
    ASSERT_EQ(static_cast<size_t>(s.main.optimal.decision.size()), decision.size()) << what;
    for (size_t i = 0; i < decision.size(); ++i) {
      // Nodal values at a bound may be exactly 0: compare against the variable's scale (1).
      EXPECT_NEAR(s.main.optimal.decision[static_cast<Eigen::Index>(i)], decision[i].get<double>(),
                  kRelative * std::max(1.0, std::abs(decision[i].get<double>())))
          << what << " node " << i;
    }
    EXPECT_EQ(s.main.optimal.result.feasible, r["feasible"].get<bool>()) << what;
  }
}

}  // namespace
}  // namespace rfekit
