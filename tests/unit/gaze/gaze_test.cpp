// The gaze pattern (Table 6.1) and the gaze relay.
#include "hs/gaze/gaze.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hs {
namespace {

using K = GazeTargetKind;

// ---------------------------------------------------------------- the clamped Gaussian, analytically
// Y = clamp(X, a, b), X ~ N(mu, sd): the clamp puts the tails' mass on the bounds.
//   E[Y]   = a Phi(al) + b (1 - Phi(be)) + mu (Phi(be) - Phi(al)) + sd (phi(al) - phi(be))
//   E[Y^2] = a^2 Phi(al) + b^2 (1 - Phi(be)) + (mu^2 + sd^2)(Phi(be) - Phi(al))
//            + 2 mu sd (phi(al) - phi(be)) + sd^2 (al phi(al) - be phi(be))
// with al = (a - mu) / sd, be = (b - mu) / sd.
double pdf(double z) {
  return std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
}
double cdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

struct Moments {
  double mean, sd, at_min;  // at_min: probability of exactly the lower bound
};

Moments clamped_moments(const GazeDurationParams& p) {
  const double al = (p.min - p.mean) / p.sd, be = (p.max - p.mean) / p.sd;
  const double inside = cdf(be) - cdf(al);
  const double m1 = p.min * cdf(al) + p.max * (1 - cdf(be)) + p.mean * inside + p.sd * (pdf(al) - pdf(be));
  const double m2 = p.min * p.min * cdf(al) + p.max * p.max * (1 - cdf(be)) + (p.mean * p.mean + p.sd * p.sd) * inside +
                    2 * p.mean * p.sd * (pdf(al) - pdf(be)) + p.sd * p.sd * (al * pdf(al) - be * pdf(be));
  return {m1, std::sqrt(m2 - m1 * m1), cdf(al)};
}

// The same by numerical integration (Simpson) of the density between the bounds plus the bounds'
// point masses: a check of the closed form above.
Moments clamped_moments_numeric(const GazeDurationParams& p) {
  const int n = 20000;
  const double h = (p.max - p.min) / n;
  double m1 = 0, m2 = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = p.min + i * h;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double f = pdf((x - p.mean) / p.sd) / p.sd;
    m1 += w * x * f;
    m2 += w * x * x * f;
  }
  m1 *= h / 3;
  m2 *= h / 3;
  const double lo = cdf((p.min - p.mean) / p.sd), hi = 1 - cdf((p.max - p.mean) / p.sd);
  m1 += lo * p.min + hi * p.max;
  m2 += lo * p.min * p.min + hi * p.max * p.max;
  return {m1, std::sqrt(m2 - m1 * m1), lo};
}

TEST(GazeDuration, ClosedFormMatchesNumericalIntegration) {
  const GazePatternParams p;
  for (const GazeDurationParams& d : {p.main, p.sub}) {
    const Moments a = clamped_moments(d), n = clamped_moments_numeric(d);
    EXPECT_NEAR(a.mean, n.mean, 1e-9);
    EXPECT_NEAR(a.sd, n.sd, 1e-9);
  }
  // the figures themselves (main 1.40 +- 1.30 in [0.5, 2.5], sub 0.77 +- 0.58 in [0.27, 1.27])
  EXPECT_NEAR(clamped_moments(p.main).mean, 1.4442, 1e-4);
  EXPECT_NEAR(clamped_moments(p.main).sd, 0.7820, 1e-4);
  EXPECT_NEAR(clamped_moments(p.sub).mean, 0.7700, 1e-4);  // symmetric bounds
  EXPECT_NEAR(clamped_moments(p.sub).sd, 0.3785, 1e-4);
}

