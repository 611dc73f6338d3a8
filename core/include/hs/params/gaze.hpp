// Parameters of the robot's gaze (core/gaze, HANDOVER.md §9, thesis 6.2, 9.2.1): the gaze pattern
// of Table 6.1, the gaze relay, and the head controller that turns a gaze point into neck, eye and
// lid motion. Defaults: the human gaze durations of Mutlu et al. (thesis 6.2.2) and the thesis's
// own gaze_relay module (HANDOVER.md §4).
#pragma once

#include "hs/params/field.hpp"

namespace hs {

/// A gaze duration: a Gaussian deviate clamped to [min, max] (the bounds prevent outliers).
struct GazeDurationParams {
  double mean = 1.40;  // [s] mean of the Gaussian before clamping
  double sd = 1.30;    // [s] its standard deviation
  double min = 0.5;    // [s] shortest gaze
  double max = 2.5;    // [s] longest gaze

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.mean, {.name = "mean",
               .unit = "s",
               .min = 0.05,
               .max = 10,
               .live = true,
               .doc = "mean of the gaze duration Gaussian (before clamping)"});
    v(s.sd, {.name = "sd",
             .unit = "s",
             .min = 0,
             .max = 10,
             .live = true,
             .doc = "standard deviation of the gaze duration Gaussian"});
    v(s.min, {.name = "min", .unit = "s", .min = 0.05, .max = 10, .live = true, .doc = "shortest gaze"});
    v(s.max, {.name = "max", .unit = "s", .min = 0.05, .max = 20, .live = true, .doc = "longest gaze"});
  }
};

/// The pattern generator: main gazes (state and intent) interrupted by sub gazes (glances).
struct GazePatternParams {
  GazeDurationParams main;                         // 1.40 +- 1.30 s in [0.5, 2.5] s
  GazeDurationParams sub{0.77, 0.58, 0.27, 1.27};  // glances: 0.77 +- 0.58 s in [0.27, 1.27] s
  double transition = 0.5;                         // [s] added to every gaze: time to move between targets
  double glance_chance = 1.0;                      // [1] probability that a main gaze is followed by a glance
  int seed = 7;                                    // seed of the duration draws (the stack may fork its own)
  int history = 32;                                // gaze entries kept for the Scene

  template <class S, class V>
  static void fields(S& s, V& v) {
    v.group("main", s.main);
    v.group("sub", s.sub);
    v(s.transition, {.name = "transition",
                     .unit = "s",
                     .min = 0,
                     .max = 3,
                     .live = true,
                     .doc = "extra time per gaze for moving between targets"});
    v(s.glance_chance, {.name = "glance_chance",
                        .unit = "1",
                        .min = 0,
                        .max = 1,
                        .live = true,
                        .doc = "probability that a glance interrupts after a main gaze"});
    v(s.seed, {.name = "seed", .min = 0, .max = 2147483647, .doc = "seed of the gaze duration draws"});
    v(s.history, {.name = "history", .min = 1, .max = 1000, .doc = "past gaze entries kept for the Scene"});
  }
};

/// The gaze relay: minimum gaze duration without blocking the behaviour, forwarding of moving
/// targets every tick, fallback to a neutral point.
struct GazeRelayParams {
  double min_duration = 0.5;     // [s] a gaze is held at least this long before the target changes
  double stale_age = 0.5;        // [s] target positions older than this are dropped
  Vec3 neutral{2.0, 0.0, 0.30};  // [m] neutral point in the head base frame (head joints at zero)
  double search_yaw = 0.7;       // [rad] look-left / look-right: the neutral point turned by this

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.min_duration, {.name = "min_duration",
                       .unit = "s",
                       .min = 0,
                       .max = 5,
                       .live = true,
                       .doc = "a gaze is held at least this long before the relay switches"});
    v(s.stale_age, {.name = "stale_age",
                    .unit = "s",
                    .min = 0.01,
                    .max = 5,
                    .live = true,
                    .doc = "target positions older than this are dropped (neutral instead)"});
    v(s.neutral, {.name = "neutral",
                  .unit = "m",
                  .min = -10,
                  .max = 10,
                  .live = true,
                  .doc = "neutral gaze point in the head base frame (head joints at zero)"});
    v(s.search_yaw, {.name = "search_yaw",
                     .unit = "rad",
                     .min = 0,
                     .max = 1.5,
                     .live = true,
                     .doc = "yaw of the look-left / look-right points from the neutral point"});
  }
};

