#include "hs/prediction/otp.hpp"

#include "hs/common/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace hs {
namespace {

// An ideal minimum-jerk reach from a towards b, starting at t0 after rest, sampled at `rate`.
struct IdealReach {
  Vec3 a{1.55, 0.15, 0.85}, b{0.95, 0.05, 1.05};
  double t0 = 1.0, duration = 1.24, rate = 30.0;
  Vec3 at(double t) const {
    const double tau = std::clamp((t - t0) / duration, 0.0, 1.0);
    return a + (b - a) * min_jerk_profile(tau);
  }
};

ReceiverFrame robot() { return {Vec3(0.44, 0.0, 0.0), 0.0}; }

OtpParams ideal_params(const IdealReach& r) {
  OtpParams p;
  p.default_duration = r.duration;
  p.update_at_speed_peak = false;
  p.update_at_acceleration_peaks = false;
  return p;
}

TEST(OtpPrediction, StaticOtpFollowsEquation82) {
  const ReceiverFrame r = robot();
  OtpParams p;
  p.distance_from = OtpDistanceFrom::kHand;  // the thesis's form and constants
  p.wrist_weight = 0.65;
  p.torso_weight = 0.35;
  p.distance_factor = 0.4;
  p.lateral_share = 0.0;
  p.min_distance = 0.0;
  p.arm_reach = 0.0;
  const Vec3 hand(1.6, 0.2, 0.9), wrist(1.62, 0.22, 0.95), torso(1.75, 0.05, 1.25);
  const Vec3 s = static_otp(r, hand, wrist, torso, p);
  EXPECT_NEAR(s.z(), 0.65 * 0.95 + 0.35 * 1.25, 1e-12);
  EXPECT_NEAR(s.x() - 0.44, 0.4 * (1.6 - 0.44), 1e-12);
  EXPECT_NEAR(s.y(), 0.2 + (0.05 - 0.22), 1e-12);
  // from the torso's distance: a hand already held out does not pull the OTP towards the robot
  p.distance_from = OtpDistanceFrom::kTorso;
  EXPECT_NEAR(static_otp(r, hand, wrist, torso, p).x() - 0.44, 0.4 * (1.75 - 0.44), 1e-12);
  EXPECT_NEAR(static_otp(r, Vec3(1.2, 0.2, 0.9), wrist, torso, p).x() - 0.44, 0.4 * (1.75 - 0.44), 1e-12);
  // the receiver may stand anywhere, facing anywhere
  const ReceiverFrame turned{Vec3(2.0, -1.0, 0.0), kPi / 2};  // facing +y
  const Vec3 h2 = turned.origin + Vec3(-0.2, 1.16, 0.9), w2 = turned.origin + Vec3(-0.22, 1.18, 0.95),
             t2 = turned.origin + Vec3(-0.05, 1.31, 1.25);
  p.distance_from = OtpDistanceFrom::kHand;
  const Vec3 s2 = static_otp(turned, h2, w2, t2, p);
  EXPECT_NEAR((s2 - turned.origin).dot(turned.forward()), 0.4 * 1.16, 1e-12);
}

TEST(OtpPrediction, AStaticOtpStaysOutsideTheReceiversIntimateSpace) {
  const ReceiverFrame r = robot();
  OtpParams p;
  p.distance_factor = 0.44;
  p.min_distance = 0.5;
  p.arm_reach = 0.0;  // the far bound: below
  const Vec3 wrist(1.5, 0.2, 1.0);
  // far enough away: the share of the torso's distance
  const Vec3 far_torso(0.44 + 1.4, 0.05, 1.25);
  EXPECT_NEAR(static_otp(r, Vec3(1.6, 0.2, 0.9), wrist, far_torso, p).x() - 0.44, 0.44 * 1.4, 1e-12);
  // standing close (0.9 m): not at 0.40 m from the receiver but at its limit; sideways and height unchanged
  const Vec3 close_torso(0.44 + 0.9, 0.05, 1.25);
  const Vec3 s = static_otp(r, Vec3(1.2, 0.2, 0.9), wrist, close_torso, p);
  EXPECT_NEAR(s.x() - 0.44, 0.5, 1e-12);
  p.min_distance = 0.0;
  const Vec3 thesis = static_otp(r, Vec3(1.2, 0.2, 0.9), wrist, close_torso, p);
  EXPECT_NEAR(thesis.x() - 0.44, 0.44 * 0.9, 1e-12);
  EXPECT_NEAR(thesis.y(), s.y(), 1e-12);
  EXPECT_NEAR(thesis.z(), s.z(), 1e-12);
  // and one who stops far off cannot hold it out at the share: at most an arm's length and a lean
  // in front of the own torso. 1.8 m away, 0.44 of it would be 1.01 m in front of the person
  p.min_distance = 0.5;
  p.arm_reach = 0.75;
  const Vec3 very_far_torso(0.44 + 1.8, 0.05, 1.25);
  EXPECT_NEAR(static_otp(r, Vec3(1.6, 0.2, 0.9), wrist, very_far_torso, p).x() - 0.44, 1.8 - 0.75, 1e-12);
  const Vec3 usual_torso(0.44 + 1.3, 0.05, 1.25);  // the share: 0.73 m in front of the person
  EXPECT_NEAR(static_otp(r, Vec3(1.6, 0.2, 0.9), wrist, usual_torso, p).x() - 0.44, 0.44 * 1.3, 1e-12);
  p.arm_reach = 0.0;  // eq 8.2's share however far
  EXPECT_NEAR(static_otp(r, Vec3(1.6, 0.2, 0.9), wrist, very_far_torso, p).x() - 0.44, 0.44 * 1.8, 1e-12);
}

// A person standing far off leans into the reach: the torso keypoint comes 0.1 m forward, but the
// person does not hand over further in front of where they stand. The static OTP's distance comes
// from the person track on the floor; the torso stands in where there is none.
TEST(OtpPrediction, ALeanDoesNotBringTheStaticOtpForward) {
  const ReceiverFrame r = robot();
  OtpParams p;  // distance_from: body, arm_reach 0.8 m
  const double d = 1.6;  // 0.44 of it would be 0.9 m in front of the person: the arm's bound holds it
  const Vec3 floor(0.44 + d, 0.05, 0.0), upright(0.44 + d, 0.05, 1.25), leaning(0.44 + d - 0.1, 0.05, 1.22);
  const Vec3 hand(0.44 + d - 0.2, 0.2, 0.9), wrist(0.44 + d - 0.18, 0.2, 0.95);
  const double expected = d - p.arm_reach;
  EXPECT_NEAR(static_otp(r, hand, wrist, leaning, p, floor).x() - 0.44, expected, 1e-12);
  EXPECT_NEAR(static_otp(r, hand, wrist, upright, p).x() - 0.44, expected, 1e-12) << "no track: the torso";
  EXPECT_NEAR(static_otp(r, hand, wrist, leaning, p).x() - 0.44, expected - 0.1, 1e-12) << "the lean, without";
  p.distance_from = OtpDistanceFrom::kTorso;
  EXPECT_NEAR(static_otp(r, hand, wrist, leaning, p, floor).x() - 0.44, expected - 0.1, 1e-12);
  // nearer, the share: a lean moves a share of the torso's distance by 0.044 m
  p.distance_from = OtpDistanceFrom::kBody;
  const Vec3 near_floor(0.44 + 1.3, 0.05, 0.0), near_leaning(0.44 + 1.2, 0.05, 1.22);
  EXPECT_NEAR(static_otp(r, hand, wrist, near_leaning, p, near_floor).x() - 0.44, 0.44 * 1.3, 1e-12);
  EXPECT_NEAR(static_otp(r, hand, wrist, near_leaning, p).x() - 0.44, 0.44 * 1.2, 1e-12);

  // through the predictor: the floor position as it was at the time the static OTP is taken for
  auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
  pred->set_receiver(r);
  pred->set_body(0.0, wrist, leaning);
  pred->set_floor_position(0.0, floor);
  pred->set_floor_position(0.5, floor - Vec3(0.3, 0, 0));  // the person steps in later
  pred->initiate(0.0);
  EXPECT_NEAR(pred->update(0.1, hand).static_otp->x() - 0.44, expected, 1e-9);
  EXPECT_NEAR(pred->update(0.6, hand).static_otp->x() - 0.44, 0.44 * (d - 0.3), 1e-9);

  // WalkingVelocity gives that position: the mean of a standing person's noisy track
  WalkingVelocity walking(0.6, 0.2);
  EXPECT_FALSE(walking.position());
  Rng rng(5);
  for (int k = 0; k < 7; ++k) walking.add(k * 0.1, floor + Vec3(rng.normal(0, 0.03), rng.normal(0, 0.03), 0.0));
  ASSERT_TRUE(walking.position());
  EXPECT_LT((*walking.position() - Vec3(floor.x(), floor.y(), 0.0)).norm(), 0.05);
  // and of a walking one, where it is now (not where it was on average)
  WalkingVelocity walk(0.6, 0.2);
  for (int k = 0; k <= 6; ++k) walk.add(k * 0.1, Vec3(3.0 - 1.0 * k * 0.1, 0.0, 0.0));
  EXPECT_NEAR(walk.position()->x(), 2.4, 1e-9);
}

// The tracker locked onto something else (the other hand): the wrist keypoint stands in for the
// hand in eq 8.2 while the handover waits for the reach, and in the static OTP fixed at the onset.
TEST(OtpPrediction, AHandFarFromItsWristKeypointIsNotTrustedForTheStaticOtp) {
  const ReceiverFrame r = robot();
  OtpParams p;
  p.hand_wrist_gap = 0.25;
  const Vec3 wrist(1.55, 0.2, 0.85), torso(1.75, 0.05, 1.25);
  const auto static_seen = [&](const Vec3& hand) {
    auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
    pred->set_receiver(r);
    pred->set_body(0.0, wrist, torso);
    pred->initiate(0.0);
    std::optional<Vec3> s;
    for (int k = 0; k < 10; ++k) s = pred->update(k / 30.0, hand).static_otp;
    return *s;
  };
  const Vec3 other_hand(1.5, -0.25, 1.2);  // 0.6 m from the wrist
  EXPECT_LT((static_seen(other_hand) - static_otp(r, wrist, wrist, torso, p)).norm(), 1e-9);
  const Vec3 hand(1.6, 0.22, 0.83);  // next to its wrist: the hand, as eq 8.2 has it
  EXPECT_LT((static_seen(hand) - static_otp(r, hand, wrist, torso, p)).norm(), 1e-9);
  EXPECT_GT((static_otp(r, hand, wrist, torso, p) - static_otp(r, wrist, wrist, torso, p)).norm(), 0.01);
  p.hand_wrist_gap = 0.0;  // never: the tracked hand whatever the keypoints say
  EXPECT_LT((static_seen(other_hand) - static_otp(r, other_hand, wrist, torso, p)).norm(), 1e-9);
  EXPECT_GT(std::abs(static_seen(other_hand).y() - static_otp(r, wrist, wrist, torso, p).y()), 0.2);
}

TEST(OtpPrediction, RecoversTheEndPointOfAnIdealReachWithinAMillimetre) {
  const IdealReach r;
  auto pred = make_otp_predictor(OtpMethod::kIntegrated, ideal_params(r));
  pred->set_receiver(robot());
  int checked = 0;
  for (int k = 0; k <= 90; ++k) {
    const double t = k / r.rate;
    const OtpPrediction o = pred->update(t, r.at(t));
    const double tau = (t - r.t0) / r.duration;
    if (tau >= 0.5 && tau <= 1.0 && o.dynamic_otp) {
      EXPECT_LT((*o.dynamic_otp - r.b).norm(), 1e-3) << "tau " << tau;
      ++checked;
    }
  }
  EXPECT_GT(checked, 15);
}

TEST(OtpPrediction, EndTimeUpdatesLandOnTheRightTimes) {
  for (double duration : {0.8, 1.0, 1.6}) {
    IdealReach r;
    r.duration = duration;
    r.rate = 90.0;
    OtpParams p = ideal_params(r);
    p.default_duration = 1.24;  // the guess, wrong on purpose
    p.update_at_speed_peak = true;
    p.update_at_acceleration_peaks = true;
    p.window = 9;
    p.model_fit = false;  // the extrema alone
    auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
    pred->set_receiver(robot());
    int seen = 0;
    for (int k = 0; k <= static_cast<int>((r.t0 + duration + 0.3) * r.rate); ++k) {
      const double t = k / r.rate;
      const OtpPrediction o = pred->update(t, r.at(t));
      if (!o.t_end || o.end_time_updates == seen) continue;
      seen = o.end_time_updates;
      // each update moves the end time onto the reach's true end
      EXPECT_NEAR(*o.t_end, r.t0 + duration, 0.02 * duration) << "duration " << duration << " updates " << seen;
    }
    EXPECT_EQ(seen, 7) << "acceleration peak, speed peak and deceleration peak all seen (duration " << duration << ")";
  }
}

TEST(OtpPrediction, ModelFitFindsTheEndTimeOnNoisyData) {
  for (double duration : {0.9, 1.24, 1.6}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      IdealReach r;
      r.duration = duration;
      Rng rng(seed);
      OtpParams p;  // default guess 1.24 s; tracker-like noise of 4 mm
      auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
      pred->set_receiver(robot());
      OtpPrediction o;
      const double until = r.t0 + 0.65 * duration;
      for (int k = 0; k / r.rate <= until; ++k) {
        const double t = k / r.rate;
        o = pred->update(t, r.at(t) + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.004);
      }
      ASSERT_TRUE(o.t_end) << duration << " seed " << seed;
      EXPECT_TRUE(o.end_time_updates & 8) << "the model fit ran";
      EXPECT_NEAR(*o.t_end, r.t0 + duration, 0.08 * duration) << duration << " seed " << seed;
      ASSERT_TRUE(o.dynamic_otp);
      const Vec3 end = o.dynamic_otp.value_or(Vec3::Constant(1e9));
      EXPECT_LT((end - r.b).norm(), 0.05) << duration << " seed " << seed;
    }
  }
}

