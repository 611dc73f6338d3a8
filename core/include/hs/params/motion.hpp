// Parameters of the reaching motion (core/motion, HANDOVER.md §7, thesis chapter 7).
#pragma once

#include "hs/params/field.hpp"

namespace hs {

struct BaseTrajectoryParams {
  std::string directory = "assets/trajectories";  // base-trajectory files (*.bt); relative to the asset root
  Vec3 p_offset{-0.05, 0.0, 0.0};  // [m] eq 7.1: approach offset added to the goal (arm root frame)
  // goal validation: damped-least-squares position IK from the selected BT's end
  int ik_iterations = 200;
  double ik_damping = 0.05;        // [m] lambda of the validation IK
  double ik_tolerance = 0.01;      // [m] a goal is reachable when the IK gets this close
  double check_step = 0.02;        // [rad] the BT's joint path is collision-checked at this spacing
  // fitting the BT to the goal: its waypoints are shifted in joint space, smoothly from nothing at the
  // start to the goal's IK solution at the end, so that the gesture ends on the goal instead of at
  // its hand-made end (the adaption then only follows the goal's late changes)
  bool fit_to_goal = true;
  double fit_max_change = 0.6;     // [rad] no joint is shifted further by the fit
  double refit_distance = 0.01;    // [m] the BT's remaining waypoints are shifted again when the goal moved this far

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.directory, {.name = "directory", .doc = "base-trajectory files (*.bt), relative to the asset root"});
    v(s.p_offset, {.name = "p_offset", .unit = "m", .min = -1, .max = 1, .live = true,
                   .doc = "approach offset added to the goal for the BT selection (eq 7.1), arm root frame"});
    v(s.ik_iterations, {.name = "ik_iterations", .min = 1, .max = 10000, .live = true,
                        .doc = "iterations of the goal-validation IK"});
    v(s.ik_damping, {.name = "ik_damping", .unit = "m", .min = 1e-4, .max = 1, .live = true,
                     .doc = "damping of the goal-validation IK"});
    v(s.ik_tolerance, {.name = "ik_tolerance", .unit = "m", .min = 1e-4, .max = 0.2, .live = true,
                       .doc = "a goal the IK gets this close to is reachable"});
    v(s.check_step, {.name = "check_step", .unit = "rad", .min = 0.001, .max = 0.2, .live = true,
                     .doc = "joint-space spacing of the base trajectory's collision check"});
    v(s.fit_to_goal, {.name = "fit_to_goal", .live = true,
                      .doc = "shift the BT's waypoints so that it ends on the goal (off: the thesis's fixed BT end, the adaption covers the gap)"});
    v(s.fit_max_change, {.name = "fit_max_change", .unit = "rad", .min = 0, .max = 3, .live = true,
                         .doc = "no joint is shifted further than this by the fit"});
    v(s.refit_distance, {.name = "refit_distance", .unit = "m", .min = 0.001, .max = 0.5, .live = true,
                         .doc = "the BT's waypoints still ahead are fitted again when the goal moved this far"});
  }
};

/// How the adaption orients the handover frame (thesis 7.2.3).
enum class AdaptionOrientation { kKeepBtEnd, kAwayFromShoulder, kUpright };
inline constexpr std::string_view kAdaptionOrientationNames[] = {"keep_bt_end", "away_from_shoulder", "upright"};

