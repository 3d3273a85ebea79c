#pragma once
// The onshore boom crane of part I as a crane::CraneModel (docs/onshore-crane.md): one immutable
// model, built once from OnshoreCraneParams in one boom form and one drive variant:
//   rigid  q = [phi, alpha, x_N, y_N]                 rigid boom (m = 0)
//   modal  q = [phi, alpha, x_N, y_N, p_1..p_m]       floating-frame modal boom
//   full   q = [phi, alpha, x_N, y_N, phi_1..phi_n]   RFE joint-coordinate chain, exact in large
//                                                     rotations
// The state of every form is x = [q, q'] (alpha and alpha' are states in both drive variants; in
// the acceleration variant they are integrated from the prescribed alpha'' = u(t)). Built with the
// same RFE discretisation, the forms differ only by the modal truncation. The crane assembly
// (ropes, drum, load, deck) is written once against crane::PlanarBoomBody.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/boom.h"
#include "crane/crane_model.h"
#include "crane/onshore/onshore_params.h"
#include "crane/rope.h"
#include "crane/contact.h"
#include "crane/base_motion.h"
#include "crane/winch.h"

namespace rfekit::crane::onshore {

// The drive variants (paper section 4): the drum torque M(t) in units of the static holding
// torque m_N g r_b, or the drum angular acceleration alpha''(t) in rad/s^2.
inline constexpr const char* kTorqueVariant = "torque";
inline constexpr const char* kAccelerationVariant = "acceleration";

// The output channels, in the order of OnshoreCrane::Outputs() (crane/onshore/onshore_crane.cpp
// declares their names, units and meanings).
enum Output : int {
  kPhi, kPhiDot, kAlpha, kAlphaDot, kAlphaDdot, kXN, kYN, kXNDot, kYNDot, kXT, kYT, kYD, kYDDot,
  kRopeForce, kRopeElongation, kRopeElongationRate, kRopeStiffness, kRopeUnstretched,
  kElongationRatio, kRopeSpeed, kLuffingForce, kContactForce, kFrictionForce, kTorque,
  kTipDeflection, kDrivePower, kDeckPower, kRopeStiffnessPower, kOutputCount
};
// The energy channels.
enum Energy : int { kKinetic, kGravity, kBoomElastic, kLuffingRope, kHoistRope, kContact, kEnergyCount };

const ChannelTable& OutputChannels();
const ChannelTable& EnergyChannels();
// The drive channel of a variant: "torque" (m_N g r_b) or "acceleration" (rad/s^2).
ChannelTable DriveChannels(bool torque_variant);

// Static equilibrium found for the initial state.
struct InitialEquilibrium {
  double luffing_tension = 0.0;      // N, S_L at t_A
  double luffing_unstretched = 0.0;  // m, l_L0 (fixed for the whole run)
  double hoist_unstretched = 0.0;    // m, l_u0 = geometric rope length at t_A (just taut)
  double rope_stiffness = 0.0;       // N/m, k_r = EA / l_u0
  double tip_deflection = 0.0;       // m, transverse tip displacement in the boom frame
  int newton_iterations = 0;         // of the boom's static solve
  double residual = 0.0;             // N m, max |generalised force| at the solution
};

class OnshoreModel final : public CraneModel {
 public:
  // Builds the RFE boom (and its modal basis for the modal form), solves the static equilibrium
  // at phi0, and fixes every constant. Throws std::invalid_argument on invalid options or
  // parameters (the message names the field) and std::runtime_error when the static solve fails.
  OnshoreModel(const OnshoreCraneParams& params, const ModelOptions& options);

  // CraneModel
  std::string_view Kind() const override { return "onshore"; }
  const ModelOptions& Options() const override { return options_; }
  int Modes() const override { return boom_.Modes(); }
  int Elements() const override { return boom_.rfe.ElementCount(); }
  int Dof() const override;
  int StateSize() const override { return 2 * n_q_; }
  std::string StateName(int i) const override;
  const ChannelTable& Drives() const override { return drives_; }
  const ChannelTable& Outputs() const override { return OutputChannels(); }
  const ChannelTable& Energies() const override { return EnergyChannels(); }
  double StartTime() const override { return params_.lift.t_A; }
  const Eigen::VectorXd& InitialState() const override { return x0_; }
  // The initial state with 0.3 rad of rope wound in: the hoist rope taut, every force active.
  Eigen::VectorXd RepresentativeState() const override;
  double HighestFrequency() const override;
  double DefaultStep() const override { return params_.integration.dt; }
  double DefaultOutputStep() const override { return params_.integration.output_dt; }
  Eigen::VectorXd RetainedModeFrequencies() const override;
  const BoomModel* BoomData() const override { return &boom_; }
  std::unique_ptr<System> MakeSystem() const override;

  // The onshore crane's own.
  const OnshoreCraneParams& Params() const { return params_; }
  bool TorqueDriven() const { return parts_.winch.torque_driven; }
  int CoordinateCount() const { return n_q_; }   // entries of q
  std::vector<std::string> CoordinateNames() const;  // "phi", "alpha", "x_N", "y_N", "p_1".. / "phi_1"..
  const InitialEquilibrium& Equilibrium() const { return equilibrium_; }
  const BoomModel& Boom() const { return boom_; }
  // Highest natural frequency of the linearised boom (rad/s): omega_m (modal), the highest sde
  // frequency of the clamped RFE chain (full), 0 for rigid.
  double HighestBoomFrequency() const { return boom_.highest_frequency; }
  // Rope-load frequency sqrt(k_r / m_N) at t_A and contact frequency sqrt(k_c / m_N) (rad/s).
  double RopeFrequency() const;
  double ContactFrequency() const;
  // m_N g r_b (N m): the unit of the torque drive.
  double StaticTorque() const;

  // The constants the right-hand side uses (internal to the onshore kind).
  struct Parts {
    double g = 9.81;               // m/s^2
    double m_N = 0.0;              // kg
    TensionOnlyLink luffing;       // anchor P_L, k_L, b_L, l_L0
    HoistRope hoist;               // drum D, EA, beta_r, r_b, l_u0, l_u min
    Winch winch;
    Heave deck;                    // y_d(t)
    SurfaceContact contact;
    double drive_scale = 1.0;      // SI units per drive unit (m_N g r_b for the torque variant)
  };
  const Parts& parts() const { return parts_; }

 private:
  OnshoreCraneParams params_;
  ModelOptions options_;
  BoomModel boom_;
  ChannelTable drives_;
  Parts parts_;
  InitialEquilibrium equilibrium_;
  Eigen::VectorXd x0_;
  int n_q_ = 4;
};

}  // namespace rfekit::crane::onshore
