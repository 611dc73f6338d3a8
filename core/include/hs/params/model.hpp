// Parameters of the robot model (core/model) and of the handed-over object.
#pragma once

#include "hs/params/field.hpp"

#include <string>
#include <vector>

namespace hs {

/// Names of the frames the stack relies on. One place for each frame name.
struct FrameNames {
  std::string base = "base_link";                    // floor frame at the centre of the omni base
  std::string torso_upper = "torso_upper";           // top of the torso; reach-map frame
  std::string handover_right = "handover_frame_right";  // where a grasped object sits (right)
  std::string handover_left = "handover_frame_left";
  std::string ft_right = "ft_sensor_right";          // wrist force/torque sensor frames
  std::string ft_left = "ft_sensor_left";
  std::string head_base = "neck_link";               // frame of the gaze relay's neutral point
  std::string gaze = "eyes_tilt_link";               // between the eyes: origin of the gaze ray
  std::string camera_hands = "camera_hands_optical_frame";  // depth camera 1 (hands)
  std::string camera_faces = "camera_faces_optical_frame";  // camera 2 (faces)

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.base, {.name = "base", .doc = "robot base frame on the floor"});
    v(s.torso_upper, {.name = "torso_upper", .doc = "top of the torso; arm chains start here"});
    v(s.handover_right, {.name = "handover_right", .doc = "right handover frame (arm chain tip)"});
    v(s.handover_left, {.name = "handover_left", .doc = "left handover frame (arm chain tip)"});
    v(s.ft_right, {.name = "ft_right", .doc = "right wrist F/T sensor frame"});
    v(s.ft_left, {.name = "ft_left", .doc = "left wrist F/T sensor frame"});
    v(s.head_base, {.name = "head_base", .doc = "head base frame (gaze neutral point)"});
    v(s.gaze, {.name = "gaze", .doc = "origin of the robot's gaze ray"});
    v(s.camera_hands, {.name = "camera_hands", .doc = "optical frame of the hand depth camera"});
    v(s.camera_faces, {.name = "camera_faces", .doc = "optical frame of the face camera"});
  }
};

/// Self-collision checking on the URDF collision geometry.
struct CollisionParams {
  double padding = 0.005;  // [m] every collision shape is inflated by this much
  bool allow_colliding_at_zero = true;  // pairs already touching at the zero pose are not checked
  std::vector<std::string> allowed_pairs = {};  // extra "linkA:linkB" pairs never checked
  // subtrees whose links are never checked against each other: the hands, whose fingers close
  // onto their own palm by design (an empty closing touches it)
  std::vector<std::string> internal_subtrees = {"handmount_right", "handmount_left"};

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.padding, {.name = "padding", .unit = "m", .min = 0.0, .max = 0.05,
                  .doc = "inflation of every collision shape"});
    v(s.allow_colliding_at_zero,
      {.name = "allow_colliding_at_zero", .doc = "skip link pairs that already touch at the zero pose"});
    v(s.allowed_pairs, {.name = "allowed_pairs", .doc = "extra link pairs never checked, as \"a:b\""});
    v(s.internal_subtrees, {.name = "internal_subtrees",
                            .doc = "links below each of these are not checked against each other (the hands)"});
  }
};

struct ModelParams {
  std::string urdf = "assets/robots/floka/floka.urdf";  // relative paths: to the asset root
  FrameNames frames;
  CollisionParams collision;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.urdf, {.name = "urdf", .doc = "robot description (URDF); relative to the asset root"});
    v.group("frames", s.frames);
    v.group("collision", s.collision);
  }
};

/// The object that is handed over (the study bottle, HANDOVER.md §3).
struct ObjectParams {
  double length = 0.18;  // [m] along the handover frame's z axis
  double radius = 0.025;  // [m]
  double mass = 0.2;      // [kg]

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.length, {.name = "length", .unit = "m", .min = 0.02, .max = 0.6, .doc = "object length"});
    v(s.radius, {.name = "radius", .unit = "m", .min = 0.005, .max = 0.15, .doc = "object radius"});
    v(s.mass, {.name = "mass", .unit = "kg", .min = 0.0, .max = 3.0, .doc = "object mass"});
  }
};

}  // namespace hs
