#include "hs/gesture/gestures.hpp"

#include "hs/common/error.hpp"
#include "hs/model/chain.hpp"
#include "hs/motion/arm_validity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hs {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

constexpr int kElbow = 3;            // the elbow flexion j3 in an arm chain (j0 .. j6)
constexpr double kIkStep = 0.05;     // [m] largest position step of one IK iteration
constexpr double kIkTurn = 0.2;      // [rad] largest palm turn of one IK iteration
constexpr double kIkGapShare = 0.5;  // [1] share of the gap above the clearance one IK iteration may close

std::string controller_of(Side arm) {
  return arm == Side::kLeft ? "left_arm" : "right_arm";
}

// The rotation vector that turns unit vector `from` onto unit vector `to` by the smallest angle.
Vec3 turn_between(const Vec3& from, const Vec3& to) {
  const Vec3 c = from.cross(to);
  const double s = c.norm(), cos = from.dot(to);
  if (s > 1e-9) return c / s * std::atan2(s, cos);
  return cos > 0 ? Vec3::Zero() : Vec3(from.unitOrthogonal() * kPi);  // opposite: any perpendicular axis
}

// The part of v perpendicular to unit vector n.
Vec3 horizontal(const Vec3& v, const Vec3& n) {
  return v - v.dot(n) * n;
}

}  // namespace

VecX urdf_speed_limit(const KinematicChain& chain) {
  VecX v(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) v[i] = chain.max_velocity()[i] > 0 ? chain.max_velocity()[i] : 1.0;
  return v;
}

// ---------------------------------------------------------------------------------------------
// SecondArmGesture

namespace {

// Links that move with the chain's joints (the free arm and its hand).
}  // namespace

SecondArmGesture::SecondArmGesture(const RobotModel& model, const Params& params, Side arm, VecX neutral,
                                   const SelfCollisionChecker& checker)
    : model_(model),
      chain_(model.chain(params.model.frames.torso_upper,
                         handover_frame(params.model.frames, arm))),
      other_(model.chain(params.model.frames.torso_upper,
                         handover_frame(params.model.frames, other(arm)))),
      mirror_(other_, chain_),
      controller_(controller_of(arm)),
      neutral_(std::move(neutral)),
      checker_(checker),
      clearance_(model, arm_pairs_only(model, moved_by(model, chain_), params.model.collision)),
      torso_link_(model.require_link(params.model.frames.torso_upper)),
      base_link_(model.require_link(params.model.frames.base)) {
  HS_ASSERT(neutral_.size() == chain_.dof(), "neutral pose of the wrong size");
  HS_ASSERT(chain_.within_limits(neutral_, 1e-6), "neutral pose outside the joint limits");
  // the object rides on the arm root frame at the pose step() is given; only the free arm's
  // links are checked against it
  const std::vector<bool> moved = moved_by(model, chain_);
  object_.link = torso_link_;
  object_.shape = cylinder_shape(params.object.radius, params.object.length);
  for (std::size_t l = 0; l < moved.size(); ++l)
    if (!moved[l]) object_.allowed_links.push_back(static_cast<int>(l));
}

void SecondArmGesture::start(Seconds now, const VecX& robot_q, const SecondArmParams& p) {
  q_ref_ = chain_.extract(robot_q).cwiseMax(chain_.lower()).cwiseMin(chain_.upper());
  v_ref_ = VecX::Zero(chain_.dof());
  q_goal_ = q_ref_;
  started_ = now;
  switch (p.kind) {
    case SecondArmKind::kCLow:
      phase_ = SecondArmPhase::kPresent;
      break;
    case SecondArmKind::kCHigh:
      phase_ = SecondArmPhase::kProtect;
      break;
    case SecondArmKind::kNone:
      phase_ = SecondArmPhase::kNeutral;
      break;
  }
  arrived_at_.reset();
  passing_ = passed_ = presenting_ = present_requested_ = resting_ = false;
  goal_key_ = -1;
  withheld_ = 0;
  collision_.clear();
  error_ = 0;
}

void SecondArmGesture::present() {
  present_requested_ = true;
}

void SecondArmGesture::stop() {
  if (phase_ == SecondArmPhase::kIdle || phase_ == SecondArmPhase::kReturn) return;
  phase_ = SecondArmPhase::kReturn;
  passing_ = passed_ = presenting_ = resting_ = false;
  arrived_at_.reset();
}