TEST(OtpPrediction, StagesGoFixedBlendedLocked) {
  const IdealReach r;
  auto pred = make_otp_predictor(OtpMethod::kIntegrated, OtpParams{});
  pred->set_receiver(robot());
  std::vector<OtpStage> order;
  for (int k = 0; k <= 100; ++k) {
    const double t = k / r.rate;
    const OtpPrediction o = pred->update(t, r.at(t));
    if (o.stage != OtpStage::kNone && (order.empty() || order.back() != o.stage)) order.push_back(o.stage);
  }
  EXPECT_EQ(order, (std::vector<OtpStage>{OtpStage::kFixed, OtpStage::kBlended, OtpStage::kLocked}));
}

// fusion: prior. A slow reach (1.6 s, the guess 1.24 s) to where the static OTP says, and one to a
// point 0.15 m nearer the robot. Early in the reach its samples fit a short reach to a near end as well as
// a long one to a far end; the prior picks between them, so where the reach ends at the static OTP
// the integrated OTP stays much nearer it than the blend with the samples' own timing does. Where it
// ends elsewhere, the samples overrule the prior before the end. The dynamic OTP (eq 8.8) is the
// samples' alone in either fusion.
TEST(OtpPrediction, ThePriorPicksTheReachTheStaticOtpExpects) {
  IdealReach r;
  r.duration = 1.6;
  const auto run = [&](OtpFusion fusion, double* mid_error, double* end_error, std::vector<Vec3>* dynamic) {
    OtpParams p;
    p.fusion = fusion;
    auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
    pred->set_receiver(robot());
    pred->initiate(0.0);
    Rng rng(7);
    *mid_error = 0;
    for (int k = 0; k <= 90; ++k) {
      const double t = k / r.rate, tau = (t - r.t0) / r.duration;
      const OtpPrediction o = pred->update(t, r.at(t) + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.004);
      if (!o.integrated_otp) continue;
      const double e = (*o.integrated_otp - r.b).norm();
      if (tau >= 0.25 && tau <= 0.6) *mid_error = std::max(*mid_error, e);
      *end_error = e;
      if (o.dynamic_otp) dynamic->push_back(*o.dynamic_otp);
    }
  };
  // where the static OTP of this start lies (the predictor's stand-in body: no keypoints)
  OtpParams p;
  auto probe = make_otp_predictor(OtpMethod::kIntegrated, p);
  probe->set_receiver(robot());
  probe->initiate(0.0);
  const Vec3 s = probe->update(0.0, r.a).static_otp.value_or(Vec3::Zero());
  ASSERT_GT((s - r.a).norm(), 0.3);

  r.b = s;
  double mid_prior = 0, end_prior = 0, mid_blend = 0, end_blend = 0;
  std::vector<Vec3> dyn_prior, dyn_blend;
  run(OtpFusion::kPrior, &mid_prior, &end_prior, &dyn_prior);
  run(OtpFusion::kBlend, &mid_blend, &end_blend, &dyn_blend);
  EXPECT_GT(mid_blend, 0.05) << "the samples' own timing is wrong early on";
  EXPECT_LT(mid_prior, 0.5 * mid_blend) << "the prior's is not";
  EXPECT_LT(end_prior, 0.02);
  ASSERT_EQ(dyn_prior.size(), dyn_blend.size());
  for (std::size_t i = 0; i < dyn_prior.size(); ++i) EXPECT_LT((dyn_prior[i] - dyn_blend[i]).norm(), 1e-12);

  r.b = s + Vec3(-0.15, 0.0, 0.0);  // 0.15 m nearer the robot than the prior
  run(OtpFusion::kPrior, &mid_prior, &end_prior, &dyn_prior);
  EXPECT_LT(end_prior, 0.02) << "the samples overrule a wrong prior by the end";
}

