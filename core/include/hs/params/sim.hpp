// Parameters of the built-in simulator (core/sim): robot actuation, wrist F/T sensors, the depth
// camera, the detectors and the simulated human. Defaults from HANDOVER.md §3 and §4.
#pragma once

#include "hs/params/field.hpp"

namespace hs {

struct SimRobotParams {
  double rate = 1000.0;             // [Hz] physics and F/T sampling
  double joint_state_rate = 100.0;  // [Hz] joint states sent to the stack
  double lift_height = 0.3;         // [m] z-lift position at the start
  double stiffness = 1.0;           // [1] arm joint stiffness at the start (0 = fully compliant)
  double omega_stiff = 28.0;        // [rad/s] series-elastic tracking bandwidth at stiffness 1
  double omega_soft = 6.0;          // [rad/s] at stiffness 0
  double damping_ratio = 0.45;      // [1] below 1 the joints ring after stops
  double max_acceleration = 8.0;    // [rad/s^2] joint acceleration limit of the arms and torso
  double hand_close_time = 2.4;     // [s] fully open to closed at full finger stiffness
  double hand_close_time_soft = 3.0;  // [s] the same at reduced finger stiffness
  double grasp_radius = 0.04;       // [m] the object's centre must be this close to the handover frame
  double grasp_angle = 0.7;         // [rad] max angle between object axis and handover frame z

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.rate, {.name = "rate", .unit = "Hz", .min = 200, .max = 5000, .doc = "physics and F/T sampling rate"});
    v(s.joint_state_rate, {.name = "joint_state_rate", .unit = "Hz", .min = 10, .max = 1000,
                           .doc = "rate of joint states sent to the stack"});
    v(s.lift_height, {.name = "lift_height", .unit = "m", .min = 0, .max = 0.45, .doc = "z-lift position at the start"});
    v(s.stiffness, {.name = "stiffness", .unit = "1", .min = 0, .max = 1, .live = true,
                    .doc = "arm joint stiffness at the start (0 = fully compliant)"});
    v(s.omega_stiff, {.name = "omega_stiff", .unit = "rad/s", .min = 1, .max = 200,
                      .doc = "series-elastic tracking bandwidth at stiffness 1"});
    v(s.omega_soft, {.name = "omega_soft", .unit = "rad/s", .min = 0.5, .max = 200,
                     .doc = "series-elastic tracking bandwidth at stiffness 0"});
    v(s.damping_ratio, {.name = "damping_ratio", .unit = "1", .min = 0.05, .max = 3, .live = true,
                        .doc = "joint tracking damping ratio (below 1: ringing after stops)"});
    v(s.max_acceleration, {.name = "max_acceleration", .unit = "rad/s^2", .min = 0.5, .max = 100,
                           .doc = "joint acceleration limit of arms and torso"});
    v(s.hand_close_time, {.name = "hand_close_time", .unit = "s", .min = 0.2, .max = 10,
                          .doc = "hand fully open to closed at full finger stiffness"});
    v(s.hand_close_time_soft, {.name = "hand_close_time_soft", .unit = "s", .min = 0.2, .max = 10,
                               .doc = "hand fully open to closed at reduced finger stiffness"});
    v(s.grasp_radius, {.name = "grasp_radius", .unit = "m", .min = 0.005, .max = 0.2,
                       .doc = "object centre this close to the handover frame can be grasped"});
    v(s.grasp_angle, {.name = "grasp_angle", .unit = "rad", .min = 0.05, .max = 3.1416,
                      .doc = "max angle between object axis and handover frame z for a grasp"});
  }
};