Vec3 SecondArmGesture::up(const VecX& robot_q) const {
  // the base frame's z (gravity points along -z on a level floor) seen from the arm root frame
  const Mat3 r = model_.relative_pose(robot_q, torso_link_, base_link_).linear();
  return r.transpose() * Vec3::UnitZ();
}

VecX SecondArmGesture::solve(VecX q, const Vec3& goal, const Vec3& palm, int iterations, const VecX& robot_q,
                             const SecondArmParams& p) {
  Iso3 tip;
  Mat6X j(6, chain_.dof());
  const double l2 = p.damping * p.damping;
  for (int it = 0; it < iterations; ++it) {
    chain_.fk_jacobian(q, tip, j);
    // position and palm direction; the turn about the palm normal is left free (projected out)
    const Vec3 n = tip.linear() * p.palm_normal.normalized();
    Vec3 e_pos = goal - tip.translation();
    Vec3 e_rot = turn_between(n, palm);
    if (e_pos.norm() < 1e-4 && e_rot.norm() < 1e-3) break;
    if (e_pos.norm() > kIkStep) e_pos *= kIkStep / e_pos.norm();  // small steps: stay in the basin
    if (e_rot.norm() > kIkTurn) e_rot *= kIkTurn / e_rot.norm();
    const double w = p.rotation_weight;
    Mat6X task = j;
    task.bottomRows<3>() = w * (Mat3::Identity() - n * n.transpose()) * j.bottomRows<3>();
    Vec6 e;
    e << e_pos, w * e_rot;
    // eq 7.5: dq = J^T (J J^T + lambda^2 I)^-1 e
    const Eigen::Matrix<double, 6, 6> a = task * task.transpose() + l2 * Eigen::Matrix<double, 6, 6>::Identity();
    // each iteration may close a share of the gap to the rest of the robot, never all of it
    const VecX dq = keep_clear(q, task.transpose() * a.ldlt().solve(e), kIkGapShare, robot_q, p);
    q = (q + dq).cwiseMax(chain_.lower()).cwiseMin(chain_.upper());
  }
  return q;
}

bool SecondArmGesture::acceptable(const VecX& q, const VecX& robot_q, const SecondArmParams& p) {
  VecX check = robot_q;
  chain_.insert(q, check);
  if (checker_.in_collision(check)) return false;
  return p.influence <= 0.0 || clearance_.min_distance(check) >= p.clearance;
}

void SecondArmGesture::choose_goal(const Vec3& goal, const Vec3& palm, const VecX& robot_q, const SecondArmParams& p) {
  // seeds: where the arm is, where it was heading, the mirror image of the handing arm (which
  // holds the object in front: a natural posture for reaching there), the neutral pose, and the
  // same with the elbow bent further (a straight elbow cannot bring the hand round)
  std::vector<VecX> seeds{q_ref_, mirror_.map(other_.extract(robot_q)), neutral_};
  if ((q_goal_ - q_ref_).cwiseAbs().maxCoeff() > p.neutral_tolerance) seeds.push_back(q_goal_);
  for (std::size_t i = 0, n = seeds.size(); i < n; ++i) {
    VecX bent = seeds[i];
    bent[kElbow] = std::clamp(p.elbow_bend, chain_.lower()[kElbow], chain_.upper()[kElbow]);
    seeds.push_back(bent);
  }
  double best_error = std::numeric_limits<double>::infinity(), best_motion = best_error;
  std::optional<VecX> best;
  for (const VecX& seed : seeds) {
    const VecX q = solve(seed, goal, palm, p.ik_iterations, robot_q, p);
    const double error = (chain_.fk(q).translation() - goal).norm();
    const double motion = (q - q_ref_).cwiseAbs().maxCoeff();
    // within the tolerance the least motion wins, else the smallest error
    const bool close = error <= p.arrive_tolerance, best_close = best_error <= p.arrive_tolerance;
    const bool better = close ? (!best_close || motion < best_motion) : (!best_close && error < best_error);
    if (better && acceptable(q, robot_q, p)) {
      best = q;
      best_error = error;
      best_motion = motion;
    }
  }
  if (best) q_goal_ = *best;  // else the previous goal stays
}

