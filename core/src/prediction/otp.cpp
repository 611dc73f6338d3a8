#include "hs/prediction/otp.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

namespace {

constexpr double kTauAccPeak = (3.0 - 1.7320508075688772) / 6.0;  // eq 8.6, ~0.2113
constexpr double kTauDecPeak = (3.0 + 1.7320508075688772) / 6.0;  // ~0.7887

struct Sample {
  Seconds t;
  Vec3 p;
  Vec3 body = Vec3::Zero();  ///< how far the walking body moved since the first sample
};

// Vertex of the parabola through three equally spaced samples (offset in samples, -0.5..0.5).
double parabola_vertex(double a, double b, double c) {
  const double den = a - 2.0 * b + c;
  return std::abs(den) < 1e-12 ? 0.0 : std::clamp(0.5 * (a - c) / den, -0.5, 0.5);
}

// What all predictors share: the samples, local kinematics, the reach onset and its end time.
class ReachObserver {
 public:
  explicit ReachObserver(const OtpParams& p) : p_(p) {}
  void set_params(const OtpParams& p) { p_ = p; }
  void reset() {
    samples_.clear();
    centred_.clear();
    onset_.reset();
    tf_ = 0;
    updates_ = 0;
    above_ = 0;
    peak_speed_ = peak_acc_ = 0;
    max_speed_ = speed_now_ = 0;
    moving_until_ = -1e300;
    last_jump_ = -1e300;
    min_acc_ = 0;
    speed_done_ = acc_done_ = dec_done_ = false;
    landmarks_.clear();
    prior_.reset();
    posterior_.reset();
    posterior_done_ = false;
  }
  void set_receiver(const ReceiverFrame& r) { receiver_ = r; }
  void set_body_velocity(const Vec3& v) { body_velocity_ = v; }
  /// The end point the posterior fit is drawn towards (fusion: prior): the static OTP.
  void set_prior(const Vec3& end) { prior_ = end; }
  bool has_prior() const { return prior_.has_value(); }
  /// The integrated OTP locked to the hand: the posterior is no longer asked for, stop fitting it.
  void finish_posterior() { posterior_done_ = true; }
  /// The reach so far fitted with the static OTP as prior on its end point (fusion: prior).
  struct Posterior {
    Seconds t0;
    double duration;
    Vec3 start, end;
  };
  const std::optional<Posterior>& posterior() const { return posterior_; }

  void add(Seconds t, const Vec3& hand) {
    if (!samples_.empty() && t <= samples_.back().t) return;  // out of order: ignored
    if (!hand.allFinite()) return;
    const Vec3 body = samples_.empty() ? Vec3::Zero() : Vec3(samples_.back().body + body_velocity_ * (t - samples_.back().t));
    // faster than a hand moves: the tracker jumped (caught up with the hand, or onto something else)
    if (!samples_.empty() && (hand - samples_.back().p).norm() > p_.jump_speed * (t - samples_.back().t)) {
      last_jump_ = t;
      // before the onset, what was tracked until now is another object's path (a shoulder, the head,
      // the thigh the hand left): an onset must not be found in the step from it to the hand, nor
      // dated back into it. The reach is looked for in the samples from here on.
      if (p_.jump_restarts_onset && !onset_) {
        samples_.clear();
        centred_.clear();
        above_ = 0;
      }
    }
    samples_.push_back({t, hand, body});
    while (samples_.size() > 600) samples_.pop_front();
    fit_latest();
  }

  const std::deque<Sample>& samples() const { return samples_; }
  bool reaching() const { return onset_.has_value(); }
  Seconds t0() const { return onset_->t; }
  const Vec3& h0() const { return onset_->p; }
  Seconds tf() const { return tf_; }
  int updates() const { return updates_; }
  /// Velocity estimated at the newest sample (end of the fit window).
  const Vec3& velocity_now() const { return v_now_; }
  /// Speed along the reach: the newest centred estimate, and the highest since the onset.
  double speed() const { return onset_ && !centred_.empty() ? centred_.back().speed : 0.0; }
  double peak_speed() const { return max_speed_; }
  /// Speed along the reach at the newest sample (the fit window's end: no lag, but noisier).
  double speed_now() const { return onset_ ? speed_now_ : 0.0; }

 private:
  struct Centred {
    Seconds t;
    Vec3 p, v, a;
    Vec3 body;     // body travel at this time
    double speed;  // along the reach (or towards the receiver before the onset)
    double acc;
  };

