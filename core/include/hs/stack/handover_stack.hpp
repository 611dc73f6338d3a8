// The handover stack (DESIGN.md data flow): perception -> prediction -> behaviour -> motion /
// transfer / gaze, one step per sensor batch, Commands out, a Scene of its state. The one place
// that wires the modules. The behaviour (core/behavior) decides the phase; the stages act on its
// decision: the reach when it asks for one, the transfer monitoring from the start of each
// handover, the retreat, the hold, the torso turned towards the person, the gaze pattern of the
// phase through the relay to the head.
#pragma once

#include "hs/behavior/behavior.hpp"
#include "hs/common/scene.hpp"
#include "hs/stack/gaze_stage.hpp"
#include "hs/stack/gesture_stage.hpp"
#include "hs/stack/motion_stage.hpp"
#include "hs/stack/perception_stage.hpp"
#include "hs/stack/prediction_stage.hpp"
#include "hs/stack/transfer_stage.hpp"

#include <filesystem>

namespace hs {

class HandoverStack {
 public:
  HandoverStack(const RobotModel& model, const Params& params, const std::filesystem::path& bt_directory);

  /// One tick at `now` with what arrived; `carried_object` is the object's pose while the robot
  /// holds it (from the Source's grasp state). Returns what to send.
  Commands step(Seconds now, const SensorBatch& batch, const std::optional<Iso3>& carried_object,
                const OperatorInput& op = {});
  void set_params(const Params& params);

  /// The stack's part of the Scene (sensors, track, OTPs, reach, transfer, gaze, phase); `source` names it.
  Scene scene(Seconds now, const std::string& source) const;

  const PerceptionStage& perception() const { return perception_; }
  const PredictionStage& prediction() const { return prediction_; }
  const MotionStage& motion() const { return motion_; }
  const TransferStage& transfer() const { return transfer_; }
  const GazeStage& gaze() const { return gaze_; }
  const GestureStage& gestures() const { return gestures_; }
  const HandoverBehavior& behavior() const { return behavior_; }
  const BehaviorDecision& decision() const { return decision_; }

 private:
  BehaviorInputs behavior_inputs(Seconds now, bool carrying, bool regrasp, const OperatorInput& op) const;
  GazeTargets gaze_targets(Seconds now, const VecX& q, const std::optional<Iso3>& carried_object) const;
  std::optional<JointTrajectory> torso_command(const VecX& q) const;

  const RobotModel& model_;
  Params params_;
  PerceptionStage perception_;
  PredictionStage prediction_;
  MotionStage motion_;
  TransferStage transfer_;
  GazeStage gaze_;
  GestureStage gestures_;
  HandoverBehavior behavior_;
  BehaviorDecision decision_;
  int hand_left_link_ = -1, hand_right_link_ = -1;
  std::vector<int> torso_vars_;  ///< torso_j0 (yaw), torso_j1 (pitch)
  std::vector<std::string> torso_joints_;
  bool stopped_sent_ = false;
  bool monitoring_due_ = false;  ///< the behaviour asked for the monitoring; it starts with the reach
};

}  // namespace hs
