#include "tools/io/bench_outputs.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "crane/onshore/onshore_model.h"

#include "tools/io/plot.h"

namespace rfekit::io {

nlohmann::json BenchEntryJson(const study::BenchEntry& e) {
  nlohmann::json j;
  j["name"] = e.name;
  j["form"] = e.form;
  j["dof"] = e.dof;
  j["elements"] = e.elements;
  j["modes"] = e.modes;
  j["rhs_ns"] = e.rhs_ns;
  j["lift_seconds"] = e.run_seconds;
  j["rhs_wall_ns"] = e.rhs_wall_ns;
  j["lift_wall_seconds"] = e.run_wall_seconds;
  j["steps"] = e.steps;
  j["rhs_evaluations"] = e.rhs_evaluations;
  j["integrator"] = e.integrator;
  j["dt"] = e.dt;
  j["t_end"] = e.t_end;
  j["seconds_per_simulated_second"] = e.seconds_per_simulated_second;
  j["objective"] = std::isfinite(e.objective) ? nlohmann::json(e.objective) : nlohmann::json(nullptr);
  j["ok"] = e.ok;
  return j;
}

nlohmann::json BenchRatiosJson(const std::vector<study::BenchEntry>& models) {
  nlohmann::json ratios = nlohmann::json::object();
  for (const study::BenchRatio& r : study::BenchRatios(models)) {
    ratios[r.name] = {{"rhs_ns", r.rhs_ns}, {"lift_seconds", r.run_seconds}, {"integrators", r.integrators}};
  }
  return ratios;
}

nlohmann::json BenchJson(const study::BenchResult& result) {
  nlohmann::json j;
  j["variant"] = result.variant;
  j["models"] = nlohmann::json::array();
  for (const auto& e : result.models) j["models"].push_back(BenchEntryJson(e));
  j["ratios"] = BenchRatiosJson(result.models);
  j["same_integrator"] = nlohmann::json::array();
  for (const auto& e : result.same_integrator) j["same_integrator"].push_back(BenchEntryJson(e));
  // Ratios on CVODE for all (the RK4 run of the full model is listed after its CVODE run).
  j["same_integrator_ratios"] = BenchRatiosJson(result.same_integrator);
  j["notes"] = {
      "models: each with the integrator it needs (RK4 at the model's step for rigid and modal-3, "
      "CVODE BDF for full and full-5x); the work is one run of the kind's initial drive",
      "same_integrator: every model with CVODE BDF; the full model also with RK4 at its "
      "stability-limited step 0.9 * 2.78 / rho (rho the Jacobian's spectral radius)",
      "rhs_ns: median over timing loops of one right-hand-side evaluation at the model's "
      "representative state (every force active); lift_seconds: median CPU time of `repeat` runs"};
  if (!result.sweep.empty()) {
    std::vector<double> n, rhs, run;
    j["sweep"] = nlohmann::json::array();
    for (const auto& p : result.sweep) {
      j["sweep"].push_back({{"elements", p.elements}, {"dof", p.dof}, {"rhs_ns", p.rhs_ns},
                            {"lift_seconds", p.run_seconds}, {"steps", p.steps},
                            {"rhs_evaluations", p.rhs_evaluations}, {"integrator", "cvode_bdf"},
                            {"ok", p.ok}});
      n.push_back(p.elements);
      rhs.push_back(p.rhs_ns);
      run.push_back(p.run_seconds);
    }
    j["sweep_slopes"] = {{"rhs_ns", study::LogLogSlope(n, rhs)},
                         {"lift_seconds", study::LogLogSlope(n, run)}};
  }
  // The reduced lift against its floor (issue 13; fields added to the contract, none changed).
  j["reduced_floor"] = nlohmann::json::array();
  for (const auto& f : result.floor) {
    j["reduced_floor"].push_back({{"name", f.name}, {"rhs_ns", f.rhs_ns},
                                  {"lift_seconds", f.run_seconds}, {"steps", f.steps},
                                  {"rhs_evaluations", f.rhs_evaluations},
                                  {"floor_seconds", f.floor_seconds},
                                  {"floor_ratio", f.floor_ratio},
                                  {"overhead_ns_per_step", f.overhead_ns_per_step}});
  }
  j["reduced_targets"] = {
      {"model", "modal-3"}, {"rhs_ns_max", 60.0}, {"lift_seconds_max", 2.5e-3},
      {"python_ratio_min", 130.0},
      {"note", "issue 13: the m = 3 right-hand side within 60 ns and its 9 s RK4 lift within "
               "2.5 ms, at least 130x a plain Python RK4 of the same equations "
               "(benchmarks/python_reference_lift.py)"}};
  j["clock"] = "rhs_ns and lift_seconds: CPU time of the thread (CLOCK_THREAD_CPUTIME_ID); "
               "rhs_wall_ns and lift_wall_seconds: wall clock";
  j["wall_seconds"] = result.wall_seconds;
  return j;
}

std::string BenchTable(const study::BenchResult& result) {
  std::string out;
  char line[256];
  auto table = [&](const char* title, const std::vector<study::BenchEntry>& entries) {
    out += title;
    out += "\n";
    std::snprintf(line, sizeof line, "%-9s %5s %5s %11s %10s %10s %9s %9s %10s %10s\n", "model",
                  "dof", "n", "rhs [ns]", "integrator", "dt [s]", "t_end [s]", "steps",
                  "run [s]", "s/sim-s");
    out += line;
    for (const auto& e : entries) {
      std::snprintf(line, sizeof line, "%-9s %5d %5d %11.1f %10s %10.3g %9.3g %9lld %10.4f %10.4g%s\n",
                    e.name.c_str(), e.dof, e.elements, e.rhs_ns, e.integrator.c_str(), e.dt,
                    e.t_end, static_cast<long long>(e.steps), e.run_seconds,
                    e.seconds_per_simulated_second, e.ok ? "" : "  FAILED");
      out += line;
    }
  };
  table("Each model with the integrator it needs (RK4 for reduced, CVODE BDF for full); CPU time:",
        result.models);
  if (!result.same_integrator.empty()) {
    out += "\n";
    table("Same integrator (CVODE BDF for all; the full model also with RK4 at its "
          "stability-limited step):",
          result.same_integrator);
  }
  if (!result.floor.empty()) {
    out += "\nReduced RK4 runs against their floor (rhs evaluations x rhs [ns]; CPU time):\n";
    std::snprintf(line, sizeof line, "%-9s %11s %10s %10s %10s %8s %14s\n", "model", "rhs [ns]",
                  "rhs evals", "floor [s]", "run [s]", "ratio", "beyond [ns/step]");
    out += line;
    for (const auto& f : result.floor) {
      std::snprintf(line, sizeof line, "%-9s %11.1f %10lld %10.5f %10.5f %8.2f %14.0f\n",
                    f.name.c_str(), f.rhs_ns, static_cast<long long>(f.rhs_evaluations),
                    f.floor_seconds, f.run_seconds, f.floor_ratio, f.overhead_ns_per_step);
      out += line;
    }
  }
  if (!result.sweep.empty()) {
    out += "\nFull model (CVODE BDF) against the element count (CPU time):\n";
    std::snprintf(line, sizeof line, "%6s %5s %12s %10s %8s %10s\n", "n", "dof", "rhs [ns]",
                  "run [s]", "steps", "rhs evals");
    out += line;
    std::vector<double> n, rhs, run;
    for (const auto& p : result.sweep) {
      std::snprintf(line, sizeof line, "%6d %5d %12.1f %10.4f %8lld %10lld%s\n", p.elements, p.dof,
                    p.rhs_ns, p.run_seconds, static_cast<long long>(p.steps),
                    static_cast<long long>(p.rhs_evaluations), p.ok ? "" : "  FAILED");
      out += line;
      n.push_back(p.elements);
      rhs.push_back(p.rhs_ns);
      run.push_back(p.run_seconds);
    }
    std::snprintf(line, sizeof line, "log-log slopes: rhs %.2f, run %.2f\n",
                  study::LogLogSlope(n, rhs), study::LogLogSlope(n, run));
    out += line;
  }
  return out;
}

nlohmann::json OnshoreReferenceJson(const crane::CraneDefinition& crane,
                                    const std::string& variant) {
  crane::ModelOptions form;
  form.form = crane::BoomForm::kModal;
  form.modes = 3;
  form.variant = crane.ResolveVariant(variant);
  const std::unique_ptr<crane::CraneModel> model = crane.Build(form);
  const auto* onshore = dynamic_cast<const crane::onshore::OnshoreModel*>(model.get());
  if (onshore == nullptr) {
    throw std::invalid_argument("--reference: only the onshore crane has a reference script, not the " +
                                std::string(crane.Kind()) + " crane");
  }
  const crane::DriveProblem problem = crane.Problem(*model);
  const std::vector<optim::DriveFunction> drives =
      problem.parameterisation.Build(problem.initial_decision);
  const auto& p = onshore->parts();
  const modal::ModalBasis& b = onshore->Boom().basis;
  const auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.begin(), v.end()); };
  const auto xy = [](const Eigen::Vector2d& v) { return std::vector<double>{v.x(), v.y()}; };
  nlohmann::json damping = nlohmann::json::array();
  for (Eigen::Index r = 0; r < b.damping.rows(); ++r) {
    damping.push_back(vec(b.damping.row(r).transpose()));
  }
  nlohmann::json j;
  j["model"] = model->Name();
  j["variant"] = model->Variant();
  j["gravity"] = p.g;
  j["load_mass"] = p.m_N;
  j["t_A"] = model->StartTime();
  j["t_B"] = problem.criteria.t_end;
  j["dt"] = model->DefaultStep();
  j["boom"] = {{"length", b.length}, {"J_O", b.J_O}, {"S_1", b.S_1}, {"h", vec(b.h)},
               {"d", vec(b.d)}, {"psi_tip", vec(b.psi_tip)}, {"omega", vec(b.omega)},
               {"damping", damping}};
  j["luffing"] = {{"anchor", xy(p.luffing.anchor)}, {"stiffness", p.luffing.stiffness},
                  {"damping", p.luffing.damping}, {"unstretched", p.luffing.unstretched}};
  j["hoist"] = {{"drum", xy(p.hoist.drum)}, {"EA", p.hoist.EA},
                {"damping_time", p.hoist.damping_time}, {"drum_radius", p.hoist.drum_radius},
                {"unstretched_at_zero", p.hoist.unstretched_at_zero},
                {"min_unstretched", p.hoist.min_unstretched}};
  j["winch"] = {{"radius", p.winch.radius}, {"inertia", p.winch.inertia},
                {"viscous_damping", p.winch.viscous_damping},
                {"torque_driven", p.winch.torque_driven}};
  j["deck"] = {{"mean", p.deck.mean}, {"amplitude", p.deck.amplitude},
               {"frequency", p.deck.frequency}, {"phase", p.deck.phase},
               {"contact_stiffness", p.contact.stiffness}, {"contact_damping", p.contact.damping},
               {"friction_coefficient", p.contact.friction_coefficient},
               {"friction_velocity", p.contact.friction_velocity}};
  const optim::DriveFunction& drive = drives.front();
  std::vector<double> values;
  for (const double t : drive.Times()) values.push_back(drive.Value(t));
  const bool linear = onshore->TorqueDriven()
                          ? onshore->Params().torque_drive.interpolation ==
                                optim::DriveInterpolation::kPiecewiseLinear
                          : onshore->Params().acceleration_drive.interpolation ==
                                optim::DriveInterpolation::kPiecewiseLinear;
  j["drive"] = {{"channel", model->Drives()[0].name}, {"unit", model->Drives()[0].unit},
                {"scale", p.drive_scale},
                {"interpolation", linear ? "piecewise_linear" : "cubic_spline"},
                {"times", drive.Times()}, {"values", values}};
  j["initial_state"] = vec(model->InitialState());
  j["state_names"] = nlohmann::json::array();
  for (int i = 0; i < model->StateSize(); ++i) j["state_names"].push_back(model->StateName(i));
  j["objective"] = problem.criteria.objective.Describe();
  return j;
}

bool RenderSweepPlot(const study::BenchResult& result, const std::filesystem::path& png,
                     std::string* error) {
  PlotSpec spec;
  spec.title = "Full RFE crane model: cost against the number of elements (CVODE BDF)";
  spec.x_label = "elements n";
  spec.y_label = "CPU time";
  spec.log_x = spec.log_y = true;
  PlotSeries a{"rhs evaluation [us]", {}, {}, "linespoints lw 2 pt 7"};
  PlotSeries b{"run of the initial drive [s]", {}, {}, "linespoints lw 2 pt 5"};
  for (const auto& p : result.sweep) {
    a.x.push_back(p.elements);
    a.y.push_back(1e-3 * p.rhs_ns);
    b.x.push_back(p.elements);
    b.y.push_back(p.run_seconds);
  }
  spec.series = {a, b};
  return RenderPlot(spec, png, error);
}

}  // namespace rfekit::io