  // Least-squares quadratic over the last `window` samples: the state at the window's centre and
  // the velocity at its newest end.
  void fit_latest() {
    const int w = std::max(3, p_.window | 1);
    if (static_cast<int>(samples_.size()) < w) return;
    const std::size_t first = samples_.size() - static_cast<std::size_t>(w);
    const Sample& centre = samples_[first + static_cast<std::size_t>(w / 2)];
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Matrix<double, 3, 3> atb = Eigen::Matrix<double, 3, 3>::Zero();  // columns: x, y, z
    for (std::size_t i = first; i < samples_.size(); ++i) {
      const double dt = samples_[i].t - centre.t;
      const Eigen::Vector3d row(1.0, dt, dt * dt);
      ata += row * row.transpose();
      atb += row * samples_[i].p.transpose();
    }
    const Eigen::Matrix3d coef = ata.ldlt().solve(atb);  // rows: constant, linear, quadratic
    Centred c;
    c.t = centre.t;
    c.body = centre.body;
    c.p = coef.row(0).transpose();
    c.v = coef.row(1).transpose();
    c.a = 2.0 * coef.row(2).transpose();
    const double dt_end = samples_.back().t - centre.t;
    v_now_ = c.v + c.a * dt_end;
    const Vec3 v_rel = c.v - body_velocity_;
    if (!onset_) {
      // towards the receiver, relative to the walking body
      Vec3 to_receiver = receiver_.origin - c.p;
      to_receiver.z() = 0;
      const double n = to_receiver.norm();
      const Vec3 dir = n > 1e-6 ? Vec3(to_receiver / n) : receiver_.forward() * -1.0;
      const auto towards = [&](const Vec3& v) { return v.norm() * (v.dot(dir) >= 0.3 * v.norm() ? 1.0 : 0.0); };
      c.speed = towards(v_rel);
      c.acc = 0;
      centred_.push_back(c);
      while (centred_.size() > 300) centred_.pop_front();
      detect_onset(towards(v_now_ - body_velocity_));
      return;
    }
    const Vec3 d = (samples_.back().p - onset_->p).norm() > 1e-3 ? Vec3((samples_.back().p - onset_->p).normalized())
                                                                  : Vec3::UnitX();
    c.speed = v_rel.dot(d);
    speed_now_ = (v_now_ - body_velocity_).dot(d);
    c.acc = c.a.dot(d);
    // the peak the lock compares with is the hand's: not a tracker jump inside the fit's window
    if (c.t >= onset_->t && last_jump_ < samples_[first].t) max_speed_ = std::max(max_speed_, c.speed);
    // the window around c.t, up to the newest sample, shows the hand moving
    if (c.speed >= p_.onset_speed) moving_until_ = samples_.back().t;
    centred_.push_back(c);
    while (centred_.size() > 300) centred_.pop_front();
    update_end_time();
    if (p_.model_fit) refine_model();
    if (p_.fusion == OtpFusion::kPrior) posterior_end();
  }

  // A reach is on once the speed at the newest sample (the end of the fit window: no lag) stayed
  // above onset_speed for onset_samples samples; it is then dated back with the centred estimates.
  void detect_onset(double speed_now) {
    const Centred& c = centred_.back();
    above_ = speed_now >= p_.onset_speed ? above_ + 1 : 0;
    if (above_ < p_.onset_samples) return;
    // date it back to the last moment of rest, at most half a reach back: a reach passes the onset
    // speed early in its first half; an older rest belongs to the walk in, not to this reach
    std::size_t k = centred_.size() - 1;
    while (k > 0 && centred_[k].speed > p_.onset_rest_speed && centred_[k - 1].t >= c.t - 0.5 * p_.default_duration) --k;
    const Centred& rest = centred_[k];
    Vec3 to_receiver = receiver_.origin - rest.p;
    to_receiver.z() = 0;
    // the hand's travel relative to the walking body (an arm swing while walking stays small)
    const double rise = ((samples_.back().p - samples_.back().body) - (rest.p - rest.body)).dot(to_receiver.norm() > 1e-6 ? Vec3(to_receiver.normalized()) : Vec3::Zero());
    if (rise < p_.onset_min_rise) return;
    // a reach starts from rest; when tracking began mid-motion (no calm sample before) only a long
    // travel towards the robot counts, not what the walk in or an arm swing does
    if (rest.speed > p_.onset_rest_speed && rise < p_.onset_moving_rise) return;
    // Early in a minimum-jerk reach the speed grows with the square of the time since the start:
    // extrapolate sqrt(speed) from the rest crossing and the detection back to zero, then refine the
    // start by fitting the minimum-jerk profile to the raw samples around it.
    Seconds start = rest.t;
    const double vr = std::max(0.0, rest.speed), vd = c.speed;
    if (vd > vr + 1e-6 && c.t > rest.t) {
      const double back = (c.t - rest.t) * std::sqrt(vr) / (std::sqrt(vd) - std::sqrt(vr));
      start = rest.t - std::clamp(back, 0.0, 0.3);
    }
    // the hand was at rest at rest.t: the start lies shortly before it at the earliest, not further
    // back among older samples (e.g. the tracker settling onto the hand when it began)
    onset_ = fit_onset(rest.t - p_.onset_search, std::min(start + p_.onset_search, samples_.back().t));
    first_onset_ = onset_->t;
    moving_until_ = samples_.back().t;  // it moves at onset_speed now
    tf_ = onset_->t + p_.default_duration;
    centred_.erase(centred_.begin(), centred_.begin() + static_cast<std::ptrdiff_t>(k));
  }

