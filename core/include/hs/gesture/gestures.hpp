// Gestures (HANDOVER.md §9 and §10, thesis 5.1.2, 9.2.2, 9.2.3): motion generators that make the
// robot's state legible without taking part in the transfer itself. This module owns only their
// state; the behaviour state machine decides when each runs and sends what they return.
//
// - SecondArmGesture: the free arm while the other hands over (the first study's conditions).
//   C_low presents the free hand below the object (ready to receive / support); C_high first
//   protects the object from above (not ready yet), then presents below; none (control) keeps the
//   arm in its neutral (ready) pose. The target follows the object every cycle. Like the reach
//   (BT, then AT), the motion is in joint space towards a goal posture: for each new target the
//   best of several seeds (where the arm is, the mirror image of the handing arm, the neutral
//   pose, each also with the elbow bent) is iterated by damped least squares (eq 7.5) onto the
//   target position and palm direction, and kept only when it is collision-free with clearance;
//   while the object moves, a few iterations per cycle refine it. A joint reference closes a share
//   of the distance to that goal per second, limited in speed and acceleration, and is sent as
//   one short JTC command per cycle, long before the previous one ends. When the hand has to
//   cross the object's height it goes round via a point beside the object. Below `influence` the
//   free arm may approach the rest of the robot or the object only as fast as a velocity damper
//   allows, and is pushed away below `clearance` (distances by FCL on the collision model, only
//   the free arm's pairs and the object; their joint gradient by finite differences). On top,
//   every command is checked for self-collision with the robot's measured joints (and the object,
//   when the checker has it attached); a command in collision is withheld, the reference holds
//   and the arm stops at its last checked command.
// - GrabbingGesture: the receiving hand opens as the arm sets off, grabs a little in the air
//   part-way through the reach and is open again, ready to close, before the hand arrives.
// - readiness_motion(): the small arm motion at the end of the approach (forearm up and back).
//
// Frames: the arm root frame is torso_upper (as for the reach goals); "up" is the base frame's z,
// taken through the measured torso joints every cycle.
#pragma once

#include "hs/common/commands.hpp"
#include "hs/model/chain.hpp"
#include "hs/model/collision.hpp"
#include "hs/params/params.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hs {

enum class SecondArmPhase { kIdle, kNeutral, kProtect, kPresent, kReturn };
inline constexpr std::string_view kSecondArmPhaseNames[] = {"idle", "neutral", "protect", "present", "return"};
inline std::string_view to_string(SecondArmPhase p) {
  return kSecondArmPhaseNames[static_cast<int>(p)];
}

class SecondArmGesture {
 public:
  /// `arm`: the free arm (the left one while the right hands over); `neutral`: its ready pose
  /// (chain variables, e.g. BtDatabase::ready). The checker is used for every command. From
  /// `params`: the frames, the collision model's padding and allowed pairs, the object's size.
  SecondArmGesture(const RobotModel& model, const Params& params, Side arm, VecX neutral,
                   const SelfCollisionChecker& checker);

  /// Starts the gesture `p.kind` from the measured joints `robot_q` (all robot variables).
  void start(Seconds now, const VecX& robot_q, const SecondArmParams& p);
  /// One cycle of 1 / p.rate: the command to send now, or nothing (idle, resting in the neutral
  /// pose, or the command would collide). `object` is the held object's pose (centre, z along its
  /// axis) in the arm root frame: the handing arm's handover frame.
  std::optional<JointTrajectory> step(Seconds now, const VecX& robot_q, const Iso3& object, const SecondArmParams& p);
  /// C_high: stop protecting and present now (the behaviour became ready).
  void present();
  /// Ends the gesture: the arm goes back to neutral (step() keeps sending until it is there).
  void stop();

  SecondArmPhase phase() const { return phase_; }
  bool active() const { return phase_ != SecondArmPhase::kIdle; }
  /// Heading for the via point beside the object (crossing its height).
  bool passing() const { return passing_; }
  /// Presenting and within p.arrive_tolerance of the target below the object (readiness shown).
  bool presenting() const { return presenting_; }
  /// Where the free handover frame is heading (arm root frame; in the neutral and return phases
  /// the neutral pose's handover frame), and its distance from the measured handover frame [m].
  const Vec3& target() const { return target_; }
  double error() const { return error_; }
  /// Distance between the free arm and the rest of the robot or the object at the last cycle [m]
  /// (only computed below p.influence; +inf above), and that pair.
  double clearance() const { return clearance_now_; }
  const LinkPair& closest() const { return closest_; }
  /// Commands withheld because they would collide, and the last colliding pair ("a - b").
  int withheld() const { return withheld_; }
  const std::string& collision() const { return collision_; }
  const VecX& reference() const { return q_ref_; }
  const KinematicChain& chain() const { return chain_; }
  const std::string& controller() const { return controller_; }

