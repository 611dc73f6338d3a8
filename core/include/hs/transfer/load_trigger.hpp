// The load trigger of the transfer (ours, next to the thesis's force derivative; docs/transfer.md):
// while the robot carries the object, every wrist F/T sample is compared with what the hand and the
// object weigh and their inertia, in the robot's frame:
//
//   change = | R (f - b) - m (g - a) |,   m = hand mass + object mass,
//
// R the sensor's orientation and a its acceleration (both from the measured joints), b the sensor
// offset estimated over the first quiet samples after arming (the robot holds the object alone
// then). A person who takes hold of the offered object carries part of its weight or pulls: the
// change, low-passed, above the threshold for hold_time triggers. It waits while the wrist
// accelerates faster than max_acceleration (an inertia model is never exact).
#pragma once

#include "hs/common/sensors.hpp"
#include "hs/params/transfer.hpp"

#include <optional>

namespace hs {

class LoadTrigger {
 public:
  explicit LoadTrigger(const LoadTriggerParams& params) : p_(params) {}
  void set_params(const LoadTriggerParams& p) { p_ = p; }

  /// Starts afresh while the robot holds an object of `object_mass` [kg] alone: the next quiet
  /// samples estimate the sensor offset; no trigger before that.
  void rearm(double object_mass);
  /// Stops watching (nothing carried).
  void disarm();
  /// The sensor's pose in the robot's frame at time t (every tick, from the measured joints).
  void set_sensor(Seconds t, const Iso3& sensor);
  /// Every F/T sample of the wrist, in time order (sensor frame).
  void add_wrench(const WrenchSample& sample);

  bool armed() const { return armed_; }
  bool referenced() const { return armed_ && referenced_; }
  std::optional<Seconds> triggered_at() const { return triggered_at_; }
  /// The low-passed change of the wrist force [N] and the low-passed wrist acceleration [m/s^2].
  double change() const { return change_; }
  double acceleration() const { return acceleration_.norm(); }
  double threshold() const { return p_.threshold; }

 private:
  LoadTriggerParams p_;
  bool armed_ = false;
  double mass_ = 0.0;
  // sensor pose history (for the acceleration)
  Mat3 rotation_ = Mat3::Identity();
  Vec3 positions_[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  Seconds times_[3] = {0, 0, 0};
  int pose_count_ = 0;
  Vec3 acceleration_ = Vec3::Zero();
  Seconds last_sample_ = -1;
  // the offset estimate
  Vec3 offset_sum_ = Vec3::Zero();
  double reference_elapsed_ = 0.0;  // [s] of quiet samples in offset_sum_
  long reference_samples_ = 0;
  bool referenced_ = false;
  Vec3 offset_ = Vec3::Zero();
  Vec3 filtered_ = Vec3::Zero();
  double change_ = 0.0;
  std::optional<Seconds> above_since_, triggered_at_;
};

}  // namespace hs