struct SimFtParams {
  double hand_mass = 0.55;       // [kg] everything below the sensor but the object
  Vec3 hand_com{0.0, 0.0, 0.07};  // [m] its centre of mass in the sensor frame
  double force_noise = 0.05;     // [N] white noise, 1 sigma per axis
  double torque_noise = 0.003;   // [Nm]
  double bias_force = 0.3;       // [N] largest initial bias per axis
  double bias_torque = 0.02;     // [Nm]
  double drift_force = 0.02;     // [N/sqrt(s)] bias random walk
  double drift_torque = 0.001;   // [Nm/sqrt(s)]

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.hand_mass, {.name = "hand_mass", .unit = "kg", .min = 0, .max = 5, .doc = "mass below the F/T sensor (without object)"});
    v(s.hand_com, {.name = "hand_com", .unit = "m", .min = -0.3, .max = 0.3, .doc = "its centre of mass in the sensor frame"});
    v(s.force_noise, {.name = "force_noise", .unit = "N", .min = 0, .max = 5, .live = true, .doc = "force noise, 1 sigma per axis"});
    v(s.torque_noise, {.name = "torque_noise", .unit = "Nm", .min = 0, .max = 1, .live = true, .doc = "torque noise, 1 sigma per axis"});
    v(s.bias_force, {.name = "bias_force", .unit = "N", .min = 0, .max = 20, .doc = "largest initial force bias per axis"});
    v(s.bias_torque, {.name = "bias_torque", .unit = "Nm", .min = 0, .max = 2, .doc = "largest initial torque bias per axis"});
    v(s.drift_force, {.name = "drift_force", .unit = "N/sqrt(s)", .min = 0, .max = 2, .doc = "force bias random walk"});
    v(s.drift_torque, {.name = "drift_torque", .unit = "Nm/sqrt(s)", .min = 0, .max = 0.2, .doc = "torque bias random walk"});
  }
};

struct SimCameraParams {
  int width = 424;                       // [px] 848 x 480 available
  int height = 240;                      // [px]
  double rate = 30.0;                    // [Hz] the sensor can do 90
  double fov_h = deg_to_rad(91.0);       // [rad]
  double fov_v = deg_to_rad(65.0);       // [rad]
  double min_range = 0.2;                // [m]
  double max_range = 4.0;                // [m]
  double noise_k = 0.0025;               // [1/m] depth noise sigma = k z^2 (stereo)
  double dropout = 0.005;                // [1] share of pixels lost at random
  double edge_dropout = 0.35;            // [1] chance to lose a pixel at a depth edge
  double edge_jump = 0.04;               // [m] depth step that makes an edge
  double latency = 0.02;                 // [s] capture to delivery

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.width, {.name = "width", .unit = "px", .min = 16, .max = 1920, .doc = "depth image width (424 or 848)"});
    v(s.height, {.name = "height", .unit = "px", .min = 16, .max = 1080, .doc = "depth image height (240 or 480)"});
    v(s.rate, {.name = "rate", .unit = "Hz", .min = 1, .max = 90, .doc = "frame rate"});
    v(s.fov_h, {.name = "fov_h", .unit = "rad", .min = 0.2, .max = 2.8, .doc = "horizontal field of view"});
    v(s.fov_v, {.name = "fov_v", .unit = "rad", .min = 0.2, .max = 2.8, .doc = "vertical field of view"});
    v(s.min_range, {.name = "min_range", .unit = "m", .min = 0.01, .max = 2, .doc = "closest measurable depth"});
    v(s.max_range, {.name = "max_range", .unit = "m", .min = 0.5, .max = 20, .doc = "farthest measurable depth"});
    v(s.noise_k, {.name = "noise_k", .unit = "1/m", .min = 0, .max = 0.1, .live = true,
                  .doc = "depth noise: sigma = k * z^2"});
    v(s.dropout, {.name = "dropout", .unit = "1", .min = 0, .max = 1, .live = true, .doc = "share of pixels lost at random"});
    v(s.edge_dropout, {.name = "edge_dropout", .unit = "1", .min = 0, .max = 1, .live = true,
                       .doc = "chance to lose a pixel at a depth edge"});
    v(s.edge_jump, {.name = "edge_jump", .unit = "m", .min = 0.001, .max = 1, .doc = "depth step that makes an edge"});
    v(s.latency, {.name = "latency", .unit = "s", .min = 0, .max = 1, .doc = "capture to delivery"});
  }
};

struct SimDetectorParams {
  double skeleton_rate = 18.0;     // [Hz] skeleton and face detections
  double latency_min = 0.3;        // [s] detector latency, drawn uniformly per detection
  double latency_max = 0.4;        // [s]
  double keypoint_noise = 0.015;   // [m] 3D keypoint noise, 1 sigma per axis
  double pixel_noise = 2.5;        // [px] 2D keypoint noise
  double max_distance = 4.5;       // [m] farthest detectable person
  double lidar_rate = 10.0;        // [Hz] laser person tracker
  double lidar_noise = 0.03;       // [m]
  double lidar_range = 8.0;        // [m]

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.skeleton_rate, {.name = "skeleton_rate", .unit = "Hz", .min = 1, .max = 60, .doc = "skeleton and face detection rate"});
    v(s.latency_min, {.name = "latency_min", .unit = "s", .min = 0, .max = 2, .doc = "shortest detector latency"});
    v(s.latency_max, {.name = "latency_max", .unit = "s", .min = 0, .max = 2, .doc = "longest detector latency"});
    v(s.keypoint_noise, {.name = "keypoint_noise", .unit = "m", .min = 0, .max = 0.5, .doc = "3D keypoint noise (1 sigma)"});
    v(s.pixel_noise, {.name = "pixel_noise", .unit = "px", .min = 0, .max = 50, .doc = "2D keypoint noise (1 sigma)"});
    v(s.max_distance, {.name = "max_distance", .unit = "m", .min = 0.5, .max = 20, .doc = "farthest detectable person"});
    v(s.lidar_rate, {.name = "lidar_rate", .unit = "Hz", .min = 1, .max = 100, .doc = "laser person tracker rate"});
    v(s.lidar_noise, {.name = "lidar_noise", .unit = "m", .min = 0, .max = 1, .doc = "laser person position noise"});
    v(s.lidar_range, {.name = "lidar_range", .unit = "m", .min = 1, .max = 50, .doc = "laser person tracker range"});
  }
};

