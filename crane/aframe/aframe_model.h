#pragma once
// The A-frame offshore crane (docs/aframe-crane.md) as a crane::CraneModel: one immutable model
// in one boom form, with
//   q = [gamma, alpha, x_N, z_N, deformation]   (rigid: none; modal: p_1..p_m; full: phi_1..phi_n)
// and x = [q, q']. The A-frame's angle gamma (from the vessel's vertical, positive astern) and
// the drum angle alpha (alpha > 0 winds in) are prescribed by the two drives, gamma'' and
// alpha'', and integrated as states; the load (x_N, z_N) and the A-frame's deformation are the
// mechanical unknowns. The vessel heaves and pitches (crane::VesselMotion): the A-frame's hinge,
// the winch and the rope's departure point move with it.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/aframe/aframe_params.h"
#include "crane/base_motion.h"
#include "crane/boom.h"
#include "crane/crane_model.h"
#include "crane/rope.h"
#include "crane/winch.h"

namespace rfekit::crane::aframe {

// The output channels, in the order of OutputChannels().
enum Output : int {
  kGamma, kGammaDot, kGammaDdot, kAlpha, kAlphaDot, kAlphaDdot, kRopeSpeed, kXN, kZN, kXNDot,
  kZNDot, kDxN, kDzN, kDisplacement, kXS, kZS, kZV, kThetaV, kRopeForce, kRopeElongation,
  kRopeUnstretched, kTorque, kFrameMoment, kTipDeflection, kOutputCount
};
enum Energy : int { kKinetic, kGravity, kBoomElastic, kRope, kEnergyCount };

const ChannelTable& OutputChannels();
const ChannelTable& EnergyChannels();
// The drive channels: gamma'' and alpha'' (rad/s^2), and with free initial rates gamma'(0) and
// alpha'(0) (rad/s, constant functions).
ChannelTable DriveChannels(bool free_initial_rates);

// The state at t = 0.
struct InitialEquilibrium {
  Eigen::Vector2d sheave = Eigen::Vector2d::Zero();  // m, S (the A-frame's top)
  Eigen::Vector2d drum = Eigen::Vector2d::Zero();    // m, W
  Eigen::Vector2d load = Eigen::Vector2d::Zero();    // m, r_N(0)
  double rope_unstretched = 0.0;  // m, l_u0 = |S - W| + the free length
  double rope_stiffness = 0.0;    // N/m, k_r = EA / l_u0
  double tip_deflection = 0.0;    // m, the A-frame's static deflection at its top
  int newton_iterations = 0;
};

class AFrameModel final : public CraneModel {
 public:
  // Throws std::invalid_argument on invalid options or parameters (naming the field) and
  // std::runtime_error when the static deflection does not converge.
  AFrameModel(const AFrameParams& params, const ModelOptions& options);

  std::string_view Kind() const override { return "aframe"; }
  const ModelOptions& Options() const override { return options_; }
  int Modes() const override { return boom_.Modes(); }
  int Elements() const override { return boom_.rfe.ElementCount(); }
  int Dof() const override { return 2 + boom_.DeformationCount(); }  // the load and the boom
  int StateSize() const override { return 2 * n_q_; }
  std::string StateName(int i) const override;
  const ChannelTable& Drives() const override { return drives_; }
  const ChannelTable& Outputs() const override { return OutputChannels(); }
  const ChannelTable& Energies() const override { return EnergyChannels(); }
  double StartTime() const override { return 0.0; }
  const Eigen::VectorXd& InitialState() const override { return x0_; }
  double HighestFrequency() const override;
  double DefaultStep() const override { return params_.integration.dt; }
  double DefaultOutputStep() const override { return params_.integration.output_dt; }
  Eigen::VectorXd RetainedModeFrequencies() const override;
  const BoomModel* BoomData() const override { return &boom_; }
  std::unique_ptr<System> MakeSystem() const override;

  const AFrameParams& Params() const { return params_; }
  int CoordinateCount() const { return n_q_; }
  const InitialEquilibrium& Equilibrium() const { return equilibrium_; }
  const BoomModel& Boom() const { return boom_; }
  double StaticTorque() const;  // N m, m_N g r_b
  double RopeFrequency() const;  // rad/s, sqrt(k_r / m_N) at t = 0

  // The constants of the right-hand side (internal to the kind).
  struct Parts {
    double g = 9.81;
    double m_N = 0.0, drag = 0.0;
    VesselMotion vessel;
    Eigen::Vector2d hinge = Eigen::Vector2d::Zero();  // vessel frame
    Eigen::Vector2d drum = Eigen::Vector2d::Zero();   // vessel frame
    HoistRope rope;
    Winch winch;  // prescribed: the torque it needs is an output
    bool free_rates = false;
  };
  const Parts& parts() const { return parts_; }

 private:
  AFrameParams params_;
  ModelOptions options_;
  BoomModel boom_;
  ChannelTable drives_;
  Parts parts_;
  InitialEquilibrium equilibrium_;
  Eigen::VectorXd x0_;
  int n_q_ = 4;
};

// The boom frame's angle from the crane's x axis for the A-frame angle gamma on a vessel pitched
// by theta_v: pi/2 + theta_v - gamma (gamma from the vessel's vertical, positive astern).
inline double FrameAngle(double theta_v, double gamma) {
  return 0.5 * std::numbers::pi + theta_v - gamma;
}

}  // namespace rfekit::crane::aframe
