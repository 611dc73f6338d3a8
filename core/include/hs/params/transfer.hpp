// Parameters of the transfer detection (core/transfer, HANDOVER.md §8, thesis 9.2.3.2 and 9.2.4).
// Defaults: the thesis's own ROS modules (HANDOVER.md §4).
#pragma once

#include "hs/params/field.hpp"

namespace hs {

/// The force trigger: wrist forces low-passed at the F/T rate, processed at `rate`, a Savitzky-Golay
/// derivative of Fx and Fy, their norm divided by the smoothed commanded arm motion.
struct ForceTriggerParams {
  int lowpass_order = 3;           // Butterworth order
  double lowpass_cutoff = 20.0;    // [Hz] -3 dB point of the low-pass at the F/T rate
  double rate = 100.0;             // [Hz] processing rate (the low-passed forces are decimated to it)
  int sg_window = 13;              // [samples] Savitzky-Golay window at the processing rate
  int sg_order = 2;                // polynomial order of the SG fit (2: the thesis's k/182 weights)
  double threshold = 0.25;         // [N/sample] signal threshold while the arm moves
  double carry_factor = 1.5;       // [1] threshold factor while the robot carries the object
  double start_blank = 0.25;       // [s] in the stack: no force trigger this soon after the reach sets off (its jolt)
  int arm_window = 30;             // [samples] sliding average of the arm-motion term
  double arm_offset = 0.5;         // [1] arm term = clip(offset + gain |q - q_cmd| / time_from_start, 0, 1)
  double arm_gain = 1.5;           // [s/rad]
  double no_command_factor = 2.0;  // [1] the arm term is 0 when no command came for this x time_from_start
  double signal_offset = 0.5;      // [1] signal = |dF_xy| / (signal_offset + arm average)
  bool include_z = true;           // also the sensor's z force (along the hand); the thesis used x, y,
                                   // but our BTs end with the hand pointing at the person: pulls act along z

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.lowpass_order, {.name = "lowpass_order", .min = 1, .max = 8, .doc = "Butterworth low-pass order"});
    v(s.lowpass_cutoff, {.name = "lowpass_cutoff", .unit = "Hz", .min = 1, .max = 200,
                         .doc = "-3 dB point of the force low-pass"});
    v(s.rate, {.name = "rate", .unit = "Hz", .min = 10, .max = 1000, .doc = "force processing rate"});
    v(s.sg_window, {.name = "sg_window", .min = 3, .max = 101, .doc = "Savitzky-Golay window (odd)"});
    v(s.sg_order, {.name = "sg_order", .min = 1, .max = 6, .doc = "Savitzky-Golay polynomial order"});
    v(s.threshold, {.name = "threshold", .unit = "N/sample", .min = 0.01, .max = 10, .live = true,
                    .doc = "force signal threshold"});
    v(s.start_blank, {.name = "start_blank", .unit = "s", .min = 0, .max = 2, .live = true,
                      .doc = "no force trigger this soon after the monitoring starts with the reach (the arm's start jolt)"});
    v(s.carry_factor, {.name = "carry_factor", .unit = "1", .min = 1, .max = 5, .live = true,
                       .doc = "threshold factor while the robot carries (a false trigger drops the object)"});
    v(s.arm_window, {.name = "arm_window", .min = 1, .max = 500, .doc = "samples of the arm-motion average"});
    v(s.arm_offset, {.name = "arm_offset", .unit = "1", .min = 0, .max = 1, .live = true,
                     .doc = "offset of the arm-motion term"});
    v(s.arm_gain, {.name = "arm_gain", .unit = "s/rad", .min = 0, .max = 20, .live = true,
                   .doc = "gain of the arm-motion term"});
    v(s.no_command_factor, {.name = "no_command_factor", .unit = "1", .min = 1, .max = 20, .live = true,
                            .doc = "arm term 0 after this many command durations without a command"});
    v(s.signal_offset, {.name = "signal_offset", .unit = "1", .min = 0.01, .max = 5, .live = true,
                        .doc = "offset of the divisor of the force signal"});
    v(s.include_z, {.name = "include_z", .live = true,
                    .doc = "the signal also takes the sensor's z force (along the hand, where pulls act in our handover pose); the thesis: x and y only"});
  }
};

