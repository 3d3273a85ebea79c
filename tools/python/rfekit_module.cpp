// The compiled part of the Python package `rfekit` (docs/python.md): bindings of rfekit::io and
// rfekit::study, beside the CLI (it does not use rfekit::cli). tools/python/rfekit/__init__.py
// wraps these functions in Python's habits (keyword arguments, dataclass results with __repr__);
// here every function takes plain values and returns dicts of numpy arrays, numbers and strings.
//
// Errors: io::InputError and std::invalid_argument (bad input or options) raise ValueError with
// the message the CLI prints (file:line:col for model and drive files); a run that fails raises
// RuntimeError with the CLI's message. Runs release the GIL and run on a worker thread while the
// calling thread polls Python's signal handlers every kSignalPollInterval: Ctrl-C sets the study's
// stop flag, the run ends after its current step, and KeyboardInterrupt is raised.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "crane/crane_definition.h"
#include "crane/simulator.h"
#include "modal/modal_analysis.h"
#include "optim/drive_function.h"
#include "optim/minimizer_registry.h"
#include "rfe/rfe_model.h"
#include "tools/io/drive_input.h"
#include "tools/io/input_error.h"
#include "tools/io/map_file.h"
#include "tools/io/map_query.h"
#include "tools/io/model_edit.h"
#include "tools/io/model_file.h"
#include "tools/io/study_outputs.h"
#include "tools/study/solve.h"

namespace py = pybind11;

namespace rfekit::python {
namespace {

// How often the calling thread looks for a pending Ctrl-C while a run works: short against a
// person's patience, long against the cost of taking the GIL.
constexpr auto kSignalPollInterval = std::chrono::milliseconds(20);

// A model file as Python holds it: replaced as a whole by Model.set (the crane definition
// itself is constant and may be shared by runs in flight).
struct Model {
  io::LoadedModel loaded;
};

// Runs `work` on a new thread with the GIL released and returns when it has returned; meanwhile
// the calling thread wakes every kSignalPollInterval, takes the GIL and runs Python's signal
// handlers (PyErr_CheckSignals, effective on the main thread). When a handler raises (Ctrl-C:
// KeyboardInterrupt) `*stop` is set, the work is awaited (it ends at its next check of the flag)
// and the Python exception is raised; otherwise an exception of `work` is rethrown.
template <class Work>
void RunInterruptibly(std::atomic<bool>* stop, Work work) {
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  std::exception_ptr error;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(mutex);
    done = true;
    finished.notify_all();
  });
  bool interrupted = false;
  for (;;) {
    bool now_done = false;
    {
      const py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex);
      now_done = finished.wait_for(lock, kSignalPollInterval, [&] { return done; });
    }
    if (now_done) break;
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop->store(true);
    }
  }
  worker.join();
  if (interrupted) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
}

// A vector as a new numpy array (a copy: the result outlives the run that made it).
py::array_t<double> Array(const std::vector<double>& values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::array_t<double> Array(const Eigen::VectorXd& values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.data(), values.data() + values.size(), a.mutable_data());
  return a;
}

// `function` at every element of `t`, in an array of t's shape.
template <class Function>
py::array_t<double> Evaluate(const py::array_t<double, py::array::forcecast>& t, Function function) {
  py::array_t<double> out(t.request().shape);
  const double* in = t.data();
  double* values = out.mutable_data();
  for (py::ssize_t i = 0; i < t.size(); ++i) values[i] = function(in[i]);
  return out;
}

// A JSON document as Python values, through Python's json module (numbers round-trip exactly:
// nlohmann writes the shortest representation that reads back to the same double).
py::object FromJson(const nlohmann::json& json) {
  return py::module_::import("json").attr("loads")(json.dump());
}

