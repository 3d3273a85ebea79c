#pragma once
// The telescopic truck crane (docs/telescopic-crane.md) as a crane::CraneModel. The upper
// structure turns by the slewing angle psi about the vertical axis z; the boom, clamped at its
// foot A at the fixed luffing angle theta, turns with it; the load hangs from the tip sheave T on
// a hoist rope of fixed unstretched length l_u and swings in space.
//
// Drive, variant "acceleration" (the default): the slewing acceleration psi'' prescribed by a
// drive function on [0, T], zero after T. psi and psi' are then known functions of time (the
// drive's integrals, exact), so they are not states.
// Drive, variant "torque": the slewing torque M on [0, T] turns the upper structure (J_s, b_s)
// with the boom against the rope's pull; psi is a coordinate, the first of each half of the state
// (x = [psi, ..., psi', ...], the form's states below in between). After T the slewing brake
// holds the upper structure at psi(T) (psi' = 0 from T on; the end condition |psi'(T)| <=
// rate_tolerance keeps that step small).
// Forms:
//   rigid (m = 0): the tip is r_T(t) = R_z(psi(t)) (A + L e_b), e_b = (cos theta, 0, sin theta);
//     the state is the load's alone, x = [x_N, y_N, z_N, x_N', y_N', z_N'] (inertial frame {0},
//     z up, origin on the slewing axis).
//   full: the boom is the spatial RFE chain (rfe::SpatialChainOf of rfe::SpatialRfeModel, n sdes
//     with three rotational springs each), its foot piece prescribed by the slew (body 0 at
//     R_z(psi) R_luff, docs/telescopic-crane.md "The full RFE form"); the state is
//     x = [phi (3n), r_N (3), phi' (3n), r_N' (3)], phi per sde [torsion, lateral, luffing].
//   modal (m >= 1): the boom as m spatial modes of the clamped chain in the turning frame {U}
//     (modal::SlewingModalBasis: centrifugal, Euler and Coriolis terms, gravity's and the rope's
//     geometric stiffness; docs/telescopic-crane.md "The modal form"); the state is
//     x = [p (m), r_N (3), p' (m), r_N' (3)].

#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "crane/crane_model.h"
#include "crane/telescopic/telescopic_params.h"
#include "modal/spatial_modes.h"
#include "rfe/spatial_chain.h"
#include "rfe/spatial_rfe_model.h"

namespace rfekit::crane::telescopic {

// The output channels, in the order of OutputChannels().
enum Output : int {
  kPsi, kPsiDot, kPsiDdot, kXN, kYN, kZN, kXNDot, kYNDot, kZNDot, kXT, kYT, kZT, kSway, kSwing,
  kRopeForce, kRopeElongation, kResidualEnergy, kSheavePower, kDissipation, kTipLateral,
  kSlewTorque, kSlewPower, kAngularMomentum, kOutputCount
};
enum Energy : int { kKinetic, kGravity, kRope, kBoomElastic, kEnergyCount };

const ChannelTable& OutputChannels();
const ChannelTable& EnergyChannels();
// The drive of a variant: "psi" (psi'', rad/s^2) for "acceleration", "torque" (M, N m) for
// "torque". Throws std::invalid_argument for another variant.
const ChannelTable& DriveChannels(std::string_view variant = "acceleration");

// The boom's geometry in the upper structure's frame {U} at psi = 0: the undeformed tip
// r_T(0) = A + L e_b.
Eigen::Vector3d TipAtZero(const TelescopicParams& params);
// R_luff: the rotation that takes the chain's body axes to {U} for the undeformed boom: body x to
// e_b = (cos theta, 0, sin theta), body y to the luffing plane's normal (-sin theta, 0, cos theta),
// so body z = x cross y = (0, -1, 0) (a proper rotation, R_y(-theta)).
Eigen::Matrix3d LuffingRotation(const TelescopicParams& params);

class TelescopicModel final : public CraneModel {
 public:
  // Throws std::invalid_argument on invalid options (an unknown variant, more modes than 3 per
  // sde) or parameters (naming the field); std::runtime_error when the full form's static
  // deflection at t = 0 does not converge or an eigen-solver fails.
  TelescopicModel(const TelescopicParams& params, const ModelOptions& options);

