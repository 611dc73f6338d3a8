// What a joint trajectory must satisfy before anything moves: the one check shared by the simulated
// robot and the live robot source, so that no Source ever sends a target the other would refuse
// (DESIGN.md "Errors and bad input": no joint target outside limits).
#pragma once

#include "hs/common/commands.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/model.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hs {

/// Controller name -> the model variables it drives, in the controller's order.
using ControllerGroups = std::map<std::string, std::vector<int>>;

/// The robot's joint trajectory controllers: "right_arm" and "left_arm" (torso_upper to each
/// handover frame), "torso" and "lift" (base to torso_upper, revolute and prismatic joints), "head"
/// (the head base's joint and everything below it). The hands have no trajectory controller.
ControllerGroups controller_groups(const RobotModel& model, const FrameNames& frames);

/// Checks `t` against its controller: known controller, every joint belongs to it, at least one
/// point, sizes match, time_from_start positive and non-decreasing, finite positions inside the
/// joint limits, finite velocities. Returns why it must not be carried out, or nothing.
/// `slots` (optional) receives, per trajectory joint, its index within the controller's variables.
std::optional<std::string> check_trajectory(const RobotModel& model, const ControllerGroups& groups,
                                            const JointTrajectory& t, std::vector<int>* slots = nullptr);

}  // namespace hs
