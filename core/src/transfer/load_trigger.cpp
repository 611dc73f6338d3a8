#include "hs/transfer/load_trigger.hpp"

#include <algorithm>
#include <cmath>

namespace hs {
namespace {
const Vec3 kGravity(0.0, 0.0, -9.81);
}

void LoadTrigger::rearm(double object_mass) {
  armed_ = true;
  mass_ = p_.hand_mass + object_mass;
  pose_count_ = 0;  // the acceleration starts afresh from the next poses
  acceleration_.setZero();
  offset_sum_.setZero();
  reference_elapsed_ = 0.0;
  reference_samples_ = 0;
  referenced_ = false;
  filtered_.setZero();
  change_ = 0.0;
  above_since_.reset();
  triggered_at_.reset();
}

void LoadTrigger::disarm() {
  armed_ = false;
  above_since_.reset();
  triggered_at_.reset();
  change_ = 0.0;
}

void LoadTrigger::set_sensor(Seconds t, const Iso3& sensor) {
  if (pose_count_ > 0 && t <= times_[2]) {  // the same tick again: only the newest pose
    rotation_ = sensor.linear();
    return;
  }
  rotation_ = sensor.linear();
  for (int i = 0; i < 2; ++i) {
    positions_[i] = positions_[i + 1];
    times_[i] = times_[i + 1];
  }
  positions_[2] = sensor.translation();
  times_[2] = t;
  pose_count_ = std::min(pose_count_ + 1, 3);
  if (pose_count_ < 3) return;
  const double d1 = times_[1] - times_[0], d2 = times_[2] - times_[1];
  if (d1 <= 0 || d2 <= 0) return;
  const Vec3 a = ((positions_[2] - positions_[1]) / d2 - (positions_[1] - positions_[0]) / d1) / (0.5 * (d1 + d2));
  acceleration_ += (a - acceleration_) * std::min(1.0, d2 / p_.time_constant);
}

void LoadTrigger::add_wrench(const WrenchSample& w) {
  const double dt = last_sample_ >= 0 ? std::clamp(w.stamp - last_sample_, 0.0, 0.1) : 0.0;
  last_sample_ = w.stamp;
  if (!armed_) return;
  // what hand and object alone would exert on the sensor (robot frame)
  const Vec3 expected = mass_ * (kGravity - acceleration_);
  const bool quiet = acceleration_.norm() <= p_.max_acceleration;
  if (!referenced_) {
    // the offset: the sensor's reading less the expected load, in the sensor frame
    if (quiet) {
      offset_sum_ += w.force - rotation_.transpose() * expected;
      ++reference_samples_;
      reference_elapsed_ += dt;
      if (reference_elapsed_ >= p_.reference_time) {
        offset_ = offset_sum_ / static_cast<double>(reference_samples_);
        referenced_ = true;
      }
    }
    return;
  }
  const Vec3 deviation = rotation_ * (w.force - offset_) - expected;
  filtered_ += (deviation - filtered_) * std::min(1.0, dt / p_.time_constant);
  change_ = filtered_.norm();
  if (!p_.enabled || !quiet || change_ <= p_.threshold) {
    above_since_.reset();
    return;
  }
  if (!above_since_) above_since_ = w.stamp;
  if (!triggered_at_ && w.stamp - *above_since_ >= p_.hold_time) triggered_at_ = w.stamp;
}

}  // namespace hs
