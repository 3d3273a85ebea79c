// The telescopic crane model: parameters, channels, the state at t = 0
// (docs/telescopic-crane.md).
#include "crane/telescopic/telescopic_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "crane/parameter_table.h"
#include "crane/static_solve.h"
#include "rfe/beam_profile.h"

namespace rfekit::crane::telescopic {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr auto Require = RequireParameter;

void ValidateParams(const TelescopicParams& p) {
  const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  Require(pos(p.gravity), "gravity", "> 0 m/s^2", p.gravity);
  Require(pos(p.BoomLength()), "boom length", "> 0 m (sections minus overlaps)", p.BoomLength());
  Require(p.slewing.luffing_angle > -0.5 * std::numbers::pi &&
              p.slewing.luffing_angle < 0.5 * std::numbers::pi,
          "slewing.luffing_angle", "in (-90, 90) degrees", p.slewing.luffing_angle / kDegree);
  Require(std::isfinite(p.slewing.target), "slewing.target", "finite", p.slewing.target);
  Require(pos(p.slewing.max_rate), "slewing.max_rate", "> 0 rad/s", p.slewing.max_rate);
  Require(pos(p.slewing.max_acceleration), "slewing.max_acceleration", "> 0 rad/s^2",
          p.slewing.max_acceleration);
  Require(nonneg(p.slewing.inertia), "slewing.inertia", ">= 0 kg m^2", p.slewing.inertia);
  Require(nonneg(p.slewing.damping), "slewing.damping", ">= 0 N m s/rad", p.slewing.damping);
  Require(pos(p.slewing.max_torque), "slewing.max_torque", "> 0 N m", p.slewing.max_torque);
  Require(pos(p.slewing.angle_tolerance), "slewing.angle_tolerance", "> 0 rad",
          p.slewing.angle_tolerance);
  Require(pos(p.slewing.rate_tolerance), "slewing.rate_tolerance", "> 0 rad/s",
          p.slewing.rate_tolerance);
  Require(pos(p.rope.EA), "rope.EA", "> 0 N", p.rope.EA);
  Require(nonneg(p.rope.damping_time), "rope.damping_time", ">= 0 s", p.rope.damping_time);
  Require(pos(p.rope.length), "rope.length", "> 0 m", p.rope.length);
  Require(pos(p.load.mass), "load.mass", "> 0 kg", p.load.mass);
  Require(nonneg(p.load.air_damping), "load.air_damping", ">= 0 N s/m", p.load.air_damping);
  const MotionParams& m = p.motion;
  Require(pos(m.t_R), "motion.t_R", "> 0 s", m.t_R);
  Require(m.t_H > m.t_R, "motion.t_H", "> t_R", m.t_H);
  Require(m.T > m.t_H, "motion.T", "> t_H", m.T);
  Require(m.n1 >= 1, "motion.n1", ">= 1", m.n1);
  Require(m.n2 >= 1, "motion.n2", ">= 1", m.n2);
  Require(pos(m.observation), "motion.observation", "> 0 s", m.observation);
  Require(pos(p.integration.dt), "integration.dt", "> 0 s", p.integration.dt);
  Require(p.integration.output_dt >= p.integration.dt, "integration.output_dt", ">= dt",
          p.integration.output_dt);
}

}  // namespace

rfe::BeamSpec TelescopicParams::DefaultBoom() {
  rfe::BeamSpec b;
  b.elements = 30;
  const double length[] = {10.5, 9.0, 8.0, 7.0};          // m
  const double overlap[] = {0.0, 1.5, 1.5, 1.5};          // m
  const double EI[] = {2.4e9, 1.5e9, 0.9e9, 0.5e9};       // N m^2
  const double EI_lateral[] = {1.6e9, 1.0e9, 0.6e9, 0.33e9};  // N m^2
  const double GJ[] = {9e8, 5.5e8, 3.3e8, 1.8e8};         // N m^2
  const double mass[] = {230.0, 180.0, 140.0, 110.0};     // kg/m
  for (int s = 0; s < 4; ++s) {
    rfe::BeamSection section;
    section.length = length[s];
    section.overlap = overlap[s];
    section.EI = EI[s];
    section.EI_lateral = EI_lateral[s];
    section.GJ = GJ[s];
    section.mass_per_length = mass[s];
    b.sections.push_back(section);
  }
  b.point_masses.push_back({b.Length(), 300.0, 0.0});  // the boom head with the sheave
  b.damping_ratio = 0.02;
  return b;
}

