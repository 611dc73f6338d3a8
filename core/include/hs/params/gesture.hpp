// Parameters of the gestures (core/gesture, HANDOVER.md §9 and §10, thesis 5.1.2, 9.2.2, 9.2.3):
// the second-arm gestures of the first study (C_low, C_high, control), the receiver's grabbing
// gesture and the small arm motion that signals readiness at the end of the approach.
// Defaults: speeds below the URDF limits of the Meka arm (HANDOVER.md §4), offsets from the hand
// and object geometry (the bottle is 0.18 m long), timings from the 1.5 s base trajectories.
#pragma once

#include "hs/params/field.hpp"

namespace hs {

/// Which second-arm gesture runs while the other arm hands over (thesis 5.1.2).
enum class SecondArmKind { kCLow, kCHigh, kNone };
inline constexpr std::string_view kSecondArmKindNames[] = {"c_low", "c_high", "none"};

/// The free arm's gesture: a goal posture by damped least squares (eq 7.5) for a target next to
/// the object, a joint reference moving to it, one short JTC command per cycle, every command
/// collision-checked.
struct SecondArmParams {
  SecondArmKind kind = SecondArmKind::kCLow;  // c_low | c_high | none (control: the arm stays neutral)
  double rate = 100.0;              // [Hz] gesture cycles (one JTC command each)
  double command_duration = 0.25;   // [s] time_from_start of each command (several cycles: never starved)
  double low_offset = 0.15;         // [m] free handover frame this far below the object centre (vertical)
  double high_offset = 0.16;        // [m] ... and this far above it while protecting (C_high)
  Vec3 pass_offset{0.0, 0.2, 0.0};  // [m] via point beside the object (arm root frame) when crossing its height
  double pass_tolerance = 0.05;     // [m] the via point counts as passed this close
  double pass_timeout = 2.5;        // [s] go on to the goal after this long at the via point
  double protect_hold = 0.6;        // [s] C_high: protect this long once above the object, then present
  double protect_timeout = 3.5;     // [s] C_high: present at the latest this long after the start
  double arrive_tolerance = 0.04;   // [m] a target counts as reached this close (protecting / presenting)
  double convergence_rate = 3.0;    // [1/s] share of the remaining joint distance the reference closes per second
  double damping = 0.1;             // [1] lambda of eq 7.5 (metres and weighted radians)
  double rotation_weight = 0.3;     // [1] weight of the palm-direction task against the position task
  Vec3 palm_normal{0.0, -1.0, 0.0};  // [1] out of the free palm, in its handover frame (the Floka left hand)
  double elbow_bend = 1.2;          // [rad] elbow flexion (j3) of the bent-elbow IK seeds
  int ik_iterations = 60;           // DLS iterations per seed when a new target gets its goal posture
  int ik_refine = 2;                // DLS iterations per cycle that follow a moving target
  double clearance = 0.01;          // [m] the free arm is pushed away from the robot and object below this
  double influence = 0.06;          // [m] below this distance the approach is slowed by a velocity damper
  double clearance_gain = 4.0;      // [1/s] damper gain: the gap may shrink at gain * (gap - clearance)
  double speed_fraction = 0.7;      // [1] joint speed clamp as a share of each joint's URDF limit
  double max_acceleration = 2.0;    // [rad/s^2] of the reference: smooth starts, legible motion
  double neutral_tolerance = 0.01;  // [rad] the arm is neutral when every joint is this close

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.kind, {.name = "kind", .live = true, .doc = "second-arm gesture taken at the start of a handover",
               .choices = kSecondArmKindNames});
    v(s.rate, {.name = "rate", .unit = "Hz", .min = 10, .max = 1000, .doc = "gesture cycles per second"});
    v(s.command_duration, {.name = "command_duration", .unit = "s", .min = 0.02, .max = 2, .live = true,
                           .doc = "time_from_start of each gesture command"});
    v(s.low_offset, {.name = "low_offset", .unit = "m", .min = 0.0, .max = 0.5, .live = true,
                     .doc = "free hand this far below the object centre when presenting"});
    v(s.high_offset, {.name = "high_offset", .unit = "m", .min = 0.0, .max = 0.5, .live = true,
                      .doc = "free hand this far above the object centre when protecting (c_high)"});
    v(s.pass_offset, {.name = "pass_offset", .unit = "m", .min = -0.5, .max = 0.5, .live = true,
                      .doc = "via point beside the object (arm root frame) when the hand crosses its height"});
    v(s.pass_tolerance, {.name = "pass_tolerance", .unit = "m", .min = 0.005, .max = 0.3, .live = true,
                         .doc = "the via point counts as passed this close"});
    v(s.pass_timeout, {.name = "pass_timeout", .unit = "s", .min = 0.1, .max = 20, .live = true,
                       .doc = "go on to the goal after this long heading for the via point"});
    v(s.protect_hold, {.name = "protect_hold", .unit = "s", .min = 0, .max = 10, .live = true,
                       .doc = "c_high protects this long above the object before presenting"});
    v(s.protect_timeout, {.name = "protect_timeout", .unit = "s", .min = 0.1, .max = 30, .live = true,
                          .doc = "c_high presents at the latest this long after the start"});
    v(s.arrive_tolerance, {.name = "arrive_tolerance", .unit = "m", .min = 0.005, .max = 0.3, .live = true,
                           .doc = "a gesture target counts as reached this close"});
    v(s.convergence_rate, {.name = "convergence_rate", .unit = "1/s", .min = 0.1, .max = 50, .live = true,
                           .doc = "share of the remaining distance to the goal posture closed per second"});
    v(s.damping, {.name = "damping", .unit = "1", .min = 1e-4, .max = 2, .live = true,
                  .doc = "lambda of the damped least squares (eq 7.5)"});
    v(s.rotation_weight, {.name = "rotation_weight", .unit = "1", .min = 0, .max = 1, .live = true,
                          .doc = "weight of the palm direction against the hand position"});
    v(s.palm_normal, {.name = "palm_normal", .unit = "1", .min = -1, .max = 1,
                      .doc = "direction out of the free palm in its handover frame"});
    v(s.elbow_bend, {.name = "elbow_bend", .unit = "rad", .min = 0, .max = 2.3, .live = true,
                     .doc = "elbow flexion of the bent-elbow IK seeds of the goal posture"});
    v(s.ik_iterations, {.name = "ik_iterations", .min = 1, .max = 5000, .live = true,
                        .doc = "IK iterations per seed when a new target gets its goal posture"});
    v(s.ik_refine, {.name = "ik_refine", .min = 0, .max = 100, .live = true,
                    .doc = "IK iterations per cycle that follow a moving target"});
    v(s.clearance, {.name = "clearance", .unit = "m", .min = 0, .max = 0.3, .live = true,
                    .doc = "the free arm is pushed away from the robot and the object below this distance"});
    v(s.influence, {.name = "influence", .unit = "m", .min = 0, .max = 0.5, .live = true,
                    .doc = "below this distance the free arm's approach is slowed (velocity damper)"});
    v(s.clearance_gain, {.name = "clearance_gain", .unit = "1/s", .min = 0, .max = 50, .live = true,
                         .doc = "the gap to the closest part may shrink at gain * (gap - clearance)"});
    v(s.speed_fraction, {.name = "speed_fraction", .unit = "1", .min = 0.01, .max = 1, .live = true,
                         .doc = "joint speed clamp of the gesture as a share of each joint's URDF limit"});
    v(s.max_acceleration, {.name = "max_acceleration", .unit = "rad/s^2", .min = 0.05, .max = 50, .live = true,
                           .doc = "joint acceleration limit of the gesture reference"});
    v(s.neutral_tolerance, {.name = "neutral_tolerance", .unit = "rad", .min = 1e-4, .max = 0.2, .live = true,
                            .doc = "the free arm is neutral when every joint is this close"});
  }
};

