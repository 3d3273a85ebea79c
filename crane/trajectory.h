#pragma once
// Trajectories of simulations that are written out (docs/architecture.md: only those are recorded):
// one row of output channels per output step, with the channel table that names the columns.

#include <span>
#include <string_view>
#include <vector>

#include "crane/channel.h"

namespace rfekit::crane {

// Receives one row of output channels per output step (and the first and last states).
class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  virtual void OnRow(double t, std::span<const double> outputs) = 0;
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(ChannelTable channels) : channels_(std::move(channels)) {}

  const ChannelTable& channels() const { return channels_; }
  int rows() const { return static_cast<int>(t_.size()); }
  bool empty() const { return t_.empty(); }
  double time(int row) const { return t_[static_cast<size_t>(row)]; }
  const std::vector<double>& times() const { return t_; }
  double value(int row, int channel) const {
    return data_[static_cast<size_t>(row) * static_cast<size_t>(channels_.size()) +
                 static_cast<size_t>(channel)];
  }
  // All rows of one channel; the name must be in the table (std::logic_error otherwise).
  std::vector<double> Column(int channel) const;
  std::vector<double> Column(std::string_view name) const { return Column(channels_.Index(name)); }

  void Append(double t, std::span<const double> outputs);
  void Clear();

 private:
  ChannelTable channels_;
  std::vector<double> t_;     // s
  std::vector<double> data_;  // rows x channels, row-major
};

// A sink that appends to a Trajectory (which must outlive it).
class TrajectoryRecorder final : public TrajectorySink {
 public:
  explicit TrajectoryRecorder(Trajectory* trajectory) : trajectory_(trajectory) {}
  void OnRow(double t, std::span<const double> outputs) override { trajectory_->Append(t, outputs); }

 private:
  Trajectory* trajectory_;
};

}  // namespace rfekit::crane
