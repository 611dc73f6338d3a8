// Parameters of the OTP prediction (core/prediction, HANDOVER.md §6, thesis 8.3.3).
#pragma once

#include "hs/params/field.hpp"

namespace hs {

enum class OtpMethod { kIntegrated, kCurrentHand, kConstantVelocity };
inline constexpr std::string_view kOtpMethodNames[] = {"integrated", "current_hand", "constant_velocity"};

/// What the static OTP's distance (eq 8.2) is a share of: the hand's distance from the receiver
/// (the thesis), the torso's (the same where the hand rests at the body, but not misled by a hand
/// that is already held out, e.g. carrying the object in front), or the body's on the floor (the
/// person track: a person leaning into the reach brings the torso keypoint forward, not the place
/// they stand at; the torso stands in without a track).
enum class OtpDistanceFrom { kHand, kTorso, kBody };
inline constexpr std::string_view kOtpDistanceFromNames[] = {"hand", "torso", "body"};

/// What eq 8.10's blend draws the dynamic OTP towards: the static OTP (the thesis), or the end point
/// of the minimum-jerk fit with the static OTP as its prior (the maximum a posteriori end: early in
/// the reach, while the samples say little about the end, it stays near the static OTP; as they
/// come to say more, it follows them).
enum class OtpFusion { kBlend, kPrior };
inline constexpr std::string_view kOtpFusionNames[] = {"blend", "prior"};

struct OtpParams {
  OtpMethod method = OtpMethod::kIntegrated;  // the predictor, or one of the two baselines
  // static OTP (eq 8.2)
  double wrist_weight = 0.0;       // [1] height = wrist_weight * wrist height + torso_weight * torso height
  double torso_weight = 0.8;       // [1] (the thesis: 0.65 and 0.35)
  double distance_factor = 0.44;   // [1] distance = f * hand (torso, body) distance from the robot
  OtpDistanceFrom distance_from = OtpDistanceFrom::kBody;
  double lateral_share = 0.5;      // [1] offset moved this share of the wrist's side offset from the torso (0: eq 8.2)
  double min_distance = 0.5;       // [m] nor closer to the receiver than this: outside its intimate space (0: eq 8.2)
  double arm_reach = 0.8;          // [m] nor further in front of the person (torso, body) than an arm's length and a lean (0: eq 8.2)
  double hand_wrist_gap = 0.25;    // [m] a tracked hand this far from the wrist keypoint is on something else: the wrist stands in (0: never)
  // dynamic OTP (eqs 8.3-8.8)
  double default_duration = 1.24;  // [s] reach duration until the end-time updates
  double min_tau = 0.12;           // [1] no dynamic prediction before this share of the reach
  double max_extent = 1.2;         // [m] a predicted reach longer than this is not believed
  int window = 7;                  // [samples] local fit for speed and acceleration
  bool update_at_speed_peak = true;         // eq 8.4
  bool update_at_acceleration_peaks = true;  // eqs 8.6, 8.7 (with + t0)
  bool refit_onset = true;         // with two extrema seen: t0 and tf from both (not only from the onset)
  bool model_fit = true;           // refine start and end time by fitting the whole model to the reach so far
  bool end_after_motion = true;    // the model fits end the reach no earlier than the hand was last seen moving
  double model_fit_after = 0.25;   // [s] after the onset
  double extremum_drop = 0.04;     // [1] a peak is taken once the signal fell this share below it
  // reach onset, judged relative to the walking body
  double body_velocity_window = 0.6;  // [s] the walking velocity: a line through the person track's positions of this long
  double body_min_speed = 0.2;        // [m/s] slower counts as standing
  double onset_speed = 0.15;       // [m/s] speed (towards the robot) that marks a reach
  double onset_rest_speed = 0.08;  // [m/s] the onset is dated back to the last time below this
  int onset_samples = 3;           // samples above onset_speed in a row
  double onset_search = 0.25;      // [s] the start is fitted within this much around its first estimate
  double onset_moving_rise = 0.10; // [m] the travel needed when the hand was never seen at rest
  double onset_min_rise = 0.04;    // [m] and the hand moved at least this far towards the robot
  // a hand held out already (reached out while walking, before the tracking began): no motion to
  // detect, so a hand this far out from the person's body and still this long counts as the onset,
  // its position as the OTP (the stack's prediction stage)
  double presented_extent = 0.3;   // [m] the tracked hand this far in front of the person track, towards the robot
  double presented_near = 0.55;    // [m] or this close to the robot's torso (on the floor; a person standing close)
  double presented_still = 0.04;   // [m] the hand stays within this of where it came to rest
  bool presented_at_rest = true;   // judge both at where the hand rests and the person stood, not where they are
  double presented_time = 0.6;     // [s] that long
  // integrated OTP (eqs 8.9, 8.10)
  double usable_after = 0.35;      // [s] t_s - t_0: before it the integrated OTP stays at the static one
  double trust_radius = 0.2;       // [m] a dynamic OTP further than this from the static one weighs less (0: eq 8.10)
  double lock_distance = 0.06;     // [m] once the integrated OTP is this close to the hand, it locks to the hand
  double lock_min_tau = 0.5;       // [1] and not before this share (a wrong end time puts the dynamic OTP on the hand)
  double lock_tau = 0.75;          // [1] and it locks at the latest at this share of the reach
  double lock_speed_share = 0.4;   // [1] either lock waits until the hand slowed below this share of the reach's peak speed
  double hold_tau = 0.97;          // [1] a blend timed this far into the reach while the hand has not slowed holds its last OTP (0: never)
  double hold_time = 0.25;         // [s] for at most this long
  double jump_speed = 3.0;         // [m/s] a tracked step faster than this is the tracker jumping, not the hand
  bool jump_restarts_onset = true; // before the onset, a jump discards the samples before it (another object's track)
  OtpFusion fusion = OtpFusion::kPrior;
  // fusion: prior. The spread of where people hand over around the static OTP, in the receiver's
  // axes, and of the tracked hand around the fitted minimum-jerk path (more than the tracker's
  // noise: its errors are correlated from frame to frame, and people's reaches are not quite
  // minimum jerk): their ratios weigh the prior against the samples.
  double prior_along_sd = 0.09;     // [m] along the receiver-person axis
  double prior_across_sd = 0.08;    // [m] across it
  double prior_vertical_sd = 0.07;  // [m]
  double sample_sd = 0.07;          // [m]

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.method, {.name = "method", .live = true, .doc = "predictor or baseline", .choices = kOtpMethodNames});
    v(s.wrist_weight, {.name = "wrist_weight", .unit = "1", .min = 0, .max = 1, .live = true,
                       .doc = "static OTP height: weight of the wrist height (eq 8.2: 0.65)"});
    v(s.torso_weight, {.name = "torso_weight", .unit = "1", .min = 0, .max = 1.5, .live = true,
                       .doc = "static OTP height: weight of the torso height (eq 8.2: 0.35)"});
    v(s.distance_factor, {.name = "distance_factor", .unit = "1", .min = 0, .max = 1, .live = true,
                          .doc = "static OTP distance: share of the hand's distance (eq 8.2)"});
    v(s.distance_from, {.name = "distance_from", .live = true,
                        .doc = "static OTP distance as a share of the hand's (thesis), the torso's or the body's (person track) distance",
                        .choices = kOtpDistanceFromNames});
    v(s.lateral_share, {.name = "lateral_share", .unit = "1", .min = 0, .max = 1, .live = true,
                        .doc = "static OTP offset: share of the wrist's offset from the torso kept (0: eq 8.2)"});
    v(s.min_distance, {.name = "min_distance", .unit = "m", .min = 0, .max = 1.5, .live = true,
                       .doc = "static OTP distance: never closer to the receiver than this (0: eq 8.2)"});
    v(s.arm_reach, {.name = "arm_reach", .unit = "m", .min = 0, .max = 1.5, .live = true,
                    .doc = "static OTP distance: never further in front of the person (torso or body) than this (0: eq 8.2)"});
    v(s.hand_wrist_gap, {.name = "hand_wrist_gap", .unit = "m", .min = 0, .max = 2, .live = true,
                         .doc = "static OTP: a tracked hand this far from the wrist keypoint is taken for a false lock, the wrist stands in (0: never)"});
    v(s.default_duration, {.name = "default_duration", .unit = "s", .min = 0.2, .max = 5, .live = true,
                           .doc = "reach duration before the end-time updates"});
    v(s.min_tau, {.name = "min_tau", .unit = "1", .min = 0.01, .max = 0.9, .live = true,
                  .doc = "no dynamic prediction before this share of the reach"});
    v(s.max_extent, {.name = "max_extent", .unit = "m", .min = 0.1, .max = 5, .live = true,
                     .doc = "longest believable predicted reach"});
    v(s.window, {.name = "window", .min = 3, .max = 31, .live = true, .doc = "samples of the local speed/acceleration fit"});
    v(s.update_at_speed_peak, {.name = "update_at_speed_peak", .live = true, .doc = "end-time update at the speed peak (eq 8.4)"});
    v(s.update_at_acceleration_peaks, {.name = "update_at_acceleration_peaks", .live = true,
                                       .doc = "end-time updates at the acceleration extrema (eq 8.7)"});
    v(s.refit_onset, {.name = "refit_onset", .live = true, .doc = "with two extrema seen, t0 and tf from both"});
    v(s.model_fit, {.name = "model_fit", .live = true,
                    .doc = "refine start and end time by a least-squares fit of the minimum-jerk model"});
    v(s.end_after_motion, {.name = "end_after_motion", .live = true,
                           .doc = "the model fits end the reach no earlier than the hand was last seen moving along it (onset_speed)"});
    v(s.model_fit_after, {.name = "model_fit_after", .unit = "s", .min = 0, .max = 3, .live = true,
                          .doc = "the model fit starts this long after the onset"});
    v(s.extremum_drop, {.name = "extremum_drop", .unit = "1", .min = 0, .max = 0.5, .live = true,
                        .doc = "a peak is taken once the signal fell this share below it"});
    v(s.body_velocity_window, {.name = "body_velocity_window", .unit = "s", .min = 0.1, .max = 3, .live = true,
                               .doc = "walking velocity: least-squares line through the person track over this long"});
    v(s.body_min_speed, {.name = "body_min_speed", .unit = "m/s", .min = 0, .max = 1, .live = true,
                         .doc = "a slower walking velocity counts as standing"});
    v(s.onset_speed, {.name = "onset_speed", .unit = "m/s", .min = 0.02, .max = 3, .live = true,
                      .doc = "hand speed towards the robot that marks a reach"});
    v(s.onset_rest_speed, {.name = "onset_rest_speed", .unit = "m/s", .min = 0, .max = 1, .live = true,
                           .doc = "the onset is dated back to the last time below this speed"});
    v(s.onset_search, {.name = "onset_search", .unit = "s", .min = 0, .max = 1, .live = true,
                       .doc = "reach start fitted within this much around its first estimate"});
    v(s.onset_samples, {.name = "onset_samples", .min = 1, .max = 30, .live = true, .doc = "samples above onset_speed in a row"});
    v(s.onset_min_rise, {.name = "onset_min_rise", .unit = "m", .min = 0, .max = 0.5, .live = true,
                         .doc = "minimum hand travel towards the robot for an onset"});
    v(s.presented_extent, {.name = "presented_extent", .unit = "m", .min = 0.05, .max = 2, .live = true,
                           .doc = "a tracked hand this far in front of the person, towards the robot, held still, counts as the onset"});
    v(s.presented_near, {.name = "presented_near", .unit = "m", .min = 0, .max = 2, .live = true,
                         .doc = "a hand held still this close to the robot's torso (on the floor) is presented too, however far out from the person (0: off)"});
    v(s.presented_still, {.name = "presented_still", .unit = "m", .min = 0.005, .max = 0.3, .live = true,
                          .doc = "a presented hand stays within this of where it came to rest"});
    v(s.presented_at_rest, {.name = "presented_at_rest", .live = true,
                            .doc = "presented_extent and presented_near are judged at where the hand rests and the person stood (their means since the hand came to rest), not where they are now"});
    v(s.presented_time, {.name = "presented_time", .unit = "s", .min = 0.05, .max = 10, .live = true,
                         .doc = "a hand held out and still this long counts as the onset"});
    v(s.onset_moving_rise, {.name = "onset_moving_rise", .unit = "m", .min = 0, .max = 1, .live = true,
                            .doc = "hand travel needed for an onset when the hand was never seen at rest"});
    v(s.usable_after, {.name = "usable_after", .unit = "s", .min = 0, .max = 3, .live = true,
                       .doc = "t_s - t_0: the integrated OTP stays static before (eq 8.10)"});
    v(s.trust_radius, {.name = "trust_radius", .unit = "m", .min = 0, .max = 2, .live = true,
                       .doc = "a dynamic OTP further than this from the static one weighs (radius / distance)^2 of eq 8.10's blend (0: the thesis)"});
    v(s.lock_distance, {.name = "lock_distance", .unit = "m", .min = 0, .max = 0.5, .live = true,
                        .doc = "integrated OTP locks to the hand this close to it"});
    v(s.lock_min_tau, {.name = "lock_min_tau", .unit = "1", .min = 0, .max = 2, .live = true,
                       .doc = "the closeness lock waits for this share of the reach"});
    v(s.lock_tau, {.name = "lock_tau", .unit = "1", .min = 0.3, .max = 2, .live = true,
                   .doc = "and locks at the latest at this share of the reach"});
    v(s.lock_speed_share, {.name = "lock_speed_share", .unit = "1", .min = 0, .max = 1, .live = true,
                           .doc = "either lock waits until the hand slowed below this share of its peak speed"});
    v(s.hold_tau, {.name = "hold_tau", .unit = "1", .min = 0, .max = 2, .live = true,
                   .doc = "a blend whose timing puts the reach this far through while the hand, at its newest sample, has not slowed below lock_speed_share of its peak (or was never seen moving) is contradicted by the hand: the integrated OTP holds its last value (0: never)"});
    v(s.hold_time, {.name = "hold_time", .unit = "s", .min = 0, .max = 5, .live = true,
                    .doc = "the integrated OTP holds against such a timing for at most this long; a contradiction that lasts is the timing's to win"});
    v(s.jump_speed, {.name = "jump_speed", .unit = "m/s", .min = 0.5, .max = 50, .live = true,
                     .doc = "a tracked step faster than this is the tracker jumping: no peak speed for the lock"});
    v(s.jump_restarts_onset, {.name = "jump_restarts_onset", .live = true,
                              .doc = "before the reach onset, a jump discards the samples before it: they are another object's track, and no onset is found across the jump"});
    v(s.fusion, {.name = "fusion", .live = true,
                 .doc = "eq 8.10 blends the dynamic OTP with the static one (blend), or with the minimum-jerk fit's end point, the static OTP its prior (prior)",
                 .choices = kOtpFusionNames});
    v(s.prior_along_sd, {.name = "prior_along_sd", .unit = "m", .min = 0.005, .max = 2, .live = true,
                         .doc = "fusion prior: spread of the OTP around the static one along the receiver-person axis"});
    v(s.prior_across_sd, {.name = "prior_across_sd", .unit = "m", .min = 0.005, .max = 2, .live = true,
                          .doc = "fusion prior: the same across the axis"});
    v(s.prior_vertical_sd, {.name = "prior_vertical_sd", .unit = "m", .min = 0.005, .max = 2, .live = true,
                            .doc = "fusion prior: the same vertically"});
    v(s.sample_sd, {.name = "sample_sd", .unit = "m", .min = 0.001, .max = 0.5, .live = true,
                    .doc = "fusion prior: spread of the tracked hand around the fitted minimum-jerk path"});
  }
};

struct PredictionParams {
  OtpParams otp;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v.group("otp", s.otp);
  }
};

}  // namespace hs
