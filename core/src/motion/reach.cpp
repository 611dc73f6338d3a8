#include "hs/motion/reach.hpp"

#include "hs/common/error.hpp"
#include "hs/motion/arm_validity.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hs {

std::string arm_controller(Side arm) { return arm == Side::kRight ? "right_arm" : "left_arm"; }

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
  // the whole joint path, from where the arm is through every waypoint, before anything moves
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
  status_ = ReachStatus::kBaseTrajectory;
  blend_at_ = now + std::max(0.0, bt.duration() - p.at.blend_before_end);
  adaption_.start(goal, bt.points.back().q, bt.final_pose);
  ++sent_;
  return bt.to_trajectory(chain, arm_controller(arm_));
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
    return std::nullopt;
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
