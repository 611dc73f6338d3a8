#include "hs/stack/gaze_stage.hpp"

namespace hs {

GazeStage::GazeStage(const RobotModel& model, const Params& params)
    : model_(model),
      params_(params),
      planner_(static_cast<std::uint64_t>(params.gaze.pattern.seed)),
      head_(model, params.model.frames) {}

std::optional<JointTrajectory> GazeStage::step(Seconds now, const GazeContext& context, const GazeTargets& targets,
                                               const VecX& robot_q) {
  if (now - last_tick_ < 1.0 / params_.gaze.rate - 1e-9) return std::nullopt;
  last_tick_ = now;
  const GazeTargetKind wanted = planner_.step(now, context, params_.gaze.pattern);
  out_ = relay_.step(now, wanted, targets, head_.head_base(robot_q), params_.gaze.relay);
  const HeadController::Step s = head_.step(now, out_->point, Iso3::Identity(), robot_q, params_.gaze.head);
  origin_ = s.gaze.origin;
  return s.command;
}

void GazeStage::fill(Scene& scene) const {
  if (!out_) return;
  scene.robot_gaze_origin = origin_;
  scene.robot_gaze_target = out_->point;
  std::string text = "gaze: " + std::string(to_string(out_->kind));
  if (out_->fallback) text += " (neutral: no fresh target)";
  scene.labels.push_back({out_->point, text, {0.75f, 0.45f, 1.0f, 1.0f}});
}

}  // namespace hs
