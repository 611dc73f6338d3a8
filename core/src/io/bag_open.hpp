// Opening a ROS 1 bag for reading with one set of clear errors (private to core/io).
#pragma once

#include <rosbag/bag.h>

#include <filesystem>
#include <string>

namespace hs {

/// Checks that `path` is a ROS 1 bag and opens it; throws InputError naming the file and the problem.
void open_bag_for_reading(rosbag::Bag& bag, const std::filesystem::path& path);

/// Inside a catch block: turns the exception in flight (rosbag's, or a decompression failure)
/// into an InputError naming the file.
[[noreturn]] void rethrow_as_bag_error(const std::string& file);

}  // namespace hs
