#include "crane/channel.h"

#include <stdexcept>

namespace rfekit::crane {

ChannelTable::ChannelTable(std::initializer_list<Channel> channels) {
  for (const Channel& c : channels) Add(c);
}

int ChannelTable::Add(Channel channel) {
  if (channel.name.empty()) throw std::logic_error("ChannelTable: a channel needs a name");
  if (Find(channel.name)) {
    throw std::logic_error("ChannelTable: channel '" + channel.name + "' declared twice");
  }
  channels_.push_back(std::move(channel));
  return size() - 1;
}

void ChannelTable::AddAt(int index, Channel channel) {
  const std::string name = channel.name;
  if (Add(std::move(channel)) != index) {
    throw std::logic_error("ChannelTable: channel '" + name + "' out of order (expected at " +
                           std::to_string(index) + ")");
  }
}

std::optional<int> ChannelTable::Find(std::string_view name) const {
  for (int i = 0; i < size(); ++i) {
    if (channels_[static_cast<size_t>(i)].name == name) return i;
  }
  return std::nullopt;
}

int ChannelTable::Index(std::string_view name) const {
  if (const auto i = Find(name)) return *i;
  std::string known;
  for (const Channel& c : channels_) known += (known.empty() ? "" : ", ") + c.name;
  throw std::logic_error("ChannelTable: no channel '" + std::string(name) + "' (channels: " +
                         known + ")");
}

std::vector<std::string> ChannelTable::Names() const {
  std::vector<std::string> names;
  for (const Channel& c : channels_) names.push_back(c.name);
  return names;
}

std::vector<int> ChannelTable::TrajectoryIndices() const {
  std::vector<int> indices;
  for (int i = 0; i < size(); ++i) {
    if (channels_[static_cast<size_t>(i)].in_trajectory) indices.push_back(i);
  }
  return indices;
}

}  // namespace rfekit::crane
