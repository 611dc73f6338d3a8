#include "hs/stack/gesture_stage.hpp"

#include "hs/motion/reach.hpp"

#include <algorithm>

namespace hs {

GestureStage::GestureStage(const RobotModel& model, const Params& params, const BtDatabase& database)
    : model_(model),
      params_(params),
      database_(database),
      checker_(model, params.model.collision),
      torso_link_(model.require_link(params.model.frames.torso_upper)) {
  second_arm_.reserve(2);  // each refers to checker_: never moved after this
  for (Side side : {Side::kRight, Side::kLeft}) {
    hand_var_[static_cast<int>(side)] = hand_variable(model, params.model.frames, side).value_or(-1);
    second_arm_.emplace_back(model, params, side, database.ready(side), checker_);
  }
}

Commands GestureStage::step(Seconds now, const VecX& robot_q, const GestureContext& c) {
  Commands out;
  out.stamp = now;
  const GestureParams& p = params_.gesture;
  const bool handover = in_handover(c.phase);

  if (c.readiness) {
    const Side side = c.readiness_arm;
    const ReadinessMotion m =
        readiness_motion(database_.chain(side), arm_controller(side), robot_q, checker_, p.readiness);
    readiness_note_ = m.reason;
    if (m.trajectory) {
      out.trajectories.push_back(*m.trajectory);
      ++readiness_sent_;
    }
  }

  // giving: the free arm, from the start of the reach until the handover is over
  if (c.giving && handover && c.reach_started && !second_) {
    second_ = other(c.arm);
    second_arm_[static_cast<std::size_t>(*second_)].start(now, robot_q, p.second_arm);
  }
  if (second_) {
    SecondArmGesture& g = second_arm_[static_cast<std::size_t>(*second_)];
    if (!(c.giving && handover)) g.stop();
    else if (c.reached) g.present();
    if (c.object) object_in_root_ = model_.relative_pose(robot_q, torso_link_).inverse() * *c.object;
    if (auto t = g.step(now, robot_q, object_in_root_, p.second_arm)) out.trajectories.push_back(std::move(*t));
    if (!g.active()) second_.reset();
  }

  // receiving: the grabbing gesture, paced by the reach, until the transfer takes the hand
  if (!c.giving && handover && c.reach_started && !grabbed_) {
    grabbed_ = true;
    start_error_ = c.reach_error;
    const int v = hand_var_[static_cast<int>(c.arm)];
    double closure = 0.0;
    if (v >= 0) {
      const double top = model_.variable_limits(v).upper;
      closure = top > 0 ? std::clamp(robot_q[v] / top, 0.0, 1.0) : 0.0;
    }
    grabbing_.start(now, c.arm, closure, p.grabbing);
  }
  if (grabbing_.phase() != GrabPhase::kIdle) {
    if (!handover || c.phase == HandoverPhase::kTransfer) {
      grabbing_.stop();
    } else {
      // the reach's first distance to its goal comes a tick after it sets off
      if (start_error_ <= 1e-6) start_error_ = c.reach_error;
      const double progress = start_error_ > 1e-6 ? std::clamp(1.0 - c.reach_error / start_error_, 0.0, 1.0) : 0.0;
      for (HandCommand& h : grabbing_.step(now, progress, p.grabbing)) out.hands.push_back(std::move(h));
    }
  }
  if (!handover) grabbed_ = false;
  return out;
}

}  // namespace hs