// A reach whose speed peak comes late (the hand dawdles, then hurries): the end-time updates come
// too early and eq 8.8 throws the dynamic OTP far past the end. Where it is furthest from the static
// OTP, the trust radius keeps the blend much nearer the static one; both runs end on the hand.
TEST(OtpPrediction, AWildDynamicOtpWeighsLessInTheBlend) {
  IdealReach r;
  const auto travel = [&](double t) {  // a skewed profile: the speed peak at 68 % of the time
    const double tau = std::clamp((t - r.t0) / r.duration, 0.0, 1.0);
    return r.a + (r.b - r.a) * min_jerk_profile(std::pow(tau, 1.6));
  };
  struct Step {
    double gap = 0;     // dynamic to static OTP, while blending
    double pulled = 0;  // integrated to static OTP
  };
  const auto run = [&](double radius, double* last) {
    OtpParams p;
    p.fusion = OtpFusion::kBlend;  // the static OTP in the blend, as eq 8.9 has it
    p.trust_radius = radius;
    auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
    pred->set_receiver(robot());
    pred->initiate(0.0);
    std::vector<Step> steps;
    for (int k = 0; k <= 90; ++k) {
      const double t = k / r.rate;
      const OtpPrediction o = pred->update(t, travel(t));
      Step s;
      if (o.stage == OtpStage::kBlended && o.dynamic_otp && o.static_otp && o.integrated_otp)
        s = {(*o.dynamic_otp - *o.static_otp).norm(), (*o.integrated_otp - *o.static_otp).norm()};
      steps.push_back(s);
      if (o.integrated_otp) *last = (*o.integrated_otp - r.b).norm();
    }
    return steps;
  };
  double last_off = 1e9, last_on = 1e9;
  const auto off = run(0.0, &last_off), on = run(0.25, &last_on);
  const auto widest = std::max_element(off.begin(), off.end(), [](const Step& a, const Step& b) { return a.gap < b.gap; });
  const auto k = static_cast<std::size_t>(widest - off.begin());
  ASSERT_GT(off[k].gap, 0.5) << "the dynamic OTP does go wild";
  ASSERT_NEAR(on[k].gap, off[k].gap, 1e-9) << "the observer is the same";
  EXPECT_GT(off[k].pulled, 0.05) << "and pulls the thesis's blend with it";
  EXPECT_LT(on[k].pulled, 0.5 * off[k].pulled) << "trusted less, it pulls the blend less";
  EXPECT_LT(last_off, 0.03);
  EXPECT_LT(last_on, 0.03);
}

