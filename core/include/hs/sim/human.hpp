// The simulated person: a kinematic body of primitives that walks a straight, maximally smooth
// approach, stops at a sampled interpersonal distance, reaches with a minimum-jerk hand motion to an
// OTP drawn from the human figures of HANDOVER.md §3, and then gives (holds, pushes, pulls away and
// re-offers) or takes (holds, pulls) the object as its persona and the scenario's transfer style say,
// releases, and retracts. It reacts to what a person would see of the robot: its hands, their
// motion and closure, and who holds the object.
//
// World frame = the robot's base frame (x forward, z up); the person starts in front of the robot.
#pragma once

#include "hs/common/math.hpp"
#include "hs/common/rng.hpp"
#include "hs/common/types.hpp"
#include "hs/params/sim.hpp"
#include "hs/sim/scenario.hpp"

#include <array>
#include <optional>
#include <string>

namespace hs {

/// Joint positions of the body at one instant (index 0 = right, 1 = left, as Side).
struct HumanBody {
  Vec3 root = Vec3::Zero();  ///< on the floor, between the feet
  double yaw = 0.0;          ///< facing direction
  double height = 1.72;
  Vec3 head, neck, chest, pelvis;
  std::array<Vec3, 2> shoulder, elbow, wrist, palm, hip, knee, ankle;
  std::array<Mat3, 2> hand_frame;  ///< columns: finger direction, palm normal, thumb side
  std::array<double, 2> finger_curl{0.0, 0.0};  ///< 0 open .. 1 closed
  Vec3 face = Vec3::Zero();   ///< between the eyes
  Vec3 gaze = Vec3::UnitX();  ///< unit direction the person looks along

  Vec3 forward() const { return {std::cos(yaw), std::sin(yaw), 0.0}; }
  Vec3 left() const { return {-std::sin(yaw), std::cos(yaw), 0.0}; }
};

/// What the person sees of the robot and the object this instant.
struct HumanView {
  struct RobotHand {
    Iso3 handover = Iso3::Identity();  ///< handover frame pose
    Vec3 velocity = Vec3::Zero();
    double closure = 0.0;  ///< 0 open .. 1 closed
    bool holds_object = false;
  };
  std::array<RobotHand, 2> robot_hands;
  Vec3 robot_face = Vec3::Zero();
  Vec3 robot_torso = Vec3::Zero();  ///< a point on the torso axis, at the floor
  Iso3 object = Iso3::Identity();   ///< object pose (frame at its centre, z along its axis)
  bool object_held_by_robot = false;
  bool object_free = false;         ///< falling or on the floor
};

enum class HumanPhase { kApproach, kWait, kReach, kTransfer, kWithdraw, kReoffer, kRetract, kDone };
inline constexpr std::string_view kHumanPhaseNames[] = {"approach", "wait",    "reach",   "transfer",
                                                        "withdraw", "reoffer", "retract", "done"};

/// Facts about the person's behaviour, for scoring and evaluation (the stack never sees these).
struct HumanTruth {
  Persona persona = Persona::kNaive;
  Side hand = Side::kRight;
  TransferStyle style = TransferStyle::kHold;  ///< resolved (never kRandom)
  bool tests_robot = false;   ///< pulls the object away as the hand closes
  HumanPhase phase = HumanPhase::kApproach;
  Seconds stop_time = -1, reach_start = -1, reach_end = -1, contact_time = -1, release_time = -1;
  Seconds gave_up_time = -1;
  Vec3 planned_otp = Vec3::Zero();  ///< where the hand (palm) is meant to end
  Vec3 reach_start_point = Vec3::Zero();
  double reach_duration = 0.0;
  double stop_distance = 0.0;
  double force = 0.0;  ///< push/pull magnitude the person applies at the transfer [N]
  double reaction = 0.0;  ///< reaction time to the robot's offer (Table 5.2), when the robot leads
  int reoffers = 0;
};

class SimHuman {
 public:
  /// `rng` is the person's own stream; `giver` and `initiative` come from the scenario.
  SimHuman(const SimHumanParams& params, const Scenario& scenario, double object_mass, Rng rng);

  /// Advances the person to time t (steps of dt), reacting to `view`.
  void step(Seconds t, double dt, const HumanView& view);

  const HumanBody& body() const { return body_; }
  const HumanTruth& truth() const { return truth_; }
  bool is_giver() const { return giver_; }
  Side hand() const { return truth_.hand; }

  /// True while the person's hand grips the object.
  bool grips_object() const { return grip_; }
  /// Object pose when the person alone holds it (from the gripping hand).
  Iso3 object_in_hand() const;
  /// Force the person applies to the object (world, N): support of its weight plus push or pull.
  Vec3 force_on_object() const { return force_; }
  /// The push with which a giver presses the object into the robot's open hand (world, N; zero
  /// when not pressing): the robot's wrist feels it before its fingers close.
  Vec3 press_on_robot() const { return press_; }

