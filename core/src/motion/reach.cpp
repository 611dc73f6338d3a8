#include "hs/motion/reach.hpp"

#include "hs/common/error.hpp"
#include "hs/common/math.hpp"
#include "hs/motion/arm_validity.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hs {

std::string arm_controller(Side arm) { return arm == Side::kRight ? "right_arm" : "left_arm"; }

namespace {

// the shares of a fit's shift tried when the full one would collide, largest first
constexpr double kFitShares[] = {1.0, 0.6, 0.3};

// waypoint k's time from the BT's start
std::vector<double> waypoint_times(const BaseTrajectory& bt) {
  std::vector<double> t;
  double at = 0;
  for (const auto& point : bt.points) t.push_back(at += point.duration);
  return t;
}

// How a fit from waypoint `first` on moves each waypoint per unit of end shift: the minimum-jerk
// share of the time since the waypoint before `first` (the BT's start for 0), and its rate.
struct FitProfile {
  std::vector<double> share, rate;  // per waypoint; 0 before `first`
};
FitProfile fit_profile(const BaseTrajectory& bt, std::size_t first) {
  const std::vector<double> t = waypoint_times(bt);
  const double t0 = first == 0 ? 0.0 : t[first - 1];
  const double span = t.back() - t0;
  FitProfile f{std::vector<double>(t.size(), 0.0), std::vector<double>(t.size(), 0.0)};
  for (std::size_t k = first; k < t.size(); ++k) {
    const double u = span > 0 ? (t[k] - t0) / span : 1.0;
    f.share[k] = min_jerk(u);
    f.rate[k] = span > 0 ? min_jerk_rate(u) / span : 0.0;
  }
  return f;
}

// `bt` with its end shifted by `change` along the profile
BaseTrajectory shifted(const BaseTrajectory& bt, const FitProfile& f, const VecX& change) {
  BaseTrajectory out = bt;
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    out.points[k].q += f.share[k] * change;
    out.points[k].velocity += f.rate[k] * change;
  }
  return out;
}

// The end shifts [lo, hi] of joint i for which every waypoint from `first` on stays inside the
// joint's limits and every segment's spline peaks no faster than the joint's speed limit (or than
// it did unshifted: the hand-made BTs run their shoulders at the limit). The speed at each instant
// is affine in the shift, so its peak is convex in it and the feasible shifts are an interval:
// bisection on each side of 0, within +-max_change.
std::pair<double, double> shift_range(const KinematicChain& chain, const BaseTrajectory& bt, const FitProfile& f,
                                      std::size_t first, int i, double start_q, double max_change) {
  const auto feasible = [&](double x) {
    double p0 = first == 0 ? start_q : bt.points[first - 1].q[i];
    double v0 = first == 0 ? 0.0 : bt.points[first - 1].velocity[i];
    double p0u = p0, v0u = v0;
    for (std::size_t k = first; k < bt.points.size(); ++k) {
      const auto& point = bt.points[k];
      const double p1 = point.q[i] + f.share[k] * x, v1 = point.velocity[i] + f.rate[k] * x;
      if (p1 < chain.lower()[i] - 1e-9 || p1 > chain.upper()[i] + 1e-9) return false;
      if (chain.max_velocity()[i] > 0) {
        const double own = hermite_peak_speed(p0u, v0u, point.q[i], point.velocity[i], point.duration);
        if (hermite_peak_speed(p0, v0, p1, v1, point.duration) > std::max(chain.max_velocity()[i], own) + 1e-9)
          return false;
      }
      p0 = p1, v0 = v1, p0u = point.q[i], v0u = point.velocity[i];
    }
    return true;
  };
  const auto furthest = [&](double sign) {
    if (feasible(sign * max_change)) return sign * max_change;
    double ok = 0.0, bad = sign * max_change;
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (ok + bad);
      (feasible(mid) ? ok : bad) = mid;
    }
    return ok;
  };
  return {furthest(-1.0), furthest(1.0)};
}

}  // namespace

