// The combined handover behaviour (HANDOVER.md §10, thesis 9.2): a state machine over the handover
// phases for all four HTypes — the robot gives or receives (who holds the object), the person or
// the robot takes the initiative.
//
//   idle ──person ≤ approach_distance (a new one: after a handover the last must leave first)──▶ approach ──in the interaction space──▶ base_reach (2a)
//   base_reach ──BT done──▶ adapt (2b) ──trigger──▶ transfer ──released / verified──▶ retreat ──ready──▶ idle
//   transfer ──no object (regrasp)──▶ adapt          base_reach ──trigger (in-motion)──▶ transfer
//   any ──emergency stop──▶ stopped ──release──▶ retreat (arm out) / idle
//   retreat ──safe stop / timeout──▶ held (stuck) ──operator──▶ retreat
//
// It decides; the stack acts. Each tick it gets what the modules report (BehaviorInputs) and returns
// what should happen now (BehaviorDecision): track the hands, reach (to the prediction or
// proactively to the static OTP), monitor the transfer, retreat, hold, the readiness motion, the
// gaze phase and role, where to turn the torso. Every transition is an event with its time, cause
// and a detail. The operator's start trigger acts in every state (start the handover, reach now,
// trigger the transfer, retry the retreat); the emergency stop in every state.
#pragma once

#include "hs/common/math.hpp"
#include "hs/gaze/gaze.hpp"
#include "hs/params/behavior.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

enum class HandoverPhase { kIdle, kApproach, kBaseReach, kAdapt, kTransfer, kRetreat, kHeld, kStopped };
inline constexpr std::string_view kHandoverPhaseNames[] = {"idle",     "approach", "base_reach", "adapt",
                                                           "transfer", "retreat",  "held",       "stopped"};
inline constexpr int kHandoverPhaseCount = 8;
inline std::string_view to_string(HandoverPhase p) { return kHandoverPhaseNames[static_cast<int>(p)]; }
/// The phases of one handover proper: Base Reach, Adapt, Transfer.
inline bool in_handover(HandoverPhase p) {
  return p == HandoverPhase::kBaseReach || p == HandoverPhase::kAdapt || p == HandoverPhase::kTransfer;
}

/// Why a transition happened.
enum class TransitionCause {
  kPersonNear,      ///< a person within the approach / interaction distance
  kPersonLeft,      ///< the person went away or was lost
  kOnset,           ///< the person started to reach (the prediction is initiated)
  kBaseDone,        ///< the base trajectory handed over to the adaption
  kVisual,          ///< the transfer triggers
  kForce,
  kBoth,
  kOperator,        ///< the operator's start trigger
  kReleased,        ///< the giver's hand is open
  kVerified,        ///< the receiver's fingers hold the object
  kRegrasp,         ///< the receiver closed on nothing
  kReachFailed,     ///< the reach was rejected or stopped (collision) — the arm holds, then retreats
  kTimeout,
  kAtReady,         ///< the retreat arrived
  kSafeStop,        ///< no retreat could be planned
  kEmergencyStop,
  kEmergencyRelease,
};
inline constexpr std::string_view kTransitionCauseNames[] = {
    "person_near", "person_left", "onset",    "base_done", "visual",    "force",          "both",
    "operator",    "released",    "verified", "regrasp",   "reach_failed", "timeout",     "at_ready",
    "safe_stop",   "emergency_stop", "emergency_release"};
inline std::string_view to_string(TransitionCause c) { return kTransitionCauseNames[static_cast<int>(c)]; }

struct PhaseTransition {
  Seconds t = 0;
  HandoverPhase from = HandoverPhase::kIdle, to = HandoverPhase::kIdle;
  TransitionCause cause = TransitionCause::kOperator;
  std::string detail;
};

