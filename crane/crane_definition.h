#pragma once
// A crane of one kind with its parameters, as a model file describes it (docs/architecture.md): the
// factory of its CraneModels (any boom form, any drive variant) and of the drive problem the kind
// proposes (the paper's functional and constraints, the drive parameterisation and the initial
// drive). Constant once loaded. A new crane kind implements this interface in its own folder
// under crane/ and adds one entry to the model-file registry (tools/io); the studies
// (optimisation + verification, reduction, bench, maps) then work for it unchanged.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "crane/channel.h"
#include "crane/crane_model.h"
#include "crane/functional.h"
#include "crane/plausibility.h"
#include "crane/sketch.h"
#include "crane/trajectory.h"
#include "optim/drive_parameterisation.h"
#include "rfe/beam.h"

namespace rfekit::crane {

// A time the kind names (e.g. "t_B", the end of the lift), usable in model files' windows.
struct NamedTime {
  std::string name;
  double value = 0.0;  // s
  std::string description;
};

// What to optimise on a model: the drive functions as nodal values (one or several channels,
// linear end conditions eliminated exactly), the model's initial drive as a full nodal decision,
// and the criteria.
struct DriveProblem {
  optim::DriveParameterisation parameterisation;
  Eigen::VectorXd initial_decision;  // FullSize() nodal values, each channel in its unit
  Criteria criteria;
  // K > 0: every max/min functional over a window (of the objective and the constraints) is
  // handed to the optimiser also as its values over K equal parts of the window, smooth terms of
  // a minimax ("slsqp" constrains each; CriteriaEvaluator::SetParts). 0: none.
  int parts = 0;
  // The optimiser that suits this problem, and its evaluation budget per start (the study's
  // defaults when the user names none; "" / 0: the study's own).
  std::string method;
  int max_evaluations = 0;
};

// Changes a model file makes to the kind's default criteria: [objective] replaces the objective;
// a [[constraint]] whose name is a default constraint's changes that constraint's fields (or
// removes it), any other adds a constraint.
struct ConstraintOverride {
  std::string name;
  bool remove = false;                          // `enabled = false`
  std::optional<FunctionalSpec> functional;
  std::optional<Bound> bound;
  std::optional<double> limit, scale, tolerance, margin;
  std::optional<std::string> description;
};
struct CriteriaOverrides {
  std::optional<FunctionalSpec> objective;
  std::vector<ConstraintOverride> constraints;

  bool empty() const { return !objective && constraints.empty(); }
  // Applies the overrides to `criteria` (units of new constraints from `outputs`). Throws
  // std::invalid_argument when a new constraint lacks its functional, bound or limit.
  void ApplyTo(Criteria* criteria, const ChannelTable& outputs) const;
};

// Outputs compared between a reduced model and the full one in a reduction study, with the
// tolerance that decides whether a number of modes is enough (NaN: compared, not decided on).
struct ComparedOutput {
  std::string channel;
  double tolerance = kNaN;       // absolute, unit of the channel
  double range_fraction = kNaN;  // relative to the full model's range (max - min) of the channel
};

// A static operating point for linearisation (crane-level frequencies of a reduction study): a
// guess of the state, the coordinates that are free (the others are held, as a prescribed drive
// holds them), and a check of the solution on its outputs (empty string: fine).
struct OperatingPoint {
  Eigen::VectorXd state;
  std::vector<int> free_coordinates;   // indices into q (the first StateSize()/2 entries of x)
  std::string description;             // "load hanging 1 m above the deck, drum held"
  std::function<std::string(const Eigen::VectorXd& outputs)> check;
};

// A figure of a study's report: the first channel drawn for every run (initial, optimised on the
// rigid boom, optimised, replayed on the full model), the others once, from the optimal run (e.g.
// the deck under the load). Constraints on these channels are drawn as limit lines.
struct FigureSpec {
  std::string file;                   // "height.png"
  std::string title;                  // "Load height and deck height"
  std::vector<std::string> channels;  // output channels
  std::string y_label;                // "y [m]"
  std::string x_channel{};            // the abscissa: an output channel; empty: time
  std::string x_label{};              // with x_channel
};

class CraneDefinition {
 public:
  virtual ~CraneDefinition() = default;