std::optional<BaseTrajectory> Reach::fit(const BaseTrajectory& bt, std::size_t first, const Vec3& goal,
                                         const VecX& robot_q, const MotionParams& p) const {
  const KinematicChain& chain = db_.chain(arm_);
  for (const auto& point : bt.points)
    HS_ASSERT(point.velocity.size() == point.q.size(), "a base trajectory without waypoint velocities");
  const FitProfile f = fit_profile(bt, first);
  // the box of end joints that the limits and the speed limits leave, and the goal's IK inside it
  const VecX start = chain.extract(robot_q), end = bt.points.back().q;
  VecX lower(chain.dof()), upper(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const auto [lo, hi] = shift_range(chain, bt, f, first, i, start[i], p.bt.fit_max_change);
    lower[i] = end[i] + lo;
    upper[i] = end[i] + hi;
  }
  // as close as the box allows; the AT does the rest
  const VecX q = solve_position_ik(chain, end, goal, p.bt.ik_iterations, p.bt.ik_damping, &lower, &upper).first;
  const VecX change = q - end;
  if (change.cwiseAbs().maxCoeff() < 1e-6) return std::nullopt;
  // clear of the body, or as much of it as is
  const ArmValidity validity(chain, checker_, robot_q);
  for (const double share : kFitShares) {
    BaseTrajectory out = shifted(bt, f, share * change);
    VecX from = first == 0 ? start : out.points[first - 1].q;
    bool clear = true;
    for (std::size_t k = first; k < out.points.size() && clear; ++k) {
      clear = validity.segment(from, out.points[k].q, p.bt.check_step);
      from = out.points[k].q;
    }
    if (clear) return out;
  }
  return std::nullopt;
}

Reach::Reach(const BtDatabase& database, Side arm, const SelfCollisionChecker& checker,
             const SelfCollisionChecker* clearance)
    : db_(database),
      arm_(arm),
      checker_(checker),
      adaption_(database.chain(arm), arm_controller(arm), checker, clearance) {}

bool Reach::active() const {
  return status_ == ReachStatus::kBaseTrajectory || status_ == ReachStatus::kAdapting ||
         status_ == ReachStatus::kReached;
}

const BaseTrajectory* Reach::base_trajectory() const {
  return bt_index_ < 0 ? nullptr : &db_.all()[static_cast<std::size_t>(bt_index_)];
}

std::optional<JointTrajectory> Reach::start(Seconds now, const Vec3& goal, const VecX& robot_q,
                                            const MotionParams& p) {
  status_ = ReachStatus::kIdle;
  reason_.clear();
  bt_index_ = -1;
  sent_bt_ = BaseTrajectory{};
  refits_ = 0;
  epsilon_ = error_ = 0;
  reached_at_.reset();
  bt_trace_.clear();
  adaption_started_ = false;
  at_trace_.clear();
  at_path_.clear();
  sent_ = 0;
  goal_ = goal;
  start_ = clock_ = now;
  const auto selection = db_.select(arm_, goal, p.bt);
  if (!selection) {
    status_ = ReachStatus::kRejected;
    std::ostringstream m;
    m << "goal (" << goal.x() << ", " << goal.y() << ", " << goal.z() << ") has no IK solution";
    reason_ = m.str();
    return std::nullopt;
  }
  bt_index_ = selection->index;
  epsilon_ = selection->epsilon;
  const BaseTrajectory& bt = *base_trajectory();
  const KinematicChain& chain = db_.chain(arm_);
  // fitted to the goal as far as the limits, the speed limits and the body allow; else the BT as
  // it was made (the adaption covers the gap)
  sent_bt_ = bt;
  bool fitted = false;
  if (p.bt.fit_to_goal) {
    if (auto f = fit(bt, 0, goal, robot_q, p)) {
      sent_bt_ = std::move(*f);
      fitted = true;
    }
    fit_goal_ = goal;
  }
  // the whole joint path, from where the arm is through every waypoint, before anything moves
  // (a fitted one was checked in fit())
  if (!fitted) {
    const ArmValidity validity(chain, checker_, robot_q);
    VecX from = chain.extract(robot_q);
    double t = 0;
    for (const auto& point : bt.points) {
      double s = 0;
      if (!validity.segment(from, point.q, p.bt.check_step, nullptr, &s)) {
        const auto pairs = validity.colliding_pairs(from + s * (point.q - from));
        std::ostringstream m;
        m << "base trajectory '" << bt.name << "' would collide at " << t + s * point.duration << " s ("
          << (pairs.empty() ? std::string("self-collision") : pairs.front().first + " - " + pairs.front().second)
          << ")";
        status_ = ReachStatus::kCollisionStop;
        reason_ = m.str();
        return std::nullopt;
      }
      from = point.q;
      t += point.duration;
    }
  }
  status_ = ReachStatus::kBaseTrajectory;
  blend_at_ = now + std::max(0.0, bt.duration() - p.at.blend_before_end);
  adaption_.start(goal, sent_bt_.points.back().q, chain.fk(sent_bt_.points.back().q));
  ++sent_;
  return sent_bt_.to_trajectory(chain, arm_controller(arm_));
}

