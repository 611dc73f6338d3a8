#include "hs/behavior/behavior.hpp"

#include <algorithm>

namespace hs {

void HandoverBehavior::go(Seconds now, HandoverPhase to, TransitionCause cause, std::string detail) {
  transitions_.push_back({now, phase_, to, cause, std::move(detail)});
  phase_ = to;
  since_ = now;
  entered_ = true;
}

bool HandoverBehavior::person_left(const BehaviorInputs& in) const {
  if (in.person_distance) return *in.person_distance > p_.leave_distance;
  // lost: seen once, not for lost_timeout (an operator may start a handover nobody was seen for)
  return person_seen_ && in.now - *person_seen_ > p_.lost_timeout;
}

BehaviorDecision HandoverBehavior::step(const BehaviorInputs& in) {
  const Seconds now = in.now;
  if (in.person_distance) person_seen_ = now;
  // where an arm that may be out goes when the handover is abandoned
  const auto abandon = [&](TransitionCause cause, std::string detail = {}) {
    go(now, in.arm_at_ready ? HandoverPhase::kIdle : HandoverPhase::kRetreat, cause, std::move(detail));
  };

  if (in.emergency_stop && phase_ != HandoverPhase::kStopped) {
    before_stop_ = phase_;
    go(now, HandoverPhase::kStopped, TransitionCause::kEmergencyStop);
  }
  bool operator_trigger = false;
  switch (phase_) {
    case HandoverPhase::kStopped:
      if (in.emergency_release && !in.emergency_stop) abandon(TransitionCause::kEmergencyRelease);
      break;
    case HandoverPhase::kIdle:
      // after a handover the same person is not approached again until they went away
      if (awaiting_departure_ && (!in.person_distance || *in.person_distance > p_.leave_distance))
        awaiting_departure_ = false;
      if (in.operator_start) go(now, HandoverPhase::kBaseReach, TransitionCause::kOperator, "start");
      else if (!awaiting_departure_ && in.person_distance && *in.person_distance <= p_.approach_distance)
        go(now, HandoverPhase::kApproach, TransitionCause::kPersonNear);
      break;
    case HandoverPhase::kApproach:
      if (in.operator_start) go(now, HandoverPhase::kBaseReach, TransitionCause::kOperator, "start");
      else if (person_left(in)) go(now, HandoverPhase::kIdle, TransitionCause::kPersonLeft);
      else if (in.person_engaged) go(now, HandoverPhase::kBaseReach, TransitionCause::kPersonNear);
      break;
    case HandoverPhase::kBaseReach:
      if (in.operator_start) proactive_ = true;  // reach now, to the static OTP if nobody reached out
      if (in.trigger) go(now, HandoverPhase::kTransfer, *in.trigger);  // in-motion handover (expert shortcut)
      else if (in.reach_failed) abandon(TransitionCause::kReachFailed, in.reach_reason);
      else if (in.reach_adapting) go(now, HandoverPhase::kAdapt, TransitionCause::kBaseDone);
      else if (!in.reach_base && !in.onset && !proactive_ && now - since_ > p_.onset_timeout)
        abandon(TransitionCause::kTimeout, "nobody reached out");
      else if (now - since_ > p_.reach_timeout && (in.reach_base || in.onset || proactive_))
        abandon(TransitionCause::kTimeout, "reach");
      else if (person_left(in) && !in.reach_base) abandon(TransitionCause::kPersonLeft);
      break;
    case HandoverPhase::kAdapt:
      operator_trigger = in.operator_start;  // the operator triggers the transfer
      if (in.trigger) go(now, HandoverPhase::kTransfer, *in.trigger);
      else if (in.reach_failed) abandon(TransitionCause::kReachFailed, in.reach_reason);
      else if (now - reach_started_ > p_.reach_timeout) abandon(TransitionCause::kTimeout, "adapt");
      else if (person_left(in)) abandon(TransitionCause::kPersonLeft);
      break;
    case HandoverPhase::kTransfer:
      if (in.released || in.verified) {
        ++completed_;
        go(now, HandoverPhase::kRetreat, in.released ? TransitionCause::kReleased : TransitionCause::kVerified);
      } else if (in.regrasp) {
        if (++regrasps_ > p_.max_regrasps) go(now, HandoverPhase::kRetreat, TransitionCause::kRegrasp, "gave up");
        else go(now, HandoverPhase::kAdapt, TransitionCause::kRegrasp);
      } else if (now - since_ > p_.transfer_timeout) {
        go(now, HandoverPhase::kRetreat, TransitionCause::kTimeout, "transfer");
      }
      break;
    case HandoverPhase::kRetreat:
      if (!entered_ && in.arm_at_ready) {
        awaiting_departure_ = true;
        go(now, HandoverPhase::kIdle, TransitionCause::kAtReady);
      }
      else if (in.retreat_safe_stop) go(now, HandoverPhase::kHeld, TransitionCause::kSafeStop, in.retreat_reason);
      else if (now - since_ > in.retreat_duration + p_.retreat_timeout)
        go(now, HandoverPhase::kHeld, TransitionCause::kTimeout, "retreat");
      break;
    case HandoverPhase::kHeld:
      if (in.operator_start) go(now, HandoverPhase::kRetreat, TransitionCause::kOperator, "retry");
      else if (in.arm_at_ready) go(now, HandoverPhase::kIdle, TransitionCause::kAtReady);
      break;
  }

  // entry actions and what holds in the phase
  BehaviorDecision d;
  d.phase = phase_;
  const bool handover = in_handover(phase_);
  if (entered_ && phase_ == HandoverPhase::kBaseReach) {
    const TransitionCause cause = transitions_.back().cause;
    if (transitions_.back().from != HandoverPhase::kTransfer) {  // a new handover
      reach_started_ = now;
      regrasps_ = 0;
      giving_ = in.robot_carries;
      proactive_ = p_.initiative == BehaviorInitiative::kRobot || cause == TransitionCause::kOperator;
      monitoring_ = false;
      d.new_handover = true;
      d.readiness_motion = cause == TransitionCause::kPersonNear;
    }
  }
  if (!handover && phase_ != HandoverPhase::kStopped && phase_ != HandoverPhase::kHeld) giving_ = in.robot_carries;
  d.track_hands = handover;
  // the arm holds while the hand closes or opens: following the tracked hand then (the robot's
  // own fingers hide it, the track drifts by centimetres) pulls the grasp off the object; a
  // regrasp goes back to adapt
  d.reach = handover && phase_ != HandoverPhase::kTransfer &&
            (in.onset || proactive_ || in.reach_base || in.reach_adapting);
  // the triggers are watched from the start of the reach (before it the torso may still turn)
  if (d.reach && !monitoring_) d.start_monitoring = monitoring_ = true;
  d.monitor = handover && monitoring_;
  // a give that did not happen: the arm retreats with the object, but a person who took hold of
  // it as the reach timed out must not be pulled along: the wrist still lets go
  if (phase_ == HandoverPhase::kRetreat && in.robot_carries && monitoring_) d.monitor = d.wrist_only = true;
  d.proactive = proactive_ && in.static_otp;
  d.start_retreat = entered_ && phase_ == HandoverPhase::kRetreat;
  d.hold = phase_ == HandoverPhase::kStopped || phase_ == HandoverPhase::kHeld;
  d.operator_trigger = operator_trigger;

  // turn towards the person while approaching and reaching (thesis 9.2.2)
  // (only then: a turning torso shakes the hand the force trigger watches)
  const bool orient = phase_ == HandoverPhase::kApproach;
  if (orient && in.person_bearing && now - last_torso_ >= 1.0 / p_.torso_rate) {
    d.torso_yaw = std::clamp(*in.person_bearing, -p_.torso_yaw_limit, p_.torso_yaw_limit);
    const double face = in.face_height.value_or(p_.face_reference_height);
    d.torso_pitch = std::clamp(p_.torso_pitch_gain * (p_.face_reference_height - face), p_.torso_pitch_min,
                               p_.torso_pitch_max);
    last_torso_ = now;
  }

  const HandoverPhase shown = phase_ == HandoverPhase::kStopped ? before_stop_ : phase_;
  switch (shown) {
    case HandoverPhase::kIdle: d.gaze_phase = GazePhase::kIdle; break;
    case HandoverPhase::kApproach: d.gaze_phase = GazePhase::kApproach; break;
    case HandoverPhase::kBaseReach: d.gaze_phase = GazePhase::kReach; break;
    case HandoverPhase::kAdapt: d.gaze_phase = in.reach_reached ? GazePhase::kReachDone : GazePhase::kReach; break;
    case HandoverPhase::kTransfer: d.gaze_phase = GazePhase::kTransfer; break;
    case HandoverPhase::kRetreat:
    case HandoverPhase::kHeld:
    case HandoverPhase::kStopped: d.gaze_phase = GazePhase::kRetreat; break;
  }
  d.gaze_role = giving_ ? GazeRole::kGiver : GazeRole::kReceiver;
  entered_ = false;
  return d;
}

}  // namespace hs
