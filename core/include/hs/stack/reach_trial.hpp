// One reach of one arm in the simulated robot alone (no world, no person): the reachability
// analysis of HANDOVER.md §7 (thesis 7.3.1) and the motion tests. The SimRobot runs at the physics
// rate with its joint trajectory controllers and series-elastic joints; the Reach runs at the
// adaption rate on the measured joints, and whatever it returns is sent at once — exactly as the
// stack does on the robot, only in lock-step simulated time.
//
// Besides the outcome, the trial re-checks independently what was sent: every command's targets
// against the self-collision checker and the joint limits, and the controller's desired joint
// speeds (from its desired positions at the physics rate) against the limits.
#pragma once

#include "hs/motion/reach.hpp"

#include <vector>

namespace hs {

struct ReachTrialOptions {
  bool record = false;  ///< keep the handover-frame traces and the AT's joint path
};

struct ReachTrial {
  ReachStatus outcome = ReachStatus::kIdle;  ///< kRejected, kReached, kCollisionStop or kTimeout
  std::string reason;
  std::string bt;               ///< selected BT
  double time = 0;              ///< start to the outcome [s]
  double final_error = 0;       ///< handover frame to the goal when it ended [m]
  Vec3 final_position = Vec3::Zero();  ///< handover frame when it ended (arm root frame)
  VecX final_q;                 ///< the robot's joints when it ended
  Seconds blend_time = 0;       ///< when the AT took over (from the start)
  int commands = 0;             ///< trajectories sent
  int colliding_commands = 0;   ///< sent commands whose targets collide (re-checked): must be 0
  double limit_excess = 0;      ///< largest excess of a sent target over its joint limits [rad]
  double urdf_speed_ratio = 0;  ///< max desired |qd| / URDF limit over the whole trial
  double bt_speed_ratio = 0;    ///< max desired |qd| / URDF limit while the BT ran
  double at_speed_ratio = 0;      ///< max commanded AT joint speed (target to target) / AT clamp
  double jtc_at_speed_ratio = 0;  ///< max desired |qd| / AT clamp, from one command duration after the BT's end
  int starved = 0;              ///< times the controller ran out of trajectory before the next came
  std::vector<Vec3> bt_trace, at_trace;
  std::vector<VecX> at_path;
};

/// Runs one reach from `start_q` (the whole robot's joints) to `goal` (arm root frame) until it is
/// reached, stops in collision or times out.
ReachTrial run_reach_trial(const RobotModel& model, const Params& params, const BtDatabase& database,
                           const SelfCollisionChecker& checker, Side arm, const Vec3& goal, const VecX& start_q,
                           const ReachTrialOptions& options = {});

}  // namespace hs