const ChannelTable& OutputChannels() {
  static const ChannelTable table = [] {
    ChannelTable t;
    const auto add = [&](int index, const char* name, const char* unit, const char* description,
                         bool in_trajectory = false) {
      t.AddAt(index, {name, unit, description, in_trajectory});
    };
    add(kPsi, "psi", "rad", "slewing angle of the upper structure about the vertical", true);
    add(kPsiDot, "psi_dot", "rad/s", "slewing rate", true);
    add(kPsiDdot, "psi_ddot", "rad/s^2", "slewing acceleration (the drive; 0 after T)", true);
    add(kXN, "x_N", "m", "load position, x (the boom's direction at psi = 0)", true);
    add(kYN, "y_N", "m", "load position, y", true);
    add(kZN, "z_N", "m", "load height", true);
    add(kXNDot, "x_N_dot", "m/s", "load velocity, x");
    add(kYNDot, "y_N_dot", "m/s", "load velocity, y");
    add(kZNDot, "z_N_dot", "m/s", "load velocity, z");
    add(kXT, "x_T", "m", "boom tip (sheave), x", true);
    add(kYT, "y_T", "m", "boom tip (sheave), y", true);
    add(kZT, "z_T", "m", "boom tip (sheave), height", true);
    add(kSway, "sway", "m",
        "horizontal distance of the load from where it hangs at rest at the target psi_T", true);
    add(kSwing, "swing", "m", "horizontal distance of the load from the point below the tip", true);
    add(kRopeForce, "rope_force", "N", "hoist rope tension S", true);
    add(kRopeElongation, "rope_elongation", "m", "rope elongation dl (negative when slack)");
    add(kResidualEnergy, "residual_energy", "J",
        "the load's kinetic, gravity and rope strain energy above its rest at psi_T", true);
    add(kSheavePower, "sheave_power", "W", "power the moving sheave puts into the rope and load");
    add(kDissipation, "dissipation", "W",
        "power lost in the rope's and the air's damping (and the boom's sdes on the modal and "
        "full forms)");
    add(kTipLateral, "tip_lateral_deflection", "m",
        "the tip's displacement from its undeformed position along the upper structure's "
        "lateral direction R_z(psi) e_y (0 on the rigid boom)", true);
    add(kSlewTorque, "slewing_torque", "N m",
        "torque M of the slewing drive on the upper structure: the drive in the torque variant, "
        "the torque the prescribed slew needs in the acceleration variant (against J_s, b_s, the "
        "boom and the rope); after T the brake's",
        true);
    add(kSlewPower, "slewing_power", "W", "power M psi' the slewing drive puts into the crane");
    add(kAngularMomentum, "angular_momentum", "N m s",
        "angular momentum about the slewing axis of the upper structure, the boom and the load");
    return t;
  }();
  return table;
}

const ChannelTable& EnergyChannels() {
  static const ChannelTable table = [] {
    ChannelTable t;
    t.Add({"kinetic", "J",
           "kinetic energy of the load, the boom and the upper structure (J_s)"});
    t.Add({"gravity", "J",
           "potential of gravity of the load (and of the boom on the modal and full forms; z = 0 "
           "on the slewing ring's plane)"});
    t.Add({"rope", "J", "strain energy of the hoist rope"});
    t.Add({"boom_elastic", "J",
           "strain energy of the boom's sdes (of its modes on the modal form; 0 on the rigid "
           "boom)"});
    return t;
  }();
  return table;
}

