// The handover stack (DESIGN.md data flow): perception -> prediction -> motion / transfer, one
// step per sensor batch, Commands out, a Scene of its state. The one place that wires the modules.
// Until the behaviour (the handover state machine, issue 9) decides, the sequencing is the interim
// one: a reach starts once the OTP prediction is initiated; the handover is monitored from the
// start of the reach, the robot gives when it carries the object; once the object changed hands
// the arm retreats to the ready pose.
#pragma once

#include "hs/common/scene.hpp"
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
  /// holds it (until the stack tracks its own grasp). Returns what to send.
  Commands step(Seconds now, const SensorBatch& batch, const std::optional<Iso3>& carried_object,
                bool operator_trigger = false);
  void set_params(const Params& params);

  /// The stack's part of the Scene (sensors, track, OTPs, reach, transfer); `source` names it.
  Scene scene(Seconds now, const std::string& source) const;

  const PerceptionStage& perception() const { return perception_; }
  const PredictionStage& prediction() const { return prediction_; }
  const MotionStage& motion() const { return motion_; }
  const TransferStage& transfer() const { return transfer_; }

 private:
  PerceptionStage perception_;
  PredictionStage prediction_;
  MotionStage motion_;
  TransferStage transfer_;
  bool transfer_started_ = false;
};

}  // namespace hs