/// The adaptive trajectory (AT): damped least squares (eq 7.5) on the current joint positions, one
/// short JTC command per cycle. Defaults: the thesis's main adaption (HANDOVER.md §4: goal damping
/// 0.8, joint speed limit 0.15 rad/s) with the §7 analysis's convergence distance and timeout.
struct AdaptionParams {
  double rate = 100.0;              // [Hz] adaption cycles (one JTC command each)
  double damping = 0.1;             // [1] lambda of eq 7.5 (on the weighted task, metres and radians)
  double goal_damping = 0.8;        // [1] share of the remaining goal error commanded per cycle
  double rotation_priority = 0.3;   // [1] gain of the orientation task, solved where the position leaves room
  double orientation_reserve = 0.3; // [1] share of each joint's speed the position step leaves to the orientation
  double posture_gain = 1.0;        // [1/s] null-space pull towards the BT's final joints (keeps the elbow off the torso)
  double command_duration = 0.25;   // [s] time_from_start of each command (> one cycle)
  double velocity_scale = 1.0;      // [1] runtime scale of the whole motion's speed
  double joint_speed_limit = 0.15;  // [rad/s] per-joint clamp (safety; never above the URDF limit)
  AdaptionOrientation orientation = AdaptionOrientation::kUpright;
  double converge_distance = 0.045;  // [m] done when the handover frame is this close to the goal
  double timeout = 6.0;              // [s] from the start of the reach
  double blend_before_end = 0.2;     // [s] the AT replaces the BT this long before the BT ends
  double resume_delay = 0.3;         // [s] in the stack: a collision-stopped adaption is taken up again after this
  double clearance = 0.01;           // [m] the arm keeps this far from the rest of the robot (velocity damper)
  double influence = 0.05;           // [m] below this gap the approach to the body is slowed
  double clearance_gain = 5.0;       // [1/s] the gap may shrink at gain * (gap - clearance)

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.rate, {.name = "rate", .unit = "Hz", .min = 10, .max = 1000, .doc = "adaption cycles per second"});
    v(s.damping, {.name = "damping", .unit = "1", .min = 1e-4, .max = 2, .live = true,
                  .doc = "lambda of the damped least squares (eq 7.5)"});
    v(s.goal_damping, {.name = "goal_damping", .unit = "1", .min = 0.01, .max = 1, .live = true,
                       .doc = "share of the remaining goal error commanded per cycle"});
    v(s.rotation_priority, {.name = "rotation_priority", .unit = "1", .min = 0, .max = 1, .live = true,
                            .doc = "gain of the orientation goal, solved in the position goal's null space (0: position only)"});
    v(s.orientation_reserve, {.name = "orientation_reserve", .unit = "1", .min = 0, .max = 0.9, .live = true,
                              .doc = "share of each joint's speed the position step leaves to the orientation goal"});
    v(s.posture_gain, {.name = "posture_gain", .unit = "1/s", .min = 0, .max = 20, .live = true,
                       .doc = "null-space pull of the adaption towards the base trajectory's final joints"});
    v(s.command_duration, {.name = "command_duration", .unit = "s", .min = 0.02, .max = 2, .live = true,
                           .doc = "time_from_start of each adaption command"});
    v(s.velocity_scale, {.name = "velocity_scale", .unit = "1", .min = 0, .max = 2, .live = true,
                         .doc = "runtime scale of the adaption's speed"});
    v(s.joint_speed_limit, {.name = "joint_speed_limit", .unit = "rad/s", .min = 0.01, .max = 3, .live = true,
                            .doc = "per-joint speed clamp of the adaption (safety)"});
    v(s.orientation, {.name = "orientation", .live = true, .doc = "hand orientation during the adaption",
                      .choices = kAdaptionOrientationNames});
    v(s.converge_distance, {.name = "converge_distance", .unit = "m", .min = 0.005, .max = 0.3, .live = true,
                            .doc = "the reach is done this close to the goal"});
    v(s.timeout, {.name = "timeout", .unit = "s", .min = 0.5, .max = 60, .live = true,
                  .doc = "a reach that has not converged after this long stops"});
    v(s.resume_delay, {.name = "resume_delay", .unit = "s", .min = 0, .max = 10, .live = true,
                       .doc = "the stack takes a collision-stopped adaption up again after this (timeouts at once)"});
    v(s.clearance, {.name = "clearance", .unit = "m", .min = 0, .max = 0.2, .live = true,
                    .doc = "the adapting arm keeps this far from the rest of the robot"});
    v(s.influence, {.name = "influence", .unit = "m", .min = 0, .max = 0.5, .live = true,
                    .doc = "below this gap to the body the adaption's approach is slowed (velocity damper)"});
    v(s.clearance_gain, {.name = "clearance_gain", .unit = "1/s", .min = 0, .max = 100, .live = true,
                         .doc = "the gap to the body may shrink at gain * (gap - clearance)"});
    v(s.blend_before_end, {.name = "blend_before_end", .unit = "s", .min = 0, .max = 1, .live = true,
                           .doc = "the adaption takes over this long before the base trajectory ends"});
  }
};

/// The retreat to the ready pose: OMPL in the arm's joint space with FCL validity checks, after an
/// escape when noise left the start (virtually) in collision.
struct RetreatParams {
  double planning_time = 1.0;      // [s] OMPL's budget per attempt
  int attempts = 3;                // planning attempts before a safe stop
  double resolution = 0.02;        // [rad] joint-space step of the motion validity checks
  double speed = 0.55;             // [rad/s] joint speed of the retreat (never above the URDF limit)
  double escape_radius = 0.25;     // [rad] how far the escape may move a joint from the start
  double ready_tolerance = 0.01;   // [rad] already in the ready pose when every joint is this close

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.planning_time, {.name = "planning_time", .unit = "s", .min = 0.01, .max = 30, .live = true,
                        .doc = "planner budget per attempt"});
    v(s.attempts, {.name = "attempts", .min = 1, .max = 20, .live = true, .doc = "planning attempts before a safe stop"});
    v(s.resolution, {.name = "resolution", .unit = "rad", .min = 0.001, .max = 0.2, .live = true,
                     .doc = "joint-space step of the motion validity checks"});
    v(s.speed, {.name = "speed", .unit = "rad/s", .min = 0.01, .max = 3, .live = true, .doc = "joint speed of the retreat"});
    v(s.escape_radius, {.name = "escape_radius", .unit = "rad", .min = 0, .max = 1, .live = true,
                        .doc = "largest joint change the escape from a colliding start may make"});
    v(s.ready_tolerance, {.name = "ready_tolerance", .unit = "rad", .min = 1e-4, .max = 0.2, .live = true,
                          .doc = "the arm is in the ready pose when every joint is this close"});
  }
};

/// Which arm takes an object the person gives (a give always uses the arm that holds the object).
enum class ReceiveArm { kNearest, kRight, kLeft };
inline constexpr std::string_view kReceiveArmNames[] = {"nearest", "right", "left"};

struct MotionParams {
  BaseTrajectoryParams bt;
  AdaptionParams at;
  RetreatParams retreat;
  /// nearest: the arm on the OTP's side of the torso (each arm's torso collision bounds the other
  /// side, thesis 7.3.1: the right elbow meets the torso for goals left of the robot).
  ReceiveArm receive_arm = ReceiveArm::kNearest;
  double receive_arm_margin = 0.0;  // [m] the goal's y in torso_upper above which "nearest" takes the left arm

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.receive_arm, {.name = "receive_arm", .live = true, .doc = "the arm that receives: the one on the OTP's side, or a fixed one",
                      .choices = kReceiveArmNames});
    v(s.receive_arm_margin, {.name = "receive_arm_margin", .unit = "m", .min = -0.5, .max = 0.5, .live = true,
                             .doc = "with nearest: the left arm receives when the OTP is this far left of the torso centre"});
    v.group("bt", s.bt);
    v.group("at", s.at);
    v.group("retreat", s.retreat);
  }
};

}  // namespace hs
