// The adaptive trajectory (AT; HANDOVER.md §7, thesis 7.1.2 and 7.2.3): inverse instantaneous
// kinematics by damped least squares (eq 7.5) that carries the handover frame from wherever the
// base trajectory left it to the goal — which may move while it runs (the OTP is re-predicted).
//
// The AT integrates a joint reference q_r that starts at the BT's final waypoint (where the BT
// was heading when the AT takes over) and is sent to the JTC every cycle. One cycle of length dt:
//   e    = [p_goal - p(q_r) ;  w * rotvec(R_goal R(q_r)^T)]            (position/rotation priorities)
//   J_w  = [J_pos ; w * J_rot] at q_r
//   dq   = goal_damping * dt / T * J_w^T (J_w J_w^T + lambda^2 I)^-1 e                    (eq 7.5)
//        + (I - J_w^T (J_w J_w^T + lambda^2 I)^-1 J_w) * k_p dt (q_bt - q_r)    (posture, null space)
//   dq  *= velocity_scale
//   dq   scaled down as a whole until every |dq_i| <= v_i * dt              (per-joint speed clamp)
//   q_r += dq (inside the joint limits); command: q_r at time_from_start T = command_duration
// so the reference closes `goal_damping` of the remaining error per command duration (the goal
// damping sets the speed), while the redundant freedom of the 7-joint arm keeps it near the
// posture q_bt the BT ended in (posture_gain k_p; without it the shortest joint path to a low goal
// in front swings the upper arm into the torso), never faster than v_i = min(joint_speed_limit, URDF limit), and the JTC
// follows it smoothly with every command sent long before the previous one ends. The reference,
// not the measured joints, carries the motion: a compliant arm lags its commands, and a target
// taken from lagging joints would pull the controller backwards. The measured joints decide when
// the goal is reached. Every command is checked for self-collision (with the carried object when
// the checker has it attached) before it is returned; a command in collision is never returned,
// the reference stays where it was (the arm holds at its last checked command), and the colliding
// pair is reported. Before it gives up, a cycle whose step would collide is solved again with one
// joint held — the one stepping most first — and the first collision-free variant is sent: the
// redundant arm slides along the obstacle instead of stopping at it (a low goal in front makes the
// shortest step swing the upper arm into the torso).
#pragma once

#include "hs/common/commands.hpp"
#include "hs/model/chain.hpp"
#include "hs/model/collision.hpp"
#include "hs/params/motion.hpp"

#include <limits>
#include <optional>
#include <string>

namespace hs {

using Vec6 = Eigen::Matrix<double, 6, 1>;

/// eq 7.5 on a task whose rotation rows (of the Jacobian and of the error) are weighted by
/// `rotation_weight` against the position rows; weight 0 solves the position task alone.
VecX dls_step(const Mat6X& jacobian, const Vec6& error, double lambda, double rotation_weight);

/// The rotation vector (root frame) of the rotation that takes `current` to `target`.
Vec3 orientation_error(const Mat3& current, const Mat3& target);

/// The handover-frame orientation the AT steers to (thesis 7.2.3): the one at the end of the BT
/// (`kKeepBtEnd`), or that orientation turned by the smallest rotation that makes the hand face
/// away from the shoulder towards the goal (`kAwayFromShoulder`): the frame axis that pointed most
/// along shoulder -> hand at the BT's end is turned onto shoulder -> goal; or that orientation
/// turned by the smallest rotation that makes its z axis — the object's axis — vertical
/// (`kUpright`, `vertical`: the world's up in the root frame), so that a bottle a person holds
/// out upright lies in the grasp, and one the robot offers is upright.
Mat3 adaption_orientation(AdaptionOrientation strategy, const Iso3& bt_end, const Vec3& shoulder, const Vec3& goal,
                          const Vec3& vertical = Vec3::UnitZ());

/// The per-joint speed clamp v_i = min(joint_speed_limit, URDF limit) [rad/s].
VecX adaption_speed_limit(const KinematicChain& chain, const AdaptionParams& p);

class Adaption {
 public:
  /// `chain`: the arm (torso_upper -> handover frame); `controller`: its JTC. The checker is used
  /// for every command; attach the object to it while carrying. `clearance`, when given, holds
  /// only the pairs between this arm and the rest (arm_pairs_only()): every step keeps the arm
  /// clear of the body by the velocity damper (keep_clear(), AdaptionParams::clearance).
  Adaption(const KinematicChain& chain, std::string controller, const SelfCollisionChecker& checker,
           const SelfCollisionChecker* clearance = nullptr);

  /// Starts adapting towards `goal` (arm root frame) from the reference `q_start` (chain
  /// variables: the BT's final waypoint); `bt_end` is the handover frame there.
  void start(const Vec3& goal, const VecX& q_start, const Iso3& bt_end);
  void set_goal(const Vec3& goal) { goal_ = goal; }
  const Vec3& goal() const { return goal_; }
  /// The world's up direction in the arm's root frame (the torso may be pitched).
  void set_vertical(const Vec3& up) { vertical_ = up.normalized(); }

  struct Step {
    std::optional<JointTrajectory> command;  ///< checked, to send now; nothing when it would collide
    VecX target;                             ///< the chain's joint target of this cycle
    Vec3 position = Vec3::Zero();            ///< handover frame at the measured joints (root frame)
    double position_error = 0;               ///< |p_goal - p(q)| at the measured joints [m]
    double rotation_error = 0;               ///< of the reference [rad]
    bool converged = false;                  ///< position_error <= converge_distance
    std::string collision;                   ///< "a - b" when the target collides (command withheld)
    int locked_joint = -1;                   ///< the joint held this cycle to keep clear of a collision
    double gap = std::numeric_limits<double>::infinity();  ///< to the body, below the damper's influence [m]
  };
  /// One cycle of 1 / p.rate at the robot's current joints `robot_q` (all of its variables).
  Step step(const VecX& robot_q, const AdaptionParams& p);
  const VecX& reference() const { return q_ref_; }

 private:
  const KinematicChain& chain_;
  std::string controller_;
  const SelfCollisionChecker& checker_;
  const SelfCollisionChecker* clearance_;
  Vec3 goal_ = Vec3::Zero();
  Iso3 bt_end_ = Iso3::Identity();
  Vec3 vertical_ = Vec3::UnitZ();
  VecX q_ref_;
  VecX posture_;  ///< the BT's final joints: the null-space target
};

}  // namespace hs
