// Validity of one arm's joint states with the rest of the robot held where it is: inside the
// chain's limits and free of self-collision (the carried object too, when the checker has it
// attached). A straight joint-space segment a -> b is checked at the states
// a + (b - a) i / n, i = 1..n, n = ceil(max_j |b_j - a_j| / resolution): the base trajectory's path
// before it is sent, and every motion of the retreat, OMPL's included, use this one discretisation.
#pragma once

#include "hs/model/chain.hpp"
#include "hs/model/collision.hpp"

namespace hs {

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
