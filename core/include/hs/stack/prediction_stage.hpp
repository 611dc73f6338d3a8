// The prediction stage of the stack: feeds the OTP predictor with every frame the hand tracker
// tracked (in capture order, catch-up frames included), the giver's wrist and torso from the
// skeleton keypoints, the walking velocity from the person track (WalkingVelocity), and the receiver frame from the
// robot's torso. The handover is initiated when the tracker starts (the static OTP is fixed then);
// a new tracker start begins a new handover.
#pragma once

#include "hs/common/scene.hpp"
#include "hs/prediction/otp.hpp"
#include "hs/stack/perception_stage.hpp"

#include <deque>
#include <memory>

namespace hs {

class PredictionStage {
 public:
  PredictionStage(const RobotModel& model, const Params& params);
  /// With another method than `params.prediction.otp.method` (the evaluation runs the baselines).
  PredictionStage(const RobotModel& model, const Params& params, OtpMethod method);

  /// After the perception stage consumed `batch`.
  void consume(const SensorBatch& batch, const PerceptionStage& perception);
  void set_params(const Params& params);

  /// The newest prediction (t = capture time of the newest tracked frame).
  const OtpPrediction& latest() const { return latest_; }
  /// True from the handover's initiation (the static OTP is fixed) until the next reset.
  bool initiated() const { return initiated_; }
  /// The hand is held out and still (OtpParams::presented_*) while no reach was detected: the
  /// onset for the behaviour; latest() then has the hand as its OTP.
  bool presented() const { return presented_; }
  /// Every prediction since the handover was initiated, in capture order.
  const std::vector<OtpPrediction>& history() const { return history_; }
  const ReceiverFrame& receiver() const { return receiver_; }
  SceneOtp scene() const;

 private:
  void begin(Seconds now, const PerceptionStage& perception);

  const RobotModel& model_;
  Params params_;
  OtpMethod method_;
  std::unique_ptr<OtpPredictor> predictor_;
  WalkingVelocity walking_;  ///< from the person track
  ReceiverFrame receiver_;
  std::optional<Seconds> started_;  ///< the tracker start this handover belongs to
  Seconds fed_ = -1;                ///< newest capture stamp given to the predictor
  bool initiated_ = false;
  bool presented_ = false;
  std::optional<Seconds> still_since_;  ///< the tracked hand rests near still_at_ since
  Vec3 still_at_ = Vec3::Zero();
  Vec3 still_sum_ = Vec3::Zero();  ///< the samples since still_since_, summed: where the hand rests
  Eigen::Vector2d still_person_sum_ = Eigen::Vector2d::Zero();  ///< the person track over the same samples
  int still_n_ = 0;
  OtpPrediction latest_;
  std::vector<OtpPrediction> history_;
  std::deque<Vec3> dynamic_history_;
};

}  // namespace hs
