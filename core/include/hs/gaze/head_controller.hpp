// The head controller (HANDOVER.md §9; the role humotion plays in the thesis, 5.1.2): turns a gaze
// point (world frame) and the measured robot joints into one command per tick for the "head" joint
// trajectory controller, with human-like head-eye coordination:
//
//  - goals, solved on the model's own head chain (joint origins and axes from the URDF):
//      neck  pan/tilt that turn the eye frame (eyes_tilt joint, eyes at zero) onto the target, by
//            a short fixed-point iteration (the eyes sit off the neck axes), times `neck_share`;
//            shifts within `neck_deadband` of the neck's current goal leave the neck where it is
//            (small saccades are eye-only), larger ones re-engage it until it has caught up.
//      eyes  closed form, relative to the neck *reference*: one tilt brings the target into the
//            plane of both eye pan axes, each eye pans onto it from its own centre (vergence).
//      lids  lid_offset + lid_gain * eyes_tilt (the lids follow the eye tilt).
//  - references: every joint's reference runs towards its goal under a speed and acceleration
//    limit (eyes fast, neck slow; capped by the URDF limits) and stays inside the position limits.
//    The eyes are re-solved every tick against the moving neck reference, so while the neck
//    follows, the eyes counter-rotate back towards centre and the gaze stays on the target.
//  - command: the references forecast over `command_horizon` (same limits and goals, one point
//    per tick, with velocities). Sent every tick, it always replaces the running one before it
//    ends, so the JTC blends instead of stopping, and it follows the planned speed profile.
//
// It owns the joint references and the neck's engagement; everything else comes in per tick.
#pragma once

#include "hs/common/commands.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/gaze.hpp"
#include "hs/params/model.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace hs {

/// The head joints the controller commands, in the order of its vectors and commands.
enum HeadJoint { kNeckPan, kNeckTilt, kEyesTilt, kLeftEyePan, kRightEyePan, kLids, kHeadJointCount };
inline constexpr const char* kHeadJointNames[kHeadJointCount] = {"neck_pan",     "neck_tilt",     "eyes_tilt",
                                                                 "left_eye_pan", "right_eye_pan", "lids"};
using HeadVector = Eigen::Matrix<double, kHeadJointCount, 1>;

/// A gaze ray: origin and unit direction.
struct GazeRay {
  Vec3 origin = Vec3::Zero();
  Vec3 direction = Vec3::UnitX();
};

class HeadController {
 public:
  /// Reads the head chain from the model: the joints of kHeadJointNames, the mount link (parent of
  /// neck_pan) and the gaze frame (`frames.gaze`, child of eyes_tilt). Throws InputError when the
  /// model lacks them or their axes are not the expected pan (z) / tilt (y) axes.
  HeadController(const RobotModel& model, const FrameNames& frames);

  struct Step {
    JointTrajectory command;                    ///< for controller "head"; always valid (inside the limits)
    HeadVector goal = HeadVector::Zero();       ///< joint goals of this tick
    HeadVector reference = HeadVector::Zero();  ///< the limited references, one tick ahead (first point)
    HeadVector velocity = HeadVector::Zero();   ///< their velocities [rad/s]
    GazeRay gaze;                               ///< cyclopean gaze of the reference, world frame (Scene origin)
    double reference_error = 0;                 ///< angle between that ray and the target [rad]
    bool reachable = true;                      ///< the eyes reach the target (their goals needed no clamping)
    bool neck_reachable = true;                 ///< the neck reaches its share (else the eyes take the rest)
    bool neck_engaged = false;                  ///< the neck is (still) turning towards the target
  };
  /// One tick at `now`: look at `target` (world); `base` is base_link in the world, `robot_q` the
  /// measured joints (all model variables). A non-finite target keeps the previous goals.
  Step step(Seconds now, const Vec3& target, const Iso3& base, const VecX& robot_q, const HeadControlParams& p);

  /// Forgets the references; the next step starts from the measured joints.
  void reset() { started_ = false; }
  /// How often the references restarted from measured joints that were too far away.
  int restarts() const { return restarts_; }

  /// Cyclopean gaze ray of a robot state in the model root frame: from the gaze frame along its x
  /// axis turned by the mean eye pan (each eye looks along its camera frame's x axis).
  GazeRay gaze_ray(const VecX& robot_q) const;
  /// The joint goals that look at `target` (root frame) exactly with the neck at `neck_pan`,
  /// `neck_tilt`, before speed limits: eyes_tilt, left/right eye pan.
  std::array<double, 3> eye_angles(const VecX& robot_q, double neck_pan, double neck_tilt, const Vec3& target) const;
  /// The neck pan/tilt that centre the eyes on `target` (root frame), before clamping.
  std::array<double, 2> neck_angles(const VecX& robot_q, const Vec3& target) const;

  /// The head base frame (`frames.head_base`) in the model root frame with every head joint at
  /// zero: the frame of the relay's neutral point (GazeRelay::step wants it in the world, i.e.
  /// base * head_base(q)). It follows the torso, not the head's own motion.
  Iso3 head_base(const VecX& robot_q) const;

  /// Model variable of each head joint.
  const std::array<int, kHeadJointCount>& variables() const { return var_; }
  const HeadVector& lower() const { return lower_; }
  const HeadVector& upper() const { return upper_; }
  /// URDF speed limits [rad/s].
  const HeadVector& max_velocity() const { return vmax_urdf_; }

 private:
  // A revolute joint of the head chain: child = parent * origin * Rot(axis, q).
  Iso3 joint_tf(int head_joint, double q) const;
  // The eyes_tilt joint frame (before its rotation) in the mount link frame.
  Iso3 eye_frame(double neck_pan, double neck_tilt) const;
  Iso3 mount_pose(const VecX& robot_q) const;
  double margin(int head_joint, const HeadControlParams& p) const;
  std::array<double, 2> neck_angles_in(const Iso3& mount, const Vec3& target) const;
  std::array<double, 3> eye_angles_in(const Iso3& mount, double neck_pan, double neck_tilt, const Vec3& target) const;
  // One limited tick of all references x, v towards the neck goal, the eye goals against x's
  // neck, and the lids. `goal` holds the previous tick's goals (their change is the eyes' goal
  // speed) and receives this tick's.
  void advance(const Iso3& mount, const HeadControlParams& p, double dt, HeadVector& x, HeadVector& v, HeadVector& goal,
               bool& reachable) const;

  const RobotModel& model_;
  int mount_link_ = -1;
  int head_base_link_ = -1;
  std::vector<int> head_variables_;           // every variable below the head base (brows too)
  std::array<int, kHeadJointCount> joint_{};  // model joint index
  std::array<int, kHeadJointCount> var_{};    // model variable index
  HeadVector lower_, upper_, vmax_urdf_;
  double pan_sign_ = 1, tilt_sign_ = 1, eyes_tilt_sign_ = 1;  // axis direction of each (+z / +y)
  std::array<double, 2> eye_pan_sign_{1, 1};
  std::array<Vec3, 2> eye_offset_{};  // eye pan joint origins in the gaze frame (left, right)

  bool started_ = false;
  Seconds last_ = 0;
  double tick_ = 0.01;  // [s] the last tick period: spacing of the forecast points
  HeadVector ref_ = HeadVector::Zero(), vel_ = HeadVector::Zero();
  HeadVector goal_ = HeadVector::Zero();  // the last tick's goals
  std::array<double, 2> neck_goal_{0, 0};
  bool engaged_ = false;
  Vec3 last_target_ = Vec3::Zero();
  bool has_target_ = false;
  int restarts_ = 0;
};

}  // namespace hs
