// The Floka model, loaded once per test binary.
#pragma once

#include "hs/model/chain.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/params.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hs::test {

inline std::filesystem::path floka_urdf() { return std::filesystem::path(HS_SOURCE_DIR) / Params{}.model.urdf; }

inline const RobotModel& floka() {
  static const RobotModel model = RobotModel::load_file(floka_urdf());
  return model;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Replaces the first occurrence of `from` (which must exist) in `text`.
inline std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("replace_once: '" + from + "' not found");
  return text.replace(at, from.size(), to);
}

}  // namespace hs::test