  // Least squares of a minimum-jerk reach from t0 over T, with a free start and end point (linear in
  // the two points), over the samples since `from`: the residual sum of squares and the start point.
  // With the prior the cost also holds the end point's distance from the prior end point over its
  // spread, in units of the samples' spread: the maximum a posteriori end point for Gaussian noise
  // and a Gaussian prior.
  double fit_points(Seconds t0, double T, Seconds from, Vec3* start_point, Vec3* end_point = nullptr,
                    bool with_prior = false) const {
    double ss = 0, sr = 0, rr = 0, pp = 0;
    Vec3 ps = Vec3::Zero(), pr = Vec3::Zero();
    int n = 0;
    for (const Sample& smp : samples_) {
      if (smp.t < from) continue;
      const double s = min_jerk_profile(std::clamp((smp.t - t0) / T, 0.0, 1.0)), r = 1.0 - s;
      ss += s * s;
      sr += s * r;
      rr += r * r;
      ps += s * smp.p;
      pr += r * smp.p;
      pp += smp.p.squaredNorm();
      ++n;
    }
    const double det = ss * rr - sr * sr;
    if (n < 4 || std::abs(det) < 1e-12) return 1e30;
    if (with_prior && prior_) return fit_points_with_prior(ss, sr, rr, pp, pr, ps, start_point, end_point);
    // normal equations [rr sr; sr ss] [h0; hf] = [pr; ps]
    const Vec3 h0 = (ss * pr - sr * ps) / det, hf = (rr * ps - sr * pr) / det;
    if (start_point) *start_point = h0;
    if (end_point) *end_point = hf;
    return pp - h0.dot(pr) - hf.dot(ps);
  }

  // The same normal equations per axis of the receiver (along, across, up), the end point's row
  // holding its prior: [rr sr; sr ss + l] [h0; hf] = [pr; ps + l prior], l = (sample_sd / axis sd)^2.
  double fit_points_with_prior(double ss, double sr, double rr, double pp, const Vec3& pr, const Vec3& ps,
                               Vec3* start_point, Vec3* end_point) const {
    const Vec3 axes[3] = {receiver_.forward(), receiver_.left(), Vec3::UnitZ()};
    const double sd[3] = {p_.prior_along_sd, p_.prior_across_sd, p_.prior_vertical_sd};
    const double noise = p_.sample_sd * p_.sample_sd;
    Vec3 h0 = Vec3::Zero(), hf = Vec3::Zero();
    double cost = pp;
    for (int k = 0; k < 3; ++k) {
      const double l = noise / (sd[k] * sd[k]), a = pr.dot(axes[k]), b = ps.dot(axes[k]), m = prior_->dot(axes[k]);
      const double det = (ss + l) * rr - sr * sr;
      const double x0 = ((ss + l) * a - sr * (b + l * m)) / det, xf = (rr * (b + l * m) - sr * a) / det;
      cost += rr * x0 * x0 + 2.0 * sr * x0 * xf + ss * xf * xf - 2.0 * (x0 * a + xf * b) + l * (xf - m) * (xf - m);
      h0 += x0 * axes[k];
      hf += xf * axes[k];
    }
    if (start_point) *start_point = h0;
    if (end_point) *end_point = hf;
    return cost;
  }

  struct SearchBox {
    Seconds t0_lo, t0_hi;
    double T_lo, T_hi;
    Seconds end_lo = -1e300;  // the reach ends no earlier (t0 + T)
  };
  // Pattern search over (start, duration) inside `box` minimising fit_points from (t0, T) with
  // residual `best`: move to the best of the eight neighbours, halve the steps when none is better.
  void pattern_search(Seconds& t0, double& T, double& best, Seconds from, const SearchBox& box, double step_t0,
                      double step_T, double min_step, bool with_prior = false) const {
    for (int iter = 0; iter < 200 && step_t0 > min_step; ++iter) {
      bool moved = false;
      const Seconds c0 = t0;
      const double cT = T;
      for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j) {
          const Seconds a = c0 + i * step_t0;
          const double b = cT + j * step_T;
          if ((i == 0 && j == 0) || a < box.t0_lo || a > box.t0_hi || b < box.T_lo || b > box.T_hi || a + b < box.end_lo)
            continue;
          const double r = fit_points(a, b, from, nullptr, nullptr, with_prior);
          if (r < best) {
            best = r;
            t0 = a;
            T = b;
            moved = true;
          }
        }
      if (!moved) {
        step_t0 *= 0.5;
        step_T *= 0.5;
      }
    }
  }