py::dict ConstraintsDict(const std::vector<crane::ConstraintValue>& constraints) {
  py::dict d;
  for (const crane::ConstraintValue& c : constraints) {
    py::dict entry;
    entry["value"] = c.value;
    entry["limit"] = c.limit;
    entry["kind"] = c.upper ? "<=" : ">=";
    entry["satisfied"] = c.satisfied;
    entry["unit"] = c.unit;
    d[py::str(c.name)] = entry;
  }
  return d;
}

py::dict MetricsDict(const std::vector<crane::MetricValue>& metrics) {
  py::dict d;
  for (const crane::MetricValue& m : metrics) d[py::str(m.name)] = m.value;
  return d;
}

// One run: its numbers, trajectory (one array per output channel, when recorded) and drives.
py::dict RunDict(const study::StudyRun& run, const crane::ChannelTable& drive_channels) {
  const crane::SimulationResult& r = run.result;
  py::dict d;
  d["name"] = run.name;
  d["model"] = run.model;
  d["ok"] = r.ok;
  d["message"] = r.integration.message;
  d["objective_name"] = r.objective_name;
  d["objective"] = r.objective;
  d["objective_time"] = r.objective_time;
  d["feasible"] = r.feasible;
  d["valid"] = r.valid;
  d["constraints"] = ConstraintsDict(r.constraints);
  d["checks"] = ConstraintsDict(r.checks);
  d["metrics"] = MetricsDict(r.metrics);
  d["dof"] = r.dof;
  d["steps"] = r.steps;
  d["integrator"] = r.integrator;
  d["warnings"] = r.warnings;
  d["decision"] = Array(run.decision);
  d["t"] = Array(run.trajectory.times());
  py::dict channels, units, descriptions;
  const crane::ChannelTable& table = run.trajectory.channels();
  for (int k = 0; k < table.size(); ++k) {
    const crane::Channel& c = table[k];
    channels[py::str(c.name)] = Array(run.trajectory.empty() ? std::vector<double>()
                                                             : run.trajectory.Column(k));
    units[py::str(c.name)] = c.unit;
    descriptions[py::str(c.name)] = c.description;
  }
  d["channels"] = channels;
  d["units"] = units;
  d["descriptions"] = descriptions;
  py::dict drives, drive_units;
  for (size_t k = 0; k < run.drives.size() && static_cast<int>(k) < drive_channels.size(); ++k) {
    const crane::Channel& c = drive_channels[static_cast<int>(k)];
    drives[py::str(c.name)] = py::cast(run.drives[k]);
    drive_units[py::str(c.name)] = c.unit;
  }
  d["drives"] = drives;
  d["drive_units"] = drive_units;
  return d;
}

// The boom form the CLI's --boom/--modes name (tools/cli/command_line.cpp ParseForm): "rigid",
// "modal" (modes 0 = rigid) or "full"; the same rules and messages with keyword names.
crane::ModelOptions FormOf(const crane::CraneDefinition& crane, const std::string& boom,
                           std::optional<int> modes, std::optional<int> elements, bool allow_full) {
  crane::ModelOptions o;
  const int m = modes.value_or(3);
  if (boom == "rigid") {
    o.form = crane::BoomForm::kRigid;
    if (modes && m != 0) throw std::invalid_argument("boom='rigid' contradicts modes=" + std::to_string(m));
  } else if (boom == "full" && allow_full) {
    o.form = crane::BoomForm::kFull;
    if (modes) throw std::invalid_argument("boom='full' contradicts modes (it keeps every sde)");
  } else if (boom == "modal") {
    if (m < 0) throw std::invalid_argument("modes must be >= 0 (0 = rigid), got " + std::to_string(m));
    o.form = m == 0 ? crane::BoomForm::kRigid : crane::BoomForm::kModal;
    o.modes = m;
  } else {
    throw std::invalid_argument(allow_full ? "boom must be 'rigid', 'modal' or 'full', got '" + boom + "'"
                                           : "boom must be 'rigid' or 'modal' (the full model is "
                                             "used for the verification), got '" + boom + "'");
  }
  if (elements) {
    if (*elements < 1) throw std::invalid_argument("elements must be >= 1, got " + std::to_string(*elements));
    o.elements = *elements;
  }
  if (o.form == crane::BoomForm::kModal && crane.Boom() != nullptr) {
    const int n = o.elements > 0 ? o.elements : crane.Boom()->elements;
    if (o.modes > n) {
      throw std::invalid_argument("modes=" + std::to_string(o.modes) + " exceeds the " +
                                  std::to_string(n) + " sdes of the boom");
    }
  }
  return o;
}

