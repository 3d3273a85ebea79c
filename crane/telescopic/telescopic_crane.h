#pragma once
// The telescopic truck crane slewing its load to a target with no residual sway (the paper's part
// II; docs/telescopic-crane.md) as a crane::CraneDefinition: its channels, its forms
// (TelescopicModel) and its drive problem — the three-phase slewing acceleration with the
// coasting phase at psi'' = 0 and the end conditions psi(T) = psi_T, psi'(T) = 0 eliminated
// exactly, or the three-phase slewing torque with them as constraints; the residual sway after T
// as the functional.

#include <memory>
#include <string>
#include <vector>

#include "crane/crane_definition.h"
#include "crane/parameter_table.h"
#include "crane/telescopic/telescopic_model.h"
#include "crane/telescopic/telescopic_params.h"
#include "optim/three_phase_layout.h"

namespace rfekit::crane::telescopic {

class TelescopicCrane final : public CraneDefinition {
 public:
  explicit TelescopicCrane(TelescopicParams params) : params_(std::move(params)) {}

  std::string_view Kind() const override { return "telescopic"; }
  std::string Title() const override {
    return "telescopic truck crane slewing its load to a target with no residual sway";
  }
  // "acceleration" (psi'' prescribed, the end conditions exact) and "torque" (the slewing torque
  // M, psi a coordinate, the end conditions as constraints).
  std::vector<std::string> Variants() const override { return {"acceleration", "torque"}; }
  // The rigid boom, the spatial modes turning with psi (the default, m = 3) and the full spatial
  // RFE chain (docs/telescopic-crane.md).
  std::vector<BoomForm> Forms() const override {
    return {BoomForm::kRigid, BoomForm::kModal, BoomForm::kFull};
  }
  const ChannelTable& Outputs() const override { return OutputChannels(); }
  ChannelTable Drives(std::string_view variant) const override;
  std::vector<NamedTime> Times() const override;
  const rfe::BeamSpec* Boom() const override { return nullptr; }
  std::unique_ptr<CraneModel> Build(const ModelOptions& options) const override;
  Criteria DefaultCriteria(std::string_view variant) const override;
  DriveProblem DefaultProblem(const CraneModel& model) const override;
  std::vector<FigureSpec> Figures() const override;
  std::vector<PlausibilityNote> Plausibility() const override;
  std::vector<ProblemRow> ProblemStatement() const override;
  std::vector<SketchShape> Sketch(const Trajectory& trajectory, int row,
                                  double magnify) const override;

  const TelescopicParams& Params() const { return params_; }
  // The slew's nodes: start-up [0, t_R] in n1, the coasting [t_R, t_H], braking [t_H, T] in n2.
  optim::ThreePhaseLayout Layout() const;
  // The naive trapezoid: nodal psi'' = a before t_R, 0 at t_R and t_H, -b after t_H, with a and b
  // such that psi(T) = psi_T and psi'(T) = 0 (a = b when the two phases mirror each other).
  Eigen::VectorXd NaiveTrapezoid() const;
  // The torque variant's start: the naive trapezoid's pattern in torque (M_a at the start-up
  // nodes before t_R, 0 coasting, -M_b at the braking nodes after t_H) with (M_a, M_b) such that
  // the rigid crane in the torque variant ends at psi_T at rest (psi'(T) = 0). Throws
  // std::runtime_error if a rigid run fails.
  Eigen::VectorXd NaiveTorque() const;

 private:
  TelescopicParams params_;
};

// Reads a telescopic crane from a model file's root table (docs/model-files.md: [crane],
// [slewing], [rope], [load], [motion], [integration]); `boom` is the file's [boom] (absent: the
// default four-section boom).
std::unique_ptr<CraneDefinition> LoadTelescopicCrane(const ParameterTable& root,
                                                     const rfe::BeamSpec* boom);
const std::vector<std::string>& TelescopicTables();

}  // namespace rfekit::crane::telescopic
