// Between the stack's plain values and standard ROS 1 messages: the one place that knows how a
// SensorBatch or a Commands looks on a ROS topic. Used by the recorder, the replay source and the
// live robot source. Private to core (it brings in the ROS message headers).
//
// Where ROS has no standard message for a value (body keypoints, faces with gaze, laser person
// tracks), it goes into a sensor_msgs/PointCloud2 "table": one point per row, one FLOAT32 (or
// FLOAT64) field per column, so that `rostopic echo` and every PointCloud2 tool can read it.
//
// C++20: the ROS 1 message headers Debian ships use `std::allocator<void>::rebind`, which C++20
// removed, so the usual typedefs (sensor_msgs::JointState = JointState_<std::allocator<void>>) do
// not compile. Every message is used here through `rosmsg::msg::*`: the same message templates
// over `rosmsg::Allocator`, which keeps `rebind`. They serialise identically (same MD5 sums, same
// wire format) and work with rosbag and roscpp alike. Their strings are `rosmsg::String`; convert
// with `str()` / `ros_str()`.
#pragma once

#include "hs/common/commands.hpp"
#include "hs/common/sensors.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hs::rosmsg {

/// std::allocator with the `rebind` member the generated message headers need.
template <class T>
struct Allocator : std::allocator<T> {
  Allocator() = default;
  template <class U>
  Allocator(const Allocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = Allocator<U>;
  };
};

}  // namespace hs::rosmsg

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <trajectory_msgs/JointTrajectory.h>

namespace hs::rosmsg {

using String = std::basic_string<char, std::char_traits<char>, Allocator<char>>;
inline std::string str(const String& s) { return {s.data(), s.size()}; }
inline String ros_str(std::string_view s) { return {s.data(), s.size()}; }

namespace msg {
using A = Allocator<void>;
using Header = std_msgs::Header_<A>;
using StringMsg = std_msgs::String_<A>;
using Bool = std_msgs::Bool_<A>;
using Float64 = std_msgs::Float64_<A>;
using JointState = sensor_msgs::JointState_<A>;
using Joy = sensor_msgs::Joy_<A>;
using PointCloud2 = sensor_msgs::PointCloud2_<A>;
using PointField = sensor_msgs::PointField_<A>;
using CameraInfo = sensor_msgs::CameraInfo_<A>;
using WrenchStamped = geometry_msgs::WrenchStamped_<A>;
using PointStamped = geometry_msgs::PointStamped_<A>;
using PoseStamped = geometry_msgs::PoseStamped_<A>;
using Pose = geometry_msgs::Pose_<A>;
using Quaternion = geometry_msgs::Quaternion_<A>;
using Transform = geometry_msgs::Transform_<A>;
using TransformStamped = geometry_msgs::TransformStamped_<A>;
using TFMessage = tf2_msgs::TFMessage_<A>;
using JointTrajectory = trajectory_msgs::JointTrajectory_<A>;
using JointTrajectoryPoint = trajectory_msgs::JointTrajectoryPoint_<A>;
}  // namespace msg


/// Session time <-> ROS time: a session's time zero is `origin`; times are kept on the nanosecond
/// grid, so a time written and read back is the same double.
struct TimeBase {
  ros::Time origin{1, 0};
  ros::Time to_ros(Seconds t) const;
  Seconds from_ros(const ros::Time& t) const { return seconds_from_ns((t - origin).toNSec()); }
};

/// A message that does not fit: `what` names the field and the problem; the caller adds the topic.
struct BadMessage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// -- joint states: the model's variables by name -------------------------------------------------
msg::JointState to_msg(const JointStateSample& s, const std::vector<std::string>& names, const TimeBase& tb);
/// Joints the message lacks stay NaN (the caller decides whether that is acceptable); joints the
/// model does not have are ignored. Throws BadMessage on inconsistent array lengths.
JointStateSample from_msg(const msg::JointState& m, const std::vector<std::string>& names, const TimeBase& tb);

// -- wrist wrenches ------------------------------------------------------------------------------
msg::WrenchStamped to_msg(const WrenchSample& w, const std::string& frame, const TimeBase& tb);
WrenchSample from_msg(const msg::WrenchStamped& m, Side side, const TimeBase& tb);

// -- depth clouds: xyz FLOAT32, organised; the intrinsics and the camera pose beside it --------
msg::PointCloud2 to_msg(const PointCloud& c, const TimeBase& tb);
msg::CameraInfo camera_info(const PointCloud& c, const TimeBase& tb);
msg::TransformStamped camera_transform(const PointCloud& c, const std::string& base_frame, const TimeBase& tb);
/// Needs FLOAT32 x, y, z fields; `info` (fx = 0 when absent) and `camera_pose` complete it.
PointCloud from_msg(const msg::PointCloud2& m, const Iso3& camera_pose, const msg::CameraInfo* info,
                    const TimeBase& tb);

/// The camera pose bit for bit (a quaternion on /tf is not: matrix -> quaternion -> matrix moves the
/// last bits, and the tracker's neighbourhoods notice): a one-row table of the 3x4 matrix, F64,
/// columns r00 r01 r02 tx r10 … tz; frame_id the camera frame, stamp the capture time.
msg::PointCloud2 exact_pose_to_msg(const Iso3& pose, Seconds stamp, const std::string& child_frame, const TimeBase& tb);
Iso3 exact_pose_from_msg(const msg::PointCloud2& m);

// -- tables: keypoints, faces, person tracks -------------------------------------------------------
// Detections carry their arrival (session time, F64 column "arrival") as written by the studio;
// a table without it arrives at `arrival` (the bag time).
msg::PointCloud2 to_msg(const SkeletonDetection& s, const TimeBase& tb);
SkeletonDetection skeleton_from_msg(const msg::PointCloud2& m, Seconds arrival, const TimeBase& tb);
msg::PointCloud2 to_msg(const std::vector<FaceDetection>& faces, Seconds stamp, const std::string& base_frame,
                                const TimeBase& tb);
std::vector<FaceDetection> faces_from_msg(const msg::PointCloud2& m, Seconds arrival, const TimeBase& tb);
msg::PointCloud2 to_msg(const std::vector<PersonTrack>& people, Seconds stamp, const std::string& base_frame,
                                const TimeBase& tb);
std::vector<PersonTrack> people_from_msg(const msg::PointCloud2& m, const TimeBase& tb);

// -- poses and points ------------------------------------------------------------------------------
msg::PoseStamped to_msg(const Iso3& pose, Seconds stamp, const std::string& frame, const TimeBase& tb);
Iso3 from_msg(const msg::Pose& m);
msg::PointStamped to_msg(const Vec3& p, Seconds stamp, const std::string& frame, const TimeBase& tb);
Iso3 from_msg(const msg::Transform& m);

// -- commands ----------------------------------------------------------------------------------------
/// Header stamp zero: the controller starts it now, replacing what it runs (what the stack means).
msg::JointTrajectory to_msg(const JointTrajectory& t);
JointTrajectory from_msg(const msg::JointTrajectory& m, const std::string& controller);
msg::StringMsg to_msg(const HandCommand& h);
HandCommand hand_command_from_msg(const msg::StringMsg& m);
/// `topic_pattern` holds "{controller}"; returns the controller's topic.
std::string controller_topic(const std::string& topic_pattern, const std::string& controller);

// -- the operator's remote: buttons [start, emergency stop, release] ---------------------------------
msg::Joy to_msg(const OperatorInput& op, Seconds stamp, const TimeBase& tb);
OperatorInput operator_from_msg(const msg::Joy& m);

}  // namespace hs::rosmsg
