// The retreat (HANDOVER.md §7, thesis 7.2, 9): a collision-free motion of one arm from wherever the
// adaption left it back to the ready pose, planned by OMPL in the arm's joint space with FCL
// self-collision validity checks (including the carried object when the checker has it attached).
//
// The thesis's planner sometimes found no solution because sensor noise left the arm "virtually" in
// collision, and the robot stayed stuck. Here a start in collision is escaped first — back along the
// recorded adaption path, else by a search for the nearest free state within `escape_radius` — and
// the planner is tried `attempts` times. The result is always either a path that ends in the ready
// pose or an explicit safe stop with its reason; never nothing.
#pragma once

#include "hs/common/commands.hpp"
#include "hs/model/chain.hpp"
#include "hs/model/collision.hpp"
#include "hs/params/motion.hpp"

#include <span>
#include <string>
#include <vector>

namespace hs {

struct RetreatPlan {
  enum class Status {
    kAtReady,   ///< already within ready_tolerance of the ready pose: nothing to do
    kPlanned,   ///< `path` and `trajectory` lead to the ready pose
    kSafeStop,  ///< no way found: hold where the arm is (reason says why)
  } status = Status::kSafeStop;
  std::string reason;  ///< why a safe stop; for kPlanned a note such as how the start was escaped
  /// Chain joint vectors, the start first and (kPlanned) exactly the ready pose last. kAtReady and
  /// kSafeStop: just the start (hold there).
  std::vector<VecX> path;
  /// Leading states of `path` that are not valid: the colliding start and the recorded adaption
  /// states the escape walked back through. path[escape_states] is the first valid state (a
  /// recorded state or the nearest free state found by the search), and every segment from there
  /// to the ready pose is valid at RetreatParams::resolution; the segments before it are not
  /// checked (they leave the collision). 0: the start was valid.
  int escape_states = 0;
  double planning_wall_s = 0;  ///< wall time spent planning
  /// `path` after the start, timed, at rest (zero velocity) at every waypoint so the arm stays on
  /// the checked straight segments: each rest-to-rest cubic peaks at 1.5 times its mean speed, and
  /// that peak is within min(RetreatParams::speed, the URDF limit); a segment lasts at least 0.05 s.
  JointTrajectory trajectory;
};

std::string_view to_string(RetreatPlan::Status status);

class RetreatPlanner {
 public:
  /// `chain` is the arm (torso_upper -> handover frame), `controller` its JTC name ("right_arm").
  /// The checker is used for every validity check; attach the object to it while carrying.
  RetreatPlanner(const KinematicChain& chain, std::string controller, SelfCollisionChecker& checker);

  /// Plans from the arm's joints in `robot_q` (the whole robot's joint vector; the other joints
  /// stay as they are) to `ready` (chain variables). `adaption_path` is the recorded sequence of
  /// chain joint vectors the adaption commanded, oldest first; it is walked backwards to escape a
  /// colliding start.
  RetreatPlan plan(const VecX& robot_q, const VecX& ready, std::span<const VecX> adaption_path,
                   const RetreatParams& params) const;

  /// Validity of one chain state with the rest of the robot at `robot_q`: inside the limits and
  /// free of self-collision.
  bool valid(const VecX& robot_q, const VecX& chain_q) const;

 private:
  const KinematicChain& chain_;
  std::string controller_;
  SelfCollisionChecker& checker_;
};

}  // namespace hs
