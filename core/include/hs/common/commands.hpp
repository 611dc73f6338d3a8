// What the stack sends to a Source: joint trajectories (to the joint trajectory controllers), hand
// commands, stiffness, emergency stop. Plain values; the Source validates them before anything moves.
#pragma once

#include "hs/common/math.hpp"
#include "hs/common/types.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hs {

struct TrajectoryPoint {
  VecX positions;
  VecX velocities;  ///< empty: not given
  Seconds time_from_start = 0;
};

/// A joint trajectory for one controller. Like ROS control's JTC with start time zero: it replaces
/// whatever the controller runs and blends from the current state.
struct JointTrajectory {
  std::string controller;  ///< "right_arm", "left_arm", "torso", "head", "lift"
  std::vector<std::string> joints;
  std::vector<TrajectoryPoint> points;
};

struct HandCommand {
  Side side = Side::kRight;
  enum class Action { kOpen, kClose, kStop } action = Action::kOpen;
  double stiffness = 1.0;  ///< 0..1; reduced for a soft power grasp
};

struct Commands {
  Seconds stamp = 0;
  std::vector<JointTrajectory> trajectories;
  std::vector<HandCommand> hands;
  std::optional<double> arm_stiffness;  ///< 0..1 for both arms
  bool emergency_stop = false;          ///< hold every joint where it is, keep the grasp
  bool release_stop = false;            ///< leave the emergency stop

  bool empty() const {
    return trajectories.empty() && hands.empty() && !arm_stiffness && !emergency_stop && !release_stop;
  }
};

}  // namespace hs
