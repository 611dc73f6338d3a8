// The motion stage of the stack: the reaching motion towards the predicted OTP. Until the
// behaviour (the handover state machine) decides when to reach, it reaches with the right arm as
// soon as the prediction is initiated (the static OTP is fixed) and its OTP is reachable (checked
// again every 0.1 s while it is not), re-targets the adaption to every
// new integrated OTP, and ends the reach when the prediction is reset. Goals come in the world
// frame and are moved into the arm's root frame (torso_upper) at the current joints. When the
// handover ends (the prediction is reset) the arm retreats to the ready pose (planned, escaping
// first if noise left it in collision) or holds with the reason shown.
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
  Commands step(Seconds now, const VecX& robot_q, const PredictionStage& prediction);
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
  bool initiated_ = false;
  bool reached_for_handover_ = false;  ///< a reach was started in this handover
};

}  // namespace hs
