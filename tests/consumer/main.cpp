// The consumer test's program (tests/consumer/run_consumer_test.cmake): built against an
// installed rfekit, it simulates the onshore crane's default drive on the rigid boom with the
// default parameters (those of examples/onshore.toml) and compares the objective with the one
// `rfekit simulate examples/onshore.toml --boom rigid` wrote, passed as argv[1]: the installed
// headers and libraries must give the build tree's number exactly.
#include <cstdio>
#include <cstdlib>

#include "crane/onshore/onshore_crane.h"
#include "tools/study/solve.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: rfekit_consumer EXPECTED_OBJECTIVE\n");
    return 2;
  }
  const double expected = std::strtod(argv[1], nullptr);
  namespace onshore = rfekit::crane::onshore;
  const onshore::OnshoreCrane crane{onshore::OnshoreCraneParams{}};
  rfekit::crane::ModelOptions form;
  form.form = rfekit::crane::BoomForm::kRigid;
  form.modes = 0;
  form.variant = crane.Variants().front();
  const auto model = crane.Build(form);
  const rfekit::crane::DriveProblem problem = crane.Problem(*model);
  const rfekit::study::StudyRun run = rfekit::study::SimulateDrives(
      *model, problem.criteria, problem.parameterisation.Build(problem.initial_decision),
      rfekit::crane::SimulationOptions(), "consumer", /*record=*/false);
  std::printf("%s: %s, expected %.17g\n", run.model.c_str(), run.result.BriefReport().c_str(),
              expected);
  if (!run.result.ok || run.result.objective != expected) {
    std::fprintf(stderr, "objective %.17g differs from the CLI's %.17g\n", run.result.objective,
                 expected);
    return 1;
  }
  return 0;
}
