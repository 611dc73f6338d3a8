// The Scene: one plain value describing everything that can be drawn or streamed at one instant
// (DESIGN.md). viz/ and mr_bridge/ read Scenes only; they never reach into modules. All positions
// are in the world frame (the robot's base frame unless a base pose is set).
#pragma once

#include "hs/common/math.hpp"
#include "hs/common/sensors.hpp"
#include "hs/common/types.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hs {

/// A drawable solid (the person's body parts in the simulator, the object).
struct SceneShape {
  enum class Type { kSphere, kCapsule, kCylinder, kBox, kEllipsoid } type = Type::kSphere;
  Vec3 a = Vec3::Zero();  ///< centre (sphere, box, ellipsoid) or one end (capsule, cylinder)
  Vec3 b = Vec3::Zero();  ///< the other end
  double radius = 0.0;
  Mat3 axes = Mat3::Identity();  ///< box/ellipsoid orientation (columns)
  Vec3 half = Vec3::Zero();      ///< box half sizes / ellipsoid radii
  Eigen::Vector4f rgba{0.8f, 0.7f, 0.6f, 1.0f};
};

struct ScenePerson {
  bool present = false;
  std::array<Vec3, kNumKeypoints> keypoints{};  ///< detected, world frame
  std::array<bool, kNumKeypoints> keypoint_valid{};
  std::optional<Vec3> face;
  Vec3 gaze = Vec3::UnitX();                  ///< where the person looks (unit)
  std::optional<Eigen::Vector2d> floor_position;  ///< laser tracker
  std::vector<SceneShape> body;               ///< simulator ground truth, when known
};

struct SceneObject {
  bool known = false;
  Iso3 pose = Iso3::Identity();  ///< centre, z along the axis
  double radius = 0.025, length = 0.18;
  std::string holder;            ///< "robot", "human", "both", "falling", "floor"
};

struct SceneWrench {
  Side side = Side::kRight;
  Vec3 origin = Vec3::Zero();  ///< sensor origin, world
  Vec3 force = Vec3::Zero();   ///< world frame [N], bias-free when the producer knows the bias
  Vec3 torque = Vec3::Zero();  ///< world frame [Nm]
  bool valid = false;
};

enum class TrackState { kOff, kInitializing, kTracking, kLost, kRecovering };
inline constexpr std::string_view kTrackStateNames[] = {"off", "initializing", "tracking", "lost", "recovering"};

struct SceneHandTrack {
  TrackState state = TrackState::kOff;
  std::optional<Vec3> init_position;  ///< where tracking started (drawn red)
  Vec3 position = Vec3::Zero();       ///< current (drawn green)
  Vec3 velocity = Vec3::Zero();
  double confidence = 0.0;
  double latency = 0.0;  ///< capture to output [s]
  std::vector<Vec3> history;
};

enum class OtpStage { kNone, kFixed, kBlended, kLocked };
inline constexpr std::string_view kOtpStageNames[] = {"none", "fixed", "blended", "locked"};

struct SceneOtp {
  std::optional<Vec3> static_otp;      ///< magenta
  std::optional<Vec3> dynamic_otp;     ///< light red, with recent history
  std::optional<Vec3> integrated_otp;  ///< blue
  std::vector<Vec3> dynamic_history;
  OtpStage stage = OtpStage::kNone;
  std::optional<Seconds> predicted_end;
};

/// One target of the reachability analysis (HANDOVER.md §7), drawn as an overlay like thesis Fig 7.4.
struct SceneReachPoint {
  enum class Outcome { kRejected, kReached, kCollisionStop, kTimeout } outcome = Outcome::kRejected;
  Vec3 target = Vec3::Zero();  ///< world frame
  double time = 0.0;           ///< time to reach [s] (kReached)
};

struct ScenePhaseEvent {
  Seconds t = 0;
  std::string from, to, cause;
};

struct SceneLabel {
  Vec3 position = Vec3::Zero();
  std::string text;
  Eigen::Vector4f rgba{1, 1, 1, 1};
};

/// A series the studio plots against time (e.g. the transfer signal and its threshold).
struct SceneSignal {
  std::string name;
  double value = 0.0;
  std::optional<double> threshold;
};

struct Scene {
  Seconds time = 0;
  std::string source;
  int param_revision = 0;

  // the robot
  Iso3 base_pose = Iso3::Identity();  ///< base_link in the world
  VecX joint_positions;               ///< model variable order
  std::vector<Iso3> link_poses;       ///< every link, world frame
  std::array<double, 2> hand_closure{0.0, 0.0};  ///< 0 open .. 1 closed (right, left)

  SceneObject object;
  CloudPtr cloud;  ///< latest depth cloud (shared, immutable)
  std::array<SceneWrench, 2> wrenches;

  SceneHandTrack hand;
  SceneOtp otp;
  std::vector<Vec3> bt_trace, at_trace;  ///< base / adaptive trajectory of the handover frame
  std::optional<Vec3> reach_goal;
  std::shared_ptr<const std::vector<SceneReachPoint>> reach_map;  ///< overlay, when loaded

  std::optional<Vec3> robot_gaze_origin, robot_gaze_target;
  ScenePerson person;

  std::string phase = "idle";
  std::vector<ScenePhaseEvent> phase_history;
  std::vector<SceneSignal> signals;
  std::vector<SceneLabel> labels;
  std::vector<std::string> warnings;
};

using ScenePtr = std::shared_ptr<const Scene>;

}  // namespace hs
