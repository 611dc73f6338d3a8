// The motion stage of the stack: the reaching motion towards the predicted OTP, as the behaviour
// asks. A requested reach starts with the right arm once the prediction is initiated and its OTP
// is reachable (checked again every 0.1 s while it is not), re-targets the adaption to every new
// integrated OTP, and keeps the arm where it is when no reach is requested. Goals come in the
// world frame and are moved into the arm's root frame (torso_upper) at the current joints. The
// retreat to the ready pose is planned when the behaviour says so (escaping first if noise left
// the arm in collision), or the arm holds with the reason shown.
#pragma once

#include "hs/common/scene.hpp"
#include "hs/motion/reach.hpp"
#include "hs/motion/retreat.hpp"
#include "hs/stack/prediction_stage.hpp"

#include <filesystem>
#include <memory>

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
  /// Whether every arm joint is within `tolerance` of the ready pose.
  bool at_ready(const VecX& robot_q, double tolerance) const;
  void set_params(const Params& params) { params_ = params; }
  /// Ends the reach and plans the way back to the ready pose (the transfer is done); the next reach
  /// waits for the next handover.
  Commands retreat(Seconds now, const VecX& robot_q);
  /// Whether the right hand holds the object: its geometry joins every collision check.
  void set_carrying(bool carrying);

  /// BT/AT traces, the goal (world frame) and the reach status as a signal.
  void fill(Scene& scene) const;
  const Reach& reach() const { return *reach_; }
  /// The last retreat (status kSafeStop with an empty reason before the first one).
  const RetreatPlan& retreat() const { return retreat_; }

 private:
  const RobotModel& model_;
  Params params_;
  BtDatabase db_;
  SelfCollisionChecker checker_;
  std::unique_ptr<Reach> reach_;
  RetreatPlanner retreat_planner_;
  RetreatPlan retreat_;
  bool retreated_ = false;  ///< this handover's retreat was planned
  int torso_link_ = -1;
  Iso3 root_in_world_ = Iso3::Identity();  ///< torso_upper when the reach started
  bool reached_for_handover_ = false;  ///< a reach was started in this handover
};

}  // namespace hs
