#pragma once
// The decision vector of a drive optimisation <-> one or several drive functions. The channels
// (e.g. "torque", or "gamma_ddot" and "theta_ddot") each have a NodalLayout; their decisions stack
// in the order added into the full decision. Linear equalities on the full decision (e.g. "drum at
// rest at t_B": alpha'(t_A) + integral alpha'' dt = 0, eq. 19; "end at a target angle": the double
// integral) are imposed exactly by solving each for one entry, so the optimiser works on the free
// entries only (FreeSize = FullSize - conditions; an addition of this project to the paper's
// method, docs/rfe-model.md sec. 8). The solved entries are not bounded by the optimiser:
// EliminatedBoundConstraints / EliminatedBoundValues give the state constraints that keep them
// within their channel's bounds.
//
// A constant model once set up: Expand, Reduce, Build and the bound values are const and allocate
// nothing once sized, so one parameterisation serves all threads (each with its own Workspace).

#include <Eigen/Dense>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "optim/drive_function.h"
#include "optim/nodal_layout.h"
#include "optim/problem.h"

namespace rfekit::optim {

class DriveParameterisation {
 public:
  // Most conditions (fixed capacity of the eliminated system, so that Expand does not allocate).
  static constexpr int kMaxConditions = 8;

  struct Channel {
    std::string name;  // e.g. "torque", "gamma_ddot"; non-empty, unique
    std::string unit;  // unit of its nodal values, e.g. "m_N g r_b", "rad/s^2"
    std::shared_ptr<const NodalLayout> layout;  // non-null, valid
    double lower = 0.0;                         // lower bound of every nodal value [unit], finite
    double upper = 1.0;  // upper bound of every nodal value [unit], finite, > lower
  };
  // A linear equality on the stacked full decision, imposed exactly by solving it for one entry.
  struct LinearCondition {
    std::string name;  // e.g. "drum at rest at t_B"; used in messages and constraint names
    Eigen::VectorXd coefficients;  // c, FullSize() finite entries
    double rhs = 0.0;              // c . full = rhs [unit of the condition], finite
    int eliminated = 0;            // index into the full decision solved from it
  };
  // Per-thread scratch of Build: one workspace per channel layout.
  struct Workspace {
    std::vector<std::unique_ptr<LayoutWorkspace>> layouts;
  };

  // Channels stack in the order added; the layout is cloned (the parameterisation keeps a private,
  // constant copy: channel(k).layout is that copy). Throws std::invalid_argument for a null or
  // invalid layout, an empty or repeated name or bad bounds, std::logic_error after the first
  // condition.
  void AddChannel(Channel channel);
  // After the channels. Throws std::invalid_argument for a coefficient vector of the wrong size or
  // not finite, an eliminated index out of range or already used, more than kMaxConditions
  // conditions, or a singular system of the eliminated entries (a zero pivot for one condition);
  // the parameterisation is then unchanged.
  void AddCondition(LinearCondition condition);

  int ChannelCount() const { return static_cast<int>(channels_.size()); }
  const Channel& channel(int k) const;
  int Offset(int k) const;  // offset of channel k in the full decision
  // Index of the channel called `name`; throws std::invalid_argument (listing the names) if none.
  int ChannelIndex(const std::string& name) const;
  int ConditionCount() const { return static_cast<int>(conditions_.size()); }
  const LinearCondition& condition(int j) const;
  int FullSize() const { return full_size_; }  // sum of the channels' DecisionSize
  int FreeSize() const { return full_size_ - ConditionCount(); }  // the optimiser's variables

  // Embeds a layout-level coefficient vector of channel k (e.g. its IntegralCoefficients) into a
  // FullSize row (zeros elsewhere).
  Eigen::VectorXd ChannelRow(int k,
                             const Eigen::Ref<const Eigen::VectorXd>& layout_coefficients) const;

  // Free (FreeSize) -> full (FullSize) decision with the eliminated entries solved so that every
  // condition holds; no allocation. One condition: x_e = (rhs - sum_{i != e} c_i x_i) / c_e, summed
  // in index order (bit-identical to LinearElimination::Expand). Several: the k x k system of the
  // eliminated entries, solved with the LU factorisation made in AddCondition.
  void Expand(const Eigen::Ref<const Eigen::VectorXd>& free,
              Eigen::Ref<Eigen::VectorXd> full) const;
  Eigen::VectorXd Expand(const Eigen::Ref<const Eigen::VectorXd>& free) const;
  // Full -> free: drops the eliminated entries (does not check the conditions).
  Eigen::VectorXd Reduce(const Eigen::Ref<const Eigen::VectorXd>& full) const;

  // One Variable per free entry, in full-index order: name "<channel>_<node>(t=<node time, 3
  // decimals>)", e.g. "torque_5(t=4.875)", the channel's bounds, scale 0 (= upper - lower).
  std::vector<Variable> FreeVariables() const;
  // Two inequalities per condition, in condition order: "<name>: upper" (g = x_e - upper) and
  // "<name>: lower" (g = lower - x_e), with the bounds of the channel of x_e, scale =
  // scale_fraction
  // * (upper - lower) (scale_fraction finite, > 0), tolerance 0 and the given weight (finite, >=
  // 0).
  std::vector<Constraint> EliminatedBoundConstraints(double scale_fraction, double weight) const;
  // Their values at a full decision into g (2 * ConditionCount() entries, same order); no
  // allocation.
  void EliminatedBoundValues(const Eigen::Ref<const Eigen::VectorXd>& full,
                             Eigen::Ref<Eigen::VectorXd> g) const;

  Workspace MakeWorkspace() const;
  // The drive functions (one per channel, in channel order) of a full decision into drives
  // (ChannelCount() entries), reusing their storage and *workspace: no allocation once sized.
  void Build(const Eigen::Ref<const Eigen::VectorXd>& full, Workspace* workspace,
             std::span<DriveFunction> drives) const;
  std::vector<DriveFunction> Build(const Eigen::Ref<const Eigen::VectorXd>& full) const;
  // Channel k's slice of a full decision (its layout's decision).
  Eigen::VectorXd ChannelDecision(int k, const Eigen::Ref<const Eigen::VectorXd>& full) const;

 private:
  using SmallMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConditions, kMaxConditions>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxConditions, 1>;

  void CheckChannel(int k, const char* method) const;
  void CheckFull(const Eigen::Ref<const Eigen::VectorXd>& full, const char* method) const;

  std::vector<Channel> channels_;
  std::vector<int> offsets_;  // per channel
  int full_size_ = 0;
  std::vector<LinearCondition> conditions_;
  std::vector<char> is_eliminated_;  // FullSize() flags
  std::vector<int> channel_of_;      // FullSize(): channel of each full entry
  // Several conditions: LU of D C_E, C_E(j, l) = coefficient of condition j at the entry eliminated
  // by condition l, D = diag(row_scale_) with row_scale_[j] = 1 / max_i |c_j[i]|.
  Eigen::FullPivLU<SmallMatrix> lu_;
  SmallVector row_scale_;
};

}  // namespace rfekit::optim