/// The visual trigger: the tracked hand, shifted by an offset to where the object is (the person
/// holds it, or will grip it, below the palm and on the robot's side of it), near the handover
/// frame for long enough.
struct VisualTriggerParams {
  // [m] added to the tracked hand, in the approach frame (x: horizontally from the hand towards the
  // robot's torso, z: up): where the object is relative to the hand. A person's grip, not the
  // robot's wrist, sets it, so it holds for either arm and any wrist orientation (eval-transfer
  // measures it: median of object - hand while the robot's hand is within 0.1 m of the object,
  // (0.007, -0.012, -0.065) m over 13,375 ticks of the person holding it out)
  Vec3 hand_offset{0.01, 0.0, -0.065};
  double distance = 0.04;           // [m] nearness threshold
  int consecutive = 20;             // tracker updates in a row within the distance
  double max_age = 0.5;             // [s] older tracker data is ignored

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.hand_offset, {.name = "hand_offset", .unit = "m", .min = -0.3, .max = 0.3, .live = true,
                      .doc = "object relative to the tracked hand (x towards the robot, z up)"});
    v(s.distance, {.name = "distance", .unit = "m", .min = 0.005, .max = 0.3, .live = true,
                   .doc = "hand to handover frame distance that counts as near"});
    v(s.consecutive, {.name = "consecutive", .min = 1, .max = 200, .live = true,
                      .doc = "tracker updates in a row that must be near"});
    v(s.max_age, {.name = "max_age", .unit = "s", .min = 0.01, .max = 5, .live = true,
                  .doc = "tracker data older than this is ignored"});
  }
};

/// The load trigger (ours; the thesis has only the force derivative): while the robot carries,
/// the wrist force against what the hand and the object weigh and their inertia, in the robot's
/// frame. A person who takes hold of the offered object takes some of its weight (or pulls), a
/// lasting change the derivative of the force trigger does not see when it builds up gently.
struct LoadTriggerParams {
  bool enabled = true;
  double hand_mass = 0.55;         // [kg] calibrated mass below the wrist sensor, without the object
  double threshold = 1.0;          // [N] lasting change of the wrist force that means someone holds the object
  double hold_time = 0.2;          // [s] the change must last this long
  double reference_time = 0.3;     // [s] of quiet samples after arming that estimate the sensor's offset
  double time_constant = 0.05;     // [s] first-order low-pass of the force change and the wrist acceleration
  double max_acceleration = 1.5;   // [m/s^2] the change does not count while the wrist accelerates more (a reach: up to ~1.3)

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.enabled, {.name = "enabled", .live = true, .doc = "watch the carried load while giving"});
    v(s.hand_mass, {.name = "hand_mass", .unit = "kg", .min = 0, .max = 5, .live = true,
                    .doc = "calibrated mass below the wrist F/T sensor (without the object)"});
    v(s.threshold, {.name = "threshold", .unit = "N", .min = 0.05, .max = 20, .live = true,
                    .doc = "lasting wrist force change (weight taken, pull) that triggers the release"});
    v(s.hold_time, {.name = "hold_time", .unit = "s", .min = 0, .max = 5, .live = true,
                    .doc = "the change must last this long"});
    v(s.reference_time, {.name = "reference_time", .unit = "s", .min = 0.01, .max = 5, .live = true,
                         .doc = "quiet samples after arming that estimate the sensor offset"});
    v(s.time_constant, {.name = "time_constant", .unit = "s", .min = 0.001, .max = 1, .live = true,
                        .doc = "low-pass of the force change and the wrist acceleration"});
    v(s.max_acceleration, {.name = "max_acceleration", .unit = "m/s^2", .min = 0.01, .max = 20, .live = true,
                           .doc = "the change does not count while the wrist accelerates more than this"});
  }
};

/// What happens after a trigger: the giver opens, the receiver closes softly and verifies.
struct GraspParams {
  double receive_stiffness = 0.5;  // [1] finger stiffness of the receiving power grasp
  double verify_effort = 0.2;      // [Nm] finger resistance that means the object is in the hand
  double verify_timeout = 3.5;     // [s] closing without resistance this long: no object (regrasp)
  double release_time = 1.0;       // [s] the giver's hand is open after this long

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.receive_stiffness, {.name = "receive_stiffness", .unit = "1", .min = 0.05, .max = 1, .live = true,
                            .doc = "finger stiffness when receiving"});
    v(s.verify_effort, {.name = "verify_effort", .unit = "Nm", .min = 0.001, .max = 2, .live = true,
                        .doc = "finger resistance that verifies the grasp"});
    v(s.verify_timeout, {.name = "verify_timeout", .unit = "s", .min = 0.5, .max = 20, .live = true,
                         .doc = "closing without resistance this long means no object"});
    v(s.release_time, {.name = "release_time", .unit = "s", .min = 0.1, .max = 10, .live = true,
                       .doc = "time for the giver's hand to open"});
  }
};

struct TransferParams {
  ForceTriggerParams force;
  VisualTriggerParams visual;
  LoadTriggerParams load;
  GraspParams grasp;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v.group("force", s.force);
    v.group("visual", s.visual);
    v.group("load", s.load);
    v.group("grasp", s.grasp);
  }
};

}  // namespace hs