const ChannelTable& DriveChannels(std::string_view variant) {
  static const ChannelTable acceleration = [] {
    ChannelTable t;
    t.Add({"psi", "rad/s^2", "slewing acceleration psi'' of the upper structure"});
    return t;
  }();
  static const ChannelTable torque = [] {
    ChannelTable t;
    t.Add({"torque", "N m", "slewing torque M of the drive on the upper structure"});
    return t;
  }();
  if (variant == "acceleration") return acceleration;
  if (variant == "torque") return torque;
  throw std::invalid_argument("variant must be acceleration or torque, got '" +
                              std::string(variant) + "'");
}

Eigen::Matrix3d LuffingRotation(const TelescopicParams& params) {
  const double c = std::cos(params.slewing.luffing_angle), s = std::sin(params.slewing.luffing_angle);
  Eigen::Matrix3d r;
  // Columns: body x, y, z in {U}; z = x cross y = (0, -1, 0), det = +1.
  r << c, -s, 0.0,  //
      0.0, 0.0, -1.0,  //
      s, c, 0.0;
  return r;
}

Vector3d TipAtZero(const TelescopicParams& params) {
  const double th = params.slewing.luffing_angle;
  return params.slewing.foot + params.BoomLength() * Vector3d(std::cos(th), 0.0, std::sin(th));
}

TelescopicModel::TelescopicModel(const TelescopicParams& params, const ModelOptions& options)
    : params_(params), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (options_.variant.empty()) options_.variant = "acceleration";
  (void)DriveChannels(options_.variant);  // throws for an unknown variant
  torque_driven_ = options_.variant == "torque";
  ValidateParams(params);
  rope_stiffness_ = params.rope.EA / params.rope.length;
  const double m = params.load.mass, g = params.gravity;
  const double stretch = StaticStretch();
  highest_frequency_ = RopeFrequency();
  tip_at_rest_ = TipAtZero(params);
  if (options_.form == BoomForm::kFull) BuildFullBoom();
  if (options_.form == BoomForm::kModal) BuildModalBoom();
  ComputeBoomSlewInertia();
  // At rest: kinetic 0, gravity m g z_eq, rope 1/2 k dl^2 with dl the static stretch.
  equilibrium_energy_ =
      m * g * EquilibriumAt(params.slewing.target).z() + 0.5 * rope_stiffness_ * stretch * stretch;
  const int dof = Dof(), o = SlewDofs();
  x0_ = VectorXd::Zero(2 * dof);  // psi = 0, at rest
  const int nphi = dof - 3 - o;   // 0 on the rigid boom
  x0_.segment(o, nphi) = phi0_;
  x0_.segment<3>(o + nphi) = EquilibriumAt(0.0);
}

void TelescopicModel::ComputeBoomSlewInertia() {
  // The line integral of the undeformed boom's masses about the slewing axis z: the point at s
  // along the axis from the foot A is at radius^2 (x_A + s cos(theta))^2 + y_A^2; each section's
  // mass per length (summed in the overlaps: each section integrates its own), the polar rotary
  // inertia rho J_0 about the boom axis, which makes sin^2(theta) of it about z, and the point
  // masses with their own (isotropic) inertia. The rfe chain carries exactly these (the bodies'
  // distributed mass and inertia), so its L_z at psi' = 1 is the same number at any division
  // (tests/crane/telescopic_torque_test.cpp); the rigid form needs no chain and no spatial
  // stiffness for it: without EI_lateral, EI stands in for it in the steel estimate of rho J_0.
  const double c = std::cos(params_.slewing.luffing_angle);
  const double sin2 = 1.0 - c * c;
  const double a = params_.slewing.foot.x(), b2 = params_.slewing.foot.y() * params_.slewing.foot.y();
  const auto radius2_integral = [&](double s0, double s1) {
    return (a * a + b2) * (s1 - s0) + a * c * (s1 * s1 - s0 * s0) +
           c * c * (s1 * s1 * s1 - s0 * s0 * s0) / 3.0;
  };
  double inertia = 0.0, end = 0.0;
  for (const rfe::BeamSection& section : params_.boom.sections) {
    const double start = end - section.overlap;
    end = start + section.length;
    inertia += section.mass_per_length * radius2_integral(start, end);
    const double polar = rfe::PolarInertiaPerLength(section).value_or(
        rfe::kSteelDensity / rfe::kSteelModulus * 2.0 * section.EI);
    inertia += sin2 * polar * section.length;
  }
  for (const rfe::PointMass& pm : params_.boom.point_masses) {
    const double r = a + pm.position * c;
    inertia += pm.mass * (r * r + b2) + pm.inertia;
  }
  boom_slew_inertia_ = inertia;
}

