#include "hs/motion/arm_validity.hpp"

#include <limits>

namespace hs {

std::vector<bool> moved_by(const RobotModel& model, const KinematicChain& chain) {
  std::vector<bool> joint_in_chain(model.joints().size(), false);
  for (int v : chain.model_variables())
    joint_in_chain[static_cast<std::size_t>(model.variable_joints()[static_cast<std::size_t>(v)])] = true;
  std::vector<bool> moved(model.links().size(), false);
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (int j = model.links()[l].parent_joint; j >= 0;) {
      if (joint_in_chain[static_cast<std::size_t>(j)]) {
        moved[l] = true;
        break;
      }
      j = model.links()[static_cast<std::size_t>(model.joints()[static_cast<std::size_t>(j)].parent_link)].parent_joint;
    }
  }
  return moved;
}

CollisionParams arm_pairs_only(const RobotModel& model, const std::vector<bool>& moved, CollisionParams p) {
  const auto& links = model.links();
  for (std::size_t a = 0; a < links.size(); ++a) {
    if (links[a].collisions.empty()) continue;
    for (std::size_t b = a + 1; b < links.size(); ++b)
      if (moved[a] == moved[b] && !links[b].collisions.empty())
        p.allowed_pairs.push_back(links[a].name + ":" + links[b].name);
  }
  return p;
}

GapConstraint gap_constraint(const KinematicChain& chain, const SelfCollisionChecker& checker, const VecX& robot_q,
                             const VecX& q, double share, double clearance, double influence, LinkPair* closest) {
  GapConstraint c;
  if (influence <= 0.0) return c;
  VecX full = robot_q;
  chain.insert(q, full);
  c.gap = checker.min_distance(full, closest);
  if (c.gap >= influence) return c;
  constexpr double kStep = 1e-4;  // [rad]
  c.gradient.resize(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    VecX qi = q;
    qi[i] += kStep;
    chain.insert(qi, full);
    c.gradient[i] = (checker.min_distance(full) - c.gap) / kStep;
  }
  c.floor = -share * (c.gap - clearance);
  c.active = c.gradient.squaredNorm() > 1e-12;  // touching (gap 0) or flat: nothing to steer by
  return c;
}

VecX keep_clear(const KinematicChain& chain, const SelfCollisionChecker& checker, const VecX& robot_q, const VecX& q,
                const VecX& dq, double share, double clearance, double influence, double* gap, LinkPair* closest) {
  const GapConstraint c = gap_constraint(chain, checker, robot_q, q, share, clearance, influence, closest);
  if (gap) *gap = c.gap;
  if (c.allows(dq)) return dq;
  return dq + c.gradient * ((c.floor - c.gradient.dot(dq)) / c.gradient.squaredNorm());
}

}  // namespace hs
