// The motion stage of the stack: the reaching motion towards the predicted OTP, as the behaviour
// asks. A requested reach starts once the prediction is initiated and its OTP is reachable
// (checked again every 0.1 s while it is not), with the arm that holds the object when the robot
// gives and the arm on the OTP's side when it receives (motion.receive_arm); it re-targets the
// adaption to every new integrated OTP, shifted to where the object is when the hands meet (the
// visual trigger's hand offset), and keeps the arm where it is when no reach is requested. Goals
// come in the world frame and are moved into the arm's root frame (torso_upper) at the current
// joints. The retreat to the ready pose is planned when the behaviour says so (escaping first if
// noise left the arm in collision), or the arm holds with the reason shown.
#pragma once

#include "hs/common/scene.hpp"
#include "hs/motion/reach.hpp"
#include "hs/motion/retreat.hpp"
#include "hs/stack/prediction_stage.hpp"

#include <filesystem>
#include <memory>
#include <vector>

namespace hs {

class MotionStage {
 public:
  MotionStage(const RobotModel& model, const Params& params, const std::filesystem::path& bt_directory);

  /// One cycle after the prediction stage consumed the newest batch; `robot_q` are the measured
  /// joints. Returns what to send now (possibly nothing).
  /// `reach`: the behaviour wants the arm to reach (before the onset, too: a proactive reach goes
  /// to the integrated OTP, which is the static one until the person moves).
  Commands step(Seconds now, const VecX& robot_q, const PredictionStage& prediction, bool reach);
  /// A new handover begins: the next requested reach starts afresh.
  void new_handover();
  /// Whether every joint of the handover arm is within `tolerance` of the ready pose.
  bool at_ready(const VecX& robot_q, double tolerance) const;
  void set_params(const Params& params) { params_ = params; }
  /// Ends the reach and plans the way back to the ready pose (the transfer is done); the next reach
  /// waits for the next handover.
  Commands retreat(Seconds now, const VecX& robot_q);
  /// The hand that holds the object (nothing: none): its geometry joins every collision check,
  /// and that arm gives.
  void set_carrying(std::optional<Side> hand);

  /// BT/AT traces, the goal (world frame) and the reach status as a signal.
  void fill(Scene& scene) const;
  /// The reach of the handover arm.
  const Reach& reach() const { return *reach_[static_cast<int>(arm_)]; }
  /// The arm of the current (or last) handover; chosen when its reach starts.
  Side arm() const { return arm_; }
  /// The base trajectories and each arm's ready pose.
  const BtDatabase& database() const { return db_; }
  /// Whether this handover's reach has started (its arm is chosen).
  bool reach_started() const { return reached_for_handover_; }
  /// The reach cannot go on: its BT was refused (it would collide). An adaption that stops at a
  /// collision or times out is taken up again (motion.at.resume_delay); the behaviour's timeouts
  /// end a reach that never gets there.
  bool failed() const;
  /// The last retreat (status kSafeStop with an empty reason before the first one).
  const RetreatPlan& retreat() const { return retreat_; }

 private:
  const RobotModel& model_;
  Params params_;
  BtDatabase db_;
  SelfCollisionChecker checker_;
  /// Per Side: only that arm's pairs with the rest of the robot (the adaption keeps clear by them).
  std::vector<SelfCollisionChecker> clearance_;
  /// The arm for a goal (in torso_upper) in this handover.
  Side choose_arm(const Vec3& goal_in_root) const;
  Reach& active() { return *reach_[static_cast<int>(arm_)]; }
  /// The reach goal in torso_upper for an OTP (world): where the object will be when the hands meet.
  Vec3 goal_in_root(const Vec3& otp) const;

  std::unique_ptr<Reach> reach_[2];  ///< per Side
  std::unique_ptr<RetreatPlanner> retreat_planner_[2];
  RetreatPlan retreat_;
  Side arm_ = Side::kRight;
  std::optional<Side> carrying_;
  bool retreated_ = false;  ///< this handover's retreat was planned
  int torso_link_ = -1;
  Iso3 root_in_world_ = Iso3::Identity();  ///< torso_upper when the reach started
  bool reached_for_handover_ = false;  ///< a reach was started in this handover
  std::optional<Seconds> stopped_at_;  ///< when the adaption stopped (collision) before it resumes
};

}  // namespace hs