void TelescopicModel::BuildFullBoom() {
  rfe::BeamSpec spec = params_.boom;
  if (options_.elements > 0) spec.elements = options_.elements;
  beam_ = std::make_shared<const rfe::SpatialRfeModel>(rfe::SpatialRfeModel::Build(spec));
  chain_ = std::make_shared<const rfe::SpatialChain>(rfe::SpatialChainOf(*beam_));
  const rfe::SpatialChain& chain = *chain_;
  const int nq = chain.Dofs();

  // The highest natural frequency of the linearised chain (foot clamped, no gravity): for the
  // RK4 stability note only (the full form integrates with CVODE BDF).
  const rfe::SpatialChainLinearisation lin = rfe::LinearizeSpatialChain(chain);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      lin.stiffness, lin.mass, Eigen::EigenvaluesOnly);
  if (eig.info() == Eigen::Success) {
    highest_frequency_ = std::max(highest_frequency_, std::sqrt(eig.eigenvalues().maxCoeff()));
  }

  // Static equilibrium at psi = 0: the chain's bias (RNEA at zero rates and accelerations:
  // gravity, the sde springs and the hanging load's weight m_N g pulling the tip straight down)
  // vanishes. The base is the unturned foot.
  rfe::SpatialChainBase base;
  base.rotation = LuffingRotation(params_);
  base.position = params_.slewing.foot;
  const Vector3d gravity(0.0, 0.0, -params_.gravity);
  const rfe::SpatialPointForce weight{chain.Length(),
                                      Vector3d(0.0, 0.0, -params_.load.mass * params_.gravity)};
  rfe::SpatialChainWorkspace ws(chain);
  const VectorXd rest = VectorXd::Zero(nq);
  const auto residual = [&](const VectorXd& z, VectorXd* r) {
    r->resize(nq);
    rfe::SpatialChainBiasForces(chain, ws, base, z, rest, gravity, std::span<const rfe::SpatialPointForce>(&weight, 1), *r);
  };
  // rad: the size of an sde's rotation under the boom's weight is 1e-4 .. 1e-3; the scale sets
  // the difference step (1e-7 of it) and the convergence test (a step below 1e-12 of it).
  const VectorXd scale = VectorXd::Constant(nq, 1e-3);
  phi0_ = VectorXd::Zero(nq);
  double final_residual = 0.0;
  try {
    static_iterations_ = SolveNewton(residual, scale, &phi0_, &final_residual);
  } catch (const std::runtime_error&) {
    throw std::runtime_error(
        "the static deflection of the telescopic boom at t = 0 did not converge (is the boom "
        "stiff enough to carry its weight and the load?)");
  }
  rfe::SpatialChainKinematics(chain, base, phi0_, rest, ws);
  tip_at_rest_ = ws.joint[chain.BodyCount()];
}