  // The reach start t0 in [lo, hi] that best explains the samples since shortly before lo by a
  // minimum-jerk reach (free duration, start and end point): a coarse grid over start and duration,
  // then a fine one over the start and a parabola through its best three. Only the start is kept:
  // this early the duration is poorly determined on noisy data (the end-time updates find it later).
  Sample fit_onset(Seconds lo, Seconds hi) const {
    const Seconds from = lo - 0.2;
    Vec3 h0 = position_at(lo);
    if (!(hi > lo)) return {lo, h0};
    double best_r = 1e300, best_T = p_.default_duration;
    Seconds best_t0 = lo;
    for (double f = 0.5; f <= 2.0 + 1e-9; f += 0.1) {
      const double T = f * p_.default_duration;
      for (Seconds t0 = lo; t0 <= hi; t0 += 0.01) {
        const double r = fit_points(t0, T, from, nullptr);
        if (r < best_r) {
          best_r = r;
          best_T = T;
          best_t0 = t0;
        }
      }
    }
    // fine: pattern search over (start, duration) from the coarse optimum
    pattern_search(best_t0, best_T, best_r, from, {lo, hi, 0.2, 1e9}, 0.005, 0.05, 1e-4);
    fit_points(best_t0, best_T, from, &h0);
    return {best_t0, h0};
  }

  // An extremum of signal `get` among the centred samples: the refined time of the sample `at`.
  template <class Get>
  Seconds refine(std::size_t at, Get get) const {
    if (at == 0 || at + 1 >= centred_.size()) return centred_[at].t;
    const double off = parabola_vertex(get(centred_[at - 1]), get(centred_[at]), get(centred_[at + 1]));
    const double step = off >= 0 ? centred_[at + 1].t - centred_[at].t : centred_[at].t - centred_[at - 1].t;
    return centred_[at].t + off * step;
  }

  // An extremum at time t that the minimum-jerk profile puts at share `tau` of the reach. With one
  // landmark: tf = t0 + (t - t0) / tau (eqs 8.4, 8.7); with two or more, t0 and tf both from a
  // least-squares line t = t0 + tau T through them (the noisy onset no longer matters).
  void landmark(Seconds t, double tau, int bit) {
    landmarks_.emplace_back(tau, t);
    Seconds t0 = onset_->t, tf = t0 + (t - t0) / tau;
    if (p_.refit_onset && landmarks_.size() >= 2) {
      double st = 0, su = 0, suu = 0, sut = 0;
      const double n = static_cast<double>(landmarks_.size());
      for (const auto& [u, lt] : landmarks_) {
        su += u;
        st += lt;
        suu += u * u;
        sut += u * lt;
      }
      const double duration = (n * sut - su * st) / (n * suu - su * su);
      const double start = (st - duration * su) / n;
      // believable, and the start within onset_search of where it was first found
      if (duration > 0.4 * p_.default_duration && duration < 3.0 * p_.default_duration &&
          std::abs(start - first_onset_) <= p_.onset_search) {
        t0 = start;
        tf = start + duration;
      }
    }
    const double duration = tf - t0;
    if (!(duration > 0.4 * p_.default_duration && duration < 3.0 * p_.default_duration)) return;
    if (tf <= samples_.back().t) return;
    if (t0 != onset_->t) {
      Vec3 h0 = position_at(t0);
      fit_points(t0, tf - t0, t0 - 0.2, &h0);
      onset_ = Sample{t0, h0};
    }
    tf_ = tf;
    updates_ |= bit;
  }

  Vec3 position_at(Seconds t) const {
    for (std::size_t i = 1; i < samples_.size(); ++i) {
      if (samples_[i].t < t) continue;
      const double w = (t - samples_[i - 1].t) / std::max(1e-9, samples_[i].t - samples_[i - 1].t);
      return samples_[i - 1].p + (samples_[i].p - samples_[i - 1].p) * std::clamp(w, 0.0, 1.0);
    }
    return samples_.back().p;
  }

  // Where the model fits search: the start from lo to now, a believable duration, and (end_after_motion)
  // no end before the hand was last seen moving along the reach.
  SearchBox model_box(Seconds lo, Seconds now) const {
    return {lo, now, 0.4 * p_.default_duration, 3.0 * p_.default_duration, p_.end_after_motion ? moving_until_ : -1e300};
  }

  // Least squares of the whole minimum-jerk model (start and end time, start and end point) to the
  // samples of this reach, by a pattern search from the current estimate: every sample counts, not
  // only the few around the extrema, so tracker noise averages out. Kept when it explains the
  // samples better than the current estimate and its duration is believable.
  void refine_model() {
    const Seconds now = samples_.back().t;
    if (now - onset_->t < p_.model_fit_after) return;
    // the samples and the start's range are anchored at the first onset estimate: the start may
    // move by onset_search, not wander back into the tracker's noise before the reach call by call
    const Seconds lo = first_onset_ - p_.onset_search, from = lo - 0.2;
    const SearchBox box = model_box(lo, now);
    Seconds t0 = std::max(onset_->t, lo);
    double T = std::max(tf_, box.end_lo) - t0;
    double best = fit_points(t0, T, from, nullptr);
    pattern_search(t0, T, best, from, box, 0.02, 0.08, 1e-4);
    Vec3 h0 = onset_->p;
    fit_points(t0, T, from, &h0);
    onset_ = Sample{t0, h0};
    tf_ = t0 + T;
    updates_ |= 8;
  }