std::optional<JointTrajectory> Reach::refit(Seconds now, const VecX& robot_q, const MotionParams& p) {
  if (!p.bt.fit_to_goal || (goal_ - fit_goal_).norm() < p.bt.refit_distance) return std::nullopt;
  const std::vector<double> t = waypoint_times(sent_bt_);
  // the waypoint being approached stays; the ones after it move
  const double elapsed = now - start_;
  std::size_t next = 0;
  while (next < t.size() && t[next] <= elapsed) ++next;
  if (next + 1 >= t.size()) return std::nullopt;
  auto fitted = fit(sent_bt_, next + 1, goal_, robot_q, p);
  fit_goal_ = goal_;  // tried (a fit the limits do not allow is not tried again for this goal)
  if (!fitted) return std::nullopt;
  sent_bt_ = std::move(*fitted);
  ++refits_;
  const KinematicChain& chain = db_.chain(arm_);
  adaption_.start(goal_, sent_bt_.points.back().q, chain.fk(sent_bt_.points.back().q));
  // the remainder, timed from now: the JTC goes on from where it is to the same next waypoint
  JointTrajectory out = sent_bt_.to_trajectory(chain, arm_controller(arm_));
  out.points.erase(out.points.begin(), out.points.begin() + static_cast<std::ptrdiff_t>(next));
  for (auto& point : out.points) point.time_from_start -= elapsed;
  ++sent_;
  return out;
}

void Reach::set_goal(const Vec3& goal) {
  if (status_ == ReachStatus::kReached && (goal - goal_).norm() > 1e-9) status_ = ReachStatus::kAdapting;
  goal_ = goal;
  adaption_.set_goal(goal);
}

bool Reach::resume(Seconds now) {
  if (!adaption_started_ || (status_ != ReachStatus::kCollisionStop && status_ != ReachStatus::kTimeout)) return false;
  status_ = ReachStatus::kAdapting;
  clock_ = now;
  reason_.clear();
  return true;
}

void Reach::stop() {
  if (active()) status_ = ReachStatus::kIdle;
}

std::optional<JointTrajectory> Reach::step(Seconds now, const VecX& robot_q, const MotionParams& p) {
  if (!active()) return std::nullopt;
  const KinematicChain& chain = db_.chain(arm_);
  if (status_ == ReachStatus::kBaseTrajectory && now < blend_at_) {
    const Vec3 here = chain.fk(chain.extract(robot_q)).translation();
    bt_trace_.push_back(here);
    error_ = (goal_ - here).norm();
    return refit(now, robot_q, p);
  }
  if (status_ == ReachStatus::kBaseTrajectory) {  // the AT takes over
    status_ = ReachStatus::kAdapting;
    adaption_started_ = true;
  }
  Adaption::Step s = adaption_.step(robot_q, p.at);
  at_trace_.push_back(s.position);
  error_ = s.position_error;
  if (s.converged && status_ == ReachStatus::kAdapting) {
    status_ = ReachStatus::kReached;
    if (!reached_at_) reached_at_ = now;
  }
  if (status_ == ReachStatus::kAdapting && now - clock_ > p.at.timeout) {
    status_ = ReachStatus::kTimeout;
    std::ostringstream m;
    m << "not within " << p.at.converge_distance << " m after " << p.at.timeout << " s (" << s.position_error
      << " m left)";
    reason_ = m.str();
    return std::nullopt;
  }
  if (!s.command) {
    status_ = ReachStatus::kCollisionStop;
    reason_ = "adaption command would collide (" + s.collision + "); holding";
    return std::nullopt;
  }
  at_path_.push_back(s.target);
  ++sent_;
  return s.command;
}

}  // namespace hs
