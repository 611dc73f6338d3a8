// Validity of one arm's joint states with the rest of the robot held where it is: inside the
// chain's limits and free of self-collision (the carried object too, when the checker has it
// attached). A straight joint-space segment a -> b is checked at the states
// a + (b - a) i / n, i = 1..n, n = ceil(max_j |b_j - a_j| / resolution): the base trajectory's path
// before it is sent, and every motion of the retreat, OMPL's included, use this one discretisation.
#pragma once

#include "hs/model/chain.hpp"
#include "hs/model/collision.hpp"
#include "hs/model/robot_model.hpp"

#include <limits>
#include <vector>

namespace hs {

/// The links that move with the chain's joints (their parent joint path holds one).
std::vector<bool> moved_by(const RobotModel& model, const KinematicChain& chain);
/// The collision model `p` with only the pairs between the links in `moved` and the rest, so the
/// closest pair is always one the arm's motion changes (the arm's own pairs, e.g. finger to
/// finger, are left to the full check). For keep_clear().
CollisionParams arm_pairs_only(const RobotModel& model, const std::vector<bool>& moved, CollisionParams p);

/// The velocity damper's constraint at the chain joints `q` (Faverjon & Tournassoud): the gap to the
/// nearest part of the robot (or the attached object), its joint gradient (forward differences)
/// and the least change of the gap a step must make, -share * (gap - clearance) — a gap that may
/// shrink that much, or must grow below `clearance`. Active only below `influence`.
struct GapConstraint {
  double gap = std::numeric_limits<double>::infinity();
  VecX gradient;     ///< d gap / d q, per chain joint
  double floor = 0;  ///< a step dq must keep gradient . dq >= floor
  bool active = false;
  bool allows(const VecX& dq) const { return !active || gradient.dot(dq) >= floor; }
};
GapConstraint gap_constraint(const KinematicChain& chain, const SelfCollisionChecker& checker, const VecX& robot_q,
                             const VecX& q, double share, double clearance, double influence,
                             LinkPair* closest = nullptr);

/// Velocity damper (Faverjon & Tournassoud): the smallest change of the joint step `dq` from the
/// chain joints `q` (the rest of the robot at `robot_q`) after which the gap to the nearest part of
/// the robot (or the attached object) shrinks by at most `share` * (gap - clearance) — and grows
/// by that much below `clearance`. Only below `influence`; the gap's joint gradient by forward
/// differences. `gap`, `closest`: the gap at q and its link pair (+inf above influence).
VecX keep_clear(const KinematicChain& chain, const SelfCollisionChecker& checker, const VecX& robot_q, const VecX& q,
                const VecX& dq, double share, double clearance, double influence, double* gap = nullptr,
                LinkPair* closest = nullptr);

class ArmValidity {
 public:
  ArmValidity(const KinematicChain& chain, const SelfCollisionChecker& checker, const VecX& robot_q)
      : chain_(chain), checker_(checker), robot_(robot_q) {}

  bool state(const VecX& q) const {
    if (!chain_.within_limits(q)) return false;
    chain_.insert(q, robot_);
    return !checker_.in_collision(robot_);
  }

  /// The states of a -> b after a (a itself is not checked). On failure, `last_valid` is the
  /// fraction of the last valid state and `first_invalid` that of the first invalid one.
  bool segment(const VecX& a, const VecX& b, double resolution, double* last_valid = nullptr,
               double* first_invalid = nullptr) const {
    const int n = steps(a, b, resolution);
    for (int i = 1; i <= n; ++i) {
      const VecX q = i == n ? b : VecX(a + (b - a) * (static_cast<double>(i) / n));
      if (!state(q)) {
        if (last_valid) *last_valid = static_cast<double>(i - 1) / n;
        if (first_invalid) *first_invalid = static_cast<double>(i) / n;
        return false;
      }
    }
    return true;
  }

  static int steps(const VecX& a, const VecX& b, double resolution) {
    return std::max(1, static_cast<int>(std::ceil((a - b).cwiseAbs().maxCoeff() / resolution - 1e-12)));
  }

  std::vector<LinkPair> colliding_pairs(const VecX& q) const {
    chain_.insert(q, robot_);
    return checker_.colliding_pairs(robot_);
  }

 private:
  const KinematicChain& chain_;
  const SelfCollisionChecker& checker_;
  mutable VecX robot_;
};

}  // namespace hs
