#pragma once
// The RFE boom as a planar chain of rigid finite elements pinned at the foot O (the origin), in
// joint coordinates q_chain = [theta_0, phi_1..phi_n]: theta_0 = absolute angle of rfe 0 (the
// luffing angle), phi_k = relative rotation in sde k (MODELS.md 2.4, exact in large rotations).
// Forward dynamics by the O(n) articulated-body recursion (Featherstone 2008, ch. 7) written in
// world-aligned planar coordinates referred to each element's proximal joint, with classical
// accelerations (planar: the only velocity-product terms are the centripetal omega^2 r terms).
//
// This is the crane's own chain, kept local so that the full crane model does not wait on
// rfe/planar_chain.h; it reads only the element data of rfe::RfeModel. Constant after
// construction; all scratch lives in PlanarBoom::Workspace (one per thread, sized once).

#include <vector>

#include <Eigen/Core>

#include "rfe/rfe_model.h"

namespace rfekit::crane {

class PlanarBoom {
 public:
  explicit PlanarBoom(const rfe::RfeModel& model);

  int Elements() const { return n_; }  // n sdes; n + 1 rfes
  double Length() const { return length_; }
  // Highest natural frequency of the clamped chain (rad/s), from the dense linear eigenproblem
  // K v = w^2 M v of the RFE model (computed once at construction).
  double HighestFrequency() const { return omega_max_; }

  struct Workspace {
    explicit Workspace(int elements);
    std::vector<double> theta, omega, cos_t, sin_t;  // (n+1) absolute angle, rate, cos, sin
    std::vector<Eigen::Vector2d> r;                  // (n+2) joint points r_0 = O .. r_{n+1} = tip
    std::vector<Eigen::Vector2d> v;                  // (n+2) their velocities
    std::vector<Eigen::Matrix3d> inertia;            // (n+1) articulated inertias at r_i
    std::vector<Eigen::Vector3d> bias;               // (n+1) articulated bias forces at r_i
    std::vector<Eigen::Vector3d> U;                  // (n+1)
    std::vector<double> D, u;                        // (n+1)
  };

  // Joint points, angles and their rates; returns the tip point (x = L) and its velocity.
  // phi, phi_dot point to n values each.
  void Kinematics(double theta0, double theta0_dot, const double* phi, const double* phi_dot,
                  Workspace* ws, Eigen::Vector2d* r_tip, Eigen::Vector2d* v_tip) const;

  // After Kinematics (same state): accelerations of the chain under gravity g (-y), the sde
  // elastic and damping torques -c_k phi_k - d_k phi_k', and a force F_tip at the tip.
  // Writes theta0'' and phi'' (n values).
  void ForwardDynamics(const double* phi, const double* phi_dot, const Eigen::Vector2d& F_tip,
                       double g, Workspace* ws, double* theta0_dd, double* phi_dd) const;

  // After Kinematics: kinetic energy (J), gravity potential (J, y up, O at the origin).
  double KineticEnergy(const Workspace& ws) const;
  double GravityEnergy(double g, const Workspace& ws) const;
  // Elastic energy of the sdes, 1/2 sum c_k phi_k^2 (J).
  double ElasticEnergy(const double* phi) const;

  // After Kinematics with zero rates: the static generalised forces Q_0..Q_n (N m) of gravity,
  // the sde springs and a tip force (dV/dq with the sign of a force), written to q (n+1 values).
  void StaticForces(const double* phi, const Eigen::Vector2d& F_tip, double g,
                    const Workspace& ws, double* q) const;

 private:
  int n_ = 0;
  double length_ = 0.0;
  double omega_max_ = 0.0;
  std::vector<double> lambda_, mass_, a_, inertia_;  // (n+1) rfe length, mass, centroid, inertia
  std::vector<double> c_, d_;                        // (n) sde stiffness, damping
};

}  // namespace rfekit::crane
