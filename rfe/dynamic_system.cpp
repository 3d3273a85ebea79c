#include "rfe/dynamic_system.h"

#include <stdexcept>

namespace rfekit::rfe {

std::string OdeSystem::StateName(int i) const { return "x[" + std::to_string(i) + "]"; }

bool OdeSystem::Jacobian(double /*t*/, Eigen::Ref<const Eigen::VectorXd> /*x*/,
                         Eigen::Ref<Eigen::MatrixXd> /*jacobian*/) {
  return false;
}

bool OdeSystem::PreconditionerSetup(double /*t*/, Eigen::Ref<const Eigen::VectorXd> /*x*/,
                                    double /*gamma*/) {
  return true;
}

bool OdeSystem::PreconditionerSolve(Eigen::Ref<const Eigen::VectorXd> r,
                                    Eigen::Ref<Eigen::VectorXd> z) {
  z = r;
  return true;
}

std::string MechanicalSystem::CoordinateName(int i) const { return "q[" + std::to_string(i) + "]"; }

SecondOrderOde::SecondOrderOde(MechanicalSystem& system) : system_(system), n_(system.Dof()) {
  if (n_ <= 0) {
    throw std::logic_error("SecondOrderOde: the mechanical system has Dof() = " +
                                std::to_string(n_) + "; expected > 0");
  }
}

bool SecondOrderOde::Derivative(double t, Eigen::Ref<const Eigen::VectorXd> x,
                                Eigen::Ref<Eigen::VectorXd> xdot) {
  // x = [q; v]: q' = v, v' = a(t, q, v).
  xdot.head(n_) = x.tail(n_);
  return system_.Accelerations(t, x.head(n_), x.tail(n_), xdot.tail(n_));
}

std::string SecondOrderOde::StateName(int i) const {
  if (i < n_) return system_.CoordinateName(i);
  return system_.CoordinateName(i - n_) + "_dot";
}

MassMatrixSystem::MassMatrixSystem(int dof)
    : n_(dof),
      mass_(Eigen::MatrixXd::Zero(dof > 0 ? dof : 0, dof > 0 ? dof : 0)),
      forces_(Eigen::VectorXd::Zero(dof > 0 ? dof : 0)),
      llt_(dof > 0 ? dof : 0) {
  if (dof <= 0) {
    throw std::logic_error("MassMatrixSystem: dof = " + std::to_string(dof) +
                                "; expected > 0");
  }
}

bool MassMatrixSystem::Accelerations(double t, Eigen::Ref<const Eigen::VectorXd> q,
                                     Eigen::Ref<const Eigen::VectorXd> v,
                                     Eigen::Ref<Eigen::VectorXd> a) {
  if (!MassMatrix(t, q, mass_) || !Forces(t, q, v, forces_)) return false;
  llt_.compute(mass_);  // reads the lower triangle only; no allocation at fixed size
  if (llt_.info() != Eigen::Success) return false;
  a = forces_;
  llt_.solveInPlace(a);
  return true;
}

}  // namespace rfekit::rfe