/// What the modules report this tick.
struct BehaviorInputs {
  Seconds now = 0;
  /// The nearest tracked person: horizontal distance from the robot [m] and bearing in the robot's
  /// base frame [rad], and the face height [m] when a face is seen; nothing when nobody is tracked.
  std::optional<double> person_distance, person_bearing, face_height;
  /// The person is in the interaction space: the perception stage started the hand tracking
  /// (within perception.start_distance, Space 2, or standing still nearby).
  bool person_engaged = false;
  bool robot_carries = false;       ///< the robot holds the object (it gives)
  bool onset = false;               ///< the OTP prediction is initiated (the person reaches out)
  bool static_otp = false;          ///< a static OTP exists (proactive reach possible)
  /// The reach as it stands: running the BT, adapting, reached (following), failed.
  bool reach_base = false, reach_adapting = false, reach_reached = false, reach_failed = false;
  std::string reach_reason;
  /// Transfer triggers of the current monitoring: the first one's cause (visual, force, both,
  /// operator); the logic's outcome.
  std::optional<TransitionCause> trigger;
  bool released = false, verified = false, regrasp = false;
  bool retreat_planned = false, retreat_safe_stop = false, arm_at_ready = false;
  Seconds retreat_duration = 0;  ///< of the planned retreat trajectory
  std::string retreat_reason;
  bool operator_start = false;
  bool emergency_stop = false, emergency_release = false;
};

/// What should happen now.
struct BehaviorDecision {
  HandoverPhase phase = HandoverPhase::kIdle;
  bool track_hands = false;       ///< hand tracking and OTP prediction on
  bool reach = false;             ///< the arm should reach (or keep reaching) for the handover
  bool proactive = false;         ///< reach to the static OTP without waiting for the onset
  bool new_handover = false;      ///< a new handover begins (once, entering Base Reach)
  bool start_monitoring = false;  ///< start the transfer monitoring now (once per handover, as the reach starts)
  bool monitor = false;           ///< triggers are watched
  bool wrist_only = false;        ///< only the wrist's triggers count (retreating with the object: someone holds on)
  bool start_retreat = false;     ///< plan and send the retreat now (once per entry)
  bool hold = false;              ///< emergency stop or stuck: the arm holds, the grasp stays
  bool readiness_motion = false;  ///< the small arm motion signalling readiness (once, at the end of the approach)
  bool operator_trigger = false;  ///< pass the operator's trigger on to the transfer logic
  std::optional<double> torso_yaw, torso_pitch;  ///< turn towards the person [rad]
  GazePhase gaze_phase = GazePhase::kIdle;
  GazeRole gaze_role = GazeRole::kGiver;
};

class HandoverBehavior {
 public:
  explicit HandoverBehavior(const BehaviorParams& p) : p_(p) {}
  void set_params(const BehaviorParams& p) { p_ = p; }

  BehaviorDecision step(const BehaviorInputs& in);

  HandoverPhase phase() const { return phase_; }
  Seconds phase_since() const { return since_; }
  const std::vector<PhaseTransition>& transitions() const { return transitions_; }
  int regrasps() const { return regrasps_; }
  /// Handovers that ended with the object changing hands (released or verified).
  int completed() const { return completed_; }

 private:
  void go(Seconds now, HandoverPhase to, TransitionCause cause, std::string detail = {});
  bool person_left(const BehaviorInputs& in) const;

  BehaviorParams p_;
  HandoverPhase phase_ = HandoverPhase::kIdle;
  HandoverPhase before_stop_ = HandoverPhase::kIdle;
  Seconds since_ = 0;
  bool entered_ = true;  ///< the current phase was entered this tick (its once-actions are due)
  std::optional<Seconds> person_seen_;
  std::vector<PhaseTransition> transitions_;
  int regrasps_ = 0, completed_ = 0;
  bool giving_ = false;     ///< the robot gives in this handover (fixed at the reach)
  bool proactive_ = false;  ///< reach without waiting for the onset (robot initiative or operator)
  bool monitoring_ = false;  ///< the transfer monitoring of this handover started
  bool awaiting_departure_ = false;  ///< a handover ended: wait for the person to leave before the next
  Seconds reach_started_ = 0;
  Seconds last_torso_ = -1e9;
};

}  // namespace hs
