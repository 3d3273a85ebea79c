#pragma once
// The dynamic-system interfaces that every integrator of rfekit drives (the paper's
// form (1); docs/architecture.md).
//
//   OdeSystem         first-order  x' = f(t, x)                        (what integrators see)
//   MechanicalSystem  second-order q'' = a(t, q, q')                   (the paper's form (1)
//   solved) SecondOrderOde    adapter MechanicalSystem -> OdeSystem, x = [q; q'] MassMatrixSystem
//   form (1), A(q) q'' = F(t, q, q', u): the implementer fills A and F, the base
//                     class solves by a Cholesky factorisation held in its own workspace.
//
// Ownership and threads (Pinocchio's Model/Data split): an object implementing these interfaces
// binds a constant model (shared, read-only) plus its OWN scratch workspace. Derivative() and
// Accelerations() are therefore non-const and not thread-safe; build one instance per thread.
// Nothing in the evaluation path allocates once the object is constructed.
//
// Failures: Derivative()/Accelerations() return false for a recoverable failure (the state is
// outside the model's domain, a singular mass matrix, ...). Adaptive integrators then shrink the
// step; fixed-step integrators stop with IntegrationTermination::kRhsFailure.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>

namespace rfekit::rfe {

// First-order system x' = f(t, x), x in R^StateSize().
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  // Dimension of x; constant over the object's lifetime.
  virtual int StateSize() const = 0;

  // Writes xdot = f(t, x). `t` in s. Returns false on a recoverable failure (xdot is then
  // unspecified). Must not allocate (it runs in the integration loop).
  virtual bool Derivative(double t, Eigen::Ref<const Eigen::VectorXd> x,
                          Eigen::Ref<Eigen::VectorXd> xdot) = 0;

  // A human-readable name of component i for diagnostics (e.g. "phi_dot"). Default "x[i]".
  // Called only when reporting; may allocate.
  virtual std::string StateName(int i) const;

  // Optional analytic Jacobian J = df/dx (StateSize x StateSize), used by the implicit integrator
  // when CvodeOptions::jacobian == kSystem. Default: not provided.
  virtual bool HasJacobian() const { return false; }
  virtual bool Jacobian(double t, Eigen::Ref<const Eigen::VectorXd> x,
                        Eigen::Ref<Eigen::MatrixXd> jacobian);

  // Optional preconditioner P ~ I - gamma df/dx (the Newton matrix of an implicit step), used by
  // the implicit integrator's Krylov linear solver (CvodeOptions::linear_solver = kKrylov; the
  // Krylov iterations make up whatever P leaves out, e.g. couplings it ignores). Default: none
  // (HasPreconditioner() false; the Krylov solver then runs unpreconditioned).
  virtual bool HasPreconditioner() const { return false; }
  // Prepares P at (t, x) for gamma (s). Returns false on a recoverable failure (the integrator
  // shrinks the step). Must not allocate.
  virtual bool PreconditionerSetup(double t, Eigen::Ref<const Eigen::VectorXd> x, double gamma);
  // z = P^-1 r with the P of the last PreconditionerSetup (z does not alias r). Returns false on a
  // recoverable failure. Must not allocate. Default: z = r.
  virtual bool PreconditionerSolve(Eigen::Ref<const Eigen::VectorXd> r,
                                   Eigen::Ref<Eigen::VectorXd> z);
};

// Second-order mechanical system q'' = a(t, q, q') with n = Dof() generalised coordinates.
class MechanicalSystem {
 public:
  virtual ~MechanicalSystem() = default;

  // Number n of generalised coordinates q.
  virtual int Dof() const = 0;

  // Writes the generalised accelerations a = q'' at (t, q, v = q'). Returns false on a recoverable
  // failure. Must not allocate.
  virtual bool Accelerations(double t, Eigen::Ref<const Eigen::VectorXd> q,
                             Eigen::Ref<const Eigen::VectorXd> v,
                             Eigen::Ref<Eigen::VectorXd> a) = 0;

  // Name of coordinate i for diagnostics (e.g. "phi"). Default "q[i]".
  virtual std::string CoordinateName(int i) const;
};

// Adapter: x = [q; v] with v = q', x' = [v; a(t, q, v)]; StateSize() = 2 Dof().
// Holds a non-owning reference: `system` must outlive the adapter. State names are the
// coordinate names for the first half and "<name>_dot" for the second.
class SecondOrderOde final : public OdeSystem {
 public:
  explicit SecondOrderOde(MechanicalSystem& system);

  int StateSize() const override { return 2 * n_; }
  bool Derivative(double t, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override;
  std::string StateName(int i) const override;

  MechanicalSystem& System() { return system_; }

 private:
  MechanicalSystem& system_;
  int n_ = 0;
};

// Form (1): A(q) q'' = F(t, q, q', u) with A symmetric positive definite. Derived classes provide
// A and F into preallocated buffers (sized n x n and n by this base class); the base class solves
// q'' = A^-1 F by an LLT (Cholesky) factorisation held in its workspace, so Accelerations()
// allocates nothing. The drive u is model state of the derived class (set before integrating).
class MassMatrixSystem : public MechanicalSystem {
 public:
  // `dof` = n > 0 sizes the workspace once. Throws std::invalid_argument if dof <= 0.
  explicit MassMatrixSystem(int dof);

  int Dof() const final { return n_; }

  // Fills A (n x n, symmetric positive definite; only the lower triangle is read). `mass` arrives
  // as the workspace buffer and holds the previous call's content; overwrite every entry you use.
  virtual bool MassMatrix(double t, Eigen::Ref<const Eigen::VectorXd> q,
                          Eigen::Ref<Eigen::MatrixXd> mass) = 0;

  // Fills F(t, q, q', u) (n): all forces except the inertia term A q''.
  virtual bool Forces(double t, Eigen::Ref<const Eigen::VectorXd> q,
                      Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> forces) = 0;

  // a = A(q)^-1 F(t, q, v). Returns false if MassMatrix/Forces fail or A is not positive definite.
  bool Accelerations(double t, Eigen::Ref<const Eigen::VectorXd> q,
                     Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> a) final;

 private:
  int n_ = 0;
  Eigen::MatrixXd mass_;             // workspace A, n x n
  Eigen::VectorXd forces_;           // workspace F, n
  Eigen::LLT<Eigen::MatrixXd> llt_;  // preallocated for n x n
};

}  // namespace rfekit::rfe