VecX SecondArmGesture::keep_clear(const VecX& q, const VecX& dq, double gain, const VecX& robot_q,
                                  const SecondArmParams& p, double* distance) {
  return hs::keep_clear(chain_, clearance_, robot_q, q, dq, gain, p.clearance, p.influence, distance,
                        distance ? &closest_ : nullptr);
}

std::optional<JointTrajectory> SecondArmGesture::advance(const VecX& desired, const VecX& robot_q,
                                                         const SecondArmParams& p) {
  const double dt = 1.0 / p.rate;
  const VecX vmax = p.speed_fraction * urdf_speed_limit(chain_);
  // both clamps scale the whole vector, so the arm keeps its direction in joint space
  VecX v = desired;
  double over = 1.0;
  for (int i = 0; i < v.size(); ++i) over = std::max(over, std::abs(v[i]) / vmax[i]);
  if (!std::isfinite(over))
    v.setZero();  // numerical trouble: stand still rather than jump
  else
    v /= over;
  VecX dv = v - v_ref_;
  over = 1.0;
  for (int i = 0; i < dv.size(); ++i) over = std::max(over, std::abs(dv[i]) / (p.max_acceleration * dt));
  dv /= over;
  v = v_ref_ + dv;
  VecX q = q_ref_ + v * dt;
  for (int i = 0; i < q.size(); ++i) {
    if (q[i] < chain_.lower()[i] || q[i] > chain_.upper()[i]) {
      q[i] = std::clamp(q[i], chain_.lower()[i], chain_.upper()[i]);
      v[i] = 0.0;
    }
  }
  VecX check = robot_q;
  chain_.insert(q, check);
  if (checker_.in_collision(check)) {
    const auto pairs = checker_.colliding_pairs(check);
    collision_ = pairs.empty() ? std::string("self-collision") : pairs.front().first + " - " + pairs.front().second;
    ++withheld_;
    v_ref_.setZero();  // the arm stops at its last checked command; start again from rest
    return std::nullopt;
  }
  q_ref_ = q;
  v_ref_ = v;
  return command(q_ref_, p);
}

JointTrajectory SecondArmGesture::command(const VecX& q, const SecondArmParams& p) const {
  JointTrajectory t;
  t.controller = controller_;
  t.joints = chain_.variable_names();
  TrajectoryPoint point;
  point.positions = q;
  point.time_from_start = p.command_duration;
  t.points.push_back(std::move(point));
  return t;
}

