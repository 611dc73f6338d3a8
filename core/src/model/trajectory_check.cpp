#include "hs/model/trajectory_check.hpp"

#include "hs/model/chain.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hs {

ControllerGroups controller_groups(const RobotModel& model, const FrameNames& f) {
  ControllerGroups groups;
  const auto arm = [&](const std::string& tip) { return model.chain(f.torso_upper, tip).model_variables(); };
  groups["right_arm"] = arm(f.handover_right);
  groups["left_arm"] = arm(f.handover_left);
  // the body below the arms: the prismatic lift is its own controller on the Meka
  const KinematicChain body = model.chain(f.base, f.torso_upper);
  for (int v : body.model_variables()) {
    const Joint& j = model.joints()[static_cast<std::size_t>(model.variable_joints()[static_cast<std::size_t>(v)])];
    groups[j.type == JointType::kPrismatic ? "lift" : "torso"].push_back(v);
  }
  groups["head"] = model.subtree_variables(model.require_link(f.head_base), true);
  return groups;
}

namespace {

std::string point_problem(const std::string& controller, std::size_t k, const std::string& what) {
  return controller + ": point " + std::to_string(k) + " " + what;
}

}  // namespace

std::optional<std::string> check_trajectory(const RobotModel& model, const ControllerGroups& groups,
                                            const JointTrajectory& t, std::vector<int>* slots) {
  const auto g = groups.find(t.controller);
  if (g == groups.end()) return "unknown controller '" + t.controller + "'";
  const auto& vars = g->second;
  if (t.points.empty()) return t.controller + ": trajectory without points";
  // map the trajectory's joints onto the controller's
  std::vector<int> slot(t.joints.size(), -1);
  for (std::size_t i = 0; i < t.joints.size(); ++i) {
    const auto v = model.variable_index(t.joints[i]);
    const auto it = v ? std::find(vars.begin(), vars.end(), *v) : vars.end();
    if (it == vars.end()) return t.controller + ": joint '" + t.joints[i] + "' does not belong to it";
    const int s = static_cast<int>(it - vars.begin());
    if (std::find(slot.begin(), slot.end(), s) != slot.end())
      return t.controller + ": joint '" + t.joints[i] + "' appears twice";
    slot[i] = s;
  }
  Seconds previous = 0;
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const auto& p = t.points[k];
    if (p.positions.size() != static_cast<Eigen::Index>(t.joints.size()))
      return point_problem(t.controller, k,
                           "has " + std::to_string(p.positions.size()) + " positions for " +
                               std::to_string(t.joints.size()) + " joints");
    if (p.velocities.size() != 0 && p.velocities.size() != p.positions.size())
      return point_problem(t.controller, k, "has a velocity vector of the wrong size");
    if (!std::isfinite(p.time_from_start) || p.time_from_start < previous || (k == 0 && p.time_from_start <= 0))
      return point_problem(t.controller, k, "time_from_start must increase and be positive");
    previous = p.time_from_start;
    for (std::size_t i = 0; i < t.joints.size(); ++i) {
      const auto e = static_cast<Eigen::Index>(i);
      const double x = p.positions[e];
      const JointLimits& l = model.variable_limits(vars[static_cast<std::size_t>(slot[i])]);
      if (!std::isfinite(x) || x < l.lower - 1e-9 || x > l.upper + 1e-9) {
        std::ostringstream os;
        os << t.controller << ": " << t.joints[i] << " target " << x << " outside [" << l.lower << ", " << l.upper
           << "]";
        return os.str();
      }
      if (p.velocities.size() != 0 && !std::isfinite(p.velocities[e]))
        return t.controller + ": " + t.joints[i] + " velocity is not finite";
    }
  }
  if (slots) *slots = std::move(slot);
  return std::nullopt;
}

}  // namespace hs
