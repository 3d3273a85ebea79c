// rfekit simulate [MODEL] [options] and rfekit verify MODEL --drive CSV: one simulation of the
// onshore crane with a given drive (default: the model's initial drive), writing
// trajectory.csv and summary.json (DESIGN.md 7).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "crane/onshore_crane.h"
#include "crane/onshore_simulator.h"
#include "tools/cli.h"
#include "tools/command_line.h"
#include "tools/drive_csv.h"
#include "tools/drive_input.h"
#include "tools/input_error.h"
#include "tools/model_file.h"
#include "tools/onshore_problem.h"
#include "tools/onshore_study.h"
#include "tools/output.h"
#include "tools/progress.h"
#include "tools/study_outputs.h"

namespace rfekit::tools {


namespace {

crane::IntegratorKind ParseIntegrator(const std::string& text) {
  if (text == "default") return crane::IntegratorKind::kDefault;
  if (text == "rk4") return crane::IntegratorKind::kRk4;
  if (text == "dopri5") return crane::IntegratorKind::kDormandPrince;
  if (text == "cvode") return crane::IntegratorKind::kCvode;
  throw UsageError("--integrator must be default, rk4, dopri5 or cvode, got '" + text + "'");
}

struct SimulateRequest {
  const char* command = "simulate";
  crane::OnshoreCraneOptions crane_options;
  crane::SimulationOptions simulation;
};

}  // namespace

int RunSimulation(const std::string& command, const std::vector<std::string>& args, bool verify) {
  po::options_description options;
  if (!verify) {
    options.add_options()("boom", po::value<std::string>()->default_value("modal"),
                          "boom model: rigid, modal or full")(
        "modes", po::value<int>()->default_value(3), "modal coordinates m (--boom modal)");
  }
  options.add_options()
      ("variant", po::value<std::string>()->default_value("torque"), "drive variant: torque or acceleration")
      ("drive", po::value<std::string>(),
       verify ? "drive CSV (t, value; torque in units of m_N g r_b, acceleration in rad/s^2), required"
              : "drive CSV (t, value; torque in units of m_N g r_b, acceleration in rad/s^2); "
                "default: the model's initial drive")
      ("elements", po::value<int>(), "sdes of the RFE boom (overrides the model's)")
      ("dt", po::value<double>(), "RK4 step [s] (default: the model's integration.dt)")
      ("integrator", po::value<std::string>()->default_value("default"),
       "default (RK4 for reduced, CVODE for full), rk4, dopri5 or cvode")
      ("out", po::value<std::string>()->default_value("out/" + command), "output folder")
      ("quiet", po::bool_switch(), "no summary line on stdout");
  const auto parsed = ParseCommandLine(command, verify ? "MODEL --drive CSV [options]" : "[MODEL] [options]",
                                       options, args);
  if (parsed.help_printed) return kExitSuccess;
  const auto& vm = parsed.options;
  if (verify && !parsed.model) throw UsageError("MODEL is required");
  if (verify && !vm.count("drive")) throw UsageError("--drive CSV is required");

  crane::OnshoreCraneOptions crane_options;
  crane_options.variant = ParseVariant(vm["variant"].as<std::string>());
  if (verify) {
    crane_options.form = crane::BoomForm::kFull;
  } else {
    const std::string boom = vm["boom"].as<std::string>();
    const int modes = vm["modes"].as<int>();
    if (boom == "rigid") {
      crane_options.form = crane::BoomForm::kRigid;
      if (!vm["modes"].defaulted() && modes != 0) {
        throw UsageError("--boom rigid contradicts --modes " + std::to_string(modes));
      }
    } else if (boom == "full") {
      crane_options.form = crane::BoomForm::kFull;
      if (!vm["modes"].defaulted()) throw UsageError("--boom full contradicts --modes (it keeps every sde)");
    } else if (boom == "modal") {
      RequireRange("modes", modes, 0, 100000);
      crane_options.form = modes == 0 ? crane::BoomForm::kRigid : crane::BoomForm::kModal;
      crane_options.modes = modes;
    } else {
      throw UsageError("--boom must be rigid, modal or full, got '" + boom + "'");
    }
  }
  if (vm.count("elements")) {
    crane_options.elements = vm["elements"].as<int>();
    RequireRange("elements", crane_options.elements, 1, 100000);
  }
  crane::SimulationOptions simulation;
  simulation.integrator = ParseIntegrator(vm["integrator"].as<std::string>());
  if (vm.count("dt")) {
    simulation.dt = vm["dt"].as<double>();
    RequireRange("dt", simulation.dt, 1e-7, 0.1);
  }

  const std::string model_name = parsed.model ? *parsed.model : std::string(kBuiltinSourceName);
  const crane::OnshoreCraneParams params =
      parsed.model ? LoadOnshoreModel(*parsed.model) : LoadBuiltinOnshoreModel();
  if (crane_options.form == crane::BoomForm::kModal) {
    const int n = crane_options.elements > 0 ? crane_options.elements : params.boom.elements;
    if (crane_options.modes > n) {
      throw UsageError("--modes " + std::to_string(crane_options.modes) + " exceeds the " +
                       std::to_string(n) + " sdes of the boom");
    }
  }
  std::string error;
  if (!simulation.IsValid(&error)) throw UsageError(error);

  const auto start = std::chrono::steady_clock::now();
  const crane::OnshoreCrane crane(params, crane_options);
  const optim::ThreePhaseLayout layout = LiftLayout(params, crane_options.variant);
  const double m_st = params.load.mass * params.gravity * params.winch.radius;
  const double scale = crane_options.variant == crane::DriveVariant::kTorque ? m_st : 1.0;

  optim::DriveFunction function;
  std::string drive_source = "initial drive of the model";
  if (vm.count("drive")) {
    const DriveCsv csv = ReadDriveCsv(vm["drive"].as<std::string>());
    CheckCovers(csv, params.lift.t_A, params.lift.t_B);
    function = DriveFromCsv(csv, layout);
    drive_source = vm["drive"].as<std::string>();
  } else {
    function = InitialDriveFunction(params, crane_options.variant);
  }
  // Issue 7: an RK4 step above the stability limit of the model's highest frequency is predicted
  // from the model and reported before integrating (the same test the simulator makes).
  const bool explicit_rk4 =
      simulation.integrator == crane::IntegratorKind::kRk4 ||
      (simulation.integrator == crane::IntegratorKind::kDefault &&
       crane_options.form != crane::BoomForm::kFull);
  if (explicit_rk4 && !vm["quiet"].as<bool>()) {
    const double dt = simulation.dt > 0.0 ? simulation.dt : params.integration.dt;
    const double omega = std::max({crane.HighestBoomFrequency(), crane.ContactFrequency(),
                                   crane.RopeFrequency()});
    constexpr double kRk4Limit = 2.78;  // h omega_max on the imaginary axis (2 sqrt 2, rounded down)
    if (omega * dt > kRk4Limit) {
      std::fprintf(stderr,
                   "warning: RK4 step %g s is above the stability limit %.5g s of the model's "
                   "highest frequency %.6g rad/s; expect divergence (use --integrator cvode or a "
                   "smaller --dt)\n",
                   dt, kRk4Limit / omega, omega);
    }
  }
  const FunctionDrive drive(&function, scale);

  std::vector<crane::CraneOutputs> rows;
  struct Recorder final : crane::TrajectorySink {
    std::vector<crane::CraneOutputs>* rows;
    void OnRow(const crane::CraneOutputs& row) override { rows->push_back(row); }
  } recorder;
  recorder.rows = &rows;
  crane::OnshoreSimulator simulator(crane);
  const crane::SimulationResult r = simulator.Run(drive, simulation, &recorder);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json summary;
  summary["rfekit_version"] = Provenance()["rfekit_version"];
  summary["command"] = command;
  summary["model"] = model_name;
  summary["drive"] = drive_source;
  summary["options"] = {{"boom", crane::ToString(crane_options.form)},
                        {"modes", crane.Modes()},
                        {"variant", crane::ToString(crane_options.variant)},
                        {"elements", crane.Elements()},
                        {"integrator", vm["integrator"].as<std::string>()},
                        {"dt", simulation.dt > 0.0 ? simulation.dt : params.integration.dt}};
  summary["model_name"] = ModelName(crane);
  summary["ok"] = r.ok;
  summary["objective"] = std::isfinite(r.objective) ? nlohmann::json(r.objective) : nlohmann::json(nullptr);
  summary["constraints"] = ConstraintsJson(r.constraints);
  summary["feasible"] = r.feasible;
  summary["lift_off_time"] =
      std::isfinite(r.lift_off_time) ? nlohmann::json(r.lift_off_time) : nlohmann::json(nullptr);
  summary["max_rope_force"] = r.max_rope_force;
  summary["dof"] = r.dof;
  summary["steps"] = r.steps;
  summary["rhs_evaluations"] = r.rhs_evaluations;
  summary["integrator"] = r.integrator;
  summary["wall_seconds"] = wall;
  summary["warnings"] = r.warnings;
  summary["provenance"] = Provenance();

  // A failed run writes nothing: earlier results in --out stay intact (issue 7).
  if (!r.ok) throw RunError("simulation failed: " + r.integration.message);
  const std::filesystem::path out = vm["out"].as<std::string>();
  WriteFileAtomically(out / "trajectory.csv", TrajectoryCsv(rows));
  WriteJsonAtomically(out / "summary.json", summary);
  const bool quiet = vm["quiet"].as<bool>();
  if (!quiet) {
    for (const auto& w : r.warnings) {
      if (w.find("stability limit") == std::string::npos) std::fprintf(stderr, "warning: %s\n", w.c_str());
    }
    std::printf("%s (%s, %d dof): %s\nwrote %s\n", ModelName(crane).c_str(), r.integrator.c_str(),
                r.dof, r.BriefReport().c_str(), (out / "summary.json").string().c_str());
  }
  return kExitSuccess;
}

int RunSimulateCommand(const std::vector<std::string>& args) {
  return RunSimulation("simulate", args, false);
}

int RunVerifyCommand(const std::vector<std::string>& args) {
  return RunSimulation("verify", args, true);
}

}  // namespace rfekit::tools