TEST(OtpPrediction, StaysFiniteWithNoisyJitteryDroppedSamples) {
  const IdealReach r;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    auto pred = make_otp_predictor(OtpMethod::kIntegrated, OtpParams{});
    pred->set_receiver(robot());
    double last_error = 1e9;
    bool any = false;
    for (int k = 0; k <= 90; ++k) {
      if (rng.chance(0.3)) continue;  // dropped frames
      const double t = k / r.rate + rng.uniform(-0.004, 0.004);
      const Vec3 h = r.at(t) + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.006;
      const OtpPrediction o = pred->update(t, h);
      for (const auto& x : {o.static_otp, o.dynamic_otp, o.integrated_otp})
        if (x) {
          ASSERT_TRUE(x->allFinite()) << seed << " t " << t;
        }
      ASSERT_TRUE(std::isfinite(o.confidence));
      if (o.integrated_otp && o.reaching) {
        any = true;
        last_error = (*o.integrated_otp - r.b).norm();
        // never wild: within the reach's own scale
        EXPECT_LT((*o.integrated_otp - r.b).norm(), 0.6) << seed << " t " << t;
      }
    }
    EXPECT_TRUE(any) << seed;
    EXPECT_LT(last_error, 0.03) << seed;
  }
}

TEST(OtpPrediction, WalkingAloneIsNoReach) {
  OtpParams p;
  auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
  pred->set_receiver(robot());
  pred->set_body_velocity(Vec3(-1.0, 0, 0));  // the person walks towards the robot
  for (int k = 0; k < 60; ++k) {
    const double t = k / 30.0;
    const OtpPrediction o = pred->update(t, Vec3(3.0 - t, 0.2, 0.85));  // the hand moves with the body
    EXPECT_FALSE(o.reaching) << t;
  }
}

