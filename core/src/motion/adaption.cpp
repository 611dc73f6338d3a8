#include "hs/motion/adaption.hpp"

#include "hs/common/error.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

VecX dls_step(const Mat6X& jacobian, const Vec6& error, double lambda, double rotation_weight) {
  const double l2 = lambda * lambda;
  if (rotation_weight <= 0.0) {
    const auto jp = jacobian.topRows<3>();
    const Mat3 a = jp * jp.transpose() + l2 * Mat3::Identity();
    return jp.transpose() * a.ldlt().solve(error.head<3>());
  }
  Mat6X jw = jacobian;
  jw.bottomRows<3>() *= rotation_weight;
  Vec6 ew = error;
  ew.tail<3>() *= rotation_weight;
  const Eigen::Matrix<double, 6, 6> a = jw * jw.transpose() + l2 * Eigen::Matrix<double, 6, 6>::Identity();
  return jw.transpose() * a.ldlt().solve(ew);
}

Vec3 orientation_error(const Mat3& current, const Mat3& target) {
  const Eigen::AngleAxisd aa(target * current.transpose());
  return aa.angle() * aa.axis();
}

Mat3 adaption_orientation(AdaptionOrientation strategy, const Iso3& bt_end, const Vec3& shoulder, const Vec3& goal) {
  const Mat3 r = bt_end.linear();
  if (strategy == AdaptionOrientation::kKeepBtEnd) return r;
  const Vec3 from = bt_end.translation() - shoulder, to = goal - shoulder;
  if (from.norm() < 1e-6 || to.norm() < 1e-6) return r;
  // the frame axis (signed) that pointed most along shoulder -> hand at the end of the BT
  const Vec3 along = r.transpose() * from.normalized();
  Eigen::Index k = 0;
  along.cwiseAbs().maxCoeff(&k);
  const Vec3 axis = r.col(k) * (along[k] < 0 ? -1.0 : 1.0);
  return Eigen::Quaterniond::FromTwoVectors(axis, to.normalized()).toRotationMatrix() * r;
}

VecX adaption_speed_limit(const KinematicChain& chain, const AdaptionParams& p) {
  VecX limit(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double urdf = chain.max_velocity()[i] > 0 ? chain.max_velocity()[i] : p.joint_speed_limit;
    limit[i] = std::min(p.joint_speed_limit, urdf);
  }
  return limit;
}

Adaption::Adaption(const KinematicChain& chain, std::string controller, const SelfCollisionChecker& checker)
    : chain_(chain), controller_(std::move(controller)), checker_(checker) {}

void Adaption::start(const Vec3& goal, const VecX& q_start, const Iso3& bt_end) {
  HS_ASSERT(q_start.size() == chain_.dof(), "adaption start of the wrong size");
  goal_ = goal;
  q_ref_ = q_start;
  bt_end_ = bt_end;
}

Adaption::Step Adaption::step(const VecX& robot_q, const AdaptionParams& p) {
  HS_ASSERT(q_ref_.size() == chain_.dof(), "adaption step before start");
  Step out;
  const double dt = 1.0 / p.rate;
  // the measured hand, for the convergence test
  out.position = chain_.fk(chain_.extract(robot_q)).translation();
  out.position_error = (goal_ - out.position).norm();
  out.converged = out.position_error <= p.converge_distance;
  // eq 7.5 on the reference
  Iso3 tip;
  Mat6X j(6, chain_.dof());
  chain_.fk_jacobian(q_ref_, tip, j);
  const Mat3 r_goal = adaption_orientation(p.orientation, bt_end_, chain_.first_joint_position(), goal_);
  Vec6 e;
  e.head<3>() = goal_ - tip.translation();
  e.tail<3>() = orientation_error(tip.linear(), r_goal);
  out.rotation_error = e.tail<3>().norm();
  const double share = std::min(1.0, p.goal_damping * dt / p.command_duration);
  VecX dq = p.velocity_scale * dls_step(j, share * e, p.damping, p.rotation_priority);
  // the speed clamp scales the step as a whole, so the hand keeps its direction
  const VecX limit = adaption_speed_limit(chain_, p) * dt;
  double over = 1.0;
  for (int i = 0; i < dq.size(); ++i) over = std::max(over, std::abs(dq[i]) / limit[i]);
  if (!std::isfinite(over)) dq.setZero();  // numerical trouble: stand still rather than jump
  else dq /= over;
  out.target = (q_ref_ + dq).cwiseMax(chain_.lower()).cwiseMin(chain_.upper());

  VecX check = robot_q;
  chain_.insert(out.target, check);
  if (checker_.in_collision(check)) {
    const auto pairs = checker_.colliding_pairs(check);
    out.collision = pairs.empty() ? std::string("self-collision") : pairs.front().first + " - " + pairs.front().second;
    return out;
  }
  q_ref_ = out.target;
  JointTrajectory t;
  t.controller = controller_;
  t.joints = chain_.variable_names();
  TrajectoryPoint point;
  point.positions = out.target;
  point.time_from_start = p.command_duration;
  t.points.push_back(std::move(point));
  out.command = std::move(t);
  return out;
}

}  // namespace hs