  // The end point of the reach so far with the static OTP as prior (fusion: prior): the whole model
  // fitted again, start and duration too, from the newest such fit (or the observer's timing).
  // The timing matters most: early in the reach a shorter reach to a nearer end explains the samples
  // as well as a longer one to a further end, and the prior picks between them. The observer's own
  // timing, the end time and the dynamic OTP of eq 8.8 stay the samples' alone.
  void posterior_end() {
    const Seconds now = samples_.back().t;
    if (!prior_ || posterior_done_ || now - onset_->t < p_.model_fit_after) return;
    const Seconds lo = first_onset_ - p_.onset_search, from = lo - 0.2;
    const SearchBox box = model_box(lo, now);
    Seconds t0 = posterior_ ? posterior_->t0 : std::max(onset_->t, lo);
    double T = std::max(posterior_ ? posterior_->t0 + posterior_->duration : tf_, box.end_lo) - t0;
    double best = fit_points(t0, T, from, nullptr, nullptr, true);
    pattern_search(t0, T, best, from, box, 0.02, 0.08, 1e-4, true);
    Vec3 h0, hf;
    if (fit_points(t0, T, from, &h0, &hf, true) > 1e29) return;
    posterior_ = Posterior{t0, T, h0, hf};
  }

  void update_end_time() {
    const std::size_t n = centred_.size();
    const Centred& c = centred_.back();
    if (c.t < onset_->t) return;
    const double drop = p_.extremum_drop;
    // acceleration peak (tau ~ 0.21)
    if (!acc_done_) {
      if (c.acc > peak_acc_) {
        peak_acc_ = c.acc;
        peak_acc_i_ = n - 1;
      } else if (peak_acc_ > 0.3 && c.acc < (1.0 - drop) * peak_acc_) {
        acc_done_ = true;
        const Seconds t = refine(peak_acc_i_, [](const Centred& x) { return x.acc; });
        if (p_.update_at_acceleration_peaks) landmark(t, kTauAccPeak, 1);
      }
    }
    // speed peak (tau = 0.5)
    if (!speed_done_) {
      if (c.speed > peak_speed_) {
        peak_speed_ = c.speed;
        peak_speed_i_ = n - 1;
      } else if (peak_speed_ > p_.onset_speed && c.speed < (1.0 - drop) * peak_speed_) {
        speed_done_ = true;
        const Seconds t = refine(peak_speed_i_, [](const Centred& x) { return x.speed; });
        if (p_.update_at_speed_peak) landmark(t, 0.5, 2);
      }
    }
    // deceleration peak (tau ~ 0.79), after the speed peak
    if (speed_done_ && !dec_done_) {
      if (c.acc < min_acc_) {
        min_acc_ = c.acc;
        min_acc_i_ = n - 1;
      } else if (min_acc_ < -0.3 && c.acc > (1.0 - drop) * min_acc_) {
        dec_done_ = true;
        const Seconds t = refine(min_acc_i_, [](const Centred& x) { return x.acc; });
        if (p_.update_at_acceleration_peaks) landmark(t, kTauDecPeak, 4);
      }
    }
  }

  OtpParams p_;
  ReceiverFrame receiver_;
  Vec3 body_velocity_ = Vec3::Zero();
  std::deque<Sample> samples_;
  std::deque<Centred> centred_;
  Vec3 v_now_ = Vec3::Zero();
  std::optional<Sample> onset_;
  Seconds tf_ = 0;
  int updates_ = 0;
  int above_ = 0;
  double peak_speed_ = 0, peak_acc_ = 0, min_acc_ = 0;
  double max_speed_ = 0;     // along the reach since the onset
  double speed_now_ = 0;     // along the reach at the newest sample
  Seconds first_onset_ = 0;  // the reach start as first detected
  Seconds moving_until_ = -1e300;  // the newest time the hand was seen moving along the reach
  Seconds last_jump_ = -1e300;     // the newest sample that came faster than jump_speed
  std::size_t peak_speed_i_ = 0, peak_acc_i_ = 0, min_acc_i_ = 0;
  bool speed_done_ = false, acc_done_ = false, dec_done_ = false;
  std::vector<std::pair<double, Seconds>> landmarks_;  // (tau, time) of the extrema seen
  std::optional<Vec3> prior_;                          // the posterior fit's prior end point (the static OTP)
  std::optional<Posterior> posterior_;                 // the newest fit with the prior
  bool posterior_done_ = false;                        // no more posterior fits this reach
};

