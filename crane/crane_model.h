#pragma once
// The two central interfaces every crane kind implements (docs/architecture.md):
//
//   CraneModel  constant: a crane of one kind built in one boom form (rigid, modal m, full RFE)
//               and one drive variant, with its channel tables and its initial state. Built once,
//               shared read-only by every thread (Pinocchio's Model).
//   System      what a thread integrates (Pinocchio's Data): the right-hand side x' = f(t, x) as
//               an rfe::OdeSystem, bound to the drive functions, plus the outputs and energies of
//               a state. Made by CraneModel::MakeSystem(), one per thread; owns its workspace,
//               allocates nothing after construction.
//
// Reduced and full forms of one kind share the channel tables, so a drive found on the reduced
// model replays on the full one and the two are compared channel by channel (the paper's
// two-model approach) without any code that knows the kind.

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "crane/channel.h"
#include "optim/drive_function.h"
#include "rfe/dynamic_system.h"

namespace rfekit::crane {

struct BoomModel;  // crane/boom.h

// The boom in the crane: rigid (m = 0), floating-frame modal (m clamped modes), or the full RFE
// chain (every sde, exact in large rotations).
enum class BoomForm { kRigid, kModal, kFull };
const char* ToString(BoomForm form);  // "rigid", "modal", "full"

struct ModelOptions {
  BoomForm form = BoomForm::kModal;
  int modes = 3;         // m for kModal, >= 1 and <= the boom's elements; ignored otherwise
  int elements = 0;      // > 0 overrides the model file's boom.elements (primary division)
  std::string variant{};  // drive variant of the kind (e.g. "torque"); empty = the kind's default

  // True when valid; otherwise false and a message naming the field, its value and the rule.
  bool IsValid(std::string* error) const;
};

// "rigid", "modal-3", "full-20": the name of a form in reports and summaries.
std::string FormName(BoomForm form, int modes, int elements);

class System : public rfe::OdeSystem {
 public:
  // Binds the drive functions, one per drive channel of the model in table order, each in its
  // channel's unit. They must outlive the system (or the next SetDrives); cheap, for reuse
  // across optimiser candidates. Until the first call every drive is 0.
  virtual void SetDrives(std::span<const optim::DriveFunction> drives) = 0;
  // The output channels at (t, x) into `values` (CraneModel::Outputs().size() entries). Returns
  // false when the state is outside the model's domain (e.g. a rope wound up completely). No
  // allocation.
  virtual bool Outputs(double t, Eigen::Ref<const Eigen::VectorXd> x,
                       Eigen::Ref<Eigen::VectorXd> values) = 0;
  // The energy channels (J) at (t, x) into `values` (CraneModel::Energies().size() entries);
  // the mechanical energy is their sum.
  virtual void Energies(double t, Eigen::Ref<const Eigen::VectorXd> x,
                        Eigen::Ref<Eigen::VectorXd> values) = 0;
  // The state a run starts from (StateSize() entries), after SetDrives: the model's
  // InitialState() unless the drives set part of it (e.g. initial drive rates that an
  // optimisation chooses). No allocation.
  virtual void StartState(Eigen::Ref<Eigen::VectorXd> x) = 0;
  // What leaving the domain means for this model (when Outputs or Derivative returned false),
  // e.g. "the hoist rope was wound up completely (l_u <= 0)".
  virtual std::string DomainMessage() const { return "the state left the model's domain"; }
};

class CraneModel {
 public:
  virtual ~CraneModel() = default;

  virtual std::string_view Kind() const = 0;      // "onshore", ...
  virtual const ModelOptions& Options() const = 0;  // as built (variant resolved, never empty)
  BoomForm Form() const { return Options().form; }
  const std::string& Variant() const { return Options().variant; }
  virtual int Modes() const = 0;     // m: 0 rigid, the modes kept (modal), n (full)
  virtual int Elements() const = 0;  // n sdes of the RFE boom behind every form (0: no boom)
  std::string Name() const { return FormName(Form(), Modes(), Elements()); }

  virtual int Dof() const = 0;        // mechanical degrees of freedom (prescribed ones excluded)
  virtual int StateSize() const = 0;  // entries of x
  virtual std::string StateName(int i) const = 0;  // "phi", "alpha_dot", ...

  virtual const ChannelTable& Drives() const = 0;    // what SetDrives takes, in order
  virtual const ChannelTable& Outputs() const = 0;   // what Outputs writes, in order
  virtual const ChannelTable& Energies() const = 0;  // what Energies writes, in order

  virtual double StartTime() const = 0;                   // s, time of the initial state
  virtual const Eigen::VectorXd& InitialState() const = 0;
  // A state at which every force of the model is active (e.g. ropes taut): where benchmarks
  // time the right-hand side and stability limits are probed.
  virtual Eigen::VectorXd RepresentativeState() const { return InitialState(); }

  // Largest natural frequency (rad/s) of the model's fast parts (boom, ropes, contacts) for the
  // RK4 stability check h omega <= 2.78; 0 when unknown.
  virtual double HighestFrequency() const = 0;
  virtual double DefaultStep() const = 0;        // s, RK4 step of the reduced forms
  virtual double DefaultOutputStep() const = 0;  // s, trajectory row interval
  // Clamped natural frequencies of the boom modes the model keeps (rad/s, ascending); empty for
  // a rigid boom, for the full form and for kinds without a boom.
  virtual Eigen::VectorXd RetainedModeFrequencies() const { return {}; }
  // The RFE boom and its modal basis behind this form (reduction studies compare them); null for
  // kinds without a boom.
  virtual const BoomModel* BoomData() const { return nullptr; }

  virtual std::unique_ptr<System> MakeSystem() const = 0;
};

}  // namespace rfekit::crane
