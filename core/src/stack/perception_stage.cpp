#include "hs/stack/perception_stage.hpp"

namespace hs {

bool tracking_should_start(const PerceptionParams& p, double distance, double speed, Seconds now) {
  // a person slowing to a stop short of start_distance: the tracking starts as they come to a
  // halt, not once the track's noisy velocity happens to read them standing, by which time the
  // reach may be on
  const bool halting = distance < p.start_standing_distance && speed < p.start_standing_speed && now > 0.5;
  return distance <= p.start_distance || halting;
}

PerceptionStage::PerceptionStage(const RobotModel& model, const Params& params)
    : model_(model), params_(params), builder_(model, params), tracker_(model, params) {}

void PerceptionStage::set_params(const Params& params) {
  params_ = params;
  tracker_.set_params(params);
}

void PerceptionStage::start(Seconds now) {
  tracker_.start(now);
  started_at_ = now;
}

void PerceptionStage::stop() {
  tracker_.stop();
  started_at_.reset();
  auto_start_ = false;
}

void PerceptionStage::consume(const SensorBatch& batch, Seconds now, const std::optional<Iso3>& carried_object) {
  builder_.consume(batch);
  model_.link_poses(builder_.joint_positions(), links_);
  tracker_.set_robot(links_, carried_object);
  const auto torso = model_.link_index(params_.model.frames.torso_upper);
  const Vec3 robot = torso ? links_[static_cast<std::size_t>(*torso)].translation() : Vec3(0.44, 0, 1.0);
  for (const auto& f : batch.faces) face_ = f;
  for (const auto& p : batch.people) {
    person_track_ = p;
    tracker_.set_person(Vec3(p.position.x(), p.position.y(), robot.z()));
    const double d = (p.position - robot.head<2>()).norm();
    person_distance_ = d;
    if (auto_start_ && !started_at_ && tracking_should_start(params_.perception, d, p.velocity.norm(), now)) start(now);
  }
  for (const auto& s : batch.skeletons) tracker_.add_keypoints(s, builder_.camera_pose());
  for (const auto& c : batch.clouds) tracker_.add_cloud(c, now);
}

Scene PerceptionStage::scene(Seconds now, const std::string& source) const {
  Scene s = builder_.scene(now, source);
  s.hand = tracker_.scene();
  return s;
}

}  // namespace hs
