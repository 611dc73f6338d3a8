// The MQTT topic tree of the mixed-reality protocol (docs/mr_protocol.md): one root per site and
// robot, every topic name built here and nowhere else.
//
//   hs/v<version>/<site>/<robot>/<leaf>
#pragma once

#include <string>
#include <string_view>

namespace hs::mr {

inline constexpr int kProtocolVersion = 1;

class TopicTree {
 public:
  /// Throws InputError when a name is empty or holds '/', '+', '#' or whitespace.
  TopicTree(std::string site, std::string robot);

  const std::string& site() const { return site_; }
  const std::string& robot() const { return robot_; }
  const std::string& root() const { return root_; }

  std::string description() const { return root_ + "/description"; }  ///< retained: URDF + asset URLs
  std::string anchor() const { return root_ + "/anchor"; }            ///< retained: robot <-> headset frame
  std::string params() const { return root_ + "/params"; }            ///< retained: parameter state
  std::string params_set() const { return root_ + "/params/set"; }    ///< operator -> robot
  std::string command() const { return root_ + "/command"; }          ///< operator -> robot
  std::string state() const { return root_ + "/state"; }              ///< 30 Hz robot state
  std::string cloud() const { return root_ + "/cloud"; }              ///< decimated point cloud
  std::string overlay() const { return root_ + "/overlay"; }          ///< participant overlay
  std::string status() const { return root_ + "/status"; }            ///< retained online/offline, last will
  std::string headset_pose(std::string_view headset_id) const;        ///< headset -> robot
  std::string headset_pose_filter() const { return root_ + "/headset/+/pose"; }

  /// True when `name` may be used as one topic level.
  static bool valid_level(std::string_view name);

 private:
  std::string site_, robot_, root_;
};

}  // namespace hs::mr
