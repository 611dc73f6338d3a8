#include "hs/transfer/force_trigger.hpp"

#include "hs/common/error.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

ForceTrigger::ForceTrigger(const ForceTriggerParams& params, double sensor_rate) : p_(params) {
  const auto sections = butterworth_lowpass(p_.lowpass_order, p_.lowpass_cutoff, sensor_rate);
  const auto weights = savitzky_golay(p_.sg_window, p_.sg_order, 1, p_.sg_window / 2);
  for (int i = 0; i < 3; ++i) {
    lowpass_[i] = IirFilter(sections);
    derivative_[i] = SlidingFir(weights);
  }
  decimation_ = std::max(1, static_cast<int>(std::lround(sensor_rate / p_.rate)));
  arm_terms_.assign(static_cast<std::size_t>(p_.arm_window), 0.0);
}

void ForceTrigger::set_params(const ForceTriggerParams& p) {
  const int window = p_.arm_window;
  const ForceTriggerParams designed = p_;
  p_ = p;
  // the filters and the window stay as designed (not live parameters)
  p_.lowpass_order = designed.lowpass_order;
  p_.lowpass_cutoff = designed.lowpass_cutoff;
  p_.rate = designed.rate;
  p_.sg_window = designed.sg_window;
  p_.sg_order = designed.sg_order;
  p_.arm_window = window;
}

void ForceTrigger::add_command(Seconds t, const VecX& target, double time_from_start) {
  q_cmd_ = target;
  t_cmd_ = t;
  tfs_cmd_ = time_from_start;
}

void ForceTrigger::add_wrench(const WrenchSample& w) {
  if (first_sample_) {  // start in the steady state of the first reading (no start-up transient)
    for (int i = 0; i < 3; ++i) lowpass_[i].reset(w.force[i]);
    first_sample_ = false;
  }
  last_fx_ = lowpass_[0].step(w.force.x());
  last_fy_ = lowpass_[1].step(w.force.y());
  last_fz_ = lowpass_[2].step(w.force.z());
  if (++since_processed_ >= decimation_) {
    since_processed_ = 0;
    process(w.stamp);
  }
}

void ForceTrigger::process(Seconds t) {
  derivative_[0].push(last_fx_);
  derivative_[1].push(last_fy_);
  derivative_[2].push(last_fz_);
  // the commanded arm motion: how far the joints still are from the newest command, per its time
  double a = 0.0;
  if (t_cmd_ >= 0 && tfs_cmd_ > 0 && t - t_cmd_ <= p_.no_command_factor * tfs_cmd_ && q_.size() == q_cmd_.size() &&
      q_.size() > 0)
    a = std::clamp(p_.arm_offset + p_.arm_gain * (q_ - q_cmd_).norm() / tfs_cmd_, 0.0, 1.0);
  arm_sum_ += a - arm_terms_[arm_next_];
  arm_terms_[arm_next_] = a;
  arm_next_ = (arm_next_ + 1) % arm_terms_.size();
  arm_count_ = std::min(arm_count_ + 1, arm_terms_.size());
  arm_average_ = std::max(0.0, arm_sum_) / static_cast<double>(arm_count_);
  if (!derivative_[0].ready()) return;
  const double dz = p_.include_z ? derivative_[2].value() : 0.0;
  signal_ = std::hypot(derivative_[0].value(), derivative_[1].value(), dz) / (p_.signal_offset + arm_average_);
  pending_.push_back(t);
  pending_signal_.push_back(signal_);
}

bool ForceTrigger::update(bool carrying) {
  const double limit = threshold(carrying);
  for (std::size_t i = 0; i < pending_.size(); ++i)
    if (pending_signal_[i] > limit && !triggered_at_) triggered_at_ = pending_[i];
  pending_.clear();
  pending_signal_.clear();
  return triggered_at_.has_value();
}

}  // namespace hs