crane::IntegratorKind IntegratorOf(const std::string& text) {
  if (text == "default") return crane::IntegratorKind::kDefault;
  if (text == "rk4") return crane::IntegratorKind::kRk4;
  if (text == "dopri5") return crane::IntegratorKind::kDormandPrince;
  if (text == "cvode") return crane::IntegratorKind::kCvode;
  throw std::invalid_argument("integrator must be 'default', 'rk4', 'dopri5' or 'cvode', got '" +
                              text + "'");
}

Model LoadFile(const std::string& path) { return Model{io::LoadModel(path)}; }

Model LoadString(const std::string& text, const std::string& source_name) {
  return Model{io::LoadModelFromString(text, source_name)};
}

// Model.set: the model file's text with `key` changed, read again by the model file's rules.
void SetValue(Model& model, const std::string& key, const py::object& value) {
  io::ModelValue v;
  if (py::isinstance<py::bool_>(value)) {
    v = value.cast<bool>();
  } else if (py::isinstance<py::int_>(value) || py::hasattr(value, "__index__")) {  // numpy ints too
    v = value.cast<std::int64_t>();
  } else if (py::isinstance<py::float_>(value)) {
    v = value.cast<double>();
  } else if (py::isinstance<py::str>(value)) {
    v = value.cast<std::string>();
  } else {
    throw py::type_error("Model.set: the value of '" + key +
                         "' must be a float, int, bool or str, got " +
                         std::string(py::str(value.get_type().attr("__name__"))));
  }
  const std::string text = io::WithModelValue(model.loaded.text, model.loaded.source, key, v);
  const std::string source = model.loaded.source + " [" + key + " = " + io::ModelValueLiteral(v) + "]";
  model.loaded = io::LoadModelFromString(text, source);  // replaced only when valid
}

// rfekit modes: the clamped boom's modes (tools/cli/modes_command.cpp's analysis).
py::dict Modes(const Model& model, std::optional<int> elements, int modes, const std::string& method) {
  if (model.loaded.crane->Boom() == nullptr) {
    throw std::invalid_argument("the " + std::string(model.loaded.crane->Kind()) + " crane of " +
                                model.loaded.source + " has no RFE boom");
  }
  rfe::BeamSpec spec = *model.loaded.crane->Boom();
  if (elements) {
    const int sections = static_cast<int>(spec.sections.size());
    if (*elements < sections) {
      throw std::invalid_argument("elements must be >= " + std::to_string(sections) +
                                  " (the boom's sections), got " + std::to_string(*elements));
    }
    spec.elements = *elements;
    for (auto& s : spec.sections) s.elements = 0;  // re-share the new total among sections
  }
  const rfe::RfeModel rfe_model = rfe::RfeModel::Build(spec);
  if (modes < 1 || modes > rfe_model.ElementCount()) {
    throw std::invalid_argument("modes must be in [1, " + std::to_string(rfe_model.ElementCount()) +
                                "], got " + std::to_string(modes));
  }
  modal::ModalOptions options;
  if (method == "dense") {
    options.method = modal::EigenMethod::kDense;
  } else if (method == "sparse") {
    options.method = modal::EigenMethod::kSparse;
  } else if (method != "auto") {
    throw std::invalid_argument("method must be 'auto', 'dense' or 'sparse', got '" + method + "'");
  }
  modal::ModalResult result;
  {
    const py::gil_scoped_release release;
    result = modal::ModalAnalysis(rfe_model, modes, options);
  }
  if (!result.Ok()) throw std::runtime_error("eigen-solver failed: " + result.message);
  py::dict d;
  d["elements"] = rfe_model.ElementCount();
  d["omega"] = Array(result.omega);
  d["frequencies_hz"] = Array(Eigen::VectorXd(result.omega / (2.0 * std::numbers::pi)));
  py::array_t<double> shapes({static_cast<py::ssize_t>(result.shapes.rows()),
                              static_cast<py::ssize_t>(result.shapes.cols())});
  auto view = shapes.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < result.shapes.rows(); ++i) {
    for (Eigen::Index j = 0; j < result.shapes.cols(); ++j) view(i, j) = result.shapes(i, j);
  }
  d["shapes"] = shapes;
  d["method"] = result.method;
  d["length"] = rfe_model.Length();
  return d;
}

