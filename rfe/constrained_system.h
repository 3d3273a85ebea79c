#pragma once
// Constrained mechanical systems in the paper's form (4):
//
//   [ A(q)  D(q) ] [ q'' ]   [ F(t, q, q', u) ]
//   [ D^T    0   ] [ -R  ] = [ Q~(t, q, q')   ]                               (4)
//
// with n coordinates q, c constraints g(q) = 0, D = (dg/dq)^T (n x c), the differentiated
// constraints D^T q'' = Q (Q = -(d/dt D^T) q' for scleronomic constraints), and Baumgarte's
// stabilisation (Baumgarte, Comput. Methods Appl. Mech. Eng. 1 (1972) 1-16):
//   Q~ = Q - 2 alpha g' - beta^2 g,      g' = D^T q' (+ dg/dt),
// so that the constraint error obeys g'' + 2 alpha g' + beta^2 g = 0 instead of drifting
// (alpha = beta gives critical damping at rate beta). alpha = beta = 0 is the plain index-1 form.
//
// Sign convention: the second block row reads D^T q'' = Q~ and the first A q'' = F + D R, so R
// (c) are the Lagrange multipliers whose generalised constraint force is +D R: for a joint
// constraint g = p_joint(body 1) - p_joint(body 2), R is the force that body 2 exerts on body 1.
//
// ConstrainedSystem is what a model implements; ConstrainedMechanicalSystem solves (4) in its
// own workspace (no allocation per call) and is a MechanicalSystem (wrap it in SecondOrderOde to
// integrate). Two dense solvers: the range-space (Schur complement) method for A positive
// definite, y = A^-1 F, Y = A^-1 D, (D^T Y) R = Q~ - D^T y, q'' = y + Y R (two Cholesky
// factorisations, default); or a partially pivoted LU of the whole (n + c) saddle matrix, which
// also works when A is only positive semi-definite on the constraint manifold.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <string>

#include "rfe/dynamic_system.h"

namespace rfekit::rfe {

// The model side of (4). All outputs go into buffers sized by the caller (the solver's workspace);
// every method returns false on a recoverable failure. None may allocate.
class ConstrainedSystem {
 public:
  virtual ~ConstrainedSystem() = default;
  virtual int Dof() const = 0;              // n, > 0
  virtual int ConstraintCount() const = 0;  // c, in [1, n]

  // A(q), n x n symmetric (positive definite for kSchurComplement); the lower triangle is read.
  virtual bool MassMatrix(double t, Eigen::Ref<const Eigen::VectorXd> q,
                          Eigen::Ref<Eigen::MatrixXd> mass) = 0;
  // F(t, q, q', u), n: all applied forces (no constraint reactions).
  virtual bool Forces(double t, Eigen::Ref<const Eigen::VectorXd> q,
                      Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> forces) = 0;
  // D = (dg/dq)^T, n x c (column j is the gradient of constraint j).
  virtual bool ConstraintJacobian(double t, Eigen::Ref<const Eigen::VectorXd> q,
                                  Eigen::Ref<Eigen::MatrixXd> jacobian) = 0;
  // Q, c: the right-hand side of the twice differentiated constraints D^T q'' = Q.
  virtual bool ConstraintRhs(double t, Eigen::Ref<const Eigen::VectorXd> q,
                             Eigen::Ref<const Eigen::VectorXd> v,
                             Eigen::Ref<Eigen::VectorXd> rhs) = 0;
  // g(q), c: the constraint values (0 on the manifold), for the Baumgarte term and drift checks.
  virtual bool Constraints(double t, Eigen::Ref<const Eigen::VectorXd> q,
                           Eigen::Ref<Eigen::VectorXd> g) = 0;
  // g'(q, q'), c. `jacobian` is D at (t, q), already evaluated: scleronomic constraints return
  // D^T v, which is what the default does; override for rheonomic ones (add dg/dt).
  virtual bool ConstraintVelocities(double t, Eigen::Ref<const Eigen::VectorXd> q,
                                    Eigen::Ref<const Eigen::VectorXd> v,
                                    Eigen::Ref<const Eigen::MatrixXd> jacobian,
                                    Eigen::Ref<Eigen::VectorXd> g_dot);

  virtual std::string CoordinateName(int i) const;  // default "q[i]"
};

enum class SaddlePointSolver {
  kSchurComplement,  // LLT of A and of D^T A^-1 D (A positive definite, D full column rank)
  kLu,               // PartialPivLU of the (n + c) x (n + c) matrix of (4)
};

struct ConstraintOptions {
  double baumgarte_alpha = 0.0;  // 1/s, damping rate of the constraint error; >= 0
  double baumgarte_beta = 0.0;   // 1/s, natural frequency of the constraint error; >= 0
  SaddlePointSolver solver = SaddlePointSolver::kSchurComplement;

  bool IsValid(std::string* error) const;
};

// Solves (4) for q'' and R. Holds a non-owning reference to `system` (must outlive this object)
// and a workspace sized once in the constructor; one instance per thread.
class ConstrainedMechanicalSystem final : public MechanicalSystem {
 public:
  // Throws std::invalid_argument if the options are invalid or the sizes are not n > 0,
  // 1 <= c <= n.
  explicit ConstrainedMechanicalSystem(ConstrainedSystem& system,
                                       const ConstraintOptions& options = ConstraintOptions());

  int Dof() const override { return n_; }
  int ConstraintCount() const { return c_; }
  std::string CoordinateName(int i) const override { return system_.CoordinateName(i); }

  // q'' from (4); the reactions of this solve are then in Reactions(). False if the model fails
  // or a factorisation is singular (not positive definite for kSchurComplement).
  bool Accelerations(double t, Eigen::Ref<const Eigen::VectorXd> q,
                     Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> a) override;
  // Both unknowns of (4) at once: a = q'' (n) and reactions R (c).
  bool Solve(double t, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<const Eigen::VectorXd> v,
             Eigen::Ref<Eigen::VectorXd> a, Eigen::Ref<Eigen::VectorXd> reactions);
  // R of the last successful Accelerations()/Solve() call (c).
  const Eigen::VectorXd& Reactions() const { return reactions_; }

  // Constraint violation at (t, q, v): g and g' into the workspace, returning max |g| and
  // writing max |g'| into *velocity_violation (if not null). NaN if the model fails.
  double ConstraintViolation(double t, Eigen::Ref<const Eigen::VectorXd> q,
                             Eigen::Ref<const Eigen::VectorXd> v, double* velocity_violation);

  ConstrainedSystem& System() { return system_; }
  const ConstraintOptions& Options() const { return options_; }

 private:
  ConstrainedSystem& system_;
  ConstraintOptions options_;
  int n_ = 0;
  int c_ = 0;
  // workspace
  Eigen::MatrixXd mass_, jacobian_, y_matrix_, schur_, saddle_;
  Eigen::VectorXd forces_, rhs_, g_, g_dot_, y_, reactions_, saddle_rhs_;
  Eigen::LLT<Eigen::MatrixXd> mass_llt_, schur_llt_;
  Eigen::PartialPivLU<Eigen::MatrixXd> saddle_lu_;
};

}  // namespace rfekit::rfe
