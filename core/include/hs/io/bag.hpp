// ROS 1 bags (format 2.0, as rosbag writes them): what is in one — its topics with their message
// types, counts, rates and time span — read from the bag's index through Debian's rosbag storage
// library, without deserialising a message. A missing, truncated or foreign file is an InputError
// naming it; a bag that opens but has oddities (a topic with several types, messages out of order
// in the index, an empty bag) gets warnings instead.
#pragma once

#include "hs/common/types.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hs {

struct BagTopic {
  std::string topic;
  std::string type;  ///< e.g. sensor_msgs/JointState (several, comma-separated, if the bag mixes them)
  std::size_t messages = 0;
  Seconds first = 0, last = 0;  ///< receive stamps of its first and last message [s, bag time]

  /// Mean rate between the first and the last message [Hz]; 0 with fewer than two.
  double rate() const { return messages > 1 && last > first ? static_cast<double>(messages - 1) / (last - first) : 0.0; }
};

struct BagSummary {
  std::filesystem::path path;
  std::uintmax_t bytes = 0;
  std::uint32_t version = 0;     ///< format major.minor as 200 for 2.0
  std::size_t messages = 0;
  Seconds start = 0, end = 0;   ///< bag time of the first and last message
  std::vector<BagTopic> topics;  ///< sorted by topic name
  std::vector<std::string> warnings;

  Seconds duration() const { return end - start; }
};

/// Reads the bag's index; throws InputError (the file and what is wrong) when it cannot be read.
BagSummary summarize_bag(const std::filesystem::path& path);

}  // namespace hs