/// The head controller: human-like head-eye coordination (eyes fast, neck slower, eyes re-centre
/// as the neck follows; lids follow the eye tilt). Speeds are capped by the URDF limits.
struct HeadControlParams {
  double eye_speed = 6.0;          // [rad/s] eye pan/tilt speed limit (~340 deg/s; URDF: 8)
  double eye_acceleration = 60.0;  // [rad/s^2]
  double neck_speed = 1.2;         // [rad/s] neck pan/tilt speed limit (~70 deg/s)
  double neck_acceleration = 5.0;  // [rad/s^2]
  double neck_share = 1.0;         // [1] part of the gaze angle the neck takes once settled
  double neck_deadband = 0.08;     // [rad] gaze shifts smaller than this move the eyes only
  double lid_gain = 1.0;           // [1] lids = lid_offset + lid_gain * eyes_tilt
  double lid_offset = 0.0;         // [rad]
  double command_horizon = 0.05;   // [s] time_from_start of every head command (JTC blends)
  double resync_error = 0.3;       // [rad] measured joints this far from the reference: restart there
  double limit_margin = 0.02;      // [rad] goals stay this far inside the URDF position limits

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.eye_speed, {.name = "eye_speed",
                    .unit = "rad/s",
                    .min = 0.1,
                    .max = 20,
                    .live = true,
                    .doc = "eye speed limit (never above the URDF limit)"});
    v(s.eye_acceleration, {.name = "eye_acceleration",
                           .unit = "rad/s^2",
                           .min = 1,
                           .max = 500,
                           .live = true,
                           .doc = "eye acceleration limit"});
    v(s.neck_speed, {.name = "neck_speed",
                     .unit = "rad/s",
                     .min = 0.05,
                     .max = 10,
                     .live = true,
                     .doc = "neck speed limit (never above the URDF limit)"});
    v(s.neck_acceleration, {.name = "neck_acceleration",
                            .unit = "rad/s^2",
                            .min = 0.1,
                            .max = 100,
                            .live = true,
                            .doc = "neck acceleration limit"});
    v(s.neck_share, {.name = "neck_share",
                     .unit = "1",
                     .min = 0,
                     .max = 1,
                     .live = true,
                     .doc = "part of the gaze angle the neck takes once settled (the eyes keep the rest)"});
    v(s.neck_deadband, {.name = "neck_deadband",
                        .unit = "rad",
                        .min = 0,
                        .max = 0.5,
                        .live = true,
                        .doc = "gaze shifts smaller than this move only the eyes"});
    v(s.lid_gain,
      {.name = "lid_gain", .unit = "1", .min = 0, .max = 1.3, .live = true, .doc = "lid angle per eye tilt angle"});
    v(s.lid_offset, {.name = "lid_offset",
                     .unit = "rad",
                     .min = -0.8,
                     .max = 0.8,
                     .live = true,
                     .doc = "lid angle at zero eye tilt"});
    v(s.command_horizon, {.name = "command_horizon",
                          .unit = "s",
                          .min = 0.01,
                          .max = 0.5,
                          .live = true,
                          .doc = "time_from_start of the head commands"});
    v(s.resync_error, {.name = "resync_error",
                       .unit = "rad",
                       .min = 0.01,
                       .max = 3,
                       .live = true,
                       .doc = "measured head this far from the reference restarts the reference there"});
    v(s.limit_margin,
      {.name = "limit_margin",
       .unit = "rad",
       .min = 0,
       .max = 0.2,
       .live = true,
       .doc = "goals stay this far inside the URDF position limits (servo overshoot never hits a stop)"});
  }
};

struct GazeParams {
  double rate = 100.0;  // [Hz] pattern, relay and head controller rate
  GazePatternParams pattern;
  GazeRelayParams relay;
  HeadControlParams head;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.rate, {.name = "rate", .unit = "Hz", .min = 10, .max = 1000, .doc = "gaze and head control rate"});
    v.group("pattern", s.pattern);
    v.group("relay", s.relay);
    v.group("head", s.head);
  }
};

}  // namespace hs