// rfekit simulate / verify (tools/cli/simulate_command.cpp): one run with the model's initial
// drive or a drive file, recorded; `summary` is the CLI's summary.json.
py::dict Simulate(const Model& model, const std::string& boom, std::optional<int> modes,
                  std::optional<int> elements, const std::string& variant,
                  const std::string& drive, std::optional<double> dt,
                  const std::string& integrator, const std::string& command) {
  const crane::CraneDefinition& crane = *model.loaded.crane;
  crane::SimulationOptions simulation;
  simulation.integrator = IntegratorOf(integrator);
  if (dt) {
    if (!(*dt >= 1e-7 && *dt <= 0.1)) {
      throw std::invalid_argument("dt must be in [1e-07, 0.1] s, got " + io::FormatNumber(*dt));
    }
    simulation.dt = *dt;
  }
  std::string error;
  if (!simulation.IsValid(&error)) throw std::invalid_argument(error);
  crane::ModelOptions form = FormOf(crane, boom, modes, elements, /*allow_full=*/true);
  form.variant = crane.ResolveVariant(io::SimulationVariant(crane, variant, drive));

  std::atomic<bool> stop{false};
  simulation.stop = &stop;
  const auto start = std::chrono::steady_clock::now();
  const std::unique_ptr<crane::CraneModel> built = crane.Build(form);
  const crane::DriveProblem problem = crane.Problem(*built);
  std::vector<optim::DriveFunction> drives = io::SimulationDrives(crane, problem, form.variant, drive);
  study::StudyRun run;
  RunInterruptibly(&stop, [&] {
    run = study::SimulateDrives(*built, problem.criteria, std::move(drives), simulation, command, true);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!run.result.ok) throw std::runtime_error("simulation failed: " + run.result.integration.message);
  const double step = simulation.dt > 0.0 ? simulation.dt : built->DefaultStep();
  const io::RunProvenance provenance{model.loaded.source, model.loaded.text,
                                     {{"boom", crane::ToString(form.form)},
                                      {"modes", built->Modes()},
                                      {"variant", form.variant},
                                      {"elements", built->Elements()},
                                      {"integrator", integrator},
                                      {"dt", step}}};
  const std::string drive_source = drive.empty() ? "initial drive of the model" : drive;
  py::dict d = RunDict(run, built->Drives());
  d["summary"] = FromJson(io::SimulationSummaryJson(run, *built, command, drive_source, provenance, wall));
  d["variant"] = form.variant;
  d["wall_seconds"] = wall;
  return d;
}

// The drive of an earlier optimisation (its decision on the model's nodes) replayed on the full
// model, as `rfekit verify` replays drive.csv (DrivesFromCsv builds the layout's own functions).
py::dict VerifyDecision(const Model& model, const std::string& variant,
                        const Eigen::VectorXd& decision, std::optional<int> elements) {
  const crane::CraneDefinition& crane = *model.loaded.crane;
  crane::ModelOptions form = FormOf(crane, "full", std::nullopt, elements, true);
  form.variant = crane.ResolveVariant(variant);
  std::atomic<bool> stop{false};
  crane::SimulationOptions simulation;
  simulation.stop = &stop;
  const std::unique_ptr<crane::CraneModel> built = crane.Build(form);
  const crane::DriveProblem problem = crane.Problem(*built);
  if (decision.size() != problem.parameterisation.FullSize()) {
    throw std::invalid_argument("the decision has " + std::to_string(decision.size()) +
                                " nodal values, the drive parameterisation of variant '" +
                                form.variant + "' " +
                                std::to_string(problem.parameterisation.FullSize()));
  }
  study::StudyRun run;
  RunInterruptibly(&stop, [&] {
    run = study::SimulateDrives(*built, problem.criteria, problem.parameterisation.Build(decision),
                                simulation, "verify", true);
  });
  if (!run.result.ok) throw std::runtime_error("simulation failed: " + run.result.integration.message);
  run.decision = decision;
  py::dict d = RunDict(run, built->Drives());
  d["variant"] = form.variant;
  return d;
}

// rfekit optimize (tools/cli/optimize_command.cpp): the study, with the CLI's defaults except
// threads (1 unless asked) and no files written; `summary` is the CLI's summary.json.
py::dict Optimize(const Model& model, const std::string& variant, const std::string& boom,
                  std::optional<int> modes, const std::string& method, int starts,
                  std::uint64_t seed, int threads, std::optional<int> max_evaluations,
                  double initial_step, double penalty_weight, std::optional<int> elements,
                  const std::string& drive, bool rigid, bool verify, double verify_tolerance) {
  const crane::CraneDefinition& crane = *model.loaded.crane;
  const crane::ModelOptions form = FormOf(crane, boom, modes, elements, /*allow_full=*/false);
  study::StudyOptions options;
  options.variant = crane.ResolveVariant(variant);
  options.boom = form.form;
  options.modes = form.modes;
  options.full_elements = form.elements;
  options.method = method;
  options.starts = starts;
  options.seed = seed;
  options.threads = threads;
  if (max_evaluations) {
    if (*max_evaluations < 1) {
      throw std::invalid_argument("max_evaluations must be >= 1, got " + std::to_string(*max_evaluations));
    }
    options.max_evaluations = *max_evaluations;
  }
  options.initial_step = initial_step;
  options.problem.penalty_weight = penalty_weight;
  options.optimise_rigid_too = rigid;
  options.verify = verify;
  options.verify_tolerance = verify_tolerance;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  study::Study problem{model.loaded.crane.get(), std::nullopt};
  options = study::ResolveStudyOptions(problem, options);
  if (!drive.empty()) {
    const auto reduced = crane.Build({form.form, form.modes, form.elements, options.variant});
    const crane::DriveProblem p = crane.Problem(*reduced);
    const io::DriveCsv csv =
        io::ReadDriveCsv(drive, io::ChannelNames(p.parameterisation), crane.Kind(), options.variant);
    problem.start = io::DecisionFromCsv(csv, p.parameterisation);
    if (!problem.start) {
      throw io::InputError(csv.source, csv.header_line, 1, {},
                           "a drive on the nodes of the model's drive parameterisation (as "
                           "drive.csv of rfekit optimize)",
                           "other nodes");
    }
  }
  std::atomic<bool> stop{false};
  options.stop = &stop;
  study::StudySummary summary;
  RunInterruptibly(&stop, [&] { study::Solve(options, problem, &summary); });
  if (summary.main.optimal.name.empty() || !summary.ok) throw std::runtime_error(summary.message);

  const study::CaseResult& m = summary.main;
  const io::RunProvenance provenance{
      model.loaded.source, model.loaded.text,
      io::StudyOptionsJson(options, drive.empty() ? "initial drive of the model" : drive)};
  py::dict d;
  d["summary"] = FromJson(io::StudySummaryJson(summary, provenance));
  d["variant"] = summary.variant;
  d["method"] = options.method;
  d["variable_names"] = m.variable_names;
  d["decision"] = Array(m.optimal.decision);
  d["initial"] = RunDict(m.initial, summary.drive_channels);
  d["optimal"] = RunDict(m.optimal, summary.drive_channels);
  d["verification"] = verify ? py::object(RunDict(m.verification, summary.drive_channels)) : py::none();
  d["rigid_optimal"] = summary.rigid_optimal.name.empty()
                           ? py::none()
                           : py::object(RunDict(summary.rigid_optimal, summary.drive_channels));
  d["relative_difference"] = m.relative_difference;
  d["agreement"] = m.agreement;
  d["evaluations"] = m.optimisation.total_evaluations;
  d["drive_csv"] = io::DriveCsvOf(m.parameterisation, m.optimal.decision, crane.Kind(), summary.variant);
  d["wall_seconds"] = summary.wall_seconds;
  return d;
}

// rfekit map query (tools/cli/map_command.cpp, io::QueryMap): the drive interpolated at `at`
// (axis key -> value) and its run; with `refine`, optimised afresh from it. No files written;
// `summary` is the CLI's summary.json without wall_seconds.
py::dict MapQuery(const std::string& path, const std::map<std::string, double>& at, bool refine,
                  int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1, got " + std::to_string(threads));
  const io::MapContents map = io::ReadMapFile(path);
  const std::vector<double> point = io::MapPointOf(map.grid, at);
  std::atomic<bool> stop{false};
  io::MapQueryOptions options;
  options.refine = refine;
  options.threads = threads;
  options.stop = &stop;
  io::MapQueryResult q;
  RunInterruptibly(&stop, [&] {
    try {
      q = io::QueryMap(map, path, point, options);
    } catch (const std::out_of_range& e) {
      throw std::invalid_argument(e.what());  // a point outside the grid is bad input
    }
  });
  const std::string kind(q.model.crane->Kind());
  py::dict d;
  d["summary"] = FromJson(io::MapQuerySummaryJson(map, path, q));
  d["point"] = at;
  py::list nodes;
  for (size_t k = 0; k < q.stencil.nodes.size(); ++k) {
    const study::MapNodeResult& n = map.nodes[static_cast<size_t>(q.stencil.nodes[k])];
    py::dict node;
    node["node"] = n.node;
    py::dict node_point;
    const std::vector<double> values = map.grid.Point(n.node);
    for (size_t i = 0; i < map.grid.axes.size(); ++i) node_point[py::str(map.grid.axes[i].key)] = values[i];
    node["point"] = node_point;
    node["weight"] = q.stencil.weights[k];
    node["objective"] = n.objective_optimal;
    node["feasible"] = n.feasible;
    nodes.append(node);
  }
  d["nodes"] = nodes;
  d["decision"] = Array(q.decision);
  d["interpolated"] = RunDict(q.interpolated, q.drive_channels);
  d["drive_csv"] = io::DriveCsvOf(q.parameterisation, q.decision, kind, q.options.variant);
  d["refined"] = py::none();
  d["refined_drive_csv"] = py::none();
  if (q.refined) {
    d["refined"] = RunDict(q.refined->optimal, q.drive_channels);
    d["refined_drive_csv"] = io::DriveCsvOf(q.refined->parameterisation, q.refined->optimal.decision,
                                            kind, q.options.variant);
  }
  d["variant"] = q.options.variant;
  d["objective_name"] = map.layout.objective_name;
  return d;
}

}  // namespace
}  // namespace rfekit::python

