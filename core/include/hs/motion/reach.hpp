// One reaching motion of one arm (HANDOVER.md §7, thesis 7.2): goal validation, base-trajectory
// selection (eq 7.1), the BT sent as one JTC trajectory after its whole joint path was checked for
// self-collision, then — `blend_before_end` before the BT ends — the adaption (AT) replaces it by
// trajectory replacement and carries the hand to the (possibly moving) goal.
//
// With `motion.bt.fit_to_goal` the BT is fitted to the goal: each waypoint is shifted in joint space
// by a share of (goal IK solution - BT end) that grows smoothly (minimum-jerk profile over the BT's
// time) from nothing at the start to all of it at the end. The gesture keeps its shape, its start
// and its timing, and ends on the goal — or as near as each joint's limits and speed limit allow
// (the IK is solved inside that box; the hand-made BTs run the shoulder at its limit already).
// While the BT runs, a goal that moved by `refit_distance` shifts the waypoints still ahead again
// (the one being approached stays, so the JTC's replacement is seamless); the AT follows what
// changes after the last waypoint began. Every command it
// returns has been checked; what it refuses to send is reported in `reason()`.
//
// Call start() once, then step() at the adaption rate with the robot's current joints; send what
// they return at once. Goals are in the arm root frame (torso_upper).
#pragma once

#include "hs/motion/adaption.hpp"
#include "hs/motion/base_trajectory.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hs {

enum class ReachStatus { kIdle, kRejected, kBaseTrajectory, kAdapting, kReached, kCollisionStop, kTimeout };
inline constexpr std::string_view kReachStatusNames[] = {"idle",    "rejected",       "base_trajectory", "adapting",
                                                         "reached", "collision_stop", "timeout"};
inline std::string_view to_string(ReachStatus s) { return kReachStatusNames[static_cast<int>(s)]; }

class Reach {
 public:
  /// `clearance`: optional, the arm's pairs only, for the adaption's velocity damper (Adaption).
  Reach(const BtDatabase& database, Side arm, const SelfCollisionChecker& checker,
        const SelfCollisionChecker* clearance = nullptr);

  /// Validates the goal, selects the BT and checks its joint path (from the current joints, every
  /// `motion.bt.check_step` rad) for self-collision. Returns the BT command, or nothing with status kRejected
  /// (no IK solution) or kCollisionStop (the BT would collide), and the reason.
  std::optional<JointTrajectory> start(Seconds now, const Vec3& goal, const VecX& robot_q, const MotionParams& p);
  /// A new goal (the OTP moved); the BT keeps running, the AT follows it.
  void set_goal(const Vec3& goal);
  /// The world's up direction in the arm's root frame, for the adaption's upright orientation.
  void set_vertical(const Vec3& up) { adaption_.set_vertical(up); }
  /// One cycle: the AT command to send now, or nothing (BT still running, done, stopped).
  std::optional<JointTrajectory> step(Seconds now, const VecX& robot_q, const MotionParams& p);
  /// Ends the reach (e.g. the transfer happened); the arm stops at its last command.
  void stop();
  /// Takes an adaption that stopped (collision stop or timeout) up again from its last command:
  /// the goal may have moved clear, and the timeout counts afresh from `now`. False (nothing
  /// changes) when there is nothing to resume: no adaption ran (a refused BT) or it is running.
  bool resume(Seconds now);
  /// The adaption has taken over from the BT (in this reach).
  bool adaption_started() const { return adaption_started_; }

  ReachStatus status() const { return status_; }
  const std::string& reason() const { return reason_; }
  /// BT or AT running (kReached keeps following the goal).
  bool active() const;
  Side arm() const { return arm_; }
  const Vec3& goal() const { return goal_; }
  Seconds started() const { return start_; }
  std::optional<Seconds> reached_at() const { return reached_at_; }
  Seconds blend_time() const { return blend_at_; }
  /// The selected BT as in the database (nullptr before start or when rejected).
  const BaseTrajectory* base_trajectory() const;
  /// The BT as last sent: fitted to the goal, or the database's (empty before start).
  const BaseTrajectory& sent_trajectory() const { return sent_bt_; }
  /// Times the BT was fitted to a moved goal while it ran.
  int refits() const { return refits_; }
  double epsilon() const { return epsilon_; }
  /// Handover-frame distance to the goal at the last step [m].
  double error() const { return error_; }
  /// Handover-frame positions (root frame) at each step during the BT, and during the AT.
  const std::vector<Vec3>& bt_trace() const { return bt_trace_; }
  const std::vector<Vec3>& at_trace() const { return at_trace_; }
  /// The chain joint targets the AT sent, oldest first (the retreat escapes back along them).
  const std::vector<VecX>& at_path() const { return at_path_; }
  int commands_sent() const { return sent_; }

 private:
  const BtDatabase& db_;
  Side arm_;
  const SelfCollisionChecker& checker_;
  Adaption adaption_;
  ReachStatus status_ = ReachStatus::kIdle;
  std::string reason_;
  int bt_index_ = -1;
  double epsilon_ = 0, error_ = 0;
  Vec3 goal_ = Vec3::Zero();
  Seconds start_ = 0, blend_at_ = 0;
  Seconds clock_ = 0;  ///< the timeout counts from here (the start, or the last resume)
  std::optional<Seconds> reached_at_;
  bool adaption_started_ = false;
  std::vector<Vec3> bt_trace_, at_trace_;
  std::vector<VecX> at_path_;
  int sent_ = 0;
  BaseTrajectory sent_bt_;  ///< the BT as last sent (fitted or as in the database)
  Vec3 fit_goal_ = Vec3::Zero();  ///< the goal it was last fitted to
  int refits_ = 0;

  /// `bt` with its waypoints from index `first` on shifted (minimum-jerk profile from the waypoint
  /// before `first`) so that it ends on `goal`, or as near as the joint limits, the speed limits and
  /// `fit_max_change` allow, clear of the body (nothing when no shift is possible).
  std::optional<BaseTrajectory> fit(const BaseTrajectory& bt, std::size_t first, const Vec3& goal, const VecX& robot_q,
                                    const MotionParams& p) const;
  /// While the BT runs: its remaining waypoints fitted to a goal that moved, timed from now.
  std::optional<JointTrajectory> refit(Seconds now, const VecX& robot_q, const MotionParams& p);
};

/// The arm's JTC name ("right_arm", "left_arm").
std::string arm_controller(Side arm);

}  // namespace hs