TEST(OtpPrediction, TrackingThatBeginsMidReachStillFindsALongReach) {
  const IdealReach r;  // 0.63 m reach
  auto pred = make_otp_predictor(OtpMethod::kIntegrated, OtpParams{});
  pred->set_receiver(robot());
  bool reaching = false;
  for (int k = 0; k <= 90; ++k) {
    const double t = k / r.rate;
    if (t < r.t0 + 0.15 * r.duration) continue;  // the hand is first seen already moving
    reaching = pred->update(t, r.at(t)).reaching || reaching;
  }
  EXPECT_TRUE(reaching);
  // a short motion first seen while moving (the end of a walk in, an arm swing) is no reach
  IdealReach small;
  small.b = small.a + Vec3(-0.06, 0, 0);
  auto other = make_otp_predictor(OtpMethod::kIntegrated, OtpParams{});
  other->set_receiver(robot());
  for (int k = 0; k <= 90; ++k) {
    const double t = k / small.rate;
    if (t < small.t0 + 0.3 * small.duration) continue;
    EXPECT_FALSE(other->update(t, small.at(t)).reaching) << t;
  }
}

TEST(WalkingVelocity, StandingStillReadsZeroWalkingReadsItsSpeed) {
  // a laser person track as the simulator's: positions noisy by 0.03 m at 10 Hz
  Rng rng(3);
  WalkingVelocity walking(0.6, 0.2);
  Vec3 differenced = Vec3::Zero(), last = Vec3::Zero();
  int moving = 0, differenced_moving = 0, n = 0;
  for (int k = 0; k < 600; ++k) {
    const double t = k / 10.0;
    const Vec3 p(1.5 + 0.03 * rng.normal(), 0.2 + 0.03 * rng.normal(), 0.0);
    walking.add(t, p);
    if (k > 0) differenced = 0.5 * differenced + 0.5 * (p - last) / 0.1;  // a smoothed difference
    last = p;
    if (k < 7) continue;
    ++n;
    moving += walking.velocity().norm() > 0.0;
    differenced_moving += differenced.norm() > 0.2;
  }
  EXPECT_LE(moving, n / 100);            // standing reads as standing
  EXPECT_GE(differenced_moving, n / 2);  // what a differenced track would have claimed
  // walking towards the robot at 0.8 m/s
  WalkingVelocity walk(0.6, 0.2);
  for (int k = 0; k < 40; ++k) {
    const double t = k / 10.0;
    walk.add(t, Vec3(3.0 - 0.8 * t + 0.03 * rng.normal(), 0.2 + 0.03 * rng.normal(), 1.0));
    if (k >= 7) {
      EXPECT_NEAR(walk.velocity().x(), -0.8, 0.2) << t;
      EXPECT_EQ(walk.velocity().z(), 0.0);
    }
  }
  walk.add(1.0, Vec3(9, 9, 9));  // older: ignored
  EXPECT_NEAR(walk.velocity().x(), -0.8, 0.2);
}

