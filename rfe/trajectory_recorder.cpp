#include "rfe/trajectory_recorder.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rfekit::rfe {

bool TrajectoryRecorderOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(interval >= 0.0) || !std::isfinite(interval)) {
    out << "TrajectoryRecorderOptions::interval = " << interval << " s; expected finite >= 0";
  } else if (!(time_tolerance >= 0.0 && time_tolerance < 0.5)) {
    out << "TrajectoryRecorderOptions::time_tolerance = " << time_tolerance
        << "; expected in [0, 0.5)";
  } else if (expected_samples < 0) {
    out << "TrajectoryRecorderOptions::expected_samples = " << expected_samples
        << "; expected >= 0";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

TrajectoryRecorder::TrajectoryRecorder(const TrajectoryRecorderOptions& options)
    : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  times_.reserve(static_cast<std::size_t>(options_.expected_samples));
}

void TrajectoryRecorder::Clear() {
  times_.clear();
  values_.clear();
  next_index_ = 0;
  last_on_grid_ = true;
}

void TrajectoryRecorder::Append(double t, Eigen::Ref<const Eigen::VectorXd> x) {
  times_.push_back(t);
  values_.insert(values_.end(), x.data(), x.data() + x.size());
}

bool TrajectoryRecorder::OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t step,
                                const DenseOutput* dense) {
  if (step == 0) {
    Clear();
    state_size_ = static_cast<int>(x.size());
    t0_ = t;
    scratch_.resize(x.size());
    values_.reserve(static_cast<std::size_t>(options_.expected_samples) * x.size());
    Append(t, x);
    next_index_ = 1;
    return true;
  }
  if (!last_on_grid_) {  // drop the provisional final sample of the previous call
    times_.pop_back();
    values_.resize(values_.size() - static_cast<std::size_t>(state_size_));
    last_on_grid_ = true;
  }
  if (options_.interval == 0.0) {
    Append(t, x);
    return true;
  }
  const double snap = options_.time_tolerance * options_.interval;
  for (;;) {
    const double t_out = t0_ + static_cast<double>(next_index_) * options_.interval;
    if (t_out > t + snap) break;
    if (t_out >= t - snap) {
      Append(t_out, x);  // on the step end (within the snap tolerance)
    } else if (dense == nullptr) {
      // No interpolant (a foreign caller): record the step end at its own time, once.
      if (times_.back() < t) Append(t, x);
    } else {
      dense->Evaluate(t_out, scratch_);
      Append(t_out, scratch_);
    }
    ++next_index_;
  }
  if (options_.record_final && times_.back() < t - snap) {
    Append(t, x);  // provisional: replaced if the integration goes on
    last_on_grid_ = false;
  }
  return true;
}

Eigen::Map<const Eigen::VectorXd> TrajectoryRecorder::State(std::int64_t k) const {
  if (k < 0 || k >= SampleCount()) {
    throw std::out_of_range("TrajectoryRecorder::State: sample " + std::to_string(k) +
                            " not in [0, " + std::to_string(SampleCount()) + ")");
  }
  return Eigen::Map<const Eigen::VectorXd>(values_.data() + k * state_size_, state_size_);
}

Eigen::Map<const Eigen::MatrixXd> TrajectoryRecorder::States() const {
  return Eigen::Map<const Eigen::MatrixXd>(values_.data(), state_size_, SampleCount());
}

}  // namespace rfekit::rfe
