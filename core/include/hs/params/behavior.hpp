// Parameters of the combined handover behaviour (core/behavior, HANDOVER.md §10, thesis 9.2 and 9.3).
#pragma once

#include "hs/params/field.hpp"

namespace hs {

/// Who starts the reach: the person (HTypes 1 and 3, the thesis's final system: the robot reacts to
/// the detected reach onset) or the robot (HTypes 2 and 4: it reaches proactively to the static OTP).
enum class BehaviorInitiative { kHuman, kRobot };
inline constexpr std::string_view kBehaviorInitiativeNames[] = {"human", "robot"};

struct BehaviorParams {
  BehaviorInitiative initiative = BehaviorInitiative::kHuman;
  double approach_distance = 3.0;      // [m] Space 3 (social): turn torso and gaze to the person
  double leave_distance = 3.5;         // [m] a person beyond this (or unseen) has left
  double lost_timeout = 2.0;           // [s] no person track this long: the person has left
  double onset_timeout = 30.0;         // [s] waiting for the person to reach out, then back to idle
  double reach_timeout = 20.0;         // [s] Base Reach + Adapt without a transfer: give up, retreat
  double transfer_timeout = 8.0;       // [s] a transfer that neither releases nor verifies: retreat
  int max_regrasps = 5;                // transfers that met no object before the robot gives up
  double retreat_timeout = 5.0;        // [s] a retreat not arrived this long after its planned end: hold (stuck)
  double ready_tolerance = 0.05;       // [rad] the arm is back when every joint is this close to ready
  double torso_yaw_limit = 0.75;       // [rad] torso turn towards the person (thesis: j0 +-0.75 rad)
  double torso_pitch_min = -0.1;       // [rad] torso tilt by face height (thesis: j1 -0.1 .. 0.07 rad)
  double torso_pitch_max = 0.07;       // [rad]
  double torso_pitch_gain = 0.25;      // [rad/m] tilt per metre of face height below the reference
  double face_reference_height = 1.6;  // [m] a face at this height: no tilt
  double chest_below_face = 0.35;      // [m] the chest gaze target this far below the face (or the reference height)
  double torso_rate = 10.0;            // [Hz] torso orientation commands while approaching

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.initiative, {.name = "initiative", .live = true, .doc = "who starts the reach (human: react to the onset; robot: proactive)",
                     .choices = kBehaviorInitiativeNames});
    v(s.approach_distance, {.name = "approach_distance", .unit = "m", .min = 0.5, .max = 10, .live = true,
                            .doc = "a person this near starts the approach (social space)"});
    v(s.leave_distance, {.name = "leave_distance", .unit = "m", .min = 0.5, .max = 12, .live = true,
                         .doc = "a person beyond this has left"});
    v(s.lost_timeout, {.name = "lost_timeout", .unit = "s", .min = 0.1, .max = 60, .live = true,
                       .doc = "no person track this long: the person has left"});
    v(s.onset_timeout, {.name = "onset_timeout", .unit = "s", .min = 1, .max = 600, .live = true,
                        .doc = "waiting for the person to reach out, then idle"});
    v(s.reach_timeout, {.name = "reach_timeout", .unit = "s", .min = 1, .max = 600, .live = true,
                        .doc = "reach and adapt without a transfer this long: retreat"});
    v(s.transfer_timeout, {.name = "transfer_timeout", .unit = "s", .min = 1, .max = 120, .live = true,
                           .doc = "a transfer that neither releases nor verifies: retreat"});
    v(s.max_regrasps, {.name = "max_regrasps", .min = 0, .max = 100, .live = true,
                       .doc = "empty closings before the robot gives up and retreats"});
    v(s.retreat_timeout, {.name = "retreat_timeout", .unit = "s", .min = 1, .max = 120, .live = true,
                          .doc = "a retreat not arrived this long after its planned end: hold (stuck)"});
    v(s.ready_tolerance, {.name = "ready_tolerance", .unit = "rad", .min = 0.001, .max = 0.5, .live = true,
                          .doc = "every arm joint this close to the ready pose: retreat done"});
    v(s.torso_yaw_limit, {.name = "torso_yaw_limit", .unit = "rad", .min = 0, .max = 2, .live = true,
                          .doc = "torso turn towards the person, at most"});
    v(s.torso_pitch_min, {.name = "torso_pitch_min", .unit = "rad", .min = -0.3, .max = 0.3, .live = true,
                          .doc = "torso tilt, lowest"});
    v(s.torso_pitch_max, {.name = "torso_pitch_max", .unit = "rad", .min = -0.3, .max = 0.3, .live = true,
                          .doc = "torso tilt, highest"});
    v(s.torso_pitch_gain, {.name = "torso_pitch_gain", .unit = "rad/m", .min = 0, .max = 2, .live = true,
                           .doc = "torso tilt per metre of face height below the reference"});
    v(s.face_reference_height, {.name = "face_reference_height", .unit = "m", .min = 0.5, .max = 2.5, .live = true,
                                .doc = "face height that needs no torso tilt"});
    v(s.chest_below_face, {.name = "chest_below_face", .unit = "m", .min = 0, .max = 1, .live = true,
                           .doc = "the gaze's chest target: this far below the face (below face_reference_height while no face is seen)"});
    v(s.torso_rate, {.name = "torso_rate", .unit = "Hz", .min = 0.5, .max = 100, .live = true,
                     .doc = "torso orientation commands while approaching"});
  }
};

}  // namespace hs