/// The receiver's grabbing gesture (thesis 9.2.3, after Lee et al.): the hand opens as the arm
/// sets off, makes a small grab in the air part-way through the reach and is open again, ready to
/// close, before the hand arrives. Progress is the reach's share done, 0..1.
struct GrabbingParams {
  double open_at = 0.0;        // [1] progress at which the hand opens
  double grab_at = 0.3;        // [1] progress at which the (first) grab starts
  double ready_at = 0.9;       // [1] from here on the hand is held open, ready to close at the handover
  int grabs = 1;               // small grabs in the air
  double grab_closure = 0.2;   // [1] share of the full closure of each grab
  double grab_hold = 0.15;     // [s] a grab holds its closure this long before reopening
  double grab_pause = 0.2;     // [s] open pause between two grabs
  double hand_time = 2.4;      // [s] the hand's full open-to-closed time at the gesture's finger stiffness
  double stiffness = 1.0;      // [1] finger stiffness of the gesture (the Meka hand is slower below 1)

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.open_at, {.name = "open_at", .unit = "1", .min = 0, .max = 1, .live = true,
                  .doc = "reach progress at which the receiving hand opens"});
    v(s.grab_at, {.name = "grab_at", .unit = "1", .min = 0, .max = 1, .live = true,
                  .doc = "reach progress at which the grab in the air starts"});
    v(s.ready_at, {.name = "ready_at", .unit = "1", .min = 0, .max = 1, .live = true,
                   .doc = "reach progress from which the hand is held open, ready to close"});
    v(s.grabs, {.name = "grabs", .min = 0, .max = 5, .live = true, .doc = "small grabs in the air"});
    v(s.grab_closure, {.name = "grab_closure", .unit = "1", .min = 0.01, .max = 0.8, .live = true,
                       .doc = "share of the full hand closure of each grab"});
    v(s.grab_hold, {.name = "grab_hold", .unit = "s", .min = 0, .max = 2, .live = true,
                    .doc = "a grab holds its closure this long before reopening"});
    v(s.grab_pause, {.name = "grab_pause", .unit = "s", .min = 0, .max = 2, .live = true,
                     .doc = "open pause between two grabs"});
    v(s.hand_time, {.name = "hand_time", .unit = "s", .min = 0.2, .max = 10,
                    .doc = "the hand's full open-to-closed time at the gesture's finger stiffness"});
    v(s.stiffness, {.name = "stiffness", .unit = "1", .min = 0.05, .max = 1, .live = true,
                    .doc = "finger stiffness of the grabbing gesture"});
  }
};

