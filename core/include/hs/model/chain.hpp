// A kinematic chain (root link -> tip link) compiled for fast forward kinematics and geometric
// Jacobians. Built from the KDL chain that kdl_parser makes of the URDF; consecutive fixed segments
// are folded into their neighbours, so the cost is one rotation per moving joint. Mimic joints
// inside the chain follow their master, and the chain's variables are the distinct masters.
//
// Jacobian convention (same as KDL's ChainJntToJacSolver): rows (vx, vy, vz, wx, wy, wz) of the tip
// frame origin, expressed in the root frame.
#pragma once

#include "hs/common/math.hpp"
#include "hs/common/types.hpp"
#include "hs/model/robot_model.hpp"

#include <string>
#include <vector>

namespace hs {

class KinematicChain {
 public:
  int dof() const { return static_cast<int>(variable_names_.size()); }
  const std::string& root() const { return root_; }
  const std::string& tip() const { return tip_; }
  const std::vector<std::string>& variable_names() const { return variable_names_; }
  /// Index in the model's joint vector of each chain variable.
  const std::vector<int>& model_variables() const { return model_variables_; }
  const VecX& lower() const { return lower_; }
  const VecX& upper() const { return upper_; }
  const VecX& max_velocity() const { return max_velocity_; }

  Iso3 fk(const VecX& q) const;
  void fk_jacobian(const VecX& q, Iso3& tip, Mat6X& jacobian) const;
  /// Where the first moving joint's axis passes through, root frame (the shoulder of an arm chain).
  Vec3 first_joint_position() const {
    return segments_.empty() ? base_.translation() : Vec3(base_ * segments_.front().pivot);
  }
  /// Rotation axis (root frame) of each variable at q; for mirroring and diagnostics.
  std::vector<Vec3> axes(const VecX& q) const;

  /// The chain variables out of a whole-robot joint vector, and back.
  VecX extract(const VecX& robot_q) const;
  void insert(const VecX& chain_q, VecX& robot_q) const;
  bool within_limits(const VecX& q, double tolerance = 1e-9) const;

 private:
  friend class RobotModel;

  // One moving joint: T_child = T_parent * translate(pivot) * Rot(axis, s * q + offset) * after
  struct Segment {
    Vec3 pivot;  ///< point on the axis, in the frame of the previous segment's end
    Vec3 axis;   ///< unit, same frame
    Mat3 after_rot;
    Vec3 after_pos;
    bool prismatic = false;
    int variable = 0;
    double multiplier = 1.0;
    double offset = 0.0;
    int unit_axis = -1;          ///< 0/1/2 when axis is +-x/y/z (fast path), else -1
    double unit_sign = 1.0;      ///< sign of that unit axis
    bool after_identity = false;  ///< after_rot is the identity
  };
  // Walks the segments at q, calling on_joint(segment index, pivot point, axis) in the root frame
  // before each joint moves; returns the tip pose.
  template <class OnJoint>
  Iso3 walk(const VecX& q, OnJoint&& on_joint) const;
  void finish_segments();
  std::string root_, tip_;
  Iso3 base_ = Iso3::Identity();  ///< fixed transform before the first moving joint
  std::vector<Segment> segments_;
  std::vector<std::string> variable_names_;
  std::vector<int> model_variables_;
  VecX lower_, upper_, max_velocity_;
};

/// Maps joint vectors between two chains that are mirror images in the root's x-z plane (the
/// left and right arms). Derived from the joint axes; construction checks that the chains really
/// are mirror images (throws InputError otherwise).
class ChainMirror {
 public:
  ChainMirror(const KinematicChain& a, const KinematicChain& b);
  /// q of chain b that gives the mirror pose of q on chain a (and the inverse: the map is its own).
  VecX map(const VecX& q) const { return signs_.cwiseProduct(q); }
  const VecX& signs() const { return signs_; }

 private:
  VecX signs_;
};

}  // namespace hs

#include "hs/params/model.hpp"

#include <optional>

namespace hs {

/// The ends of the chains the stack uses, by name: "right_arm" and "left_arm" (torso_upper to the
/// handover frames), "head" (torso_upper to the gaze frame).
struct ChainEnds {
  std::string root, tip;
};
std::optional<ChainEnds> named_chain(const FrameNames& frames, std::string_view name);
inline constexpr std::string_view kChainNames[] = {"right_arm", "left_arm", "head"};

/// The handover frame (arm chain tip) and the wrist F/T sensor frame of a side.
inline const std::string& handover_frame(const FrameNames& frames, Side side) {
  return side == Side::kRight ? frames.handover_right : frames.handover_left;
}
inline const std::string& ft_frame(const FrameNames& frames, Side side) {
  return side == Side::kRight ? frames.ft_right : frames.ft_left;
}

/// The open/close variable of a hand: the moving joints below the link that side's handover frame
/// is mounted on (the others mimic it). Nothing when there is none; all of them in `all`.
std::optional<int> hand_variable(const RobotModel& model, const FrameNames& frames, Side side,
                                 std::vector<int>* all = nullptr);

}  // namespace hs