// 10,000 main gazes and 10,000 glances out of the planner (Transfer: object, glance, object, ...).
TEST(GazePlanner, DurationsMatchTheClampedGaussianOver10000Draws) {
  const GazePatternParams p;
  GazePlanner planner(42);
  std::vector<double> mains, subs;
  Seconds now = 0;
  planner.step(now, GazePhase::kTransfer, GazeRole::kGiver, false, p);
  while (mains.size() < 10000 || subs.size() < 10000) {
    const GazeEntry& e = planner.current();
    // every gaze lasts its draw plus the transition time, never less than its minimum
    const GazeDurationParams& d = e.main ? p.main : p.sub;
    ASSERT_NEAR(e.end - e.start, e.duration + p.transition, 1e-9);
    ASSERT_GE(e.duration, d.min - 1e-12);
    ASSERT_LE(e.duration, d.max + 1e-12);
    (e.main ? mains : subs).push_back(e.duration);
    now = e.end;
    planner.step(now, GazePhase::kTransfer, GazeRole::kGiver, false, p);
  }
  mains.resize(10000);
  subs.resize(10000);
  const auto check = [](const std::vector<double>& x, const GazeDurationParams& d, const char* what) {
    double s = 0, s2 = 0;
    int at_min = 0;
    for (double v : x) {
      s += v;
      s2 += v * v;
      if (v == d.min) ++at_min;
    }
    const double n = static_cast<double>(x.size());
    const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
    const Moments m = clamped_moments(d);
    // 4 standard errors; the sd's standard error is below sd / sqrt(n) for this bounded variable
    EXPECT_NEAR(mean, m.mean, 4 * m.sd / std::sqrt(n)) << what;
    EXPECT_NEAR(sd, m.sd, 4 * m.sd / std::sqrt(n)) << what;
    EXPECT_NEAR(at_min / n, m.at_min, 4 * std::sqrt(m.at_min * (1 - m.at_min) / n)) << what;
    std::printf("[ figures  ] %s gaze: mean %.4f s (expected %.4f), sd %.4f s (expected %.4f), at min %.3f (%.3f)\n",
                what, mean, m.mean, sd, m.sd, at_min / n, m.at_min);
  };
  check(mains, p.main, "main");
  check(subs, p.sub, "sub");
}

