// The gesture stage of the stack (HANDOVER.md §9, thesis 5.1.2, 9.2.2, 9.2.3): the gestures the
// behaviour's phase calls for, run at the stack's rate, their commands returned with the rest.
//
// - the readiness motion, once, when the approach ends (the behaviour says so), on the arm on the
//   person's side (or the one holding the object);
// - giving: from the start of the reach, the free arm's gesture (gesture.second_arm.kind: C_low
//   presents the free hand below the object, C_high protects it from above first and presents
//   once the reach arrived, none keeps the arm neutral); it returns to neutral when the handover
//   is over;
// - receiving: the grabbing gesture on the receiving hand, paced by the reach's progress (the
//   share of the distance to the goal covered since the reach started); it stops when the
//   transfer takes the hand over.
#pragma once

#include "hs/behavior/behavior.hpp"
#include "hs/common/commands.hpp"
#include "hs/gesture/gestures.hpp"
#include "hs/model/collision.hpp"
#include "hs/motion/base_trajectory.hpp"
#include "hs/params/params.hpp"

#include <optional>
#include <vector>

namespace hs {

/// What the gestures need to know of the handover this tick.
struct GestureContext {
  HandoverPhase phase = HandoverPhase::kIdle;
  bool giving = false;         ///< the robot holds the object (the free arm gestures)
  bool reach_started = false;  ///< the handover arm set off
  Side arm = Side::kRight;     ///< the handover arm
  double reach_error = 0;      ///< distance of the handover frame to the reach goal [m]
  bool reached = false;        ///< the reach arrived (C_high presents now)
  std::optional<Iso3> object;  ///< the held object (world), while the robot holds it
  bool readiness = false;      ///< make the readiness motion now (once)
  Side readiness_arm = Side::kRight;
};

class GestureStage {
 public:
  /// `database`: the arms' chains and ready poses (a ready pose is the free arm's neutral pose).
  GestureStage(const RobotModel& model, const Params& params, const BtDatabase& database);

  Commands step(Seconds now, const VecX& robot_q, const GestureContext& c);
  void set_params(const Params& params) { params_ = params; }

  /// The free arm's gesture now running (its side), if any.
  std::optional<Side> second_arm() const { return second_; }
  const SecondArmGesture& second_arm_gesture(Side free) const { return second_arm_[static_cast<std::size_t>(free)]; }
  const GrabbingGesture& grabbing() const { return grabbing_; }
  /// Readiness motions sent, and why the last one was not (empty when it was).
  int readiness_sent() const { return readiness_sent_; }
  const std::string& readiness_note() const { return readiness_note_; }

 private:
  const RobotModel& model_;
  Params params_;
  const BtDatabase& database_;
  SelfCollisionChecker checker_;
  std::vector<SecondArmGesture> second_arm_;     ///< Side-indexed: that arm as the free one
  int torso_link_ = -1;
  int hand_var_[2] = {-1, -1};
  std::optional<Side> second_;
  Iso3 object_in_root_ = Iso3::Identity();  ///< the object's last pose in torso_upper
  GrabbingGesture grabbing_;
  bool grabbed_ = false;  ///< the grabbing gesture of this handover has started
  double start_error_ = 0;
  int readiness_sent_ = 0;
  std::string readiness_note_;
};

}  // namespace hs
