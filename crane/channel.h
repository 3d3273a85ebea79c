#pragma once
// Named channels: the drives a crane kind takes, the outputs it computes at every state, and the
// parts of its energy (docs/architecture.md: between modules they are addressed by name, never by
// position). A kind declares its tables once; trajectories, functionals, constraints, CSV columns
// and plots are built from them, and code outside the kind looks a channel up by name
// (`table.Index("rope_force")`) instead of using a fixed struct field.

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rfekit::crane {

struct Channel {
  std::string name;         // identifier, e.g. "rope_force" (letters, digits, '_')
  std::string unit;         // SI unit, e.g. "N", "rad/s^2"; "-" for dimensionless
  std::string description;  // one line for people: "hoist-rope tension S"
  // Written to trajectory.csv (the kind's documented column list); every channel is available to
  // functionals and constraints whether or not it is written.
  bool in_trajectory = false;
};

class ChannelTable {
 public:
  ChannelTable() = default;
  ChannelTable(std::initializer_list<Channel> channels);

  // Appends a channel and returns its index. A duplicate or empty name is a programming error of
  // the kind (std::logic_error naming it).
  int Add(Channel channel);
  // The same for a channel that must land at `index` (a kind's enum of its channels); out of
  // order is a programming error (std::logic_error naming the channel).
  void AddAt(int index, Channel channel);

  int size() const { return static_cast<int>(channels_.size()); }
  bool empty() const { return channels_.empty(); }
  const Channel& operator[](int index) const { return channels_.at(static_cast<size_t>(index)); }
  std::vector<Channel>::const_iterator begin() const { return channels_.begin(); }
  std::vector<Channel>::const_iterator end() const { return channels_.end(); }

  // The index of `name`, or nothing. For names that come from users (model files, options).
  std::optional<int> Find(std::string_view name) const;
  // The index of `name`; a missing name is a programming error (std::logic_error naming it and
  // the known channels). For names fixed in code.
  int Index(std::string_view name) const;
  std::vector<std::string> Names() const;
  // The channels written to trajectory.csv, in table order.
  std::vector<int> TrajectoryIndices() const;

 private:
  std::vector<Channel> channels_;
};

}  // namespace rfekit::crane
