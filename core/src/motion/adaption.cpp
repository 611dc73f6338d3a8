#include "hs/motion/adaption.hpp"

#include "hs/common/error.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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
  posture_ = q_start;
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
  const VecX limit = adaption_speed_limit(chain_, p) * dt;
  const Eigen::Index n = chain_.dof();
  // one step with the joints in `locked` held (their Jacobian columns removed)
  const auto solve = [&](const std::vector<bool>& locked) {
    Mat6X jl = j;
    for (Eigen::Index i = 0; i < n; ++i)
      if (locked[static_cast<std::size_t>(i)]) jl.col(i).setZero();
    VecX dq = dls_step(jl, share * e, p.damping, p.rotation_priority);
    // the secondary task in the null space of the (weighted) primary one: stay near the posture
    // the BT ended in, which the database made collision-free and readable
    if (p.posture_gain > 0.0) {
      // the exact projector I - J+ J (undamped: a damped one leaks into the primary task and
      // leaves the hand short of the goal); only the rows the primary task uses
      MatX jt = p.rotation_priority > 0.0 ? MatX(jl) : MatX(jl.topRows<3>());
      if (p.rotation_priority > 0.0) jt.bottomRows(3) *= p.rotation_priority;
      const Eigen::CompleteOrthogonalDecomposition<MatX> cod(jt);
      const MatX null = MatX::Identity(n, n) - cod.pseudoInverse() * jt;
      dq += null * (std::min(1.0, p.posture_gain * dt) * (posture_ - q_ref_));
    }
    for (Eigen::Index i = 0; i < n; ++i)
      if (locked[static_cast<std::size_t>(i)]) dq[i] = 0.0;
    dq *= p.velocity_scale;
    // the speed clamp scales the step as a whole, so the hand keeps its direction
    double over = 1.0;
    for (Eigen::Index i = 0; i < n; ++i) over = std::max(over, std::abs(dq[i]) / limit[i]);
    if (!std::isfinite(over)) dq.setZero();  // numerical trouble: stand still rather than jump
    else dq /= over;
    return VecX((q_ref_ + dq).cwiseMax(chain_.lower()).cwiseMin(chain_.upper()));
  };
  const auto collides = [&](const VecX& target) {
    VecX check = robot_q;
    chain_.insert(target, check);
    return checker_.in_collision(check);
  };

  std::vector<bool> locked(static_cast<std::size_t>(n), false);
  out.target = solve(locked);
  if (collides(out.target)) {
    // use the redundancy: hold the joint that moves most towards the collision (largest step
    // first) and let the others reach the goal; hold the arm only when no single lock helps
    const VecX first = out.target;
    std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return std::abs(first[a] - q_ref_[a]) > std::abs(first[b] - q_ref_[b]);
    });
    bool found = false;
    for (Eigen::Index i : order) {
      std::fill(locked.begin(), locked.end(), false);
      locked[static_cast<std::size_t>(i)] = true;
      out.target = solve(locked);
      if (!collides(out.target)) {
        out.locked_joint = static_cast<int>(i);
        found = true;
        break;
      }
    }
    if (!found) {
      out.target = first;
      VecX check = robot_q;
      chain_.insert(out.target, check);
      const auto pairs = checker_.colliding_pairs(check);
      out.collision = pairs.empty() ? std::string("self-collision") : pairs.front().first + " - " + pairs.front().second;
      return out;
    }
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
