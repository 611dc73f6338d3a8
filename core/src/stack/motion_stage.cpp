#include "hs/stack/motion_stage.hpp"

#include "hs/motion/arm_validity.hpp"
#include "hs/transfer/visual_trigger.hpp"

namespace hs {

namespace {
constexpr Seconds kRetryPeriod = 0.1;  // [s] between goal validations of an unreachable OTP
}  // namespace

MotionStage::MotionStage(const RobotModel& model, const Params& params, const std::filesystem::path& bt_directory)
    : model_(model),
      params_(params),
      db_(model, params, bt_directory),
      checker_(model, params.model.collision),
      torso_link_(model.require_link(params.model.frames.torso_upper)) {
  for (Side side : {Side::kRight, Side::kLeft})
    clearance_.emplace_back(model, arm_pairs_only(model, moved_by(model, db_.chain(side)), params.model.collision));
  for (Side side : {Side::kRight, Side::kLeft}) {
    const int s = static_cast<int>(side);
    reach_[s] = std::make_unique<Reach>(db_, side, checker_, &clearance_[static_cast<std::size_t>(s)]);
    retreat_planner_[s] = std::make_unique<RetreatPlanner>(db_.chain(side), arm_controller(side), checker_);
  }
}

Vec3 MotionStage::goal_in_root(const Vec3& otp) const {
  // where the object is when the hands meet: below the hand, on the robot's side of it
  return root_in_world_.inverse() * (otp + object_from_hand(params_.transfer.visual, otp, root_in_world_.translation()));
}

Side MotionStage::choose_arm(const Vec3& goal_in_root) const {
  if (carrying_) return *carrying_;
  switch (params_.motion.receive_arm) {
    case ReceiveArm::kRight: return Side::kRight;
    case ReceiveArm::kLeft: return Side::kLeft;
    case ReceiveArm::kNearest: break;
  }
  return goal_in_root.y() > params_.motion.receive_arm_margin ? Side::kLeft : Side::kRight;
}

Commands MotionStage::step(Seconds now, const VecX& robot_q, const PredictionStage& prediction, bool reach) {
  Commands out;
  out.stamp = now;
  if (!reach || !prediction.initiated()) return out;  // the arm stays where it is
  const OtpPrediction& latest = prediction.latest();
  // (re)try while the goal is out of reach: the OTP comes closer as the person reaches out
  const bool retry = active().status() == ReachStatus::kRejected && now - active().started() >= kRetryPeriod;
  if (!retreated_ && (!reached_for_handover_ || retry)) {
    if (const auto otp = latest.best()) {
      reached_for_handover_ = true;
      root_in_world_ = model_.relative_pose(robot_q, torso_link_);
      arm_ = choose_arm(root_in_world_.inverse() * *otp);
      active().set_vertical(root_in_world_.linear().transpose() * Vec3::UnitZ());
      const Vec3 goal = goal_in_root(*otp);
      if (auto bt = active().start(now, goal, robot_q, params_.motion)) {
        out.trajectories.push_back(std::move(*bt));
      } else if (active().status() == ReachStatus::kRejected) {
        // out of reach (a person standing far off): offer as far out as the arm goes, on the line
        // from the shoulder to the goal — the person closes the rest; the adaption keeps
        // following the real goal
        const Vec3 shoulder = db_.chain(arm_).first_joint_position();
        for (const double k : {0.9, 0.8, 0.7, 0.6}) {
          if (auto near = active().start(now, shoulder + k * (goal - shoulder), robot_q, params_.motion)) {
            out.trajectories.push_back(std::move(*near));
            break;
          }
          if (active().status() != ReachStatus::kRejected) break;
        }
      }
    }
  } else if (!retreated_) {
    // the behaviour owns the handover's timeouts: an adaption that stopped is taken up again,
    // after a collision stop once the goal had time to move
    Reach& r = active();
    if (r.status() == ReachStatus::kCollisionStop || r.status() == ReachStatus::kTimeout) {
      if (!stopped_at_) stopped_at_ = now;
      if ((r.status() == ReachStatus::kTimeout || now - *stopped_at_ >= params_.motion.at.resume_delay) && r.resume(now))
        stopped_at_.reset();
    }
  }
  if (!retreated_ && reached_for_handover_ && active().active() && out.trajectories.empty()) {
    if (const auto otp = latest.best()) active().set_goal(goal_in_root(*otp));
    if (auto cmd = active().step(now, robot_q, params_.motion)) out.trajectories.push_back(std::move(*cmd));
  }
  return out;
}

bool MotionStage::failed() const {
  const Reach& r = reach();
  return reached_for_handover_ && r.status() == ReachStatus::kCollisionStop && !r.adaption_started();
}

void MotionStage::new_handover() {
  stopped_at_.reset();
  for (auto& r : reach_) r->stop();
  reached_for_handover_ = false;
  retreated_ = false;
}

bool MotionStage::at_ready(const VecX& robot_q, double tolerance) const {
  const VecX q = db_.chain(arm_).extract(robot_q);
  return (q - db_.ready(arm_)).cwiseAbs().maxCoeff() <= tolerance;
}

Commands MotionStage::retreat(Seconds now, const VecX& robot_q) {
  Commands out;
  out.stamp = now;
  active().stop();
  retreat_ = retreat_planner_[static_cast<int>(arm_)]->plan(robot_q, db_.ready(arm_), active().at_path(),
                                                            params_.motion.retreat);
  retreated_ = true;
  if (retreat_.status == RetreatPlan::Status::kPlanned) out.trajectories.push_back(retreat_.trajectory);
  return out;
}

void MotionStage::set_carrying(std::optional<Side> hand) {
  if (hand == carrying_) return;
  carrying_ = hand;
  checker_.detach();
  for (auto& c : clearance_) c.detach();
  if (hand) {
    const AttachedObject object = held_object(model_, params_.model.frames, params_.object, *hand);
    checker_.attach(object);
    clearance_[static_cast<std::size_t>(*hand)].attach(object);
  }
}

void MotionStage::fill(Scene& scene) const {
  if (retreated_ && retreat_.status == RetreatPlan::Status::kSafeStop)
    scene.warnings.push_back("retreat: safe stop, holding: " + retreat_.reason);
  const Reach& r = reach();
  if (r.status() == ReachStatus::kIdle) return;
  for (const Vec3& p : r.bt_trace()) scene.bt_trace.push_back(root_in_world_ * p);
  for (const Vec3& p : r.at_trace()) scene.at_trace.push_back(root_in_world_ * p);
  if (r.active()) scene.reach_goal = root_in_world_ * r.goal();
  scene.signals.push_back({"reach: distance of the handover frame to the goal [m]", r.error(),
                           params_.motion.at.converge_distance});
  if (!r.reason().empty()) scene.warnings.push_back("reach " + std::string(to_string(r.status())) + ": " + r.reason());
}

}  // namespace hs