/// How a persona reacts (HANDOVER.md §3, Table 5.2: reaction time = human reaching minus robot ready).
struct PersonaParams {
  double reaction_mean = 0.36;  // [s]
  double reaction_sd = 1.09;    // [s]
  double early_share = 0.1;     // [1] takes the in-motion shortcut in a free ("random") transfer
  double test_share = 0.0;      // [1] pulls the object away as the robot's hand closes
  double no_force_share = 0.3;  // [1] applies no force at all in a free ("random") transfer
  double delay_share = 0.0;     // [1] introduces an extra delay before acting

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.reaction_mean, {.name = "reaction_mean", .unit = "s", .min = -3, .max = 5, .doc = "reaction time mean"});
    v(s.reaction_sd, {.name = "reaction_sd", .unit = "s", .min = 0, .max = 5, .doc = "reaction time spread"});
    v(s.early_share, {.name = "early_share", .unit = "1", .min = 0, .max = 1, .doc = "share taking the in-motion shortcut in a free transfer"});
    v(s.test_share, {.name = "test_share", .unit = "1", .min = 0, .max = 1,
                     .doc = "share pulling the object away as the hand closes"});
    v(s.no_force_share, {.name = "no_force_share", .unit = "1", .min = 0, .max = 1,
                         .doc = "share applying no force in a free transfer"});
    v(s.delay_share, {.name = "delay_share", .unit = "1", .min = 0, .max = 1, .doc = "share introducing extra delays"});
  }
};