 private:
  // Damped least squares (eq 7.5) iterated from q towards the target position and palm direction.
  // Each iteration keeps clear like the motion does (keep_clear).
  VecX solve(VecX q, const Vec3& goal, const Vec3& palm, int iterations, const VecX& robot_q, const SecondArmParams& p);
  // Free of collisions and (with the object) at least p.clearance from the rest of the robot.
  bool acceptable(const VecX& q, const VecX& robot_q, const SecondArmParams& p);
  // A fresh joint goal for a new target: the best of several IK seeds.
  void choose_goal(const Vec3& goal, const Vec3& palm, const VecX& robot_q, const SecondArmParams& p);
  // The smallest change to the step `dq` from q that keeps the free arm clear (the velocity
  // damper: the gap may shrink by gain * (gap - clearance)); the gap in `distance`.
  VecX keep_clear(const VecX& q, const VecX& dq, double gain, const VecX& robot_q, const SecondArmParams& p,
                  double* distance = nullptr);
  // The reference steps with velocity `desired`, inside the speed and acceleration limits; the
  // checked command, or nothing when the step would collide.
  std::optional<JointTrajectory> advance(const VecX& desired, const VecX& robot_q, const SecondArmParams& p);
  JointTrajectory command(const VecX& q, const SecondArmParams& p) const;
  Vec3 up(const VecX& robot_q) const;

  const RobotModel& model_;
  KinematicChain chain_, other_;  // the free arm, the handing arm
  ChainMirror mirror_;            // handing arm -> free arm
  std::string controller_;
  VecX neutral_;
  const SelfCollisionChecker& checker_;
  SelfCollisionChecker clearance_;  // only the free arm's pairs, with the object where it is now
  AttachedObject object_;
  std::optional<Iso3> object_attached_;  // the object pose the clearance model has
  int torso_link_ = -1, base_link_ = -1;
  SecondArmPhase phase_ = SecondArmPhase::kIdle;
  VecX q_ref_, v_ref_;  // the commanded reference and its velocity
  VecX q_goal_;         // where the reference is heading (joint space)
  int goal_key_ = -1;   // which target q_goal_ was chosen for (phase, via point)
  Seconds started_ = 0, pass_since_ = 0;
  std::optional<Seconds> arrived_at_;
  bool passing_ = false, passed_ = false;  // heading for the via point; done with it in this phase
  bool presenting_ = false, present_requested_ = false;
  bool resting_ = false;  // the last command put the arm onto the neutral pose; nothing more to send
  Vec3 target_ = Vec3::Zero();
  double error_ = 0;
  double clearance_now_ = 0;
  LinkPair closest_;
  int withheld_ = 0;
  std::string collision_;
};

/// armed: waiting for p.open_at; opening: the open command runs; open: open, waiting for the next
/// grab; closing / holding / reopening: one grab; ready: open and held open until the transfer.
enum class GrabPhase { kIdle, kArmed, kOpening, kOpen, kClosing, kHolding, kReopening, kReady };
inline constexpr std::string_view kGrabPhaseNames[] = {"idle",    "armed",   "opening",   "open",
                                                       "closing", "holding", "reopening", "ready"};
inline std::string_view to_string(GrabPhase p) {
  return kGrabPhaseNames[static_cast<int>(p)];
}

class GrabbingGesture {
 public:
  /// Starts the gesture for the receiving `hand`; `closure` is the hand's closure now, 0 (open)
  /// .. 1 (closed), which decides how long the first opening takes.
  void start(Seconds now, Side hand, double closure, const GrabbingParams& p);
  /// One tick with the reach progress (0 at the start, 1 at the goal; progress that goes back is
  /// ignored): the hand commands due now, in order.
  std::vector<HandCommand> step(Seconds now, double progress, const GrabbingParams& p);
  /// Ends the gesture (the transfer takes the hand over); no further commands.
  void stop() { phase_ = GrabPhase::kIdle; }

  GrabPhase phase() const { return phase_; }
  /// Open and held open: the hand can close for the transfer.
  bool ready() const { return phase_ == GrabPhase::kReady; }
  int grabs_done() const { return grabs_done_; }
  double progress() const { return progress_; }

 private:
  HandCommand command(HandCommand::Action action, const GrabbingParams& p) const;

  Side hand_ = Side::kRight;
  GrabPhase phase_ = GrabPhase::kIdle;
  Seconds since_ = 0;      // start of the current phase
  double phase_time_ = 0;  // how long the hand motion of the current phase takes [s]
  double progress_ = 0;
  int grabs_done_ = 0;
};

/// The readiness motion and why none was made (empty when it was).
struct ReadinessMotion {
  std::optional<JointTrajectory> trajectory;
  double duration = 0;  ///< [s], after stretching for the speed limit
  VecX peak;            ///< chain joints at the top of the motion
  std::string reason;
};

/// The small motion that signals readiness at the end of the approach: the arm's j0 and j3 rise by
/// p.shoulder_lift and p.elbow_lift (inside the joint limits) and come back to where they are in
/// `robot_q`, as one trajectory (up, back; zero velocity at both) for `controller`. The path is
/// checked for self-collision; nothing when it would collide.
ReadinessMotion readiness_motion(const KinematicChain& arm, const std::string& controller, const VecX& robot_q,
                                 const SelfCollisionChecker& checker, const ReadinessParams& p);

/// Every chain joint's URDF speed limit [rad/s]; 1 rad/s where the URDF gives none (as the simulator).
VecX urdf_speed_limit(const KinematicChain& chain);

}  // namespace hs
