#include "hs/transfer/visual_trigger.hpp"

namespace hs {

Vec3 object_from_hand(const VisualTriggerParams& p, const Vec3& hand, const Vec3& robot_torso) {
  Vec3 x = robot_torso - hand;
  x.z() = 0.0;
  x = x.norm() > 1e-9 ? Vec3(x.normalized()) : Vec3(-Vec3::UnitX());  // right above the torso: facing it
  const Vec3 z = Vec3::UnitZ();
  return p.hand_offset.x() * x + p.hand_offset.y() * z.cross(x) + p.hand_offset.z() * z;
}

bool VisualTrigger::update(Seconds now, Seconds capture, const Vec3& hand, const Iso3& handover_frame,
                           const Vec3& robot_torso, const VisualTriggerParams& p) {
  if (now - capture > p.max_age) {
    ++stale_;
    return triggered_at_.has_value();
  }
  if (last_capture_ && capture <= *last_capture_) return triggered_at_.has_value();  // seen already
  last_capture_ = capture;
  const Vec3 shifted = hand + object_from_hand(p, hand, robot_torso);
  distance_ = (shifted - handover_frame.translation()).norm();
  run_ = *distance_ < p.distance ? run_ + 1 : 0;
  if (run_ >= p.consecutive && !triggered_at_) triggered_at_ = now;
  return triggered_at_.has_value();
}

void VisualTrigger::rearm() {
  triggered_at_.reset();
  distance_.reset();
  run_ = 0;
}

}  // namespace hs
