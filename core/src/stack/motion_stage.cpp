#include "hs/stack/motion_stage.hpp"

namespace hs {

namespace {
constexpr Seconds kRetryPeriod = 0.1;  // [s] between goal validations of an unreachable OTP
}  // namespace

MotionStage::MotionStage(const RobotModel& model, const Params& params, const std::filesystem::path& bt_directory)
    : model_(model),
      params_(params),
      db_(model, params, bt_directory),
      checker_(model, params.model.collision),
      reach_(std::make_unique<Reach>(db_, Side::kRight, checker_)),
      retreat_planner_(db_.chain(Side::kRight), arm_controller(Side::kRight), checker_),
      torso_link_(model.require_link(params.model.frames.torso_upper)) {}

Commands MotionStage::step(Seconds now, const VecX& robot_q, const PredictionStage& prediction, bool reach) {
  Commands out;
  out.stamp = now;
  if (!reach || !prediction.initiated()) return out;  // the arm stays where it is
  const OtpPrediction& latest = prediction.latest();
  // (re)try while the goal is out of reach: the OTP comes closer as the person reaches out
  const bool retry = reach_->status() == ReachStatus::kRejected && now - reach_->started() >= kRetryPeriod;
  if (!retreated_ && (!reached_for_handover_ || retry)) {
    if (const auto goal = latest.best()) {
      reached_for_handover_ = true;
      root_in_world_ = model_.relative_pose(robot_q, torso_link_);
      if (auto bt = reach_->start(now, root_in_world_.inverse() * *goal, robot_q, params_.motion))
        out.trajectories.push_back(std::move(*bt));
    }
  } else if (reach_->active()) {
    if (const auto goal = latest.best()) reach_->set_goal(root_in_world_.inverse() * *goal);
    if (auto cmd = reach_->step(now, robot_q, params_.motion)) out.trajectories.push_back(std::move(*cmd));
  }
  return out;
}

void MotionStage::new_handover() {
  reach_->stop();
  reached_for_handover_ = false;
  retreated_ = false;
}

bool MotionStage::at_ready(const VecX& robot_q, double tolerance) const {
  const VecX q = db_.chain(Side::kRight).extract(robot_q);
  return (q - db_.ready(Side::kRight)).cwiseAbs().maxCoeff() <= tolerance;
}

Commands MotionStage::retreat(Seconds now, const VecX& robot_q) {
  Commands out;
  out.stamp = now;
  reach_->stop();
  retreat_ = retreat_planner_.plan(robot_q, db_.ready(Side::kRight), reach_->at_path(), params_.motion.retreat);
  retreated_ = true;
  if (retreat_.status == RetreatPlan::Status::kPlanned) out.trajectories.push_back(retreat_.trajectory);
  return out;
}

void MotionStage::set_carrying(bool carrying) {
  if (carrying == checker_.has_attached()) return;
  if (carrying) checker_.attach(held_object(model_, params_.model.frames, params_.object, Side::kRight));
  else checker_.detach();
}

void MotionStage::fill(Scene& scene) const {
  if (retreated_ && retreat_.status == RetreatPlan::Status::kSafeStop)
    scene.warnings.push_back("retreat: safe stop, holding: " + retreat_.reason);
  const Reach& r = *reach_;
  if (r.status() == ReachStatus::kIdle) return;
  for (const Vec3& p : r.bt_trace()) scene.bt_trace.push_back(root_in_world_ * p);
  for (const Vec3& p : r.at_trace()) scene.at_trace.push_back(root_in_world_ * p);
  if (r.active()) scene.reach_goal = root_in_world_ * r.goal();
  scene.signals.push_back({"reach: distance of the handover frame to the goal [m]", r.error(),
                           params_.motion.at.converge_distance});
  if (!r.reason().empty()) scene.warnings.push_back("reach " + std::string(to_string(r.status())) + ": " + r.reason());
}

}  // namespace hs
