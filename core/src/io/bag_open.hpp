// Opening a ROS 1 bag for reading with one set of clear errors (private to core/io).
#pragma once

#include <rosbag/bag.h>

#include <filesystem>
#include <cstdint>
#include <optional>
#include <string>

namespace hs {

/// rosbag::Bag makes a pluginlib class loader for its encryptor when it is constructed and loads the
/// plugin on open and close; that loader is not thread-safe: two threads (evaluate --record with
/// workers) making or opening bags at once fail with "Could not create object of class type
/// rosbag::NoEncryptor", or crash. A SafeBag does all of those under one process-wide lock.
class SafeBag {
 public:
  SafeBag();
  ~SafeBag();
  SafeBag(const SafeBag&) = delete;
  SafeBag& operator=(const SafeBag&) = delete;
  void open(const std::string& file, std::uint32_t mode);
  void close();
  rosbag::Bag& operator*() { return *bag_; }
  rosbag::Bag* operator->() { return &*bag_; }

 private:
  std::optional<rosbag::Bag> bag_;
};

/// Checks that `path` is a ROS 1 bag and opens it; throws InputError naming the file and the problem.
void open_bag_for_reading(SafeBag& bag, const std::filesystem::path& path);

/// Inside a catch block: turns the exception in flight (rosbag's, or a decompression failure)
/// into an InputError naming the file.
[[noreturn]] void rethrow_as_bag_error(const std::string& file);

}  // namespace hs