class PredictorBase : public OtpPredictor {
 public:
  explicit PredictorBase(const OtpParams& p) : p_(p), observer_(p) {}
  void reset() override {
    observer_.reset();
    static_.reset();
    initiated_.reset();
    body_.clear();
    floor_.clear();
    locked_ = false;
  }
  void set_receiver(const ReceiverFrame& r) override {
    receiver_ = r;
    observer_.set_receiver(r);
  }
  void set_body(Seconds t, const std::optional<Vec3>& wrist, const std::optional<Vec3>& torso) override {
    if (!body_.empty() && t < body_.back().t) return;
    body_.push_back({t, wrist, torso});
    while (body_.size() > 2 && t - body_[1].t > 2.0) body_.pop_front();
  }
  void set_body_velocity(const Vec3& v) override { observer_.set_body_velocity(v); }
  void set_floor_position(Seconds t, const Vec3& position) override {
    if (!floor_.empty() && t <= floor_.back().first) return;
    floor_.emplace_back(t, position);
    while (floor_.size() > 2 && t - floor_[1].first > 2.0) floor_.pop_front();
  }
  void initiate(Seconds t) override { initiated_ = t; }
  void set_params(const OtpParams& p) override {
    p_ = p;
    observer_.set_params(p);
  }

 protected:
  struct Body {
    Seconds t;
    std::optional<Vec3> wrist, torso;
  };

  // Eq 8.2 from a hand and the newest body seen by time t. Without keypoints: the wrist where the
  // hand is, the torso 0.25 m behind it and 0.35 m up.
  Vec3 static_from(const Vec3& hand, Seconds t) const {
    std::optional<Vec3> wrist, torso;
    for (const Body& b : body_) {
      if (b.t > t + 1e-9 && (wrist || torso)) break;
      if (b.wrist) wrist = b.wrist;
      if (b.torso) torso = b.torso;
    }
    // the tracker locked onto something else (the other hand, a shoulder) while the keypoints still
    // see the wrist: the wrist says more about where this hand is
    const Vec3 at = wrist && p_.hand_wrist_gap > 0 && (hand - *wrist).norm() > p_.hand_wrist_gap ? *wrist : hand;
    Vec3 away = at - receiver_.origin;
    away.z() = 0;
    away = away.norm() > 1e-6 ? Vec3(away.normalized()) : receiver_.forward();
    std::optional<Vec3> floor;
    for (const auto& [seen, position] : floor_) {  // the newest seen by time t
      if (seen > t + 1e-9 && floor) break;
      floor = position;
    }
    return static_otp(receiver_, at, wrist ? *wrist : at,
                      torso ? *torso : Vec3(at + 0.25 * away + Vec3(0, 0, 0.35)), p_, floor);
  }
  // The static OTP: following the posture while the handover is on and the reach not yet, fixed at
  // the reach onset from the start point h0 and the body as it was at t0.
  const Vec3& static_at_onset() {
    if (!static_) static_ = static_from(observer_.h0(), observer_.t0());
    return *static_;
  }
  OtpPrediction base(Seconds t, const Vec3& hand) const {
    OtpPrediction out;
    out.t = t;
    out.hand = hand;
    out.reaching = observer_.reaching();
    if (out.reaching) {
      out.onset_time = observer_.t0();
      out.onset_point = observer_.h0();
      out.t_end = observer_.tf();
      out.end_time_updates = observer_.updates();
    }
    return out;
  }

  OtpParams p_;
  ReceiverFrame receiver_;
  ReachObserver observer_;
  std::deque<Body> body_;
  std::deque<std::pair<Seconds, Vec3>> floor_;  // where the person stood (set_floor_position)
  std::optional<Vec3> static_;
  std::optional<Seconds> initiated_;
  bool locked_ = false;
};

class IntegratedPredictor final : public PredictorBase {
 public:
  using PredictorBase::PredictorBase;
  std::string name() const override { return "integrated"; }

