#pragma once
// An observer that records the trajectory at fixed output times t0 + k * interval (k = 0, 1, ...,
// computed by multiplication, so the times do not drift), using the integrator's dense output for
// times inside a step. Deterministic: the same integration gives the same samples.
//
// A sample time within `time_tolerance` * interval of a step's end takes that step's state exactly
// (fixed-step RK4 whose step divides the interval reproduces its own states). interval = 0 records
// every accepted step instead. Without dense output (never the case for rfekit's integrators)
// a step end is recorded at its own time. Storage grows as samples arrive (reserve with
// expected_samples); record only what is written out — functionals belong in their own observers.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "rfe/integrator.h"

namespace rfekit::rfe {

struct TrajectoryRecorderOptions {
  double interval = 0.0;         // s, spacing of output times; 0 = every accepted step; >= 0
  double time_tolerance = 1e-9;  // relative to interval: snap to a step end; in [0, 0.5)
  bool record_final = true;      // also record the last state seen if it is off the output grid
  std::int64_t expected_samples = 0;  // samples to reserve storage for; >= 0

  bool IsValid(std::string* error) const;
};

class TrajectoryRecorder final : public IntegrationObserver {
 public:
  // Throws std::invalid_argument if !options.IsValid().
  explicit TrajectoryRecorder(const TrajectoryRecorderOptions& options = {});

  bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t step,
              const DenseOutput* dense) override;

  // Forgets all samples (keeps the storage); the next OnStep with step 0 also does this.
  void Clear();

  std::int64_t SampleCount() const { return static_cast<std::int64_t>(times_.size()); }
  int StateSize() const { return state_size_; }
  const std::vector<double>& Times() const { return times_; }  // s
  // State of sample k (0 <= k < SampleCount()).
  Eigen::Map<const Eigen::VectorXd> State(std::int64_t k) const;
  // All samples, one column per sample (StateSize() x SampleCount()).
  Eigen::Map<const Eigen::MatrixXd> States() const;

 private:
  void Append(double t, Eigen::Ref<const Eigen::VectorXd> x);
  TrajectoryRecorderOptions options_;
  int state_size_ = 0;
  double t0_ = 0.0;
  std::int64_t next_index_ = 0;  // index k of the next output time t0 + k * interval
  bool last_on_grid_ = true;     // whether the last appended sample is a grid sample
  std::vector<double> times_;
  std::vector<double> values_;  // column-major, state_size_ per sample
  Eigen::VectorXd scratch_;
};

}  // namespace rfekit::rfe
