// A handover session: a Source (the built-in simulator for now) stepped tick by tick, and the
// Scene it produces. Single-threaded and deterministic; the GUI runs one on its own thread
// (LiveSession) and `snapshot`, `sim` and the evaluations run one directly.
#pragma once

#include "commands.hpp"

#include "hs/common/scene.hpp"
#include "hs/sim/world.hpp"
#include "hs/stack/handover_stack.hpp"

#include <memory>

namespace hs::app {

class Session {
 public:
  /// `bt_directory`: the base trajectories (params.motion.bt.directory resolved against the assets).
  Session(const RobotModel& model, const Params& params, const Scenario& scenario, std::uint64_t seed,
          const std::filesystem::path& bt_directory);

  /// One tick of the stack (10 ms); returns what the sensors delivered in it.
  const SensorBatch& tick();
  Seconds now() const { return world_->now(); }
  bool finished() const { return world_->finished(); }
  double tick_period() const { return 0.01; }

  Scene scene() const;
  /// Live parameter edits, applied between ticks.
  void set_params(const Params& params, int revision);
  int param_revision() const { return revision_; }
  /// The operator's buttons (start / trigger, emergency stop, release): they act through the
  /// behaviour at the next tick, like the thesis's remote. Presses between ticks add up.
  void press(const OperatorInput& op);
  /// A face seen by another sensor than the robot's (a participant's headset): delivered with the
  /// next tick's sensors, stamped with that tick's time, like a face detection.
  void add_face(const FaceDetection& face);

  const SimWorld& world() const { return *world_; }
  const HandoverStack& stack() const { return stack_; }
  const PerceptionStage& perception() const { return stack_.perception(); }
  const PredictionStage& prediction() const { return stack_.prediction(); }
  const MotionStage& motion() const { return stack_.motion(); }
  const TransferStage& transfer() const { return stack_.transfer(); }
  const Params& params() const { return params_; }
  const RobotModel& model() const { return model_; }

 private:
  const RobotModel& model_;
  Params params_;
  std::unique_ptr<SimWorld> world_;
  HandoverStack stack_;
  SensorBatch batch_;
  OperatorInput pending_;
  std::vector<FaceDetection> pending_faces_;
  int revision_ = 0;
};

}  // namespace hs::app
