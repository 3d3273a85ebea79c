// The worst case over start phases (tools/study/robust_phase.h, `rfekit optimize --robust-phase`):
// the composed problem's objective is the largest of the scenarios' objectives and it imposes
// every scenario's constraints; the command reports the robust drive and the nominal optimum over
// a phase grid, and refuses bad phase settings naming them.
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tools/io/model_edit.h"
#include "tools/io/model_file.h"
#include "tools/study/robust_phase.h"

namespace rfekit::study {
namespace {

using ::testing::HasSubstr;
using rfekit::testing::RunRfekit;

struct Scenario {
  io::LoadedModel file;
  std::unique_ptr<crane::CraneModel> model;
  std::unique_ptr<CraneProblem> problem;
};

Scenario AtPhase(double degrees) {
  Scenario s;
  const io::LoadedModel base = io::LoadBuiltinModel();
  s.file = io::LoadModelFromString(io::WithModelValue(base.text, base.source, "deck.heave_phase", degrees));
  s.model = s.file.crane->Build({crane::BoomForm::kRigid, 0, 0, "torque"});
  s.problem = std::make_unique<CraneProblem>(*s.model, s.file.crane->Problem(*s.model), ProblemOptions{});
  return s;
}

TEST(WorstCaseProblem, IsTheLargestObjectiveWithEveryScenariosConstraints) {
  const Scenario a = AtPhase(0.0), b = AtPhase(180.0);
  const WorstCaseProblem worst({a.problem.get(), b.problem.get()}, {"0", "180"});
  const optim::Problem& p = worst.Problem();
  const int n = static_cast<int>(a.problem->Criteria().constraints.size());
  const int all = static_cast<int>(a.problem->Problem().inequalities.size());
  ASSERT_EQ(static_cast<int>(p.inequalities.size()), all + n);  // the bounds once
  EXPECT_EQ(p.objective_terms, 2);
  EXPECT_THAT(p.inequalities[all].name, HasSubstr("@ 180"));
  const Eigen::VectorXd x = a.problem->InitialPoint();
  optim::Evaluation ea = a.problem->Problem().MakeEvaluation(), eb = b.problem->Problem().MakeEvaluation(),
                    ew = p.MakeEvaluation();
  ASSERT_EQ(a.problem->Problem().make_evaluator()->Evaluate(x, &ea), optim::EvaluationStatus::kSuccess);
  ASSERT_EQ(b.problem->Problem().make_evaluator()->Evaluate(x, &eb), optim::EvaluationStatus::kSuccess);
  ASSERT_EQ(p.make_evaluator()->Evaluate(x, &ew), optim::EvaluationStatus::kSuccess);
  EXPECT_NE(ea.value, eb.value);  // the phase matters
  EXPECT_EQ(ew.value, std::max(ea.value, eb.value));
  EXPECT_EQ(ew.terms[0], ea.value);
  EXPECT_EQ(ew.terms[1], eb.value);
  EXPECT_EQ(ew.inequality.head(all), ea.inequality);
  EXPECT_EQ(ew.inequality.tail(n), eb.inequality.head(n));
}

TEST(RobustPhaseCommand, ReportsBothDrivesOverThePhaseGrid) {
  const auto dir = std::filesystem::temp_directory_path() / ("rfekit_robust_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto r = RunRfekit("optimize --robust-phase 2 --phase-grid 4 --boom rigid --max-evaluations 20 "
                           "--threads 1 --quiet --out " + dir.string());
  std::ifstream in(dir / "summary.json");
  const auto s = nlohmann::json::parse(in);
  // Exit 3 exactly when the robust drive is infeasible at a design phase (so few evaluations
  // may leave it so), with the check named.
  const bool feasible = s["robust"]["feasible_at_every_design_phase"].get<bool>();
  ASSERT_EQ(r.exit_code, feasible ? 0 : 3) << r.output;
  EXPECT_EQ(s["result_checks"]["passed"], feasible);
  EXPECT_EQ(s["result_checks"]["failed"].size(), feasible ? 0u : 1u);
  if (!feasible) {
    EXPECT_THAT(r.output, HasSubstr("check failed (robust_feasible)"));
  }
  const auto& design = s["robust"]["design_phases"];
  ASSERT_EQ(design.size(), 2u);
  EXPECT_EQ(design[1]["phase_degrees"], 180.0);
  EXPECT_EQ(s["robust"]["worst_objective"].get<double>(),
            std::max(design[0]["objective"].get<double>(), design[1]["objective"].get<double>()));
  // The grid 0, 90, 180, 270 holds the design phases: the same simulations, the same numbers.
  const auto& grid = s["distribution"]["robust_runs"];
  ASSERT_EQ(grid.size(), 4u);
  EXPECT_EQ(grid[0]["objective"], design[0]["objective"]);
  EXPECT_EQ(grid[2]["objective"], design[1]["objective"]);
  // The nominal optimum at the model's own phase (90 degrees) is the nominal objective.
  EXPECT_EQ(s["distribution"]["nominal_runs"][1]["objective"], s["nominal"]["objective"]);
  EXPECT_TRUE(std::filesystem::exists(dir / "drive.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "phases.csv"));
  std::filesystem::remove_all(dir);
}

TEST(RobustPhaseCommand, BadPhaseSettingsExitTwoNamingThem) {
  auto r = RunRfekit("optimize --robust-phase 1 --boom rigid --quiet --out /tmp/rfekit_robust_bad");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--robust-phase must be in [2, 360]"));
  r = RunRfekit("optimize --robust-phase 2 --phase-key deck.heave_phasse --boom rigid --quiet --out /tmp/rfekit_robust_bad");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("deck.heave_phasse"));
  EXPECT_FALSE(std::filesystem::exists("/tmp/rfekit_robust_bad"));
}

}  // namespace
}  // namespace rfekit::study
