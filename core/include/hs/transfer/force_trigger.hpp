// The force trigger of the transfer (HANDOVER.md §8, thesis 9.2.3.2; the thesis module's numbers
// in HANDOVER.md §4): the wrist F/T forces at the sensor rate (1 kHz) are low-passed by a
// Butterworth filter designed from its parameters (3rd order, 20 Hz), decimated to the processing
// rate (100 Hz), differentiated by a Savitzky-Golay filter (13 samples, evaluated at the window's
// centre: (13 - 1) / 2 = 6 samples = 60 ms of delay), and
//
//   signal = |(dFx, dFy)| / (signal_offset + mean over arm_window samples of a(t)),   (dFz too with include_z)
//   a(t)   = clip(arm_offset + arm_gain * |q - q_cmd| / time_from_start, 0, 1)
//            (0 when no command came for no_command_factor x time_from_start)
//
// so robot-induced forces — the arm moving, and lagging its commands — need more force from the
// person. It triggers when the signal exceeds the threshold, x carry_factor while the robot carries
// the object (a false trigger while giving drops it). It runs during the whole reach, so a person
// can take the object while the arm still moves (in-motion handover).
#pragma once

#include "hs/common/sensors.hpp"
#include "hs/params/transfer.hpp"
#include "hs/transfer/filters.hpp"

#include <array>
#include <optional>

namespace hs {

class ForceTrigger {
 public:
  /// `sensor_rate`: the F/T sampling rate [Hz] (the low-pass is designed for it).
  ForceTrigger(const ForceTriggerParams& params, double sensor_rate);

  /// Every F/T sample of the monitored wrist, in time order (sensor frame).
  void add_wrench(const WrenchSample& sample);
  /// A command sent to the arm: its joint targets and time_from_start (of the last point).
  void add_command(Seconds t, const VecX& target, double time_from_start);
  /// The arm's measured joints (the chain's variables, as in the commands).
  void set_joints(const VecX& q) { q_ = q; }

  /// Processes what arrived; true when the signal is above the threshold at a processing step
  /// (the first such step's time in `triggered_at()`).
  bool update(bool carrying);
  std::optional<Seconds> triggered_at() const { return triggered_at_; }
  /// Starts monitoring afresh (a new handover): the trigger is cleared, the filters keep running.
  void rearm() { triggered_at_.reset(); }

  double signal() const { return signal_; }
  double threshold(bool carrying) const { return p_.threshold * (carrying ? p_.carry_factor : 1.0); }
  double arm_term() const { return arm_average_; }
  /// Low-passed force (x, y) at the newest processing step [N].
  Eigen::Vector2d filtered_force() const { return {last_fx_, last_fy_}; }
  /// Live parameters: thresholds and the arm term (the filters are designed at construction).
  void set_params(const ForceTriggerParams& p);

 private:
  void process(Seconds t);
  ForceTriggerParams p_;
  IirFilter lowpass_[3];
  SlidingFir derivative_[3];
  std::vector<double> arm_terms_;  // ring buffer of a(t)
  std::size_t arm_next_ = 0, arm_count_ = 0;
  double arm_sum_ = 0, arm_average_ = 0;
  int decimation_ = 10, since_processed_ = 0;
  bool first_sample_ = true;
  double last_fx_ = 0, last_fy_ = 0, last_fz_ = 0, signal_ = 0;
  VecX q_, q_cmd_;
  Seconds t_cmd_ = -1, tfs_cmd_ = 0;
  std::vector<Seconds> pending_;  // processing steps since the last update
  std::vector<double> pending_signal_;
  std::optional<Seconds> triggered_at_;
};

}  // namespace hs
