#pragma once
// The telescopic truck crane (docs/telescopic-crane.md) as a crane::CraneModel. The upper
// structure turns by the slewing angle psi about the vertical axis z; the boom, clamped at its
// foot A at the fixed luffing angle theta, turns with it; the load hangs from the tip sheave T on
// a hoist rope of fixed unstretched length l_u and swings in space.
//
// Drive (variant "acceleration"): the slewing acceleration psi'' prescribed by a drive function
// on [0, T], zero after T. psi and psi' are then known functions of time (the drive's integrals,
// exact), so the state is the load's alone:
//   x = [x_N, y_N, z_N, x_N', y_N', z_N']   (inertial frame {0}, z up, origin on the slewing axis)
// Forms: the rigid boom (m = 0), whose tip is r_T(t) = R_z(psi(t)) (A + L e_b),
// e_b = (cos theta, 0, sin theta). The spatial modal and full RFE forms need the spatial RFE boom
// and are not built yet (Build rejects them, naming the form).

#include <memory>
#include <string>

#include <Eigen/Core>

#include "crane/crane_model.h"
#include "crane/telescopic/telescopic_params.h"

namespace rfekit::crane::telescopic {

// The output channels, in the order of OutputChannels().
enum Output : int {
  kPsi, kPsiDot, kPsiDdot, kXN, kYN, kZN, kXNDot, kYNDot, kZNDot, kXT, kYT, kZT, kSway, kSwing,
  kRopeForce, kRopeElongation, kResidualEnergy, kSheavePower, kDissipation, kTipLateral,
  kOutputCount
};
enum Energy : int { kKinetic, kGravity, kRope, kEnergyCount };

const ChannelTable& OutputChannels();
const ChannelTable& EnergyChannels();
const ChannelTable& DriveChannels();  // psi'' (rad/s^2)

// The boom's geometry in the upper structure's frame {U} at psi = 0: the tip r_T(0) = A + L e_b.
Eigen::Vector3d TipAtZero(const TelescopicParams& params);

class TelescopicModel final : public CraneModel {
 public:
  // Throws std::invalid_argument on invalid options (a form other than rigid, an unknown
  // variant) or parameters (naming the field).
  TelescopicModel(const TelescopicParams& params, const ModelOptions& options);

  std::string_view Kind() const override { return "telescopic"; }
  const ModelOptions& Options() const override { return options_; }
  int Modes() const override { return 0; }
  int Elements() const override { return params_.boom.elements; }
  int Dof() const override { return 3; }  // the load
  int StateSize() const override { return 6; }
  std::string StateName(int i) const override;
  const ChannelTable& Drives() const override { return DriveChannels(); }
  const ChannelTable& Outputs() const override { return OutputChannels(); }
  const ChannelTable& Energies() const override { return EnergyChannels(); }
  double StartTime() const override { return 0.0; }
  const Eigen::VectorXd& InitialState() const override { return x0_; }
  double HighestFrequency() const override { return RopeFrequency(); }
  double DefaultStep() const override { return params_.integration.dt; }
  double DefaultOutputStep() const override { return params_.integration.output_dt; }
  std::unique_ptr<System> MakeSystem() const override;

  const TelescopicParams& Params() const { return params_; }
  double RopeStiffness() const { return rope_stiffness_; }  // N/m, k_r = EA / l_u
  double StaticStretch() const;                             // m, m_N g / k_r
  double RopeFrequency() const;                             // rad/s, sqrt(k_r / m_N)
  // Where the load hangs at rest below the tip when the crane stands at psi (m).
  Eigen::Vector3d EquilibriumAt(double psi) const;
  // The mechanical energy of the load (kinetic, gravity, rope strain) at rest at psi_T: the zero
  // of the residual energy (J).
  double EquilibriumEnergy() const { return equilibrium_energy_; }

 private:
  TelescopicParams params_;
  ModelOptions options_;
  double rope_stiffness_ = 0.0;
  double equilibrium_energy_ = 0.0;
  Eigen::VectorXd x0_;
};

}  // namespace rfekit::crane::telescopic