TEST(OtpPrediction, AStillHandBesideANoisyPersonTrackIsNoReach) {
  // the giver stands holding the object out; the tracked hand jitters, the person track is noisy
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    const OtpParams p;
    auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
    pred->set_receiver(robot());
    pred->initiate(0.0);
    WalkingVelocity walking(p.body_velocity_window, p.body_min_speed);
    for (int k = 0; k < 300; ++k) {
      const double t = k / 30.0;
      if (k % 3 == 0) {
        walking.add(t, Vec3(1.75 + 0.03 * rng.normal(), 0.2 + 0.03 * rng.normal(), 0.0));
        pred->set_body_velocity(walking.velocity());
      }
      const Vec3 hand = Vec3(1.3, 0.2, 1.05) + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.004 +
                        Vec3(0, 0, rng.chance(0.3) ? 0.02 : 0.0);  // the tracker toggles between two clusters
      EXPECT_FALSE(pred->update(t, hand).reaching) << "seed " << seed << " t " << t;
    }
  }
}

TEST(OtpPrediction, TheLockWaitsForTheHandToSlowDown) {
  // the end time is wrong (the reach takes 1.24 s, the predictor assumes 0.6 s and never updates it):
  // locking at lock_tau of the assumed duration would pin the OTP on a hand 40 % of the way
  const IdealReach r;
  OtpParams p = ideal_params(r);
  p.default_duration = 0.6;
  p.model_fit = false;
  auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
  pred->set_receiver(robot());
  std::optional<double> locked_tau;
  for (int k = 0; k <= 120 && !locked_tau; ++k) {
    const double t = k / r.rate;
    const OtpPrediction o = pred->update(t, r.at(t));
    if (o.stage == OtpStage::kLocked) locked_tau = (t - r.t0) / r.duration;
  }
  ASSERT_TRUE(locked_tau);
  // the minimum-jerk speed is 16 tau^2 (1 - tau)^2 of its peak: below lock_speed_share after
  const double slow = 0.5 * (1.0 + std::sqrt(1.0 - std::sqrt(p.lock_speed_share)));  // 0.80 for 0.4
  EXPECT_GE(*locked_tau, slow - 0.03);
  EXPECT_LE(*locked_tau, slow + 0.12);  // the speed is the centre of a 7-sample fit: it lags
}

