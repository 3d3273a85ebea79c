#include "optim/linear_elimination.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rfekit::optim {
namespace {

void CheckPivot(const Eigen::Ref<const Eigen::VectorXd>& c, int k) {
  if (k < 0 || k >= c.size()) {
    throw std::invalid_argument("LinearElimination: index " + std::to_string(k) + " outside 0.." +
                                std::to_string(c.size() - 1));
  }
  constexpr double kPivotTolerance = 1e-14;  // relative to max|c|: below it c_k is round-off
  if (!(std::abs(c[k]) > kPivotTolerance * c.cwiseAbs().maxCoeff())) {
    std::ostringstream msg;
    msg << "LinearElimination: coefficient c[" << k << "] = " << c[k]
        << " is (close to) zero, the entry cannot be solved for; eliminate another entry";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

double SolveEliminatedEntry(const Eigen::Ref<const Eigen::VectorXd>& c, double rhs,
                            const Eigen::Ref<const Eigen::VectorXd>& x, int k) {
  CheckPivot(c, k);
  if (x.size() != c.size()) throw std::logic_error("SolveEliminatedEntry: x and c differ in size");
  double sum = 0.0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    if (i != k) sum += c[i] * x[i];
  }
  return (rhs - sum) / c[k];
}

LinearElimination::LinearElimination(Eigen::VectorXd c, double rhs, int index)
    : c_(std::move(c)), rhs_(rhs), index_(index) {
  CheckPivot(c_, index_);
}

void LinearElimination::Expand(const Eigen::Ref<const Eigen::VectorXd>& reduced,
                               Eigen::Ref<Eigen::VectorXd> full) const {
  if (reduced.size() != ReducedSize() || full.size() != FullSize()) {
    throw std::logic_error("LinearElimination::Expand: sizes " + std::to_string(reduced.size()) + " -> " +
                                std::to_string(full.size()) + ", expected " + std::to_string(ReducedSize()) +
                                " -> " + std::to_string(FullSize()));
  }
  double sum = 0.0;
  for (int i = 0, r = 0; i < FullSize(); ++i) {
    if (i == index_) continue;
    full[i] = reduced[r++];
    sum += c_[i] * full[i];
  }
  full[index_] = (rhs_ - sum) / c_[index_];
}

Eigen::VectorXd LinearElimination::Expand(const Eigen::Ref<const Eigen::VectorXd>& reduced) const {
  Eigen::VectorXd full(FullSize());
  Expand(reduced, full);
  return full;
}

Eigen::VectorXd LinearElimination::Reduce(const Eigen::Ref<const Eigen::VectorXd>& full) const {
  if (full.size() != FullSize()) throw std::logic_error("LinearElimination::Reduce: wrong size");
  Eigen::VectorXd reduced(ReducedSize());
  for (int i = 0, r = 0; i < FullSize(); ++i) {
    if (i != index_) reduced[r++] = full[i];
  }
  return reduced;
}

}  // namespace rfekit::optim