std::optional<JointTrajectory> SecondArmGesture::step(Seconds now, const VecX& robot_q, const Iso3& object,
                                                      const SecondArmParams& p) {
  HS_ASSERT(robot_q.size() == model_.num_variables(), "gesture step with a joint vector of the wrong size");
  if (phase_ == SecondArmPhase::kIdle) return std::nullopt;
  const Vec3 upward = up(robot_q);
  const Vec3 obj = object.translation();
  const Vec3 hand = chain_.fk(chain_.extract(robot_q)).translation();  // measured
  // the clearance model carries the object where it is now
  if (!object_attached_ || !object_attached_->isApprox(object, 1e-9)) {
    object_.pose_in_link = object;
    clearance_.attach(object_);
    object_attached_ = object;
  }

  // C_high: protect until it was above the object long enough, or at the latest after the timeout
  if (phase_ == SecondArmPhase::kProtect) {
    const bool held = arrived_at_ && now - *arrived_at_ >= p.protect_hold;
    if (held || present_requested_ || now - started_ >= p.protect_timeout) {
      phase_ = SecondArmPhase::kPresent;
      passed_ = passing_ = false;
      arrived_at_.reset();
    }
  }
  const bool joint_space = phase_ == SecondArmPhase::kNeutral || phase_ == SecondArmPhase::kReturn;

  // the goal of this phase, and where the palm should face
  Vec3 goal = chain_.fk(neutral_).translation(), palm = upward;
  if (phase_ == SecondArmPhase::kProtect) {
    goal = obj + p.high_offset * upward;
    palm = -upward;  // the palm covers the object from above
  } else if (phase_ == SecondArmPhase::kPresent) {
    goal = obj - p.low_offset * upward;
    palm = upward;  // the palm is held open below the object
  }

  // crossing the object's height goes round via a point beside it (once per phase)
  const double h_hand = (hand - obj).dot(upward), h_goal = (goal - obj).dot(upward);
  if (!passing_ && !passed_ && h_hand * h_goal < 0 && std::abs(h_hand) > p.pass_tolerance) {
    passing_ = true;
    pass_since_ = now;
  }
  const Vec3 via = obj + p.pass_offset;
  if (passing_ && ((hand - via).norm() <= p.pass_tolerance || now - pass_since_ >= p.pass_timeout)) {
    passing_ = false;
    passed_ = true;
  }
  if (passing_) {
    goal = via;
    const Vec3 towards = horizontal(obj - via, upward);
    if (towards.norm() > 1e-6) palm = towards.normalized();  // the palm faces the object
  }
  target_ = goal;
  error_ = (goal - hand).norm();

  // the joint goal: the neutral pose, or an IK solution for the target that follows the object;
  // a new target gets a fresh choice among several seeds, a moving one is refined from the last
  if (joint_space && !passing_) {
    q_goal_ = neutral_;
    goal_key_ = -1;
  } else {
    const int key = static_cast<int>(phase_) * 2 + (passing_ ? 1 : 0);
    if (key != goal_key_) {
      choose_goal(goal, palm, robot_q, p);
      goal_key_ = key;
    } else {
      const VecX refined = solve(q_goal_, goal, palm, p.ik_refine, robot_q, p);
      if (acceptable(refined, robot_q, p)) q_goal_ = refined;
    }
  }

  const VecX e = q_goal_ - q_ref_;
  if (joint_space && !passing_ && e.cwiseAbs().maxCoeff() <= p.neutral_tolerance &&
      v_ref_.cwiseAbs().maxCoeff() <= p.max_acceleration / p.rate) {
    // there: one last command onto the pose itself, then rest (the JTC holds its last point)
    if (resting_) return std::nullopt;
    VecX check = robot_q;
    chain_.insert(neutral_, check);
    if (checker_.in_collision(check)) {
      ++withheld_;
      collision_ = "neutral pose in collision";
      return std::nullopt;
    }
    q_ref_ = neutral_;
    v_ref_.setZero();
    resting_ = true;
    if (phase_ == SecondArmPhase::kReturn) phase_ = SecondArmPhase::kIdle;
    return command(q_ref_, p);
  }
  resting_ = false;
  closest_ = {};
  auto out =
      advance(keep_clear(q_ref_, p.convergence_rate * e, p.clearance_gain, robot_q, p, &clearance_now_), robot_q, p);

  const bool at_goal = !passing_ && !joint_space && error_ <= p.arrive_tolerance;
  if (at_goal && !arrived_at_) arrived_at_ = now;
  presenting_ = phase_ == SecondArmPhase::kPresent && at_goal;
  return out;
}

// ---------------------------------------------------------------------------------------------
// GrabbingGesture

void GrabbingGesture::start(Seconds now, Side hand, double closure, const GrabbingParams& p) {
  hand_ = hand;
  phase_ = GrabPhase::kArmed;
  since_ = now;
  phase_time_ = std::clamp(closure, 0.0, 1.0) * p.hand_time;  // the first opening
  progress_ = 0;
  grabs_done_ = 0;
}

HandCommand GrabbingGesture::command(HandCommand::Action action, const GrabbingParams& p) const {
  HandCommand c;
  c.side = hand_;
  c.action = action;
  c.stiffness = p.stiffness;
  return c;
}

