#pragma once
// The A-frame offshore crane holding its load still while the vessel heaves and pitches (the
// paper's part II; docs/aframe-crane.md) as a crane::CraneDefinition: its channels, its forms
// (AFrameModel) and its drive problem — both drives, gamma'' and alpha'', optimised at once on
// uniform nodes; the load's largest distance from where it started as the functional.

#include <memory>
#include <string>
#include <vector>

#include "crane/aframe/aframe_model.h"
#include "crane/aframe/aframe_params.h"
#include "crane/crane_definition.h"
#include "crane/parameter_table.h"

namespace rfekit::crane::aframe {

class AFrameCrane final : public CraneDefinition {
 public:
  explicit AFrameCrane(AFrameParams params) : params_(std::move(params)) {}

  std::string_view Kind() const override { return "aframe"; }
  std::string Title() const override {
    return "A-frame offshore crane holding its load still while the vessel heaves and pitches";
  }
  std::vector<std::string> Variants() const override { return {"acceleration"}; }
  const ChannelTable& Outputs() const override { return OutputChannels(); }
  ChannelTable Drives(std::string_view variant) const override;
  std::vector<NamedTime> Times() const override;
  const rfe::BeamSpec* Boom() const override { return &params_.boom; }
  std::unique_ptr<CraneModel> Build(const ModelOptions& options) const override;
  Criteria DefaultCriteria(std::string_view variant) const override;
  DriveProblem DefaultProblem(const CraneModel& model) const override;
  std::vector<ComparedOutput> ComparedOutputs() const override;
  std::vector<FigureSpec> Figures() const override;
  std::vector<PlausibilityNote> Plausibility() const override;
  std::vector<ProblemRow> ProblemStatement() const override;
  std::vector<SketchShape> Sketch(const Trajectory& trajectory, int row,
                                  double magnify) const override;

  const AFrameParams& Params() const { return params_; }

 private:
  AFrameParams params_;
};

// Reads an A-frame crane from a model file's root table (docs/model-files.md: [crane], [vessel],
// [aframe], [winch], [rope], [load], [motion], [integration]); `boom` is the file's [boom] (absent:
// the default A-frame beam).
std::unique_ptr<CraneDefinition> LoadAFrameCrane(const ParameterTable& root,
                                                 const rfe::BeamSpec* boom);
const std::vector<std::string>& AFrameTables();

}  // namespace rfekit::crane::aframe