/// The small arm motion at the end of the approach (thesis 9.2.2): the forearm rises a little and
/// comes back. Positive lifts raise the hand on either arm (the Meka's j0 and j3 mirror with sign +1).
struct ReadinessParams {
  double shoulder_lift = 0.12;      // [rad] added to j0 (shoulder flexion) at the top of the motion
  double elbow_lift = 0.3;          // [rad] added to j3 (elbow flexion)
  double duration = 1.8;            // [s] up and back; stretched when a joint would be too fast
  double joint_speed_limit = 0.5;   // [rad/s] per-joint peak speed (never above the URDF limit)
  double check_step = 0.02;         // [rad] the motion's joint path is collision-checked at this spacing

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.shoulder_lift, {.name = "shoulder_lift", .unit = "rad", .min = -0.5, .max = 0.5, .live = true,
                        .doc = "shoulder flexion added at the top of the readiness motion"});
    v(s.elbow_lift, {.name = "elbow_lift", .unit = "rad", .min = -0.8, .max = 0.8, .live = true,
                     .doc = "elbow flexion added at the top of the readiness motion"});
    v(s.duration, {.name = "duration", .unit = "s", .min = 0.2, .max = 10, .live = true,
                   .doc = "duration of the readiness motion, up and back"});
    v(s.joint_speed_limit, {.name = "joint_speed_limit", .unit = "rad/s", .min = 0.01, .max = 3, .live = true,
                            .doc = "peak joint speed of the readiness motion (never above the URDF limit)"});
    v(s.check_step, {.name = "check_step", .unit = "rad", .min = 0.001, .max = 0.2, .live = true,
                     .doc = "joint-space spacing of the readiness motion's collision check"});
  }
};

struct GestureParams {
  SecondArmParams second_arm;
  GrabbingParams grabbing;
  ReadinessParams readiness;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v.group("second_arm", s.second_arm);
    v.group("grabbing", s.grabbing);
    v.group("readiness", s.readiness);
  }
};

}  // namespace hs