  std::string_view Kind() const override { return "telescopic"; }
  const ModelOptions& Options() const override { return options_; }
  int Modes() const override {
    return IsFull() ? Elements() : IsModal() ? static_cast<int>(modal_->modes.omega.size()) : 0;
  }
  int Elements() const override {
    return beam_ != nullptr ? beam_->ElementCount() : params_.boom.elements;
  }
  // The load's 3, plus 3 rotations per sde on the full form or the m modal coordinates, plus psi
  // in the torque variant.
  int Dof() const override { return SlewDofs() + 3 + static_cast<int>(phi0_.size()); }
  int StateSize() const override { return 2 * Dof(); }
  std::string StateName(int i) const override;
  const ChannelTable& Drives() const override { return DriveChannels(options_.variant); }
  const ChannelTable& Outputs() const override { return OutputChannels(); }
  const ChannelTable& Energies() const override { return EnergyChannels(); }
  double StartTime() const override { return 0.0; }
  const Eigen::VectorXd& InitialState() const override { return x0_; }
  // rad/s: the rope's bounce; on the full (modal) form the largest of it and the linearised
  // chain's highest natural frequency (of the modes kept), foot clamped.
  double HighestFrequency() const override { return highest_frequency_; }
  double DefaultStep() const override { return params_.integration.dt; }
  double DefaultOutputStep() const override { return params_.integration.output_dt; }
  std::unique_ptr<System> MakeSystem() const override;

  const TelescopicParams& Params() const { return params_; }
  // The torque variant: psi is the state's first coordinate (1 slewing dof), else 0.
  bool TorqueDriven() const { return torque_driven_; }
  int SlewDofs() const { return torque_driven_ ? 1 : 0; }
  // kg m^2: the undeformed boom's moment of inertia about the slewing axis, I_b (the line integral
  // of its masses; the rfe chain's at q = 0 is the same at any division).
  double BoomSlewInertia() const { return boom_slew_inertia_; }
  double RopeStiffness() const { return rope_stiffness_; }  // N/m, k_r = EA / l_u
  double StaticStretch() const;                             // m, m_N g / k_r
  double RopeFrequency() const;                             // rad/s, sqrt(k_r / m_N)
  // Where the load hangs at rest below the tip when the crane stands at psi (m): the initial rest
  // turned by psi about z (on the full form the static deflection turns with the upper structure).
  Eigen::Vector3d EquilibriumAt(double psi) const;
  // The tip at rest at psi = 0 (m): TipAtZero on the rigid boom, the statically deflected tip on
  // the full form.
  const Eigen::Vector3d& TipAtRest() const { return tip_at_rest_; }

  // The full form's boom (null on the rigid form; the modal form has the beam and the chain its
  // constants came from): the spatial RFE beam, its chain, and the static deflection phi (3n,
  // rad; on the modal form p, m) at t = 0 with its Newton iterations (0 on the modal form: a
  // linear solve).
  bool IsFull() const { return chain_ != nullptr && modal_ == nullptr; }
  bool IsModal() const { return modal_ != nullptr; }
  const modal::SlewingModalBasis* Modal() const { return modal_.get(); }
  const rfe::SpatialRfeModel* Beam() const { return beam_.get(); }
  const rfe::SpatialChain* Chain() const { return chain_.get(); }
  const Eigen::VectorXd& StaticDeflection() const { return phi0_; }
  int StaticIterations() const { return static_iterations_; }
  // The mechanical energy of the load (kinetic, gravity, rope strain) at rest at psi_T: the zero
  // of the residual energy (J).
  double EquilibriumEnergy() const { return equilibrium_energy_; }

 private:
  void BuildFullBoom();   // the full form: beam, chain, static deflection, tip at rest
  void BuildModalBoom();  // the modal form: beam, chain, modes, constants, static p, tip at rest
  void ComputeBoomSlewInertia();  // I_b

  TelescopicParams params_;
  ModelOptions options_;
  bool torque_driven_ = false;
  double rope_stiffness_ = 0.0;
  double boom_slew_inertia_ = 0.0;
  double equilibrium_energy_ = 0.0;
  double highest_frequency_ = 0.0;
  Eigen::Vector3d tip_at_rest_ = Eigen::Vector3d::Zero();
  std::shared_ptr<const rfe::SpatialRfeModel> beam_;
  std::shared_ptr<const rfe::SpatialChain> chain_;
  std::shared_ptr<const modal::SlewingModalBasis> modal_;
  Eigen::VectorXd phi0_;
  int static_iterations_ = 0;
  Eigen::VectorXd x0_;
};

}  // namespace rfekit::crane::telescopic
