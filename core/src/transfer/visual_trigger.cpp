#include "hs/transfer/visual_trigger.hpp"

namespace hs {

Vec3 hand_offset(const VisualTriggerParams& p, Side arm) {
  return arm == Side::kLeft ? p.hand_offset_left : p.hand_offset;
}

bool VisualTrigger::update(Seconds now, Seconds capture, const Vec3& hand, const Iso3& handover_frame,
                           const VisualTriggerParams& p) {
  if (now - capture > p.max_age) {
    ++stale_;
    return triggered_at_.has_value();
  }
  if (last_capture_ && capture <= *last_capture_) return triggered_at_.has_value();  // seen already
  last_capture_ = capture;
  const Vec3 shifted = hand + handover_frame.linear() * p.hand_offset;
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