  OtpPrediction update(Seconds t, const Vec3& hand) override {
    observer_.add(t, hand);
    OtpPrediction out = base(t, hand);
    if (!out.reaching) {
      if (initiated_) {  // the handover is on, the reach not yet: the static OTP of the posture now
        out.static_otp = out.integrated_otp = static_from(hand, t);
        out.stage = OtpStage::kFixed;
        out.confidence = 0.15;
      }
      last_ = out.integrated_otp;
      return out;
    }
    const Vec3& s = static_at_onset();
    if (!observer_.has_prior()) observer_.set_prior(s);
    out.static_otp = s;
    // the dynamic OTP from the samples alone (the observer's timing), as published
    out.dynamic_otp = dynamic(t, hand, observer_.t0(), observer_.tf(), observer_.h0());
    // the integrated OTP blends towards the static OTP with that timing (fusion: blend), or towards
    // the posterior end point with the posterior's timing (fusion: prior)
    const bool prior = p_.fusion == OtpFusion::kPrior;
    const auto& post = observer_.posterior();
    const Seconds t0 = prior && post ? post->t0 : observer_.t0();
    const Seconds tf = prior && post ? post->t0 + post->duration : observer_.tf();
    const double tau = (t - t0) / (tf - t0);
    const std::optional<Vec3> d = prior && post ? dynamic(t, hand, t0, tf, post->start) : out.dynamic_otp;
    const Seconds ts = t0 + p_.usable_after;
    if (locked_) {
      out.stage = OtpStage::kLocked;
      out.integrated_otp = hand;
    } else if (t < ts || !d || (prior && !post)) {
      out.stage = OtpStage::kFixed;
      out.integrated_otp = s;
    } else {
      const Vec3 blended = blend(*d, prior ? post->end : s, t, ts, tf);
      out.stage = OtpStage::kBlended;
      out.integrated_otp = blended;
      // only once the hand slows down, having been seen moving: a wrong, early end time must not pin
      // the OTP on a hand that is still on its way, or that the tracker has not yet seen set off
      const bool slowing = observer_.peak_speed() >= p_.onset_speed &&
                           observer_.speed() < std::max(p_.lock_speed_share * observer_.peak_speed(), p_.onset_rest_speed);
      // a timing that puts the reach at its end while the hand, at its newest sample, is still on its
      // way (or was never seen setting off) is contradicted by the hand: eq 8.8 would return the hand
      // itself, a fit pressed against the reach's newest motion. The OTP holds for up to hold_time,
      // until the timing or the hand comes round; a contradiction that lasts is the model's to win.
      const bool on_its_way = observer_.peak_speed() < p_.onset_speed ||
                              observer_.speed_now() >= p_.lock_speed_share * observer_.peak_speed();
      if (p_.hold_tau > 0 && tau >= p_.hold_tau && on_its_way && last_) {
        if (!contradicted_since_) contradicted_since_ = t;
        if (t - *contradicted_since_ <= p_.hold_time) out.integrated_otp = *last_;
      } else {
        contradicted_since_.reset();
      }
      const bool close = (blended - hand).norm() < p_.lock_distance && tau >= p_.lock_min_tau;
      if (slowing && (close || tau >= p_.lock_tau)) {
        locked_ = true;
        observer_.finish_posterior();
        out.stage = OtpStage::kLocked;
        out.integrated_otp = hand;
      }
    }
    last_ = out.integrated_otp;
    out.confidence = confidence(out, tau);
    return out;
  }
  void reset() override {
    PredictorBase::reset();
    last_.reset();
    contradicted_since_.reset();
  }

 private:
  // Eq 8.8 for a reach from h0 at t0 ending at tf: none before min_tau, the hand itself after tf.
  std::optional<Vec3> dynamic(Seconds t, const Vec3& hand, Seconds t0, Seconds tf, const Vec3& h0) const {
    const double tau = (t - t0) / (tf - t0);
    if (!(tau >= p_.min_tau)) return std::nullopt;
    Vec3 d = tau >= 1.0 ? hand : Vec3((hand - h0) / min_jerk_profile(tau) + h0);  // eq 8.8
    const double extent = (d - h0).norm();
    if (extent > p_.max_extent) d = h0 + (d - h0) * (p_.max_extent / extent);
    return d;
  }

  // Eq 8.9 with eq 8.10's weight. Eq 8.8 divides the hand's travel by the profile: early in the reach
  // a wrong end time throws the dynamic OTP far off. One further from the static OTP than
  // trust_radius weighs less, by (radius / distance)^2 (a Cauchy-like robust weight; 0: the thesis's
  // linear blend).
  Vec3 blend(const Vec3& dynamic, const Vec3& s, Seconds t, Seconds ts, Seconds tf) const {
    double w = std::clamp((t - ts) / std::max(1e-3, tf - ts), 0.0, 1.0);  // eq 8.10
    const double gap = (dynamic - s).norm(), r = p_.trust_radius;
    if (r > 0 && gap > r) w *= (r / gap) * (r / gap);
    return w * dynamic + (1.0 - w) * s;  // eq 8.9
  }

  // Stage-based, scaled by how well the minimum-jerk model with this end point explains the reach.
  double confidence(const OtpPrediction& out, double tau) const {
    double c = out.stage == OtpStage::kFixed ? 0.2 : (out.stage == OtpStage::kBlended ? 0.3 + 0.5 * std::min(1.0, tau) : 0.95);
    if (out.dynamic_otp && out.stage != OtpStage::kLocked) {
      const Seconds t0 = observer_.t0(), tf = observer_.tf();
      const Vec3& h0 = observer_.h0();
      double sum = 0;
      int n = 0;
      for (const auto& smp : observer_.samples()) {
        if (smp.t < t0) continue;
        const double u = std::clamp((smp.t - t0) / (tf - t0), 0.0, 1.0);
        sum += (h0 + (*out.dynamic_otp - h0) * min_jerk_profile(u) - smp.p).squaredNorm();
        ++n;
      }
      if (n > 0) c *= std::exp(-std::sqrt(sum / n) / 0.03);
    }
    return std::clamp(c, 0.0, 1.0);
  }

  std::optional<Vec3> last_;                // the integrated OTP published last
  std::optional<Seconds> contradicted_since_;  // the timing contradicted by the hand since (hold_tau)
};

class CurrentHandPredictor final : public PredictorBase {
 public:
  using PredictorBase::PredictorBase;
  std::string name() const override { return "current_hand"; }
  OtpPrediction update(Seconds t, const Vec3& hand) override {
    observer_.add(t, hand);
    OtpPrediction out = base(t, hand);
    out.integrated_otp = hand;
    out.stage = OtpStage::kLocked;
    out.confidence = out.reaching ? 0.5 : 0.1;
    return out;
  }
};