// A taker's empty hand leaves the thigh, and the tracker stays on the leg for the first 40 % of the
// reach (the keypoints restart it ~0.35 s later); just before, it slid 4 cm down the leg. The model
// fit then explained the few samples as a short reach already over: start and end 0.5 s apart, both
// before the hand was even seen to move, and the integrated OTP locked to a hand a third of the way
// (eval-otp, seed 1, trial 135). A reach has not ended while the hand is seen moving along it
// (end_after_motion). And the tracker's catch-up, a 0.17 m step in one frame, is no peak speed of
// the hand's (jump_speed): against it, the hand seemed to have slowed at once, and the OTP locked
// at tau 0.63-0.71.
TEST(OtpPrediction, AHandTheTrackerFollowsLateDoesNotEndTheReachEarly) {
  IdealReach r;
  r.a = Vec3(1.45, 0.2, 0.75);  // a taker: from the thigh, up and forward
  r.b = Vec3(1.0, 0.1, 1.0);
  r.duration = 1.37;
  const OtpParams p;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed);
    auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
    pred->set_receiver(robot());
    pred->initiate(0.0);
    std::optional<double> locked_tau;
    bool ended_early = false;
    for (int k = 0; k <= 120; ++k) {
      const double t = k / r.rate, tau = (t - r.t0) / r.duration;
      Vec3 seen = r.at(t);
      if (tau < 0.4) seen = r.a + Vec3(0.0, 0.0, tau > -0.1 ? -0.04 * std::min(1.0, (tau + 0.1) / 0.1) : 0.0);
      const OtpPrediction o = pred->update(t, seen + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.006);
      if (o.stage == OtpStage::kLocked && !locked_tau) locked_tau = tau;
      // from tau 0.45 to 0.75 the hand moves at 0.8-1.3 times its mean speed, and is tracked
      if (o.reaching && tau > 0.45 && tau < 0.75 && o.t_end && *o.t_end < t) ended_early = true;
    }
    EXPECT_FALSE(ended_early) << "seed " << seed << ": the predicted end before the newest sample";
    ASSERT_TRUE(locked_tau) << seed;
    // once slower than lock_speed_share of its peak (tau 0.80), not of the catch-up's 5 m/s step
    const double slow = 0.5 * (1.0 + std::sqrt(1.0 - std::sqrt(p.lock_speed_share)));
    EXPECT_GE(*locked_tau, slow - 0.05) << "seed " << seed << ": locked to a hand still on its way";
  }
}

