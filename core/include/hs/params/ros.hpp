// ROS 1 names: the topics recordings are written with and the live robot is driven on. Defaults are
// the topic names of the thesis's recordings (appendices A.1 and D.1) where it names them; the
// stack's own outputs go under /hand_over/ as in A.1. One place for each topic name.
#pragma once

#include "hs/params/field.hpp"

#include <string>

namespace hs {

struct RosTopics {
  // what the stack consumes
  std::string joint_states = "/joint_states";                            // sensor_msgs/JointState
  std::string wrench_right = "/meka_ros_pub/m3loadx6_ma29_lo/wrench";    // geometry_msgs/WrenchStamped
  std::string wrench_left = "/meka_ros_pub/m3loadx6_ma30_lo/wrench";     // geometry_msgs/WrenchStamped
  std::string depth_points = "/xtion/depth_registered/points";           // sensor_msgs/PointCloud2
  std::string depth_info = "/xtion/depth_registered/camera_info";        // sensor_msgs/CameraInfo
  std::string tf = "/tf";                                                // tf2_msgs/TFMessage
  std::string camera_pose = "/hand_over/camera_pose";                    // sensor_msgs/PointCloud2 (table)
  std::string skeletons = "/openpose/keypoints";                         // sensor_msgs/PointCloud2 (table)
  std::string faces = "/openface2/faces";                                // sensor_msgs/PointCloud2 (table)
  std::string people = "/people_tracker/positions";                      // sensor_msgs/PointCloud2 (table)
  std::string operator_input = "/hand_over/operator";                    // sensor_msgs/Joy
  std::string carried_object = "/hand_over/carried_object";              // geometry_msgs/PoseStamped
  // what it sends: {controller} is right_arm, left_arm, torso, head, lift
  std::string trajectory_command = "/meka_roscontrol/{controller}_position_trajectory_controller/command";
  std::string hand_command = "/hand_over/hand_command";                  // std_msgs/String (JSON)
  std::string emergency_stop = "/hand_over/emergency_stop";              // std_msgs/Bool
  std::string arm_stiffness = "/hand_over/arm_stiffness";                // std_msgs/Float64
  // what it decides
  std::string session = "/hand_over/session";                            // std_msgs/String (JSON)
  std::string phase = "/hand_over/phase";                                // std_msgs/String (JSON)
  std::string otp_static = "/otpprediction/static";                      // geometry_msgs/PointStamped
  std::string otp_dynamic = "/otpprediction/dynamic";                    // geometry_msgs/PointStamped
  std::string otp_integrated = "/otpprediction/integrated";              // geometry_msgs/PointStamped
  std::string hand_track = "/hand_over/hand_track";                      // geometry_msgs/PointStamped
  std::string gaze_target = "/gaze_relay/target_point";                  // geometry_msgs/PointStamped
  std::string params = "/hand_over/params";                              // std_msgs/String (JSON + YAML)
  // the simulator's ground truth, when the source is the simulator
  std::string sim_object = "/simulator/object";                          // geometry_msgs/PoseStamped
  std::string sim_events = "/simulator/events";                          // std_msgs/String

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.joint_states, {.name = "joint_states", .doc = "joint states in (sensor_msgs/JointState)"});
    v(s.wrench_right, {.name = "wrench_right", .doc = "right wrist F/T sensor (geometry_msgs/WrenchStamped)"});
    v(s.wrench_left, {.name = "wrench_left", .doc = "left wrist F/T sensor (geometry_msgs/WrenchStamped)"});
    v(s.depth_points, {.name = "depth_points", .doc = "organised depth cloud of the hand camera (sensor_msgs/PointCloud2)"});
    v(s.depth_info, {.name = "depth_info", .doc = "intrinsics of the hand camera (sensor_msgs/CameraInfo)"});
    v(s.tf, {.name = "tf", .doc = "transforms; the hand camera's pose in the base frame at capture (tf2_msgs/TFMessage)"});
    v(s.camera_pose, {.name = "camera_pose", .doc = "recordings: the hand camera's pose at capture bit for bit, a 3x4 matrix table (sensor_msgs/PointCloud2)"});
    v(s.skeletons, {.name = "skeletons", .doc = "body keypoints, one table cloud per person (sensor_msgs/PointCloud2)"});
    v(s.faces, {.name = "faces", .doc = "faces with gaze directions as a table cloud (sensor_msgs/PointCloud2)"});
    v(s.people, {.name = "people", .doc = "laser person tracks as a table cloud (sensor_msgs/PointCloud2)"});
    v(s.operator_input, {.name = "operator_input", .doc = "the operator's remote: buttons start, e-stop, release (sensor_msgs/Joy)"});
    v(s.carried_object, {.name = "carried_object", .doc = "pose of the object while the robot holds it (geometry_msgs/PoseStamped)"});
    v(s.trajectory_command, {.name = "trajectory_command",
                             .doc = "joint trajectory controller command topic; {controller} is replaced (trajectory_msgs/JointTrajectory)"});
    v(s.hand_command, {.name = "hand_command", .doc = "hand open/close/stop with stiffness (std_msgs/String, JSON)"});
    v(s.emergency_stop, {.name = "emergency_stop", .doc = "emergency stop and its release (std_msgs/Bool)"});
    v(s.session, {.name = "session", .doc = "a recording's header: source, seed, joint names, time origin (std_msgs/String, JSON)"});
    v(s.arm_stiffness, {.name = "arm_stiffness", .doc = "stiffness of both arms, 0..1 (std_msgs/Float64)"});
    v(s.phase, {.name = "phase", .doc = "phase transitions with time and cause (std_msgs/String, JSON)"});
    v(s.otp_static, {.name = "otp_static", .doc = "static OTP (geometry_msgs/PointStamped)"});
    v(s.otp_dynamic, {.name = "otp_dynamic", .doc = "dynamic OTP (geometry_msgs/PointStamped)"});
    v(s.otp_integrated, {.name = "otp_integrated", .doc = "integrated OTP (geometry_msgs/PointStamped)"});
    v(s.hand_track, {.name = "hand_track", .doc = "tracked hand position (geometry_msgs/PointStamped)"});
    v(s.gaze_target, {.name = "gaze_target", .doc = "the gaze relay's target (geometry_msgs/PointStamped)"});
    v(s.params, {.name = "params", .doc = "parameter revisions (std_msgs/String: JSON with the YAML)"});
    v(s.sim_object, {.name = "sim_object", .doc = "simulator truth: the object's pose (geometry_msgs/PoseStamped)"});
    v(s.sim_events, {.name = "sim_events", .doc = "simulator truth: what the simulated person did, who holds the object (std_msgs/String, JSON)"});
  }
};

/// The live robot over ROS 1 (built with HS_WITH_ROS).
struct RosParams {
  RosTopics topics;
  double stale_timeout = 0.2;   // [s] joint states or wrenches older than this: the robot holds
  double connect_timeout = 5.0; // [s] give up when no ROS master answers within this
  double hold_time = 0.25;      // [s] a safe stop's hold trajectory reaches the last known positions in this
  std::string node_name = "handover_studio";

  template <class S, class V>
  static void fields(S& s, V& v) {
    v.group("topics", s.topics);
    v(s.stale_timeout, {.name = "stale_timeout", .unit = "s", .min = 0.01, .max = 5.0,
                        .doc = "live robot: inputs older than this stop the robot safely (hold, keep the grasp)"});
    v(s.connect_timeout, {.name = "connect_timeout", .unit = "s", .min = 0.1, .max = 120.0,
                          .doc = "live robot: how long to wait for the ROS master"});
    v(s.hold_time, {.name = "hold_time", .unit = "s", .min = 0.01, .max = 2.0,
                    .doc = "live robot: a safe stop's hold trajectory reaches the last known positions in this"});
    v(s.node_name, {.name = "node_name", .doc = "live robot: the ROS node name"});
  }
};

}  // namespace hs