std::vector<HandCommand> GrabbingGesture::step(Seconds now, double progress, const GrabbingParams& p) {
  std::vector<HandCommand> out;
  if (phase_ == GrabPhase::kIdle || phase_ == GrabPhase::kReady) return out;
  if (std::isfinite(progress)) progress_ = std::max(progress_, std::clamp(progress, 0.0, 1.0));
  const bool late = progress_ >= p.ready_at;  // from here on: open, and stay open
  const auto enter = [&](GrabPhase next, double hand_motion) {
    phase_ = next;
    since_ = now;
    phase_time_ = hand_motion;
  };
  // a few transitions may fall due in one tick (a fast reach); each phase is left at most once
  for (int guard = 0; guard < 8; ++guard) {
    const double elapsed = now - since_;
    const GrabPhase before = phase_;
    switch (phase_) {
      case GrabPhase::kIdle:
      case GrabPhase::kReady:
        return out;
      case GrabPhase::kArmed:
        if (progress_ >= p.open_at || late) {
          out.push_back(command(HandCommand::Action::kOpen, p));
          enter(GrabPhase::kOpening, phase_time_);
        }
        break;
      case GrabPhase::kOpening:
        if (elapsed >= phase_time_) enter(GrabPhase::kOpen, 0.0);
        break;
      case GrabPhase::kOpen: {
        if (late || grabs_done_ >= p.grabs) {
          enter(GrabPhase::kReady, 0.0);
          break;
        }
        const double pause = grabs_done_ > 0 ? p.grab_pause : 0.0;
        if (progress_ >= p.grab_at && elapsed >= pause) {
          out.push_back(command(HandCommand::Action::kClose, p));
          enter(GrabPhase::kClosing, p.grab_closure * p.hand_time);
        }
        break;
      }
      case GrabPhase::kClosing:
        if (late) {  // the hand arrives: abort the grab and open again from where it got
          out.push_back(command(HandCommand::Action::kOpen, p));
          ++grabs_done_;
          enter(GrabPhase::kReopening, std::min(elapsed, phase_time_));
        } else if (elapsed >= phase_time_) {
          out.push_back(command(HandCommand::Action::kStop, p));
          enter(GrabPhase::kHolding, phase_time_);
        }
        break;
      case GrabPhase::kHolding:
        if (late || elapsed >= p.grab_hold) {
          out.push_back(command(HandCommand::Action::kOpen, p));
          ++grabs_done_;
          enter(GrabPhase::kReopening, phase_time_);  // as far back as it closed
        }
        break;
      case GrabPhase::kReopening:
        if (elapsed >= phase_time_) enter(GrabPhase::kOpen, 0.0);
        break;
    }
    if (phase_ == before) break;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// readiness motion

ReadinessMotion readiness_motion(const KinematicChain& arm, const std::string& controller, const VecX& robot_q,
                                 const SelfCollisionChecker& checker, const ReadinessParams& p) {
  HS_ASSERT(arm.dof() >= 4, "the readiness motion needs an arm with a shoulder j0 and an elbow j3");
  ReadinessMotion m;
  const VecX q0 = arm.extract(robot_q);
  m.peak = q0;
  m.peak[0] += p.shoulder_lift;
  m.peak[3] += p.elbow_lift;
  m.peak = m.peak.cwiseMax(arm.lower()).cwiseMin(arm.upper());
  const VecX delta = m.peak - q0;
  // each half is a cubic with zero velocity at both ends: its peak speed is 1.5 |delta| / half
  const VecX vmax = urdf_speed_limit(arm).cwiseMin(p.joint_speed_limit);
  double half = 0.5 * p.duration;
  for (int i = 0; i < delta.size(); ++i) half = std::max(half, 1.5 * std::abs(delta[i]) / vmax[i]);
  m.duration = 2.0 * half;
  // all joints follow the same time profile, so the path is the straight joint-space segment
  const double span = delta.cwiseAbs().maxCoeff();
  const int n = std::max(1, static_cast<int>(std::ceil(span / p.check_step)));
  VecX check = robot_q;
  for (int k = 0; k <= n; ++k) {
    arm.insert(q0 + delta * (static_cast<double>(k) / n), check);
    if (checker.in_collision(check)) {
      const auto pairs = checker.colliding_pairs(check);
      m.reason = "the readiness motion would collide: " +
                 (pairs.empty() ? std::string("self-collision") : pairs.front().first + " - " + pairs.front().second);
      return m;
    }
  }
  JointTrajectory t;
  t.controller = controller;
  t.joints = arm.variable_names();
  for (const auto& [q, at] : {std::pair<VecX, double>{m.peak, half}, {q0, 2.0 * half}}) {
    TrajectoryPoint point;
    point.positions = q;
    point.velocities = VecX::Zero(arm.dof());
    point.time_from_start = at;
    t.points.push_back(point);
  }
  m.trajectory = std::move(t);
  return m;
}

}  // namespace hs
