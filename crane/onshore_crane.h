#pragma once
// The onshore boom crane of part I (DESIGN.md 5.1, MODELS.md 4.2-4.3; equations in
// docs/onshore-crane.md): one immutable model object, built once from OnshoreCraneParams, in one
// of three forms behind one interface:
//   kRigid  q = [phi, alpha, x_N, y_N]                       rigid boom (m = 0)
//   kModal  q = [phi, alpha, x_N, y_N, p_1..p_m]             floating-frame modal boom (MODELS 3.2)
//   kFull   q = [phi, alpha, x_N, y_N, phi_1..phi_n]         RFE joint-coordinate chain (MODELS 2.4),
//                                                            exact in large rotations
// The state of every form is x = [q, q'] (so alpha and alpha' are states in both drive variants;
// in the acceleration variant they are integrated from the prescribed alpha'' = u(t)).
// Built with the same RFE discretisation, the forms differ only by the modal truncation.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/drive.h"
#include "crane/onshore_params.h"
#include "crane/onshore_system.h"
#include "modal/modal_basis.h"
#include "rfe/rfe_model.h"

namespace rfekit::crane {

enum class BoomForm { kRigid, kModal, kFull };
enum class DriveVariant {
  kTorque,        // variant 1: the drive is the drum torque M(t), N m
  kAcceleration,  // variant 2: the drive is the drum angular acceleration alpha''(t), rad/s^2
};

const char* ToString(BoomForm form);        // "rigid", "modal", "full"
const char* ToString(DriveVariant variant);  // "torque", "acceleration"

struct OnshoreCraneOptions {
  BoomForm form = BoomForm::kModal;
  int modes = 3;          // m for kModal (>= 1, <= elements); ignored otherwise
  DriveVariant variant = DriveVariant::kTorque;
  int elements = 0;       // > 0 overrides params.boom.elements (primary division of the boom)

  // True when valid; otherwise false and a message naming the field, its value and the rule.
  bool IsValid(std::string* error) const;
};

// Static equilibrium found for the initial state (MODELS.md 4.3).
struct InitialEquilibrium {
  double luffing_tension = 0.0;         // N, S_L at t_A
  double luffing_unstretched = 0.0;     // m, l_L0 (fixed for the whole run)
  double hoist_unstretched = 0.0;       // m, l_u0 = geometric rope length at t_A (just taut)
  double rope_stiffness = 0.0;          // N/m, k_r = EA / l_u0
  double tip_deflection = 0.0;          // m, transverse tip displacement in the boom frame
  int newton_iterations = 0;            // of the boom's static solve
  double residual = 0.0;                // N m, max |generalised force| at the solution
};

class OnshoreCrane {
 public:
  // Builds the RFE boom (and its modal basis for kModal), solves the static equilibrium at
  // phi0, and fixes every constant. Throws std::invalid_argument on invalid options/parameters
  // (message names the field) and std::runtime_error when the static solve fails.
  OnshoreCrane(const OnshoreCraneParams& params, const OnshoreCraneOptions& options);
  ~OnshoreCrane();
  OnshoreCrane(OnshoreCrane&&) noexcept;
  OnshoreCrane& operator=(OnshoreCrane&&) noexcept;
  OnshoreCrane(const OnshoreCrane&) = delete;
  OnshoreCrane& operator=(const OnshoreCrane&) = delete;

  const OnshoreCraneParams& Params() const;
  const OnshoreCraneOptions& Options() const;
  // Mechanical degrees of freedom: 4 + m (4 + n for kFull) in the torque variant, one fewer in
  // the acceleration variant (alpha is prescribed there).
  int Dof() const;
  int CoordinateCount() const;  // entries of q (= 4 + m or 4 + n in both variants)
  int StateSize() const;        // 2 CoordinateCount()
  int Modes() const;            // m (0 for kRigid, n for kFull)
  int Elements() const;         // n, sdes of the RFE boom (also for kRigid and kModal)
  std::vector<std::string> CoordinateNames() const;  // "phi", "alpha", "x_N", "y_N", "p_1".. / "phi_1"..
  std::string StateName(int i) const;                // coordinate names, then "<name>_dot"
  const Eigen::VectorXd& InitialState() const;       // x(t_A) = [q0, q0'] from MODELS.md 4.3
  const InitialEquilibrium& Equilibrium() const;
  // Highest natural frequency of the linearised boom (rad/s): omega_m (kModal), the highest sde
  // frequency of the clamped RFE chain (kFull), 0 for kRigid. Used for the RK4 stability warning.
  double HighestBoomFrequency() const;
  // Rope-load frequency sqrt(k_r / m_N) at t_A (rad/s) and contact frequency sqrt(k_c / m_N).
  double RopeFrequency() const;
  double ContactFrequency() const;

  // The RFE boom model (every form) and the modal basis used by the reduced form (modes = 0 for
  // kRigid and kFull): omega_k, h, d, psi_T, C_p of MODELS.md 3.1-3.2.
  const rfe::RfeModel& BoomModel() const;
  const modal::ModalBasis& Basis() const;

  // A fresh right-hand side bound to `drive` (which must outlive it); one per thread.
  std::unique_ptr<OnshoreSystem> MakeSystem(const Drive& drive) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace rfekit::crane
