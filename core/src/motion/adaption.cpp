#include "hs/motion/adaption.hpp"

#include "hs/common/error.hpp"
#include "hs/motion/arm_validity.hpp"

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

Mat3 adaption_orientation(AdaptionOrientation strategy, const Iso3& bt_end, const Vec3& shoulder, const Vec3& goal,
                          const Vec3& vertical) {
  const Mat3 r = bt_end.linear();
  if (strategy == AdaptionOrientation::kKeepBtEnd) return r;
  if (strategy == AdaptionOrientation::kUpright) {
    // the object is symmetric end for end: the nearer of up and down
    const Vec3 z = r.col(2);
    const Vec3 up = z.dot(vertical) >= 0 ? vertical : Vec3(-vertical);
    return Eigen::Quaterniond::FromTwoVectors(z, up).toRotationMatrix() * r;
  }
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

Adaption::Adaption(const KinematicChain& chain, std::string controller, const SelfCollisionChecker& checker,
                   const SelfCollisionChecker* clearance)
    : chain_(chain), controller_(std::move(controller)), checker_(checker), clearance_(clearance) {}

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
  const Mat3 r_goal = adaption_orientation(p.orientation, bt_end_, chain_.first_joint_position(), goal_, vertical_);
  Vec6 e;
  e.head<3>() = goal_ - tip.translation();
  e.tail<3>() = orientation_error(tip.linear(), r_goal);
  out.rotation_error = e.tail<3>().norm();
  const double share = std::min(1.0, p.goal_damping * dt / p.command_duration);
  const VecX limit = adaption_speed_limit(chain_, p) * dt;
  // the velocity damper's constraint at the reference (only this arm's pairs with the rest)
  const GapConstraint gap = clearance_ ? gap_constraint(chain_, *clearance_, robot_q, q_ref_,
                                                        std::min(1.0, p.clearance_gain * dt), p.clearance, p.influence)
                                       : GapConstraint{};
  out.gap = gap.gap;
  // one step with the joints in `locked` held (their Jacobian columns removed). Strict task
  // priority (Nakamura; Siciliano & Slotine): the position by eq 7.5 first; the orientation only in
  // what the position leaves free, so that an orientation the arm cannot hold there never keeps
  // the hand off the goal (a weighted compromise left the left hand 5 cm short across the
  // midline); the posture in what both leave free.
  const double l2 = p.damping * p.damping;
  const Eigen::Index n = chain_.dof();
  const MatX eye = MatX::Identity(n, n);
  // the exact projector I - A+ A onto A's null space (undamped: a damped one leaks into the task
  // above it)
  const auto null_of = [&](const MatX& a) -> MatX {
    return eye - Eigen::CompleteOrthogonalDecomposition<MatX>(a).pseudoInverse() * a;
  };
  // damped least squares of a task `a dq = b`
  const auto dls = [&](const MatX& a, const VecX& b) -> VecX {
    return a.transpose() * (a * a.transpose() + l2 * MatX::Identity(a.rows(), a.rows())).ldlt().solve(b);
  };
  // adds as much of `extra` to `dq` as every joint's speed limit leaves room for
  const auto add_within_limits = [&](VecX& dq, const VecX& extra) {
    double room = 1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (extra[i] > 0.0) room = std::min(room, (limit[i] - dq[i]) / extra[i]);
      if (extra[i] < 0.0) room = std::min(room, (-limit[i] - dq[i]) / extra[i]);
    }
    dq += std::max(0.0, room) * extra;
  };
  // one step with the joints in `locked` held (their Jacobian columns removed). Strict task
  // priority (Nakamura; Siciliano & Slotine): the position by eq 7.5 first; the orientation only in
  // what the position leaves free, so that an orientation the arm cannot hold there never keeps
  // the hand off the goal (a weighted compromise left the left hand 5 cm short across the
  // midline); the posture in what both leave free. The speed clamp goes by the same priorities:
  // the position step is scaled as a whole (the hand keeps its direction) within the share of each
  // joint's speed the orientation does not keep (`orientation_reserve`: without it a hand still
  // on its way never turned, and closed on a bottle tilted 50 degrees from its grasp axis), the
  // orientation gets what is left, the posture the rest.
  const auto solve = [&](const std::vector<bool>& locked, bool orient) {
    MatX jl = j;
    for (Eigen::Index i = 0; i < n; ++i)
      if (locked[static_cast<std::size_t>(i)]) jl.col(i).setZero();
    const MatX jp = jl.topRows(3), jr = jl.bottomRows(3);
    const Vec3 ep = share * e.head<3>();
    const bool rotate = orient && p.rotation_priority > 0.0;
    const Vec3 er = p.rotation_priority * share * e.tail<3>();
    VecX dq = dls(jp, ep);
    MatX null = null_of(jp);
    VecX d_orient = VecX::Zero(n), d_posture = VecX::Zero(n);
    if (rotate) {
      d_orient = dls(jr * null, er - jr * dq);  // its columns lie in the position's null space
      MatX both(6, n);
      both << jp, jr;
      null = null_of(both);
    }
    // last: stay near the posture the BT ended in, which the database made collision-free and
    // readable
    if (p.posture_gain > 0.0) d_posture = null * (std::min(1.0, p.posture_gain * dt) * (posture_ - q_ref_));
    for (Eigen::Index i = 0; i < n; ++i)
      if (locked[static_cast<std::size_t>(i)]) dq[i] = d_orient[i] = d_posture[i] = 0.0;
    dq *= p.velocity_scale;
    d_orient *= p.velocity_scale;
    d_posture *= p.velocity_scale;
    const double keep = rotate ? 1.0 - p.orientation_reserve : 1.0;
    double over = 1.0;
    for (Eigen::Index i = 0; i < n; ++i) over = std::max(over, std::abs(dq[i]) / (keep * limit[i]));
    if (!std::isfinite(over) || !d_orient.allFinite() || !d_posture.allFinite()) return q_ref_;  // numerical trouble: stand still
    const VecX held_back = dq * (1.0 - 1.0 / over);  // what the clamp kept of the position step
    dq /= over;
    add_within_limits(dq, d_orient);
    add_within_limits(dq, held_back);  // what the orientation did not need of the reserve
    add_within_limits(dq, d_posture);
    // near the body the damper comes first: the gap may shrink only so fast; the position is then
    // solved in what the constraint leaves free (the elbow gives way, the hand keeps heading for
    // the goal instead of being pushed off it), the orientation in what both leave free, the
    // posture waits
    if (!gap.allows(dq)) {
      VecX c = gap.gradient;
      for (Eigen::Index i = 0; i < n; ++i)
        if (locked[static_cast<std::size_t>(i)]) c[i] = 0.0;
      const double cc = c.squaredNorm();
      if (cc > 1e-12) {
        const VecX dq0 = c * (gap.floor / cc);
        const MatX a = jp * (eye - c * c.transpose() / cc);
        dq = dq0 + dls(a, p.velocity_scale * ep - jp * dq0);
        double again = 1.0;
        for (Eigen::Index i = 0; i < n; ++i) again = std::max(again, std::abs(dq[i]) / (keep * limit[i]));
        if (!std::isfinite(again)) return q_ref_;
        dq /= again;
        if (rotate) {
          MatX pc(4, n);
          pc << jp, c.transpose();
          VecX turn = dls(jr * null_of(pc), p.velocity_scale * er - jr * dq);
          for (Eigen::Index i = 0; i < n; ++i)
            if (locked[static_cast<std::size_t>(i)]) turn[i] = 0.0;
          if (turn.allFinite()) add_within_limits(dq, turn);
        }
      }
    }
    return VecX((q_ref_ + dq).cwiseMax(chain_.lower()).cwiseMin(chain_.upper()));
  };
  const auto collides = [&](const VecX& target) {
    VecX check = robot_q;
    chain_.insert(target, check);
    return checker_.in_collision(check);
  };

  std::vector<bool> locked(static_cast<std::size_t>(n), false);
  out.target = solve(locked, true);
  if (collides(out.target)) {
    // use the redundancy: first let the hand's orientation go (the BT's one may be what turns the
    // arm into the body), then also hold the joint that moves most towards the collision (largest
    // step first) and let the others reach the goal; hold the arm only when nothing helps
    const VecX first = out.target;
    std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return std::abs(first[a] - q_ref_[a]) > std::abs(first[b] - q_ref_[b]);
    });
    out.target = solve(locked, false);
    bool found = !collides(out.target);
    for (Eigen::Index i : order) {
      if (found) break;
      std::fill(locked.begin(), locked.end(), false);
      locked[static_cast<std::size_t>(i)] = true;
      out.target = solve(locked, false);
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
