// Parameters of the hand tracker and the self-filter (core/perception, HANDOVER.md §5).
#pragma once

#include "hs/params/field.hpp"

#include <string>
#include <vector>

namespace hs {

enum class TrackedHand { kAuto, kRight, kLeft };
inline constexpr std::string_view kTrackedHandNames[] = {"auto", "right", "left"};
enum class TrackerBackend { kOrganized, kPcl };
inline constexpr std::string_view kTrackerBackendNames[] = {"organized", "pcl"};

struct SelfFilterParams {
  std::vector<std::string> links = {
      "handmount_right",      "right_index_proximal", "right_index_distal", "right_middle_proximal",
      "right_middle_distal",  "right_ring_proximal",  "right_ring_distal",  "right_thumb_proximal",
      "right_thumb_distal",   "right_forearm",        "handmount_left",     "left_index_proximal",
      "left_index_distal",    "left_middle_proximal", "left_middle_distal", "left_ring_proximal",
      "left_ring_distal",     "left_thumb_proximal",  "left_thumb_distal",  "left_forearm"};
  double margin = 0.015;        // [m] the collision shapes are inflated by this much (depth noise)
  bool filter_object = true;    // remove points inside the carried object
  double object_margin = 0.008;  // [m] small: the person's fingers touch the object

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.links, {.name = "links", .doc = "robot links whose collision shapes are cut out of the cloud"});
    v(s.margin, {.name = "margin", .unit = "m", .min = 0, .max = 0.2, .live = true, .doc = "inflation of those shapes"});
    v(s.filter_object, {.name = "filter_object", .live = true, .doc = "cut out the object while the robot carries it"});
    v(s.object_margin, {.name = "object_margin", .unit = "m", .min = 0, .max = 0.2, .live = true,
                        .doc = "inflation of the carried object"});
  }
};

