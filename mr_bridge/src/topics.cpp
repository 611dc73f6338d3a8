#include "hs/mr/topics.hpp"

#include "hs/common/error.hpp"

#include <cctype>

namespace hs::mr {

bool TopicTree::valid_level(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name)
    if (c == '/' || c == '+' || c == '#' || std::isspace(static_cast<unsigned char>(c)) || c == '\0') return false;
  return true;
}

TopicTree::TopicTree(std::string site, std::string robot) : site_(std::move(site)), robot_(std::move(robot)) {
  if (!valid_level(site_)) throw InputError({"--site"}, "invalid site name '" + site_ + "' (no /, +, #, spaces)");
  if (!valid_level(robot_)) throw InputError({"--robot-id"}, "invalid robot id '" + robot_ + "' (no /, +, #, spaces)");
  root_ = "hs/v" + std::to_string(kProtocolVersion) + "/" + site_ + "/" + robot_;
}

std::string TopicTree::headset_pose(std::string_view headset_id) const {
  if (!valid_level(headset_id)) throw InputError({"headset id"}, "invalid headset id '" + std::string(headset_id) + "'");
  return root_ + "/headset/" + std::string(headset_id) + "/pose";
}

}  // namespace hs::mr
