#include "rfe/constrained_system.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rfekit::rfe {

bool ConstrainedSystem::ConstraintVelocities(double /*t*/, Eigen::Ref<const Eigen::VectorXd> /*q*/,
                                             Eigen::Ref<const Eigen::VectorXd> v,
                                             Eigen::Ref<const Eigen::MatrixXd> jacobian,
                                             Eigen::Ref<Eigen::VectorXd> g_dot) {
  g_dot.noalias() = jacobian.transpose() * v;
  return true;
}

std::string ConstrainedSystem::CoordinateName(int i) const {
  return "q[" + std::to_string(i) + "]";
}

bool ConstraintOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(baumgarte_alpha >= 0.0) || !std::isfinite(baumgarte_alpha)) {
    out << "ConstraintOptions::baumgarte_alpha = " << baumgarte_alpha
        << " 1/s; expected finite >= 0";
  } else if (!(baumgarte_beta >= 0.0) || !std::isfinite(baumgarte_beta)) {
    out << "ConstraintOptions::baumgarte_beta = " << baumgarte_beta << " 1/s; expected finite >= 0";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

ConstrainedMechanicalSystem::ConstrainedMechanicalSystem(ConstrainedSystem& system,
                                                         const ConstraintOptions& options)
    : system_(system), options_(options), n_(system.Dof()), c_(system.ConstraintCount()) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  if (n_ <= 0 || c_ < 1 || c_ > n_) {
    throw std::logic_error("ConstrainedMechanicalSystem: Dof() = " + std::to_string(n_) +
                                " and ConstraintCount() = " + std::to_string(c_) +
                                "; expected n > 0 and 1 <= c <= n");
  }
  mass_.setZero(n_, n_);
  jacobian_.setZero(n_, c_);
  y_matrix_.setZero(n_, c_);
  schur_.setZero(c_, c_);
  forces_.setZero(n_);
  rhs_.setZero(c_);
  g_.setZero(c_);
  g_dot_.setZero(c_);
  y_.setZero(n_);
  reactions_.setZero(c_);
  // Sized by factorising identities: assigning an uncomputed Eigen::LLT would copy its
  // uninitialised ComputationInfo (undefined behaviour, caught by UBSan).
  mass_llt_.compute(Eigen::MatrixXd::Identity(n_, n_));
  schur_llt_.compute(Eigen::MatrixXd::Identity(c_, c_));
  if (options_.solver == SaddlePointSolver::kLu) {
    saddle_.setZero(n_ + c_, n_ + c_);
    saddle_rhs_.setZero(n_ + c_);
    saddle_lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n_ + c_);
  }
}

bool ConstrainedMechanicalSystem::Accelerations(double t, Eigen::Ref<const Eigen::VectorXd> q,
                                                Eigen::Ref<const Eigen::VectorXd> v,
                                                Eigen::Ref<Eigen::VectorXd> a) {
  return Solve(t, q, v, a, reactions_);
}

bool ConstrainedMechanicalSystem::Solve(double t, Eigen::Ref<const Eigen::VectorXd> q,
                                        Eigen::Ref<const Eigen::VectorXd> v,
                                        Eigen::Ref<Eigen::VectorXd> a,
                                        Eigen::Ref<Eigen::VectorXd> reactions) {
  if (!system_.MassMatrix(t, q, mass_) || !system_.Forces(t, q, v, forces_) ||
      !system_.ConstraintJacobian(t, q, jacobian_) || !system_.ConstraintRhs(t, q, v, rhs_)) {
    return false;
  }
  // Baumgarte: Q~ = Q - 2 alpha g' - beta^2 g.
  if (options_.baumgarte_alpha > 0.0 || options_.baumgarte_beta > 0.0) {
    if (!system_.Constraints(t, q, g_) ||
        !system_.ConstraintVelocities(t, q, v, jacobian_, g_dot_)) {
      return false;
    }
    rhs_ -= 2.0 * options_.baumgarte_alpha * g_dot_ +
            options_.baumgarte_beta * options_.baumgarte_beta * g_;
  }
  if (options_.solver == SaddlePointSolver::kSchurComplement) {
    mass_llt_.compute(mass_);
    if (mass_llt_.info() != Eigen::Success) return false;
    y_ = forces_;
    mass_llt_.solveInPlace(y_);  // y = A^-1 F
    y_matrix_ = jacobian_;
    mass_llt_.solveInPlace(y_matrix_);  // Y = A^-1 D
    schur_.noalias() = jacobian_.transpose() * y_matrix_;
    schur_llt_.compute(schur_);
    if (schur_llt_.info() != Eigen::Success) return false;
    reactions = rhs_;
    reactions.noalias() -= jacobian_.transpose() * y_;
    schur_llt_.solveInPlace(reactions);  // (D^T A^-1 D) R = Q~ - D^T A^-1 F
    a = y_;
    a.noalias() += y_matrix_ * reactions;  // q'' = A^-1 (F + D R)
  } else {
    saddle_.topLeftCorner(n_, n_) = mass_.selfadjointView<Eigen::Lower>();
    saddle_.topRightCorner(n_, c_) = jacobian_;
    saddle_.bottomLeftCorner(c_, n_) = jacobian_.transpose();
    saddle_.bottomRightCorner(c_, c_).setZero();
    saddle_rhs_.head(n_) = forces_;
    saddle_rhs_.tail(c_) = rhs_;
    saddle_lu_.compute(saddle_);
    // PartialPivLU reports no singularity: check the pivots (U's diagonal) instead.
    const double pivot = saddle_lu_.matrixLU().diagonal().cwiseAbs().minCoeff();
    const double scale = saddle_lu_.matrixLU().diagonal().cwiseAbs().maxCoeff();
    if (!(pivot > 1e3 * std::numeric_limits<double>::epsilon() * scale)) return false;
    // The unknown of (4) is [q''; -R].
    saddle_lu_.permutationP().applyThisOnTheLeft(saddle_rhs_);
    saddle_lu_.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace(saddle_rhs_);
    saddle_lu_.matrixLU().triangularView<Eigen::Upper>().solveInPlace(saddle_rhs_);
    a = saddle_rhs_.head(n_);
    reactions = -saddle_rhs_.tail(c_);
  }
  if (reactions.data() != reactions_.data()) reactions_ = reactions;
  return true;
}

double ConstrainedMechanicalSystem::ConstraintViolation(double t,
                                                        Eigen::Ref<const Eigen::VectorXd> q,
                                                        Eigen::Ref<const Eigen::VectorXd> v,
                                                        double* velocity_violation) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (velocity_violation != nullptr) *velocity_violation = nan;
  if (!system_.Constraints(t, q, g_) || !system_.ConstraintJacobian(t, q, jacobian_) ||
      !system_.ConstraintVelocities(t, q, v, jacobian_, g_dot_)) {
    return nan;
  }
  if (velocity_violation != nullptr) *velocity_violation = g_dot_.cwiseAbs().maxCoeff();
  return g_.cwiseAbs().maxCoeff();
}

}  // namespace rfekit::rfe
