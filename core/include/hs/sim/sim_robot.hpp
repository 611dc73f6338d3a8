// The simulated Floka: joint trajectory controllers per group (arms, torso, lift, head), series-
// elastic joints that track the desired state with a stiffness-dependent lag and ring after stops,
// joint position/velocity/acceleration limits, hands that close in ~2.4 s and stop on the object,
// and an emergency stop that holds every joint and keeps the grasp.
#pragma once

#include "hs/common/commands.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/params.hpp"
#include "hs/sim/jtc.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hs {

class SimRobot {
 public:
  SimRobot(const RobotModel& model, const Params& params, const VecX& initial_q);

  /// Controller names ("right_arm", "left_arm", "torso", "lift", "head") and their variables.
  const std::map<std::string, std::vector<int>>& controllers() const { return groups_; }

  /// Validates a trajectory (known controller and joints, finite values inside the joint limits)
  /// and hands it to the controller; returns the reason when it is rejected (nothing moves then).
  std::optional<std::string> command(Seconds now, const JointTrajectory& trajectory);
  void command(Seconds now, const HandCommand& hand);
  void set_arm_stiffness(double stiffness);
  void set_damping_ratio(double zeta) { params_.damping_ratio = zeta; }
  void emergency_stop(Seconds now);
  void release_stop();
  bool stopped() const { return estop_; }

  /// One physics step of length dt ending at t. `hand_limit[side]` stops that hand's closing at a
  /// closure (rad) where it meets the object; nothing = free.
  void step(Seconds t, double dt, const std::optional<double> hand_limit[2]);

  const VecX& q() const { return q_; }
  const VecX& qd() const { return qd_; }
  VecX effort() const;
  /// The hand's open/close variable (closure in rad) and its fully closed value.
  int hand_variable(Side side) const { return hand_var_[static_cast<int>(side)]; }
  double hand_closure(Side side) const { return q_[hand_var_[static_cast<int>(side)]]; }
  double hand_max(Side side) const { return hand_max_[static_cast<int>(side)]; }
  /// True while the hand's closing is stopped by the object.
  bool hand_blocked(Side side) const { return hands_[static_cast<int>(side)].blocked; }
  double arm_stiffness() const { return stiffness_; }
  int starved(const std::string& controller) const;
  /// Desired state of every variable at the last step (for diagnostics and tests).
  const VecX& desired() const { return q_des_; }

 private:
  struct Hand {
    double target = 0.0;
    double speed = 0.0;  // rad/s
    double stiffness = 1.0;
    bool blocked = false;
  };
  const RobotModel& model_;
  SimRobotParams params_;
  std::map<std::string, std::vector<int>> groups_;
  std::map<std::string, JointTrajectoryController> jtc_;
  std::vector<std::string> group_of_;  // per variable, "" for the hands
  VecX q_, qd_, q_des_;
  VecX lower_, upper_, vmax_;
  int hand_var_[2] = {-1, -1};
  double hand_max_[2] = {0, 0};
  Hand hands_[2];
  double stiffness_ = 1.0;
  bool estop_ = false;
};

}  // namespace hs