  /// The grip point on an object at `object` for this person's hand (palm centre), given where the
  /// person stands.
  Vec3 grip_point(const Iso3& object) const;

 private:
  void update_body(Seconds t, double dt);
  void set_arm(int side, const Vec3& palm, const Vec3& palm_normal, double curl);
  Vec3 rest_palm(int side) const;
  void start_reach(Seconds t, const Vec3& target, double duration);
  Vec3 reach_position(Seconds t) const;

  SimHumanParams p_;
  Rng rng_;
  bool giver_;
  Initiative initiative_;
  double object_mass_;
  Posture posture_;
  HumanBody body_;
  HumanTruth truth_;

  // sampled once
  Vec3 start_root_, stop_root_;
  double walk_duration_ = 1.0;
  double reach_distance_ = -1.0;  // start reaching while walking at this distance (<0: never)
  double reaction_ = 0.0;         // Table 5.2 reaction time (robot initiative)
  double extra_delay_ = 0.0;
  double upper_arm_ = 0.3, forearm_ = 0.25, hand_len_ = 0.07, shoulder_half_ = 0.2;
  double otp_distance_ = 0.65, otp_lateral_ = 0.1, otp_height_ = 1.0;

  // running state
  Seconds phase_start_ = 0;
  Seconds walk_start_ = 0;
  Seconds decide_at_ = -1;        // when to start the reach
  Seconds robot_motion_onset_ = -1;
  Seconds robot_still_since_ = -1;
  Seconds robot_settled_since_ = -1;  ///< the robot's hands slower than settled_speed since
  Seconds grip_since_ = -1, both_since_ = -1, released_at_ = -1;
  bool grip_ = false;
  bool closing_ = false;
  Seconds closing_since_ = -1;
  double grip_gap_ = -1;  ///< palm to grip point at the last step (-1: not reaching)
  double curl_ = 0.0;
  Vec3 reach_from_ = Vec3::Zero(), reach_to_ = Vec3::Zero();
  Vec3 bow_ = Vec3::Zero();
  // A step of the whole body during a reach or while holding out (the lunge, the step in): the body
  // carries the hand along over the step (the walk's timing), while reach_to_ already holds where
  // it ends up. Cleared when a new reach starts from the palm.
  Vec3 carry_ = Vec3::Zero();
  /// The part of carry_ the body has not yet brought the hand at time t.
  Vec3 carry_ahead(Seconds t) const;
  /// Step the body by `shift` over `duration`, carrying the hand and the planned OTP along by
  /// `hand_shift` (the arm draws in by the rest).
  void step_body(Seconds t, const Vec3& shift, double duration, const Vec3& hand_shift);
  Seconds reach_t0_ = 0;
  double reach_T_ = 1.24;
  Vec3 palm_ = Vec3::Zero();      // current palm target of the active hand
  Vec3 palm_vel_ = Vec3::Zero();
  Vec3 force_ = Vec3::Zero();
  double lean_ = 0.0;             // forward bend of the upper body about the hips [rad]
  double support_ = 0.0;          // share of the object's weight the person carries
  double pp_force_ = 0.0;         // push (+) / pull (-) magnitude now
  Seconds both_pp_since_ = -1;    // both hold the object since (the tugs count from here)
  bool pressing_ = false;         // pushing the object into the robot's open hand
  Vec3 press_ = Vec3::Zero();     // with this force (world) [N]
  Vec3 object_offset_ = Vec3::Zero();  // object centre relative to the palm while gripping (world axes)
  bool object_attached_to_robot_ = false;
  Iso3 last_object_ = Iso3::Identity();
  HumanView last_view_;
  bool withdrew_ = false;
  bool stepped_ = false;  ///< stepped closer once because the robot's hand stayed out of reach
  double hand_gap_at_reach_ = -1;  ///< [m] the robot's nearest hand from the person when the own reach began
  Seconds last_meet_ = -1;  ///< last brought the object into the robot's stopped hand then
  double withdraw_wait_ = 1.2;  // [s] pause before offering again
};

}  // namespace hs

#include "hs/sim/raycast.hpp"

#include <vector>

namespace hs {

/// Centre of a whole hand (palm and fingers): 2 % of the body height beyond the palm centre along
/// the fingers. `side` 0 = right.
inline Vec3 hand_centre(const HumanBody& body, int side) {
  const auto k = static_cast<std::size_t>(side);
  return body.palm[k] + body.hand_frame[k].col(0) * (0.02 * body.height);
}

/// The body as ray-cast primitives (head, torso, limbs, palms and fingers), appended to `out`.
void human_primitives(const HumanBody& body, std::vector<RayPrimitive>& out);

}  // namespace hs