TEST(GazePlanner, DeterministicPerSeed) {
  const GazePatternParams p;
  const auto run = [&](std::uint64_t seed) {
    GazePlanner planner(seed);
    std::vector<double> ends;
    for (int k = 0; k < 2000; ++k) {
      const GazePhase phase = k < 1000 ? GazePhase::kApproach : GazePhase::kReach;
      planner.step(0.01 * k, phase, GazeRole::kReceiver, k > 1500, p);
      ends.push_back(planner.current().end + static_cast<double>(planner.current().kind));
    }
    return ends;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

// The sequence of kinds a phase produces, stepped at 100 Hz for `seconds`.
std::vector<GazeEntry> pattern(GazePlanner& planner, Seconds from, Seconds seconds, const GazeContext& c,
                               const GazePatternParams& p = {}) {
  std::vector<GazeEntry> out;
  for (Seconds t = from; t < from + seconds; t += 0.01) {
    planner.step(t, c, p);
    if (out.empty() || out.back().start != planner.current().start) out.push_back(planner.current());
  }
  return out;
}

std::vector<K> kinds(const std::vector<GazeEntry>& entries, bool main_only = false) {
  std::vector<K> out;
  for (const auto& e : entries)
    if (!main_only || e.main) out.push_back(e.kind);
  return out;
}

GazeContext ctx(GazePhase phase, GazeRole role = GazeRole::kGiver, bool otp = false) {
  GazeContext c;
  c.phase = phase;
  c.role = role;
  c.otp_available = otp;
  return c;
}

TEST(GazePlanner, IdleLooksLeftAndRightWithoutGlances) {
  GazePlanner planner(1);
  const auto e = pattern(planner, 0, 20, ctx(GazePhase::kIdle));
  ASSERT_GE(e.size(), 6u);
  for (std::size_t i = 0; i < e.size(); ++i) {
    EXPECT_TRUE(e[i].main);
    EXPECT_EQ(e[i].kind, i % 2 ? K::kLookRight : K::kLookLeft) << i;
  }
}

TEST(GazePlanner, ApproachFaceThenObjectWithHandAndChestGlances) {
  GazePlanner planner(2);
  const auto e = pattern(planner, 0, 30, ctx(GazePhase::kApproach));
  ASSERT_GE(e.size(), 8u);
  const std::vector<K> expected = {K::kPersonFace, K::kPersonRightHand, K::kObject, K::kPersonChest,
                                   K::kObject,     K::kPersonRightHand, K::kObject, K::kPersonChest};
  const auto k = kinds(e);
  EXPECT_EQ(std::vector<K>(k.begin(), k.begin() + 8), expected);
  for (std::size_t i = 0; i < e.size(); ++i) EXPECT_EQ(e[i].main, i % 2 == 0) << i;
}

TEST(GazePlanner, BaseReachGiverAndReceiverOrdersAreReversed) {
  GazeContext giver = ctx(GazePhase::kReach, GazeRole::kGiver);
  GazeContext receiver = ctx(GazePhase::kReach, GazeRole::kReceiver);
  GazePlanner a(5), b(5);
  const auto g = kinds(pattern(a, 0, 40, giver), true);
  const auto r = kinds(pattern(b, 0, 40, receiver), true);
  ASSERT_GE(g.size(), 6u);
  ASSERT_GE(r.size(), 6u);
  const std::vector<K> giver_order = {K::kRobotRightEef, K::kPersonRightHand, K::kPersonFace};
  const std::vector<K> receiver_order = {K::kPersonFace, K::kPersonRightHand, K::kRobotRightEef};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(g[i], giver_order[i % 3]) << i;  // the pattern repeats while the reach lasts
    EXPECT_EQ(r[i], receiver_order[i % 3]) << i;
  }
  // glances: the object only, as long as there is no OTP
  GazePlanner c(5);
  for (const auto& e : pattern(c, 0, 40, giver)) {
    if (!e.main) {
      EXPECT_EQ(e.kind, K::kObject);
    }
  }
  // the arm and the tracked hand decide which EEF / hand
  giver.robot_arm = Side::kLeft;
  giver.person_hand = Side::kLeft;
  GazePlanner d(5);
  const auto left = kinds(pattern(d, 0, 10, giver), true);
  EXPECT_EQ(left[0], K::kRobotLeftEef);
  EXPECT_EQ(left[1], K::kPersonLeftHand);
}

TEST(GazePlanner, OtpIsGlancedAtAsSoonAndAsOftenAsItExists) {
  const GazePatternParams p;
  GazePlanner planner(9);
  GazeContext c = ctx(GazePhase::kReach, GazeRole::kReceiver);
  auto before = pattern(planner, 0, 10, c);
  for (const auto& e : before) EXPECT_NE(e.kind, K::kOtp);
  // the OTP appears: no restart of the pattern, the next glance goes to it, then every second one
  const GazeEntry running = planner.current();
  c.otp_available = true;
  planner.step(10.0, c, p);
  EXPECT_EQ(planner.current().start, running.start) << "an OTP must not restart the pattern";
  const auto after = pattern(planner, 10.0, 40, c);
  std::vector<K> glances;
  for (const auto& e : after)
    if (!e.main && e.start > running.start) glances.push_back(e.kind);
  ASSERT_GE(glances.size(), 6u);
  EXPECT_EQ(glances[0], K::kOtp);
  for (std::size_t i = 0; i < glances.size(); ++i) EXPECT_EQ(glances[i], i % 2 ? K::kObject : K::kOtp) << i;
}

TEST(GazePlanner, ReachDoneTransferRetreatFollowTable61) {
  {
    GazePlanner planner(11);
    const auto k = kinds(pattern(planner, 0, 20, ctx(GazePhase::kReachDone)));
    ASSERT_GE(k.size(), 5u);
    EXPECT_EQ(std::vector<K>(k.begin(), k.begin() + 5),
              (std::vector<K>{K::kPersonFace, K::kPersonRightHand, K::kObject, K::kPersonRightHand, K::kObject}));
  }
  {
    GazePlanner planner(12);
    const auto k = kinds(pattern(planner, 0, 20, ctx(GazePhase::kTransfer)));
    ASSERT_GE(k.size(), 5u);
    EXPECT_EQ(std::vector<K>(k.begin(), k.begin() + 5),
              (std::vector<K>{K::kObject, K::kPersonRightHand, K::kObject, K::kPersonFace, K::kObject}));
  }
  {
    GazePlanner planner(13);
    const auto e = pattern(planner, 0, 20, ctx(GazePhase::kRetreat));
    ASSERT_GE(e.size(), 3u);
    EXPECT_EQ(e[0].kind, K::kRobotRightEef);
    for (std::size_t i = 1; i < e.size(); ++i) {
      EXPECT_EQ(e[i].kind, K::kStraight) << i;
      EXPECT_TRUE(e[i].main);
    }
  }
}

TEST(GazePlanner, PhaseChangeRestartsThePatternAtOnce) {
  const GazePatternParams p;
  GazePlanner planner(21);
  pattern(planner, 0, 3.3, ctx(GazePhase::kApproach));
  EXPECT_EQ(planner.step(3.3, ctx(GazePhase::kReach, GazeRole::kGiver), p), K::kRobotRightEef);
  EXPECT_DOUBLE_EQ(planner.current().start, 3.3);
  EXPECT_TRUE(planner.current().main);
  // a role change restarts too
  EXPECT_EQ(planner.step(3.5, ctx(GazePhase::kReach, GazeRole::kReceiver), p), K::kPersonFace);
  EXPECT_DOUBLE_EQ(planner.current().start, 3.5);
  // the history keeps the finished entries for the Scene, capped
  GazePatternParams small = p;
  small.history = 4;
  pattern(planner, 3.5, 30, ctx(GazePhase::kTransfer), small);
  EXPECT_EQ(planner.history().size(), 4u);
  EXPECT_EQ(planner.history().back().start, planner.current().start);
}

TEST(GazePlanner, GlanceChanceZeroMeansMainGazesOnly) {
  GazePatternParams p;
  p.glance_chance = 0;
  GazePlanner planner(4);
  for (const auto& e : pattern(planner, 0, 30, ctx(GazePhase::kTransfer), p)) EXPECT_TRUE(e.main);
}

// ---------------------------------------------------------------- the relay

Iso3 head_base() {
  return make_pose(Vec3(0.3, 0.1, 1.4), Vec3(0, 0, 0.4));
}

TEST(GazeRelay, ForwardsAMovingTargetWithinOneTick) {
  const GazeRelayParams p;
  const double dt = 0.01;
  const auto hand_at = [](Seconds t) {
    return Vec3(0.6 + 0.3 * std::sin(2 * t), 0.2 * std::cos(3 * t), 1.0 + 0.1 * t);
  };
  // (a) positions every tick: the output is the position of this very tick (lag 0)
  {
    GazeRelay relay;
    GazeTargets targets;
    double worst = 0;
    for (int k = 0; k < 500; ++k) {
      const Seconds t = k * dt;
      targets.set(K::kPersonRightHand, hand_at(t), t);
      const GazeOutput out = relay.step(t, K::kPersonRightHand, targets, head_base(), p);
      ASSERT_EQ(out.kind, K::kPersonRightHand);
      ASSERT_FALSE(out.fallback);
      worst = std::max(worst, (out.point - hand_at(t)).norm());
    }
    EXPECT_LT(worst, 1e-12);
  }
  // (b) a tracker at 30 Hz, the relay at 100 Hz: each new sample is out in the tick it arrives
  {
    GazeRelay relay;
    GazeTargets targets;
    int worst_lag = 0;
    Seconds sample_time = -1;
    int arrived_tick = 0;
    bool delivered = false;
    for (int k = 0; k < 600; ++k) {
      const Seconds t = k * dt;
      const Seconds sample = std::floor(t * 30.0) / 30.0;
      if (sample != sample_time) {
        sample_time = sample;
        arrived_tick = k;
        delivered = false;
        targets.set(K::kPersonFace, hand_at(sample), sample);
      }
      const GazeOutput out = relay.step(t, K::kPersonFace, targets, head_base(), p);
      ASSERT_FALSE(out.fallback);
      if (!delivered && (out.point - hand_at(sample_time)).norm() < 1e-12) {
        worst_lag = std::max(worst_lag, k - arrived_tick);
        delivered = true;
      }
      EXPECT_TRUE(delivered) << "tick " << k << ": the newest sample is not forwarded";
      EXPECT_NEAR(out.age, t - sample_time, 1e-12);
    }
    EXPECT_LE(worst_lag, 1);
    std::printf("[ figures  ] relay forwarding lag: %d ticks behind the sample's arrival\n", worst_lag);
  }
}

TEST(GazeRelay, StaleOrMissingTargetFallsBackToTheNeutralPoint) {
  const GazeRelayParams p;
  const Vec3 neutral = head_base() * p.neutral;
  GazeRelay relay;
  GazeTargets targets;
  // never seen: neutral at once
  GazeOutput out = relay.step(0.0, K::kPersonFace, targets, head_base(), p);
  EXPECT_TRUE(out.fallback);
  EXPECT_EQ(out.kind, K::kPersonFace);
  EXPECT_LT((out.point - neutral).norm(), 1e-12);
  // seen at t = 1.0, then no more updates: kept until 0.5 s old, dropped after
  const Vec3 face(1.2, 0.1, 1.6);
  targets.set(K::kPersonFace, face, 1.0);
  for (double t : {1.0, 1.2, 1.49, 1.5}) {
    out = relay.step(t, K::kPersonFace, targets, head_base(), p);
    EXPECT_FALSE(out.fallback) << t;
    EXPECT_LT((out.point - face).norm(), 1e-12) << t;
  }
  for (double t : {1.51, 2.0, 5.0}) {
    out = relay.step(t, K::kPersonFace, targets, head_base(), p);
    EXPECT_TRUE(out.fallback) << t;
    EXPECT_LT((out.point - neutral).norm(), 1e-12) << t;
  }
  // the neutral point is (2.0, 0, 0.30) m in the head base frame, carried into the world
  EXPECT_LT((neutral - (Vec3(0.3, 0.1, 1.4) + Eigen::AngleAxisd(0.4, Vec3::UnitZ()) * Vec3(2.0, 0, 0.3))).norm(),
            1e-12);
  // a non-finite position counts as missing
  targets.set(K::kObject, Vec3(std::nan(""), 0, 0), 5.0);
  out = relay.step(5.0, K::kObject, targets, head_base(), p);
  EXPECT_TRUE(out.fallback);
}

TEST(GazeRelay, KeepsTheMinimumDurationWhenTheWishChangesQuickly) {
  const GazeRelayParams p;  // 0.5 s
  const double dt = 0.01;
  GazeRelay relay;
  GazeTargets targets;
  std::vector<std::pair<Seconds, K>> switches;
  for (int k = 0; k < 1000; ++k) {
    const Seconds t = k * dt;
    targets.set(K::kPersonFace, Vec3(1.2, 0, 1.6), t);
    targets.set(K::kPersonRightHand, Vec3(0.6, -0.2, 1.0), t);
    targets.set(K::kObject, Vec3(0.5, -0.1, 1.0), t);
    // the behaviour changes its mind every 0.12 s between three targets
    const K wanted = std::array<K, 3>{K::kPersonFace, K::kPersonRightHand, K::kObject}[(k / 12) % 3];
    const GazeOutput out = relay.step(t, wanted, targets, head_base(), p);
    ASSERT_FALSE(out.fallback);
    if (switches.empty() || switches.back().second != out.kind) switches.push_back({t, out.kind});
  }
  ASSERT_GE(switches.size(), 10u);
  double shortest = 1e9;
  for (std::size_t i = 1; i < switches.size(); ++i)
    shortest = std::min(shortest, switches[i].first - switches[i - 1].first);
  EXPECT_GE(shortest, p.min_duration - 1e-9);
  EXPECT_LE(shortest, p.min_duration + 0.12 + 1e-9);  // and it follows the newest wish once allowed
  EXPECT_GT(relay.held_count(), 0);
  std::printf("[ figures  ] relay: shortest gaze %.2f s with the wish changing every 0.12 s (min %.2f s)\n", shortest,
              p.min_duration);
  // a wish that changes back within the hold causes no switch at all
  GazeRelay r2;
  r2.step(0.0, K::kPersonFace, targets, head_base(), p);
  r2.step(0.1, K::kObject, targets, head_base(), p);
  EXPECT_EQ(r2.step(0.2, K::kPersonFace, targets, head_base(), p).since, 0.0);
  EXPECT_EQ(r2.step(0.9, K::kPersonFace, targets, head_base(), p).kind, K::kPersonFace);
}

TEST(GazeRelay, SwitchesAtOnceWhenTheHeldTargetIsGone) {
  const GazeRelayParams p;
  for (const bool hand_fresh : {false, true}) {
    GazeRelay relay;
    GazeTargets targets;
    targets.set(K::kPersonRightHand, Vec3(0.6, -0.2, 1.0), -0.3);
    EXPECT_FALSE(relay.step(0.0, K::kPersonRightHand, targets, head_base(), p).fallback);
    // 0.3 s later (inside the minimum duration) the face is wanted; the hand is 0.6 s old unless
    // it was updated: a lost target is not worth holding, a fresh one is
    if (hand_fresh) targets.set(K::kPersonRightHand, Vec3(0.6, -0.2, 1.0), 0.3);
    targets.set(K::kPersonFace, Vec3(1.2, 0, 1.6), 0.3);
    const GazeOutput out = relay.step(0.3, K::kPersonFace, targets, head_base(), p);
    EXPECT_EQ(out.kind, hand_fresh ? K::kPersonRightHand : K::kPersonFace);
    EXPECT_FALSE(out.fallback);
  }
}

TEST(GazeRelay, SearchingPointsAreTheNeutralPointTurned) {
  const GazeRelayParams p;
  GazeRelay relay;
  const GazeTargets none;
  const Iso3 hb = head_base();
  const Vec3 left = hb.inverse() * relay.step(0, K::kLookLeft, none, hb, p).point;
  EXPECT_NEAR(std::atan2(left.y(), left.x()), p.search_yaw, 1e-12);
  EXPECT_NEAR(left.z(), p.neutral.z(), 1e-12);
  const Vec3 right = hb.inverse() * relay.step(1.0, K::kLookRight, none, hb, p).point;
  EXPECT_NEAR(std::atan2(right.y(), right.x()), -p.search_yaw, 1e-12);
  const GazeOutput straight = relay.step(2.0, K::kStraight, none, hb, p);
  EXPECT_FALSE(straight.fallback);
  EXPECT_LT((straight.point - hb * p.neutral).norm(), 1e-12);
}

}  // namespace
}  // namespace hs
