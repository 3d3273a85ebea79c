#pragma once
// The onshore boom crane lifting a load off a heaving ship deck (the paper's part I;
// docs/onshore-crane.md) as a crane::CraneDefinition: its parameters, its channels, its forms
// (OnshoreModel) and the drive problem of the paper's section 4 — the three-phase lift, the
// functional (17) and the constraints (18)-(20).

#include <memory>
#include <string>
#include <vector>

#include "crane/crane_definition.h"
#include "crane/onshore/onshore_model.h"
#include "crane/onshore/onshore_params.h"
#include "crane/parameter_table.h"

namespace rfekit::crane::onshore {

class OnshoreCrane final : public CraneDefinition {
 public:
  explicit OnshoreCrane(OnshoreCraneParams params) : params_(std::move(params)) {}

  std::string_view Kind() const override { return "onshore"; }
  std::string Title() const override {
    return "onshore boom crane lifting a load off a heaving ship deck";
  }
  std::vector<std::string> Variants() const override {
    return {kTorqueVariant, kAccelerationVariant};
  }
  const ChannelTable& Outputs() const override { return OutputChannels(); }
  ChannelTable Drives(std::string_view variant) const override;
  std::vector<NamedTime> Times() const override;
  const rfe::BeamSpec* Boom() const override { return &params_.boom; }
  std::unique_ptr<CraneModel> Build(const ModelOptions& options) const override;
  Criteria DefaultCriteria(std::string_view variant) const override;
  DriveProblem DefaultProblem(const CraneModel& model) const override;
  std::vector<ComparedOutput> ComparedOutputs() const override;
  std::string LinearisationVariant() const override;
  std::vector<FigureSpec> Figures() const override;
  std::vector<PlausibilityNote> Plausibility() const override;
  std::vector<ProblemRow> ProblemStatement() const override;
  std::vector<SketchShape> Sketch(const Trajectory& trajectory, int row,
                                  double magnify) const override;
  std::optional<OperatingPoint> LinearisationPoint(const CraneModel& model) const override;

  const OnshoreCraneParams& Params() const { return params_; }

 private:
  OnshoreCraneParams params_;
};

// The three-phase layout of the lift (start-up, steady, braking nodes; the variant's
// interpolation, zero slope at both ends).
optim::ThreePhaseLayout LiftLayout(const OnshoreCraneParams& params, bool torque_variant);
// The model's initial drive as the full nodal decision (n1 + n2 + 1 values in the drive's unit):
// [drive.torque] initial, [drive.acceleration] initial, or the naive trapezoid (constant drum
// acceleration up to `rope_speed`, coast, constant deceleration to rest at t_B). No simulation.
// Throws std::invalid_argument when the model's list has the wrong length.
Eigen::VectorXd InitialDecision(const OnshoreCraneParams& params, bool torque_variant);

// Reads an onshore crane from a model file's root table (the tables of docs/model-files.md:
// [crane], [luffing_rope], [winch], [hoist_rope], [load], [deck], [lift], [drive.torque],
// [drive.acceleration], [integration]); `boom` is the [boom] table already read (absent: the
// default boom). Every problem is reported through the table (file, line, column, key).
std::unique_ptr<CraneDefinition> LoadOnshoreCrane(const ParameterTable& root,
                                                  const rfe::BeamSpec* boom);
// The root tables an onshore model file may have besides the common ones.
const std::vector<std::string>& OnshoreTables();

}  // namespace rfekit::crane::onshore