void TelescopicModel::BuildModalBoom() {
  rfe::BeamSpec spec = params_.boom;
  if (options_.elements > 0) spec.elements = options_.elements;
  beam_ = std::make_shared<const rfe::SpatialRfeModel>(rfe::SpatialRfeModel::Build(spec));
  const int n = beam_->ElementCount();
  if (options_.modes > 3 * n) {
    throw std::invalid_argument(
        "modes = " + std::to_string(options_.modes) +
        " must be at most 3 n = " + std::to_string(3 * n) +
        " (three rotations per sde of the spatial boom, n = " + std::to_string(n) + " sdes)");
  }
  chain_ = std::make_shared<const rfe::SpatialChain>(rfe::SpatialChainOf(*beam_));
  const Vector3d gravity(0.0, 0.0, -params_.gravity);
  auto basis = std::make_shared<modal::SlewingModalBasis>(
      modal::ComputeSlewingModalBasis(*chain_, modal::SpatialModalAnalysis(*beam_, options_.modes),
                                      LuffingRotation(params_), params_.slewing.foot, gravity));
  highest_frequency_ = std::max(highest_frequency_, basis->modes.omega.maxCoeff());
  // Static deflection at psi = 0 with the load hanging straight down (the rope's pull on the tip
  // F_U = -m_N g e_z): (Lambda + K_g - F_z G_z) p0 = -c_g + F_z T^T e_z, the linear statics of
  // the modal equations (modal/spatial_modes.h).
  const double f_z = -params_.load.mass * params_.gravity;
  const Eigen::MatrixXd k_static =
      basis->stiffness + basis->gravity_stiffness - f_z * basis->tip_curvature[2];
  const VectorXd load = -basis->gravity_load + f_z * basis->tip_shapes.row(2).transpose();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(k_static);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
    throw std::runtime_error(
        "the modal telescopic boom is not stable under its weight and the load (its static "
        "stiffness is not positive definite)");
  }
  phi0_ = ldlt.solve(load);
  const VectorXd& p = phi0_;
  tip_at_rest_ = basis->tip + basis->tip_shapes * p;
  for (int a = 0; a < 3; ++a) {
    tip_at_rest_[a] += 0.5 * p.dot(basis->tip_curvature[static_cast<size_t>(a)] * p);
  }
  modal_ = std::move(basis);
}

double TelescopicModel::StaticStretch() const {
  return params_.load.mass * params_.gravity / rope_stiffness_;
}

double TelescopicModel::RopeFrequency() const {
  return std::sqrt(rope_stiffness_ / params_.load.mass);
}

Vector3d TelescopicModel::EquilibriumAt(double psi) const {
  const Vector3d& tip0 = tip_at_rest_;
  const double c = std::cos(psi), s = std::sin(psi);
  return Vector3d(c * tip0.x() - s * tip0.y(), s * tip0.x() + c * tip0.y(),
                  tip0.z() - params_.rope.length - StaticStretch());
}

std::string TelescopicModel::StateName(int i) const {
  // Rigid: [x_N, y_N, z_N, rates]; full: [phi_x_k, phi_y_k, phi_z_k (k = 1..n), x_N, y_N, z_N,
  // rates] with x torsion, y lateral and z luffing bending of sde k; modal: [p_1 .. p_m, x_N,
  // y_N, z_N, rates]; the torque variant puts psi first in each half.
  static const char* load[] = {"x_N", "y_N", "z_N"};
  static const char* axis[] = {"phi_x_", "phi_y_", "phi_z_"};
  const int dof = Dof(), o = SlewDofs();
  if (i < 0 || i >= 2 * dof) return "x[" + std::to_string(i) + "]";
  int j = i % dof;
  const std::string rate = i >= dof ? "_dot" : "";
  if (j < o) return "psi" + rate;  // the torque variant's slewing angle
  j -= o;
  const int nphi = dof - 3 - o;
  if (j >= nphi) return load[j - nphi] + rate;
  if (IsModal()) return "p_" + std::to_string(j + 1) + rate;
  return axis[j % 3] + std::to_string(j / 3 + 1) + rate;
}

}  // namespace rfekit::crane::telescopic