struct SimHumanParams {
  double height_mean = 1.72;          // [m] body height
  double height_sd = 0.08;
  double walk_speed = 1.1;            // [m/s] mean approach speed
  double walk_speed_sd = 0.15;
  double stop_distance_mean = 1.16;   // [m] interpersonal distance where walking stops
  double stop_distance_sd = 0.19;
  double reach_distance_mean = 2.16;  // [m] some start the arm motion while still walking
  double reach_distance_sd = 0.42;
  double reach_while_walking = 0.25;  // [1] share of them
  double reach_duration_mean = 1.24;  // [s] minimum-jerk reach
  double reach_duration_sd = 0.28;
  double reach_skew = 0.04;           // [1] speed peak this much before half the reach
  double reach_curvature = 0.03;      // [m] sideways bow of the hand path
  double otp_distance_mean = 0.65;    // [m] OTP in front of the giver
  double otp_distance_sd = 0.08;
  double otp_lateral = 0.10;          // [m] offset to the giver's hand side
  double otp_lateral_sd = 0.04;
  double otp_height = 0.58;           // [1] OTP height as a share of body height
  double otp_height_sd = 0.03;
  double initiative_delay = 0.43;     // [s] human reaction time when the human takes the initiative
  double initiative_delay_sd = 0.15;
  double load_transfer_time = 0.5;    // [s] first contact to full load
  double release_delay = 0.25;        // [s] until the giver lets go once the other holds
  double grasp_time = 0.25;           // [s] for the human hand to close on the object
  double gentle_pull = 0.6;           // [N] unprompted pulls stay below 40 % of the weight
  double strong_force_min = 3.0;      // [N] pushes and deliberate pulls (a tug)
  double strong_force_max = 8.0;      // [N]
  double force_rise_time = 0.05;      // [s] time constant of a push or pull building up (a tug)
  double press_distance = 0.06;       // [m] a pushing giver presses the object into a robot hand this near
  double retug_interval = 1.0;        // [s] a push or pull that did not work is repeated this often,
  double retug_pause = 0.2;           // [s]   easing off this long first,
  double retug_ease = 0.3;            // [1]   to this share of the force,
  double retug_gain = 0.3;            // [1]   then harder by this share per repetition,
  double retug_max_factor = 2.0;      // [1]   at most this times the first force
  double sway = 0.003;                // [m] physiological hand sway while holding still
  double patience = 20.0;             // [s] a person gives up after waiting this long
  double meet_distance = 0.12;        // [m] a giver brings the object into a stopped robot hand this close
  double settled_speed = 0.05;        // [m/s] a robot hand creeping slower than this looks stopped to the person,
  double settled_time = 0.7;          // [s]   who after this long brings the object into it or steps in,
  double step_in_after = 1.5;         // [s]   stepping not before this long after the own reach ended
  double early_step = 0.25;           // [m] an early (in-motion) person steps this far towards the robot's coming hand
  double retract_duration = 0.9;      // [s]
  double mix_naive = 0.5;             // [1] persona weights of a "mix"
  double mix_semi = 0.3;
  double mix_expert = 0.2;
  PersonaParams naive{0.36, 1.09, 0.05, 0.0, 0.35, 0.05};
  PersonaParams semi{-0.30, 1.38, 0.3, 0.05, 0.2, 0.1};
  PersonaParams expert{0.76, 1.86, 0.6, 0.25, 0.1, 0.3};

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.height_mean, {.name = "height_mean", .unit = "m", .min = 1.2, .max = 2.2, .doc = "body height mean"});
    v(s.height_sd, {.name = "height_sd", .unit = "m", .min = 0, .max = 0.3, .doc = "body height spread"});
    v(s.walk_speed, {.name = "walk_speed", .unit = "m/s", .min = 0.2, .max = 2.5, .doc = "mean approach speed"});
    v(s.walk_speed_sd, {.name = "walk_speed_sd", .unit = "m/s", .min = 0, .max = 1, .doc = "approach speed spread"});
    v(s.stop_distance_mean, {.name = "stop_distance_mean", .unit = "m", .min = 0.5, .max = 3,
                             .doc = "interpersonal distance where walking stops"});
    v(s.stop_distance_sd, {.name = "stop_distance_sd", .unit = "m", .min = 0, .max = 1, .doc = "its spread"});
    v(s.reach_distance_mean, {.name = "reach_distance_mean", .unit = "m", .min = 0.5, .max = 5,
                              .doc = "distance where arm motion starts while walking"});
    v(s.reach_distance_sd, {.name = "reach_distance_sd", .unit = "m", .min = 0, .max = 2, .doc = "its spread"});
    v(s.reach_while_walking, {.name = "reach_while_walking", .unit = "1", .min = 0, .max = 1,
                              .doc = "share of givers starting the reach while walking"});
    v(s.reach_duration_mean, {.name = "reach_duration_mean", .unit = "s", .min = 0.3, .max = 4, .doc = "reach duration mean"});
    v(s.reach_duration_sd, {.name = "reach_duration_sd", .unit = "s", .min = 0, .max = 2, .doc = "reach duration spread"});
    v(s.reach_skew, {.name = "reach_skew", .unit = "1", .min = -0.2, .max = 0.2,
                     .doc = "speed peak this share before half the reach"});
    v(s.reach_curvature, {.name = "reach_curvature", .unit = "m", .min = 0, .max = 0.2, .doc = "sideways bow of the hand path"});
    v(s.otp_distance_mean, {.name = "otp_distance_mean", .unit = "m", .min = 0.2, .max = 1.2, .doc = "OTP in front of the giver"});
    v(s.otp_distance_sd, {.name = "otp_distance_sd", .unit = "m", .min = 0, .max = 0.5, .doc = "its spread"});
    v(s.otp_lateral, {.name = "otp_lateral", .unit = "m", .min = -0.5, .max = 0.5, .doc = "OTP offset to the giver's hand side"});
    v(s.otp_lateral_sd, {.name = "otp_lateral_sd", .unit = "m", .min = 0, .max = 0.3, .doc = "its spread"});
    v(s.otp_height, {.name = "otp_height", .unit = "1", .min = 0.3, .max = 0.9, .doc = "OTP height as share of body height"});
    v(s.otp_height_sd, {.name = "otp_height_sd", .unit = "1", .min = 0, .max = 0.2, .doc = "its spread"});
    v(s.initiative_delay, {.name = "initiative_delay", .unit = "s", .min = 0, .max = 3,
                           .doc = "reaction time when the human has the initiative"});
    v(s.initiative_delay_sd, {.name = "initiative_delay_sd", .unit = "s", .min = 0, .max = 2, .doc = "its spread"});
    v(s.load_transfer_time, {.name = "load_transfer_time", .unit = "s", .min = 0.05, .max = 3, .doc = "first contact to full load"});
    v(s.release_delay, {.name = "release_delay", .unit = "s", .min = 0, .max = 3, .doc = "giver lets go this long after the other holds"});
    v(s.grasp_time, {.name = "grasp_time", .unit = "s", .min = 0.05, .max = 2, .doc = "human hand closing on the object"});
    v(s.gentle_pull, {.name = "gentle_pull", .unit = "N", .min = 0, .max = 5, .doc = "unprompted pull force"});
    v(s.strong_force_min, {.name = "strong_force_min", .unit = "N", .min = 0, .max = 20, .doc = "deliberate push/pull, lowest"});
    v(s.strong_force_max, {.name = "strong_force_max", .unit = "N", .min = 0, .max = 30, .doc = "deliberate push/pull, highest"});
    v(s.force_rise_time, {.name = "force_rise_time", .unit = "s", .min = 0.01, .max = 2,
                          .doc = "time constant of a push or pull building up (a tug)"});
    v(s.press_distance, {.name = "press_distance", .unit = "m", .min = 0, .max = 0.3,
                         .doc = "a pushing giver presses the object into a robot hand this near"});
    v(s.retug_interval, {.name = "retug_interval", .unit = "s", .min = 0.2, .max = 10,
                         .doc = "a push or pull that did not work is repeated this often"});
    v(s.retug_pause, {.name = "retug_pause", .unit = "s", .min = 0, .max = 2, .doc = "easing off before each repetition"});
    v(s.retug_ease, {.name = "retug_ease", .unit = "1", .min = 0, .max = 1, .doc = "share of the force while easing off"});
    v(s.retug_gain, {.name = "retug_gain", .unit = "1", .min = 0, .max = 2, .doc = "each repetition this share harder"});
    v(s.retug_max_factor, {.name = "retug_max_factor", .unit = "1", .min = 1, .max = 5,
                           .doc = "repetitions at most this times the first force"});
    v(s.sway, {.name = "sway", .unit = "m", .min = 0, .max = 0.05, .doc = "hand sway while holding still"});
    v(s.meet_distance, {.name = "meet_distance", .unit = "m", .min = 0, .max = 0.5,
                        .doc = "a giver moves the object into a robot hand that stopped this close to it (0: never)"});
    v(s.patience, {.name = "patience", .unit = "s", .min = 1, .max = 600, .doc = "a person gives up after waiting this long"});
    v(s.settled_speed, {.name = "settled_speed", .unit = "m/s", .min = 0, .max = 0.5,
                        .doc = "a robot hand slower than this looks stopped to the person"});
    v(s.settled_time, {.name = "settled_time", .unit = "s", .min = 0, .max = 5,
                       .doc = "the person meets a stopped robot hand, or steps in, after it stood this long"});
    v(s.step_in_after, {.name = "step_in_after", .unit = "s", .min = 0, .max = 10,
                        .doc = "the person steps closer not before this long after the own reach ended"});
    v(s.early_step, {.name = "early_step", .unit = "m", .min = 0, .max = 0.6,
                     .doc = "an in-motion person (giver or taker) steps this far towards the robot once the robot's reach comes (0: stands)"});
    v(s.retract_duration, {.name = "retract_duration", .unit = "s", .min = 0.2, .max = 5, .doc = "hand retraction time"});
    v(s.mix_naive, {.name = "mix_naive", .unit = "1", .min = 0, .max = 1, .doc = "weight of naive persons in a mix"});
    v(s.mix_semi, {.name = "mix_semi", .unit = "1", .min = 0, .max = 1, .doc = "weight of semi-experienced persons in a mix"});
    v(s.mix_expert, {.name = "mix_expert", .unit = "1", .min = 0, .max = 1, .doc = "weight of experts in a mix"});
    v.group("naive", s.naive);
    v.group("semi", s.semi);
    v.group("expert", s.expert);
  }
};

struct SimParams {
  SimRobotParams robot;
  SimFtParams ft;
  SimCameraParams camera;
  SimDetectorParams detectors;
  SimHumanParams human;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v.group("robot", s.robot);
    v.group("ft", s.ft);
    v.group("camera", s.camera);
    v.group("detectors", s.detectors);
    v.group("human", s.human);
  }
};

}  // namespace hs