  virtual std::string_view Kind() const = 0;  // "onshore": the model file's [crane] kind
  virtual std::string Title() const = 0;      // "onshore boom crane lifting a load off a deck"
  // Drive variants, the default first (e.g. "torque", "acceleration").
  virtual std::vector<std::string> Variants() const = 0;
  // The output channels; the same for every form and variant.
  virtual const ChannelTable& Outputs() const = 0;
  // The drive channels of a variant.
  virtual ChannelTable Drives(std::string_view variant) const = 0;
  // Times the kind names, for model-file windows ("t_A", "t_B", ...).
  virtual std::vector<NamedTime> Times() const = 0;
  // The boom forms Build can make (default: rigid, modal and full). A study optimises on the
  // first reduced form the kind has when the user names none, and verifies on the full form only
  // when the kind has it.
  virtual std::vector<BoomForm> Forms() const {
    return {BoomForm::kRigid, BoomForm::kModal, BoomForm::kFull};
  }
  bool HasForm(BoomForm form) const;
  // The RFE boom (for `rfekit modes` and reduction studies); null for kinds without one.
  virtual const rfe::BeamSpec* Boom() const = 0;

  // The crane in one form and variant. Throws std::invalid_argument for invalid options (an
  // unknown variant lists the known ones) and std::runtime_error when the model cannot be built
  // (e.g. no static equilibrium).
  virtual std::unique_ptr<CraneModel> Build(const ModelOptions& options) const = 0;
  // The kind's own criteria for a drive variant: the objective, constraints, metrics and checks.
  virtual Criteria DefaultCriteria(std::string_view variant) const = 0;
  // The kind's own drive problem on `model` (built by this definition), with
  // DefaultCriteria(model.Variant()).
  virtual DriveProblem DefaultProblem(const CraneModel& model) const = 0;
  // The same with the model file's overrides applied: what studies simulate and optimise.
  Criteria CriteriaFor(std::string_view variant) const;
  DriveProblem Problem(const CraneModel& model) const;

  // Reduction studies: the outputs compared with the full model, and the operating point of the
  // crane-level linearisation on a model built in LinearisationVariant() (whose drives hold the
  // driven coordinates; nullopt: the kind offers none).
  virtual std::vector<ComparedOutput> ComparedOutputs() const { return {}; }
  virtual std::string LinearisationVariant() const { return Variants().front(); }
  virtual std::optional<OperatingPoint> LinearisationPoint(const CraneModel&) const {
    return std::nullopt;
  }

  // The figures of a study's report besides the drives (none: only the objective's channel).
  virtual std::vector<FigureSpec> Figures() const { return {}; }

  // Values that are valid but far outside what cranes have (crane/plausibility.h): warnings
  // before any work. The default judges the boom (BoomPlausibility at g = 9.81 m/s^2).
  virtual std::vector<PlausibilityNote> Plausibility() const;

  // The problem in a reviewer's words, for the report's first section: the crane, the load, the
  // sea state, the phases, the target and the limits, one row each {quantity, value with unit,
  // model-file key}. Empty (the default): the report shows the model file only.
  struct ProblemRow {
    std::string quantity, value, key;
  };
  virtual std::vector<ProblemRow> ProblemStatement() const { return {}; }

  // The crane drawn at row `row` of a recorded trajectory of one of its models (the report's
  // animation), the boom's elastic deflection magnified `magnify` times; empty (the default):
  // the kind draws nothing, or the trajectory lacks a channel it needs.
  virtual std::vector<SketchShape> Sketch(const Trajectory& /*trajectory*/, int /*row*/,
                                          double /*magnify*/) const {
    return {};
  }

  // The variant `variant` names ("" = the default); throws std::invalid_argument naming the
  // known variants when it is not one of them.
  std::string ResolveVariant(std::string_view variant) const;

  const CriteriaOverrides& overrides() const { return overrides_; }
  void set_overrides(CriteriaOverrides overrides) { overrides_ = std::move(overrides); }

 private:
  CriteriaOverrides overrides_;
};

}  // namespace rfekit::crane
