// The transfer stage of the stack: feeds the force trigger with the handover arm's wrist F/T
// samples, its measured joints and the arm commands sent, the load trigger (while giving) with the
// same samples and the sensor's pose, the visual trigger with every tracked hand position and that
// arm's handover frame, and runs the transfer logic (open when giving; close softly and verify
// when receiving; regrasp). The behaviour starts the monitoring at the start of each handover; the
// robot gives when it carries the object.
#pragma once

#include "hs/common/scene.hpp"
#include "hs/stack/perception_stage.hpp"
#include "hs/transfer/force_trigger.hpp"
#include "hs/transfer/load_trigger.hpp"
#include "hs/transfer/transfer.hpp"
#include "hs/transfer/visual_trigger.hpp"

namespace hs {

class TransferStage {
 public:
  TransferStage(const RobotModel& model, const Params& params);

  /// Starts monitoring a handover of the `arm`'s hand; `giving`: the robot carries the object.
  void start(Seconds now, bool giving, Side arm);
  Side arm() const { return arm_; }
  void stop() { logic_.stop(); }
  bool monitoring() const { return logic_.state() == TransferState::kMonitoring; }
  /// Only the wrist counts (force and load, not the visual trigger): while the arm retreats from
  /// a handover that did not happen, a hand near the robot's is no reason to let go, a person
  /// holding on is.
  void set_wrist_only(bool on) { wrist_only_ = on; }
  /// True once per closing that met no object (the behaviour goes back to the adaption).
  bool take_regrasp() { return logic_.take_regrasp(); }

  /// One tick after the perception stage consumed `batch`; `sent` are the commands the stack sent
  /// this tick (the arm motion the force signal is normalised by). Returns hand commands.
  Commands step(Seconds now, const SensorBatch& batch, const PerceptionStage& perception, const Commands& sent,
                bool operator_trigger);
  void set_params(const Params& params);

  /// The force signal and threshold, the visual distance, the state and the triggers.
  void fill(Scene& scene) const;
  const TransferLogic& logic() const { return logic_; }
  /// The force trigger of the handover arm's wrist.
  const ForceTrigger& force() const { return current().force; }
  const VisualTrigger& visual() const { return visual_; }
  /// The load trigger of the handover arm's wrist.
  const LoadTrigger& load() const { return current().load; }

 private:
  const RobotModel& model_;
  Params params_;
  struct Arm {
    KinematicChain chain;
    int handover_link = -1, hand_var = -1, ft_link = -1;
    double hand_max = 1;
    ForceTrigger force;  ///< each wrist's chain runs all the time (its filters stay settled)
    LoadTrigger load;    ///< armed while this arm gives
  };
  const Arm& current() const { return arms_[static_cast<int>(arm_)]; }

  int torso_link_ = -1;
  std::vector<Arm> arms_;  ///< per Side
  Side arm_ = Side::kRight;
  Seconds started_ = 0;  ///< the monitoring's start
  VisualTrigger visual_;
  TransferLogic logic_;
  double hand_effort_ = 0, hand_closure_ = 0;
  bool carrying_ = false, wrist_only_ = false;
  std::size_t seen_history_ = 0;
};

}  // namespace hs
