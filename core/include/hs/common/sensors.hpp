// What a Source delivers to the stack: the sensor data that arrived in one interval. Plain values;
// the simulator, a recording and the live robot all produce exactly these (DESIGN.md data flow).
#pragma once

#include "hs/common/math.hpp"
#include "hs/common/types.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace hs {

/// Joint positions, velocities and efforts in the robot model's variable order.
struct JointStateSample {
  Seconds stamp = 0;
  VecX position;
  VecX velocity;
  VecX effort;  ///< [Nm | N]; for the hands: the fingers' resistance
};

/// One wrist force/torque reading in the sensor frame (force the hand side exerts on the sensor).
struct WrenchSample {
  Seconds stamp = 0;
  Side side = Side::kRight;
  Vec3 force = Vec3::Zero();   ///< [N]
  Vec3 torque = Vec3::Zero();  ///< [Nm]
};

/// An organised depth point cloud: width x height points in the camera's optical frame (z along
/// the line of sight), row-major, NaN where the camera saw nothing.
struct PointCloud {
  Seconds stamp = 0;  ///< capture time
  std::string frame;  ///< optical frame name
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points;
  Iso3 camera_pose = Iso3::Identity();  ///< optical frame in the robot base frame at capture
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< pinhole intrinsics [px]; fx = 0: unknown

  const Eigen::Vector3f& at(int u, int v) const { return points[static_cast<std::size_t>(v) * width + u]; }
  bool valid(int u, int v) const { return std::isfinite(at(u, v).z()); }
};
using CloudPtr = std::shared_ptr<const PointCloud>;

/// Skeleton keypoints (COCO-like subset) of one person, from a detector on the colour image.
enum class Keypoint { kNose, kNeck, kRightShoulder, kRightElbow, kRightWrist, kRightHand, kLeftShoulder,
                      kLeftElbow, kLeftWrist, kLeftHand, kRightHip, kLeftHip, kTorso };
inline constexpr int kNumKeypoints = 13;
inline constexpr std::string_view kKeypointNames[kNumKeypoints] = {
    "nose", "neck", "right_shoulder", "right_elbow", "right_wrist", "right_hand", "left_shoulder",
    "left_elbow", "left_wrist", "left_hand", "right_hip", "left_hip", "torso"};

struct SkeletonDetection {
  Seconds stamp = 0;    ///< capture time of the image it was computed from
  Seconds arrival = 0;  ///< when the result became available (detector latency)
  std::string frame;    ///< camera optical frame of the 3D points
  int person_id = 0;
  struct Point {
    Eigen::Vector2f pixel = Eigen::Vector2f::Zero();
    Vec3 position = Vec3::Zero();  ///< in `frame`
    float confidence = 0.0f;       ///< 0 = not detected
  };
  std::array<Point, kNumKeypoints> points;
  const Point& operator[](Keypoint k) const { return points[static_cast<std::size_t>(k)]; }
  Point& operator[](Keypoint k) { return points[static_cast<std::size_t>(k)]; }
};

struct FaceDetection {
  Seconds stamp = 0;
  Seconds arrival = 0;
  int person_id = 0;
  Vec3 position = Vec3::Zero();  ///< face centre in the robot base frame
  Vec3 gaze = Vec3::UnitX();     ///< unit direction the person looks along (base frame)
  float confidence = 0.0f;
};

/// A person tracked by the laser scanners, on the floor plane of the robot base frame.
struct PersonTrack {
  Seconds stamp = 0;
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
};

/// The operator's buttons (the thesis's wireless e-stop remote): one-shot presses.
struct OperatorInput {
  bool start = false;           ///< start the handover / reach now / trigger the transfer / retry
  bool emergency_stop = false;  ///< hold every joint, keep the grasp
  bool release = false;         ///< leave the emergency stop
};

/// Everything that arrived in (begin, end].
struct SensorBatch {
  Seconds begin = 0;
  Seconds end = 0;
  std::vector<JointStateSample> joints;
  std::vector<WrenchSample> wrenches;
  std::vector<CloudPtr> clouds;
  std::vector<SkeletonDetection> skeletons;
  std::vector<FaceDetection> faces;
  std::vector<PersonTrack> people;
};

}  // namespace hs