struct HandTrackerParams {
  TrackerBackend backend = TrackerBackend::kOrganized;  // organised-cloud pipeline or PCL's generic one
  TrackedHand hand = TrackedHand::kAuto;  // which hand the keypoint initialisation picks
  double pick_margin = 0.10;    // [m] auto: the left hand only when this much nearer the robot than the right
  double switch_margin = 0.15;  // [m] auto: switch to the other hand when it is this much nearer the robot
  double crop_radius = 0.15;       // [m] first crop around the predicted seed (r)
  double inner_radius = 0.10;      // [m] second crop, drops the boundary the first crop made
  double mean_shift_radius = 0.06;  // [m] d_ms of eq 8.1
  int mean_shift_iterations = 8;
  double centre_radius = 0.10;     // [m] the estimate is the centroid of all points this close to the mean-shift result (0: off)
  double view_offset = 0.02;       // [m] and lies this much behind the visible surface, along the line of sight
  double tip_length = 0.09;        // [m] with the person's position known: the centroid of the limb's last 9 cm
  double neighbour_radius = 0.025;  // [m] neighbourhood of the normal and boundary estimation
  double boundary_angle = 1.5708;  // [rad] an angular gap this wide among the neighbours makes a boundary point
  int min_points = 12;             // boundary points needed at the new position, or the track keeps its place
  int max_misses = 8;              // frames without an update before the track is lost
  double max_speed = 3.5;          // [m/s] faster apparent motion is rejected as a jump
  double velocity_smoothing = 0.5;  // [1] weight of the newest velocity estimate
  int recovery_every = 5;          // while lost, search the handover box every n-th frame
  Vec3 box_min{0.3, -0.9, 0.45};    // [m] handover box, robot base frame
  Vec3 box_max{1.7, 0.9, 1.75};     // [m]
  double min_boundary_share = 0.2;  // [1] recovery: share of boundary points a hand-like region needs
  double init_timeout = 2.0;       // [s] without keypoints, initialise from depth alone (recovery search)
  double catchup_speed = 1.7;      // [1] queued frames processed per new frame while catching up
  double max_queue = 3.0;          // [s] depth frames kept while waiting for the keypoints
  double max_arm_reach = 0.85;     // [m] a hand farther than this from its shoulder keypoint is not the hand
  double arm_margin = 0.05;        // [m] nor one this much farther than the person's arm (from the keypoints)
  double shoulder_max_age = 1.5;   // [s] shoulder keypoints older than this are not used for that test
  double drift_threshold = 0.12;   // [m] keypoints this far from where the track was at their capture: drift
  int drift_detections = 2;        // that many detections in a row restart the track from the keypoints
  double rewind = 0.6;             // [s] depth frames kept to re-track from a keypoint's capture time
  double depth_recovery_after = 0.6;  // [s] while lost, search from depth alone only once no hand keypoint was captured for this long

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.backend, {.name = "backend", .doc = "organised-cloud pipeline or PCL's generic one", .choices = kTrackerBackendNames});
    v(s.hand, {.name = "hand", .live = true, .doc = "hand picked at initialisation", .choices = kTrackedHandNames});
    v(s.pick_margin, {.name = "pick_margin", .unit = "m", .min = 0, .max = 1, .live = true,
                      .doc = "auto: at the initialisation the left hand only when this much nearer the robot than the right"});
    v(s.switch_margin, {.name = "switch_margin", .unit = "m", .min = 0, .max = 1, .live = true,
                        .doc = "auto: the track switches to the other hand once it is this much nearer the robot"});
    v(s.crop_radius, {.name = "crop_radius", .unit = "m", .min = 0.03, .max = 0.5, .live = true, .doc = "first crop radius r"});
    v(s.inner_radius, {.name = "inner_radius", .unit = "m", .min = 0.02, .max = 0.5, .live = true, .doc = "second crop radius"});
    v(s.mean_shift_radius, {.name = "mean_shift_radius", .unit = "m", .min = 0.01, .max = 0.3, .live = true,
                            .doc = "mean-shift radius d_ms (eq 8.1)"});
    v(s.mean_shift_iterations, {.name = "mean_shift_iterations", .min = 1, .max = 50, .live = true, .doc = "mean-shift steps"});
    v(s.centre_radius, {.name = "centre_radius", .unit = "m", .min = 0, .max = 0.3, .live = true,
                        .doc = "estimate = centroid of the points this close to the mean-shift result (0: off)"});
    v(s.tip_length, {.name = "tip_length", .unit = "m", .min = 0, .max = 0.3, .live = true,
                     .doc = "hand = centroid of the limb's last stretch away from the body (0: plain centroid)"});
    v(s.view_offset, {.name = "view_offset", .unit = "m", .min = 0, .max = 0.1, .live = true,
                      .doc = "the hand centre lies this much behind the visible surface"});
    v(s.neighbour_radius, {.name = "neighbour_radius", .unit = "m", .min = 0.005, .max = 0.1, .live = true,
                           .doc = "normal/boundary neighbourhood"});
    v(s.boundary_angle, {.name = "boundary_angle", .unit = "rad", .min = 0.3, .max = 3.1, .live = true,
                         .doc = "angular gap that makes a boundary point"});
    v(s.min_points, {.name = "min_points", .min = 1, .max = 1000, .live = true, .doc = "boundary points needed to move the track"});
    v(s.max_misses, {.name = "max_misses", .min = 1, .max = 300, .live = true, .doc = "frames without update before lost"});
    v(s.max_speed, {.name = "max_speed", .unit = "m/s", .min = 0.1, .max = 20, .live = true, .doc = "faster jumps are rejected"});
    v(s.velocity_smoothing, {.name = "velocity_smoothing", .unit = "1", .min = 0.01, .max = 1, .live = true,
                             .doc = "weight of the newest velocity estimate"});
    v(s.recovery_every, {.name = "recovery_every", .min = 1, .max = 100, .live = true, .doc = "recovery search every n-th frame"});
    v(s.box_min, {.name = "box_min", .unit = "m", .min = -5, .max = 5, .live = true, .doc = "handover box corner (base frame)"});
    v(s.box_max, {.name = "box_max", .unit = "m", .min = -5, .max = 5, .live = true, .doc = "handover box corner (base frame)"});
    v(s.min_boundary_share, {.name = "min_boundary_share", .unit = "1", .min = 0, .max = 1, .live = true,
                             .doc = "boundary share a hand-like region needs (recovery)"});
    v(s.init_timeout, {.name = "init_timeout", .unit = "s", .min = 0.1, .max = 60, .live = true,
                       .doc = "depth-only initialisation after this long without keypoints"});
    v(s.catchup_speed, {.name = "catchup_speed", .unit = "1", .min = 1, .max = 100, .live = true,
                        .doc = "queued frames processed per new frame while catching up"});
    v(s.max_queue, {.name = "max_queue", .unit = "s", .min = 0.1, .max = 30, .doc = "depth frames kept while waiting for keypoints"});
    v(s.max_arm_reach, {.name = "max_arm_reach", .unit = "m", .min = 0.3, .max = 3, .live = true,
                        .doc = "a track farther than this from its shoulder keypoint is rejected (slides onto the legs)"});
    v(s.arm_margin, {.name = "arm_margin", .unit = "m", .min = 0, .max = 1, .live = true,
                     .doc = "nor one this much farther than the person's own arm: shoulder-elbow-wrist-hand "
                             "from the keypoints, the median of the last 21 detections"});
    v(s.shoulder_max_age, {.name = "shoulder_max_age", .unit = "s", .min = 0, .max = 10, .live = true,
                           .doc = "shoulder keypoints older than this are not used for the arm-reach test"});
    v(s.drift_threshold, {.name = "drift_threshold", .unit = "m", .min = 0.02, .max = 2, .live = true,
                          .doc = "keypoints this far from the track at their capture time count as drift"});
    v(s.drift_detections, {.name = "drift_detections", .min = 1, .max = 100, .live = true,
                           .doc = "drifting detections in a row that restart the track from the keypoints"});
    v(s.rewind, {.name = "rewind", .unit = "s", .min = 0.1, .max = 5, .doc = "depth frames kept to re-track from a keypoint"});
    v(s.depth_recovery_after, {.name = "depth_recovery_after", .unit = "s", .min = 0, .max = 10, .live = true,
                               .doc = "while lost, the recovery searches the depth alone only once no hand keypoint was "
                                      "captured for this long: the keypoints re-initialise the track first (0: at once)"});
  }
};

struct PerceptionParams {
  HandTrackerParams tracker;
  SelfFilterParams self_filter;
  double start_distance = 1.2;           // [m] tracking starts when the person comes this close (HANDOVER.md §2)
  double start_standing_distance = 2.0;  // [m] or stands still within this distance
  double start_standing_speed = 0.5;     // [m/s] "still": the person track slower than this (slowing to a stop)

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.start_distance, {.name = "start_distance", .unit = "m", .min = 0.3, .max = 5, .live = true,
                         .doc = "hand tracking starts when the person comes this close"});
    v(s.start_standing_distance, {.name = "start_standing_distance", .unit = "m", .min = 0.3, .max = 5, .live = true,
                                  .doc = "or stands still within this distance"});
    v(s.start_standing_speed, {.name = "start_standing_speed", .unit = "m/s", .min = 0, .max = 2, .live = true,
                               .doc = "standing still: the person track slower than this, i.e. slowing to a stop"});
    v.group("tracker", s.tracker);
    v.group("self_filter", s.self_filter);
  }
};

}  // namespace hs
