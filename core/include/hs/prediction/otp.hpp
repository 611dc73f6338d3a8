// Object-transfer-point prediction (HANDOVER.md §6, thesis 8.3.3).
//
//   static OTP      once, at the reach onset, from the hand, wrist and torso relative to the robot:
//                   height = 0.65 wrist + 0.35 torso, distance = 0.4 hand distance (or, by
//                   default, 0.44 of where the person stands: see OtpDistanceFrom),
//                   offset = hand offset + (torso offset - wrist offset)                 (eq 8.2)
//   dynamic OTP     minimum jerk (Flash & Hogan) from the onset h0 at t0 and the hand h_c at t:
//                   OTP_d = (h_c - h0) / (10 tau^3 - 15 tau^4 + 6 tau^5) + h0,
//                   tau = (t - t0) / (tf - t0)                                      (eqs 8.3, 8.8)
//                   with tf = t0 + 1.24 s until the end-time updates: at the acceleration peak
//                   tf = t0 + (t - t0) / 0.2113, at the speed peak tf = t0 + 2 (t - t0), at the
//                   deceleration peak tf = t0 + (t - t0) / 0.7887          (eqs 8.4, 8.6, 8.7 with + t0)
//   integrated OTP  W OTP_d + (1 - W) OTP_s, W = (t - ts) / (tf - ts) in [0, 1]          (eqs 8.9, 8.10)
//                   in three stages: fixed at the static OTP until ts, blended, then locked to the
//                   hand once the two are close (or late in the reach). With fusion: prior (the
//                   default) OTP_s in the blend is the end point of the minimum-jerk fit to the reach
//                   so far, the static OTP its Gaussian prior (maximum a posteriori).
//
// Two baselines behind the same interface: the current hand position (purely reactive) and
// constant-velocity extrapolation to the nominal end time.
#pragma once

#include "hs/common/scene.hpp"
#include "hs/params/prediction.hpp"

#include <deque>
#include <memory>
#include <optional>

namespace hs {

/// Where the receiver stands: a point on the robot (its torso, on the floor) and the direction it
/// faces. The static OTP's distance, offset and height are measured in this frame.
struct ReceiverFrame {
  Vec3 origin = Vec3::Zero();
  double yaw = 0.0;  ///< facing direction in the world's x-y plane

  Vec3 forward() const { return {std::cos(yaw), std::sin(yaw), 0.0}; }
  Vec3 left() const { return {-std::sin(yaw), std::cos(yaw), 0.0}; }
};

struct OtpPrediction {
  Seconds t = 0;
  Vec3 hand = Vec3::Zero();           ///< the hand position this prediction was made from
  OtpStage stage = OtpStage::kNone;
  bool reaching = false;              ///< a reach onset has been seen
  std::optional<Seconds> onset_time;  ///< t0
  std::optional<Vec3> onset_point;    ///< h0
  std::optional<Vec3> static_otp, dynamic_otp, integrated_otp;
  std::optional<Seconds> t_end;       ///< predicted end of the reach, tf
  double confidence = 0.0;            ///< 0..1
  int end_time_updates = 0;           ///< which updates happened (bits: 1 acc peak, 2 speed peak, 4 dec peak)
  /// The prediction a consumer should use: the integrated OTP (or the baseline's).
  std::optional<Vec3> best() const { return integrated_otp; }
};

class OtpPredictor {
 public:
  virtual ~OtpPredictor() = default;
  virtual std::string name() const = 0;
  /// Forget the current reach (a new handover).
  virtual void reset() = 0;
  virtual void set_receiver(const ReceiverFrame& receiver) = 0;
  /// The giver's wrist and torso as seen at time t (e.g. keypoints, stamped with their capture), for
  /// the static OTP; a missing one keeps the last seen.
  virtual void set_body(Seconds t, const std::optional<Vec3>& wrist, const std::optional<Vec3>& torso) = 0;
  /// The giver's body velocity (walking), so that the reach onset is judged relative to the body.
  virtual void set_body_velocity(const Vec3& velocity) = 0;
  /// Where the giver stands on the floor at time t (a person track, smoothed: WalkingVelocity), for
  /// the static OTP's distance with `distance_from: body`; a lean does not move it.
  virtual void set_floor_position(Seconds t, const Vec3& position) = 0;
  /// The handover begins now (the behaviour's trigger, before the reach): from here on the
  /// integrated OTP is the static OTP of the current posture until the reach onset fixes it.
  /// Without this call there is no prediction before the onset.
  virtual void initiate(Seconds t) = 0;
  /// A hand position at time t (times increase; gaps are fine).
  virtual OtpPrediction update(Seconds t, const Vec3& hand) = 0;
  virtual void set_params(const OtpParams& params) = 0;
};

/// The predictor of `params.method`.
std::unique_ptr<OtpPredictor> make_otp_predictor(const OtpParams& params);
std::unique_ptr<OtpPredictor> make_otp_predictor(OtpMethod method, const OtpParams& params);

/// The static OTP of eq 8.2 from hand, wrist and torso (world frame) for this receiver.
/// `floor`: where the person stands (distance_from: body), the torso standing in without one.
Vec3 static_otp(const ReceiverFrame& receiver, const Vec3& hand, const Vec3& wrist, const Vec3& torso,
                const OtpParams& params, const std::optional<Vec3>& floor = std::nullopt);

/// The giver's walking velocity from a stream of floor positions (a person track, or the torso):
/// the slope of a least-squares line through the positions of the last `window` seconds, zero below
/// `min_speed`. A differentiated track is as noisy as its positions divided by their interval
/// (0.03 m at 10 Hz: +-0.4 m/s); a person standing still must not seem to step back while the hand
/// seems to come forward.
class WalkingVelocity {
 public:
  WalkingVelocity(double window, double min_speed) : window_(window), min_speed_(min_speed) {}
  void set(double window, double min_speed) {
    window_ = window;
    min_speed_ = min_speed;
  }
  void reset() { samples_.clear(); }
  /// A floor position (x, y; z ignored) at time t; older or equal times are ignored.
  void add(Seconds t, const Vec3& position);
  /// Horizontal velocity (z = 0) from the samples in the window; zero with fewer than three.
  Vec3 velocity() const;
  /// Where the person is now: the line's value at the newest sample, or the window's mean while
  /// standing (the velocity zero); nothing without samples.
  std::optional<Vec3> position() const;

 private:
  struct Line {
    Seconds t;  // the samples' mean time
    Vec3 p, v;  // position at that time, velocity (zero below min_speed)
  };
  Line line() const;  // least squares through the samples (at least one)
  double window_, min_speed_;
  std::deque<std::pair<Seconds, Vec3>> samples_;
};

/// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, the minimum-jerk profile of eq 8.3 (common/math.hpp).
inline double min_jerk_profile(double tau) { return min_jerk(tau); }

/// The SceneOtp of a prediction (with the recent dynamic history the renderer shows).
SceneOtp to_scene(const OtpPrediction& p, const std::deque<Vec3>& dynamic_history);

}  // namespace hs