// A taker's hand leaves the thigh while the tracker sits on the shoulder above it, 0.45 m up; at a
// third of the reach it jumps onto the hand. The step down and forward (0.5 m in one frame) looked
// like a reach setting off from the shoulder: the onset was found in it and dated back into the
// shoulder's samples, the fits explained both objects' samples as one reach, and the integrated
// OTP was drawn 0.13-0.45 m off (eval-otp seed 1 trials 56, 77, 79; seeds 500- 57, 76). Before the
// onset, a jump discards what was tracked until then (jump_restarts_onset).
TEST(OtpPrediction, AJumpOntoTheHandBeforeTheOnsetIsNoReachFromWhereTheTrackerWas) {
  IdealReach r;
  r.a = Vec3(1.45, 0.2, 0.75);  // from the thigh, up and forward
  r.b = Vec3(1.0, 0.1, 1.0);
  r.duration = 1.37;
  const Vec3 shoulder = r.a + Vec3(0.08, 0.0, 0.45);
  const double jump_tau = 0.33;
  const auto run = [&](bool restart, std::uint64_t seed, double* worst_start, double* worst_box) {
    OtpParams p;
    p.jump_restarts_onset = restart;
    Rng rng(seed);
    auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
    pred->set_receiver(robot());
    pred->set_body(0.0, r.a, Vec3(1.75, 0.12, 1.3));
    pred->initiate(0.0);
    *worst_start = *worst_box = 0.0;
    for (int k = 0; k <= 120; ++k) {
      const double t = k / r.rate, tau = (t - r.t0) / r.duration;
      const Vec3 seen = (tau < jump_tau ? shoulder : r.at(t)) + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.006;
      const OtpPrediction o = pred->update(t, seen);
      if (o.onset_point) *worst_start = std::max(*worst_start, (*o.onset_point - r.a).norm());
      // how far outside the coarse box around the end (0.2 x 0.35 x 0.35 m, here axis-aligned)
      if (o.integrated_otp && tau >= 0.0 && tau <= 1.0) {
        const Vec3 e = (*o.integrated_otp - r.b).cwiseAbs() - Vec3(0.1, 0.175, 0.175);
        *worst_box = std::max(*worst_box, e.maxCoeff());
      }
    }
  };
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    double start = 0, box = 0, old_start = 0, old_box = 0;
    run(true, seed, &start, &box);
    run(false, seed, &old_start, &old_box);
    // the reach starts on the hand's path (its first samples are a third of the way along) and the
    // OTP stays inside the box; without the rule the start is the shoulder and the OTP leaves it
    EXPECT_LT(start, 0.2) << "seed " << seed;
    EXPECT_LE(box, 0.0) << "seed " << seed << ": outside the coarse box by " << box << " m";
    EXPECT_GT(old_start, 0.3) << "seed " << seed << ": the scenario no longer shows the false onset";
    EXPECT_GT(old_box, 0.05) << "seed " << seed;
  }
}

TEST(OtpPrediction, TheReachStartStaysNearTheTruthOnNoisyData) {
  // the start may move by onset_search around its first estimate, never wander off into the noise
  // before the reach, and it converges on the truth
  const IdealReach r;
  const OtpParams p;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    auto pred = make_otp_predictor(OtpMethod::kIntegrated, p);
    pred->set_receiver(robot());
    std::optional<Seconds> last;
    for (int k = 0; k <= 90; ++k) {
      const double t = k / r.rate;
      // the tracker sags 6 cm onto the forearm for a moment before the reach
      const Vec3 sag = t > r.t0 - 0.4 && t < r.t0 - 0.2 ? Vec3(0, 0, -0.06) : Vec3::Zero();
      const OtpPrediction o = pred->update(t, r.at(t) + sag + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.006);
      if (o.onset_time) {
        // a first estimate may reach back to the rest before the sag (0.4 s) less onset_search
        EXPECT_NEAR(*o.onset_time, r.t0, 0.4 + p.onset_search) << "seed " << seed << " t " << t;
        last = o.onset_time;
      }
    }
    ASSERT_TRUE(last) << seed;
    EXPECT_NEAR(*last, r.t0, 0.05) << seed;
  }
}

TEST(OtpPrediction, BaselinesBehindTheSameInterface) {
  const IdealReach r;
  auto hand = make_otp_predictor(OtpMethod::kCurrentHand, OtpParams{});
  auto cv = make_otp_predictor(OtpMethod::kConstantVelocity, OtpParams{});
  for (auto* p : {hand.get(), cv.get()}) p->set_receiver(robot());
  for (int k = 0; k <= 60; ++k) {
    const double t = k / r.rate;
    const OtpPrediction a = hand->update(t, r.at(t));
    const OtpPrediction b = cv->update(t, r.at(t));
    ASSERT_TRUE(a.integrated_otp);
    EXPECT_EQ(*a.integrated_otp, r.at(t));
    if (b.reaching && t > r.t0 + 0.2 && t < r.t0 + r.duration - 0.1) {
      // constant velocity to the nominal end: ahead of the hand, along the motion (it overshoots
      // around the speed peak: that is the baseline's weakness)
      EXPECT_GT((*b.integrated_otp - r.at(t)).dot(r.b - r.a), 0.0) << t;
      ASSERT_TRUE(b.t_end);
      EXPECT_NEAR(*b.t_end, r.t0 + r.duration, 0.1);
    }
  }
  EXPECT_EQ(hand->name(), "current_hand");
  EXPECT_EQ(cv->name(), "constant_velocity");
}

}  // namespace
}  // namespace hs
