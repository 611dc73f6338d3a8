// Shared helpers of the simulator tests.
#pragma once

#include "hs/params/params.hpp"
#include "hs/sim/world.hpp"

#include <filesystem>

namespace hs::test {

inline const RobotModel& floka_model() {
  static const RobotModel model = RobotModel::load_file(std::filesystem::path(HS_SOURCE_DIR) / Params{}.model.urdf);
  return model;
}

inline Scenario task(int n) {
  const auto files = task_scenarios(std::filesystem::path(HS_SOURCE_DIR) / "config/scenarios");
  return load_scenario(files.at(static_cast<std::size_t>(n - 1)));
}

/// Sensors with neither noise nor bias, for exact checks.
inline Params quiet_params() {
  Params p;
  p.sim.ft.force_noise = p.sim.ft.torque_noise = 0;
  p.sim.ft.bias_force = p.sim.ft.bias_torque = 0;
  p.sim.ft.drift_force = p.sim.ft.drift_torque = 0;
  return p;
}

/// A right-arm trajectory to `q` (7 values) in `seconds`.
inline JointTrajectory right_arm_to(const RobotModel& m, const VecX& q, double seconds) {
  JointTrajectory t;
  t.controller = "right_arm";
  for (int i = 0; i < 7; ++i) t.joints.push_back("right_arm_j" + std::to_string(i));
  TrajectoryPoint p;
  p.positions = q;
  p.time_from_start = seconds;
  t.points.push_back(p);
  (void)m;
  return t;
}

/// Arm forward with the handover frame level, object held out in front of the robot.
inline VecX present_pose() {
  VecX q(7);
  q << 0.9, 0.0, 0.0, 0.65, 1.5708, 0.0, 0.0;
  return q;
}

}  // namespace hs::test
