// Library state behind RobotModel (internal to core/src/model and to tests/bench through
// hs/model/kdl_reference.hpp).
#pragma once

#include "hs/model/robot_model.hpp"

#include <kdl/tree.hpp>
#include <urdf_model/model.h>
#include <urdf_world/types.h>

namespace hs {

struct RobotModel::Impl {
  urdf::ModelInterfaceSharedPtr urdf;
  KDL::Tree tree;
  std::vector<std::vector<char>> adjacent;  ///< links x links
};

}  // namespace hs
