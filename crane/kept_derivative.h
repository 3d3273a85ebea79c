#pragma once
// The derivative a crane's system computed together with an accepted RK4 step's outputs, kept
// for the next step's first stage: RK4 asks for the outputs at the point where that stage starts,
// so one evaluation of five per step is saved. The reuse is keyed on the time and on the state's
// bits, so that the kept derivative is bit for bit the one the system computes alone (tested for
// each kind).

#include <cstring>
#include <limits>

#include <Eigen/Core>

namespace rfekit::crane {

class KeptDerivative {
 public:
  explicit KeptDerivative(int state_size)
      : bytes_(sizeof(double) * static_cast<size_t>(state_size)),
        x_(Eigen::VectorXd::Zero(state_size)),
        xdot_(Eigen::VectorXd::Zero(state_size)) {}

  // Nothing kept (new drives, or an evaluation into Slot() under way).
  void Forget() { time_ = std::numeric_limits<double>::quiet_NaN(); }
  // The kept derivative into xdot when (t, x) is where it was kept; false otherwise.
  bool Reuse(double t, const double* x, double* xdot) const {
    if (!(t == time_) || std::memcmp(x, x_.data(), bytes_) != 0) return false;
    std::memcpy(xdot, xdot_.data(), bytes_);
    return true;
  }
  // Where the evaluation with the outputs writes its derivative (Forget() first), then Keep(t, x).
  double* Slot() { return xdot_.data(); }
  void Keep(double t, const double* x) {
    time_ = t;
    std::memcpy(x_.data(), x, bytes_);
  }

 private:
  size_t bytes_;
  double time_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd x_, xdot_;  // the state and the derivative kept
};

}  // namespace rfekit::crane