class ConstantVelocityPredictor final : public PredictorBase {
 public:
  using PredictorBase::PredictorBase;
  std::string name() const override { return "constant_velocity"; }
  OtpPrediction update(Seconds t, const Vec3& hand) override {
    observer_.add(t, hand);
    OtpPrediction out = base(t, hand);
    if (!out.reaching) {
      out.integrated_otp = hand;
      return out;
    }
    // extrapolated to the nominal end of the reach (no end-time updates: they are the model's)
    const Seconds end = observer_.t0() + p_.default_duration;
    Vec3 p = hand + observer_.velocity_now() * std::max(0.0, end - t);
    const Vec3& h0 = observer_.h0();
    const double extent = (p - h0).norm();
    if (extent > p_.max_extent) p = h0 + (p - h0) * (p_.max_extent / extent);
    out.integrated_otp = p;
    out.t_end = end;
    out.stage = OtpStage::kBlended;
    out.confidence = 0.4;
    return out;
  }
};

}  // namespace

void WalkingVelocity::add(Seconds t, const Vec3& position) {
  if (!samples_.empty() && t <= samples_.back().first) return;
  if (!position.allFinite()) return;
  samples_.emplace_back(t, Vec3(position.x(), position.y(), 0.0));
  while (!samples_.empty() && samples_.front().first < t - window_) samples_.pop_front();
}

WalkingVelocity::Line WalkingVelocity::line() const {
  double st = 0;
  Vec3 sp = Vec3::Zero();
  for (const auto& [t, p] : samples_) {
    st += t;
    sp += p;
  }
  const double n = static_cast<double>(samples_.size());
  Line out{st / n, sp / n, Vec3::Zero()};
  double stt = 0;
  Vec3 stp = Vec3::Zero();
  for (const auto& [t, p] : samples_) {
    stt += (t - out.t) * (t - out.t);
    stp += (t - out.t) * (p - out.p);
  }
  if (stt >= 1e-9) out.v = stp / stt;
  if (out.v.norm() < min_speed_) out.v = Vec3::Zero();
  return out;
}

Vec3 WalkingVelocity::velocity() const { return samples_.size() < 3 ? Vec3::Zero() : line().v; }

std::optional<Vec3> WalkingVelocity::position() const {
  if (samples_.empty()) return std::nullopt;
  if (samples_.size() < 3) return samples_.back().second;
  const Line l = line();
  return Vec3(l.p + l.v * (samples_.back().first - l.t));
}

Vec3 static_otp(const ReceiverFrame& r, const Vec3& hand, const Vec3& wrist, const Vec3& torso, const OtpParams& p,
                const std::optional<Vec3>& floor) {
  const Vec3 f = r.forward(), l = r.left();
  const auto distance = [&](const Vec3& x) { return (x - r.origin).dot(f); };
  const auto offset = [&](const Vec3& x) { return (x - r.origin).dot(l); };
  const double height = p.wrist_weight * wrist.z() + p.torso_weight * torso.z();  // eq 8.2
  // people hand over outside the partner's intimate space (Hall: 0.46 m): one who stands close
  // holds the object nearer the own body rather than at the midpoint
  // and one who stands far off holds it out at arm's length (and a lean), not at the midpoint
  // where the person stands: a lean into the reach brings the torso forward, not the person's place
  const Vec3& body = floor && p.distance_from == OtpDistanceFrom::kBody ? *floor : torso;
  double dist = p.distance_factor * distance(p.distance_from == OtpDistanceFrom::kHand ? hand : body);
  if (p.arm_reach > 0) dist = std::max(dist, distance(body) - p.arm_reach);
  dist = std::max(p.min_distance, dist);
  const double off = offset(hand) + (offset(torso) - offset(wrist)) + p.lateral_share * (offset(wrist) - offset(torso));
  Vec3 out = r.origin + f * dist + l * off;
  out.z() = height;
  return out;
}

std::unique_ptr<OtpPredictor> make_otp_predictor(OtpMethod method, const OtpParams& params) {
  switch (method) {
    case OtpMethod::kIntegrated: return std::make_unique<IntegratedPredictor>(params);
    case OtpMethod::kCurrentHand: return std::make_unique<CurrentHandPredictor>(params);
    case OtpMethod::kConstantVelocity: return std::make_unique<ConstantVelocityPredictor>(params);
  }
  return nullptr;
}

std::unique_ptr<OtpPredictor> make_otp_predictor(const OtpParams& params) {
  return make_otp_predictor(params.method, params);
}

SceneOtp to_scene(const OtpPrediction& p, const std::deque<Vec3>& dynamic_history) {
  SceneOtp s;
  s.static_otp = p.static_otp;
  s.dynamic_otp = p.dynamic_otp;
  s.integrated_otp = p.integrated_otp;
  s.dynamic_history.assign(dynamic_history.begin(), dynamic_history.end());
  s.stage = p.stage;
  s.predicted_end = p.t_end;
  return s;
}

}  // namespace hs
