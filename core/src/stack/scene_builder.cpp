#include "hs/stack/scene_builder.hpp"

namespace hs {

SceneBuilder::SceneBuilder(const RobotModel& model, const Params& params)
    : model_(model),
      frames_(params.model.frames),
      q_(model.zero_state()),
      ft_chain_{model.chain(frames_.base, frames_.ft_right), model.chain(frames_.base, frames_.ft_left)},
      camera_chain_(model.chain(frames_.base, frames_.camera_hands)) {
  for (int s = 0; s < 2; ++s)
    if (const auto v = hand_variable(model, frames_, s == 0 ? Side::kRight : Side::kLeft)) {
      hand_var_[s] = *v;
      hand_max_[s] = std::max(1e-6, model.variable_limits(*v).upper);
    }
  model_.link_poses(q_, link_poses_);
}

Iso3 SceneBuilder::camera_pose() const { return camera_chain_.fk(camera_chain_.extract(q_)); }

void SceneBuilder::consume(const SensorBatch& batch) {
  if (!batch.joints.empty() && batch.joints.back().position.size() == q_.size()) {
    q_ = batch.joints.back().position;
    model_.link_poses(q_, link_poses_);
  }
  for (const auto& w : batch.wrenches) wrench_[static_cast<int>(w.side)] = w;
  if (!batch.clouds.empty()) cloud_ = batch.clouds.back();
  if (!batch.skeletons.empty()) {
    skeleton_ = batch.skeletons.back();
    skeleton_camera_ = camera_pose();
  }
  if (!batch.faces.empty()) face_ = batch.faces.back();
  if (!batch.people.empty()) track_ = batch.people.back();
}

Scene SceneBuilder::scene(Seconds now, const std::string& source) const {
  Scene s;
  s.time = now;
  s.source = source;
  s.joint_positions = q_;
  s.link_poses = link_poses_;
  for (int k = 0; k < 2; ++k)
    if (hand_var_[k] >= 0) s.hand_closure[static_cast<std::size_t>(k)] = q_[hand_var_[k]] / hand_max_[k];
  s.cloud = cloud_;
  for (int k = 0; k < 2; ++k) {
    SceneWrench& w = s.wrenches[static_cast<std::size_t>(k)];
    w.side = k == 0 ? Side::kRight : Side::kLeft;
    if (!wrench_[k]) continue;
    const Iso3 sensor = ft_chain_[k].fk(ft_chain_[k].extract(q_));
    w.origin = sensor.translation();
    w.force = sensor.linear() * wrench_[k]->force;
    w.torque = sensor.linear() * wrench_[k]->torque;
    w.valid = true;
  }
  if (skeleton_ && now - skeleton_->arrival < 1.0) {
    s.person.present = true;
    for (int i = 0; i < kNumKeypoints; ++i) {
      const auto& p = skeleton_->points[static_cast<std::size_t>(i)];
      s.person.keypoint_valid[static_cast<std::size_t>(i)] = p.confidence > 0.0f;
      s.person.keypoints[static_cast<std::size_t>(i)] = skeleton_camera_ * p.position;
    }
  }
  if (face_ && now - face_->arrival < 1.0) {
    s.person.face = face_->position;
    s.person.gaze = face_->gaze;
  }
  if (track_ && now - track_->stamp < 1.0) {
    s.person.present = true;
    s.person.floor_position = track_->position;
  }
  return s;
}

}  // namespace hs
