#include "crane/trajectory.h"

#include <stdexcept>
#include <string>

namespace rfekit::crane {

std::vector<double> Trajectory::Column(int channel) const {
  std::vector<double> column;
  column.reserve(t_.size());
  for (int r = 0; r < rows(); ++r) column.push_back(value(r, channel));
  return column;
}

void Trajectory::Append(double t, std::span<const double> outputs) {
  if (static_cast<int>(outputs.size()) != channels_.size()) {
    throw std::logic_error("Trajectory::Append: " + std::to_string(outputs.size()) +
                           " values for " + std::to_string(channels_.size()) + " channels");
  }
  t_.push_back(t);
  data_.insert(data_.end(), outputs.begin(), outputs.end());
}

void Trajectory::Clear() {
  t_.clear();
  data_.clear();
}

}  // namespace rfekit::crane
