// The base-trajectory (BT) database (HANDOVER.md §7, thesis 7.1.1): hand-made arm motions that are
// also gestures, each a list of joint waypoints with the duration to reach each one. On load, the
// handover frame's final position p_final of every BT is computed by forward kinematics; every BT
// of one arm is mirrored for the other. A reach selects the BT whose p_final is nearest the goal
// plus an approach offset (eq 7.1), after the goal was validated by IK.
//
// File format (*.bt, one BT per file; docs/motion.md):
//   # comments and blank lines are skipped
//   name <identifier>
//   arm right|left
//   units deg|rad                      (default rad)
//   point <duration s> <q_0> ... <q_n-1>   one per waypoint, the arm chain's variables in order
// A pose file (*.pose; `ready.pose` is the arm's ready pose, where the retreat ends) has the same
// name/arm/units lines and one `pose <q_0> ... <q_n-1>` line.
#pragma once

#include "hs/common/commands.hpp"
#include "hs/model/chain.hpp"
#include "hs/params/params.hpp"

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hs {

struct BaseTrajectory {
  struct Point {
    VecX q;
    double duration = 0;  ///< time to reach q from the previous point [s]
    VecX velocity;        ///< sent with the point: mean of the neighbouring slopes, 0 at turns and the end
  };
  std::string name;
  Side arm = Side::kRight;
  std::vector<Point> points;
  bool mirrored = false;            ///< made from the other arm's BT
  std::string source;               ///< file it came from
  Iso3 final_pose = Iso3::Identity();  ///< handover frame at the last point, arm root frame
  Vec3 p_final() const { return final_pose.translation(); }
  double duration() const;
  /// The JTC command: time_from_start accumulated over the durations.
  JointTrajectory to_trajectory(const KinematicChain& chain, const std::string& controller) const;
};

/// Largest speed of the cubic Hermite from (p0, v0) to (p1, v1) over d seconds.
double hermite_peak_speed(double p0, double v0, double p1, double v1, double d);

/// Parses one BT file's text; `arms` are the two arm chains (right, left) for the joint count, the
/// limits and p_final. Throws InputError with source and line.
BaseTrajectory parse_base_trajectory(std::string_view text, const std::string& source,
                                     const std::array<KinematicChain, 2>& arms);

/// One arm pose from a *.pose file.
struct ArmPose {
  std::string name;
  Side arm = Side::kRight;
  VecX q;
  std::string source;
};
ArmPose parse_arm_pose(std::string_view text, const std::string& source, const std::array<KinematicChain, 2>& arms);

/// The result of selecting a BT for a goal.
struct BtSelection {
  int index = -1;        ///< into BtDatabase::all()
  double epsilon = 0.0;  ///< |p_final - (goal + p_offset)| [m]
  VecX ik_solution;      ///< joint values that put the handover frame on the goal
};

class BtDatabase {
 public:
  /// Loads every *.bt in `directory` (sorted by name) and mirrors each for the other arm, and the
  /// ready pose from `ready.pose` (mirrored too). Throws InputError for a bad or missing file, an
  /// empty directory, or two BTs of one arm with the same name.
  BtDatabase(const RobotModel& model, const Params& params, const std::filesystem::path& directory);

  const std::vector<BaseTrajectory>& all() const { return bts_; }
  const KinematicChain& chain(Side arm) const { return chains_[static_cast<std::size_t>(arm)]; }
  /// The arm's ready pose (chain variables): where it waits and where the retreat ends.
  const VecX& ready(Side arm) const { return ready_[static_cast<std::size_t>(arm)]; }

  /// Goal validation, then eq 7.1: the BT of `arm` with the nearest p_final to goal + p_offset
  /// (goal in the arm root frame). Nothing when no IK solution reaches the goal.
  std::optional<BtSelection> select(Side arm, const Vec3& goal, const BaseTrajectoryParams& p) const;

 private:
  std::vector<BaseTrajectory> bts_;
  std::array<KinematicChain, 2> chains_;
  std::array<VecX, 2> ready_;
};

/// Damped-least-squares position IK (eq 7.5 iterated), within the joint limits (and within
/// [lower, upper] when given), from q_start. Returns the joint values and the remaining position
/// error [m].
std::pair<VecX, double> solve_position_ik(const KinematicChain& chain, const VecX& q_start, const Vec3& goal,
                                          int iterations, double damping, const VecX* lower = nullptr,
                                          const VecX* upper = nullptr);

}  // namespace hs