PYBIND11_MODULE(_rfekit, m) {
  namespace rp = rfekit::python;
  m.doc() = "rfekit's compiled core; use the package rfekit (docs/python.md)";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const rfekit::io::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<rfekit::optim::DriveFunction>(m, "DriveFunction",
                                           "A drive function M(t): call it with times in s")
      .def("__call__", [](const rfekit::optim::DriveFunction& f, double t) { return f.Value(t); },
           py::arg("t"))
      .def("__call__",
           [](const rfekit::optim::DriveFunction& f, const py::array_t<double, py::array::forcecast>& t) {
             return rp::Evaluate(t, [&](double x) { return f.Value(x); });
           },
           py::arg("t"))
      .def("derivative",
           [](const rfekit::optim::DriveFunction& f, double t) { return f.Derivative(t); },
           py::arg("t"))
      .def("derivative",
           [](const rfekit::optim::DriveFunction& f, const py::array_t<double, py::array::forcecast>& t) {
             return rp::Evaluate(t, [&](double x) { return f.Derivative(x); });
           },
           py::arg("t"))
      .def_property_readonly("knots", [](const rfekit::optim::DriveFunction& f) {
        return rp::Array(f.Times());
      })
      .def_property_readonly("start_time", &rfekit::optim::DriveFunction::StartTime)
      .def_property_readonly("end_time", &rfekit::optim::DriveFunction::EndTime)
      .def("__repr__", [](const rfekit::optim::DriveFunction& f) {
        return "DriveFunction(" + std::to_string(f.KnotCount()) + " knots, t = " +
               rfekit::io::FormatNumber(f.StartTime()) + " .. " +
               rfekit::io::FormatNumber(f.EndTime()) + " s)";
      });

  py::class_<rp::Model>(m, "Model")
      .def_property_readonly("source", [](const rp::Model& x) { return x.loaded.source; })
      .def_property_readonly("text", [](const rp::Model& x) { return x.loaded.text; })
      .def_property_readonly("kind", [](const rp::Model& x) { return std::string(x.loaded.crane->Kind()); })
      .def_property_readonly("variants", [](const rp::Model& x) { return x.loaded.crane->Variants(); })
      .def("set", &rp::SetValue, py::arg("key"), py::arg("value"))
      .def("copy", [](const rp::Model& x) { return rp::Model{x.loaded}; })
      .def("__repr__", [](const rp::Model& x) {
        std::string variants;
        for (const auto& v : x.loaded.crane->Variants()) variants += (variants.empty() ? "'" : ", '") + v + "'";
        return "Model(source='" + x.loaded.source + "', kind='" + std::string(x.loaded.crane->Kind()) +
               "', variants=[" + variants + "])";
      });

  m.def("load_file", &rp::LoadFile, py::arg("path"));
  m.def("load_string", &rp::LoadString, py::arg("text"), py::arg("source_name"));
  m.def("builtin_model", [] { return rp::Model{rfekit::io::LoadBuiltinModel()}; });
  m.def("modes", &rp::Modes, py::arg("model"), py::arg("elements"), py::arg("modes"),
        py::arg("method"));
  m.def("simulate", &rp::Simulate, py::arg("model"), py::arg("boom"), py::arg("modes"),
        py::arg("elements"), py::arg("variant"), py::arg("drive"), py::arg("dt"),
        py::arg("integrator"), py::arg("command"));
  m.def("verify_decision", &rp::VerifyDecision, py::arg("model"), py::arg("variant"),
        py::arg("decision"), py::arg("elements"));
  m.def("optimize", &rp::Optimize, py::arg("model"), py::arg("variant"), py::arg("boom"),
        py::arg("modes"), py::arg("method"), py::arg("starts"), py::arg("seed"),
        py::arg("threads"), py::arg("max_evaluations"), py::arg("initial_step"),
        py::arg("penalty_weight"), py::arg("elements"), py::arg("drive"), py::arg("rigid"),
        py::arg("verify"), py::arg("verify_tolerance"));
  m.def("map_axes", [](const std::string& path) {
    std::vector<std::string> names;
    for (const auto& a : rfekit::io::ReadMapFile(path).grid.axes) names.push_back(a.key);
    return names;
  }, py::arg("path"));
  m.def("map_query", &rp::MapQuery, py::arg("path"), py::arg("at"), py::arg("refine"),
        py::arg("threads"));
  m.def("method_names", &rfekit::optim::MinimizerNames);
  m.attr("built_in_source") = std::string(rfekit::io::kBuiltinSourceName);
}
