// The load trigger on a synthetic wrist: a sensor with an offset and noise, turning and moving as
// an arm does, carrying hand and object; a person takes some of the weight, pulls, or only bumps.
#include "hs/common/math.hpp"
#include "hs/common/rng.hpp"
#include "hs/transfer/load_trigger.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace hs {
namespace {

constexpr double kObjectMass = 0.2;
const Vec3 kGravity(0.0, 0.0, -9.81);

// A reach: 0.5 m in 1.5 s, minimum jerk (peak acceleration 1.3 m/s^2), from 0.5 s.
Vec3 reach_position(Seconds t) { return Vec3(0.3 + 0.5 * min_jerk((t - 0.5) / 1.5), -0.2, 0.8); }

// The wrist: its pose over time (position, orientation), what a person does to the object, and
// the sensor's own offset and noise. Fed like the stack: F/T at 1 kHz, joint states at 100 Hz.
struct Wrist {
  Rng rng{7};
  Vec3 offset{0.25, -0.3, 0.2};  // [N] in the sensor frame
  double noise = 0.05;           // [N] 1 sigma per axis
  std::function<Vec3(Seconds)> position = [](Seconds) { return Vec3(0.5, -0.2, 0.8); };
  std::function<Mat3(Seconds)> rotation = [](Seconds t) {
    return Mat3(Eigen::AngleAxisd(0.4 * t, Vec3(0.3, 1.0, 0.2).normalized()));  // turns 23 deg/s
  };
  std::function<Vec3(Seconds)> person = [](Seconds) { return Vec3::Zero(); };  // force on the object

  Vec3 acceleration(Seconds t) const {
    const double h = 1e-3;
    return (position(t + h) - 2.0 * position(t) + position(t - h)) / (h * h);
  }
  Vec3 reading(Seconds t, double hand_mass) {
    const Vec3 load = (hand_mass + kObjectMass) * (kGravity - acceleration(t)) + person(t);
    return rotation(t).transpose() * load + offset + noise * Vec3(rng.normal(), rng.normal(), rng.normal());
  }
};

// Feeds `trigger` from `from` to `until`; returns the largest change seen.
double feed(LoadTrigger& trigger, Wrist& wrist, Seconds from, Seconds until, double hand_mass = 0.55) {
  double largest = 0.0;
  for (long k = std::lround(from * 1000); k < std::lround(until * 1000); ++k) {
    const Seconds t = k / 1000.0;
    if (k % 10 == 0) {
      Iso3 pose = Iso3::Identity();
      pose.linear() = wrist.rotation(t);
      pose.translation() = wrist.position(t);
      trigger.set_sensor(t, pose);
    }
    WrenchSample w;
    w.stamp = t;
    w.force = wrist.reading(t, hand_mass);
    trigger.add_wrench(w);
    largest = std::max(largest, trigger.change());
  }
  return largest;
}

LoadTrigger armed(Wrist& wrist, double at = 0.0) {
  LoadTrigger trigger{LoadTriggerParams{}};
  feed(trigger, wrist, at - 0.1, at);  // poses and samples before the arming
  trigger.rearm(kObjectMass);
  return trigger;
}

TEST(LoadTrigger, TurningWristWithOffsetAndNoiseStaysQuiet) {
  Wrist wrist;
  LoadTrigger trigger = armed(wrist);
  const double largest = feed(trigger, wrist, 0.0, 6.0);  // the sensor turns by 137 degrees
  EXPECT_TRUE(trigger.referenced());
  EXPECT_FALSE(trigger.triggered_at());
  // the weight turns through the sensor's axes by 7 N; the model takes it out
  EXPECT_LT(largest, 0.2);
}

TEST(LoadTrigger, APersonTakingHalfTheWeightTriggersAfterTheHoldTime) {
  Wrist wrist;
  const double weight = kObjectMass * 9.81;
  // from 2 s the person takes the weight over 0.5 s, as a taker's grip does
  wrist.person = [weight](Seconds t) { return Vec3(0, 0, weight * std::clamp((t - 2.0) / 0.5, 0.0, 1.0)); };
  LoadTrigger trigger = armed(wrist);
  feed(trigger, wrist, 0.0, 4.0);
  ASSERT_TRUE(trigger.triggered_at());
  // 1 N of the 1.96 N is reached at 2.255 s, then the low-pass (50 ms) and the hold time (0.2 s)
  EXPECT_GT(*trigger.triggered_at(), 2.255 + 0.2);
  EXPECT_LT(*trigger.triggered_at(), 2.255 + 0.2 + 0.15);
}

TEST(LoadTrigger, AGentlePullTowardsThePersonTriggersToo) {
  Wrist wrist;
  wrist.person = [](Seconds t) { return Vec3(t > 1.5 ? 1.3 : 0.0, 0, 0); };
  LoadTrigger trigger = armed(wrist);
  feed(trigger, wrist, 0.0, 2.5);
  ASSERT_TRUE(trigger.triggered_at());
  EXPECT_NEAR(*trigger.triggered_at(), 1.5 + 0.2, 0.1);
}

TEST(LoadTrigger, ABumpShorterThanTheHoldTimeDoesNot) {
  Wrist wrist;
  wrist.person = [](Seconds t) { return Vec3(0, 3.0 * (t > 1.5 && t < 1.6), 0); };
  LoadTrigger trigger = armed(wrist);
  const double largest = feed(trigger, wrist, 0.0, 2.5);
  EXPECT_GT(largest, 1.0);  // it was seen
  EXPECT_FALSE(trigger.triggered_at());
}

TEST(LoadTrigger, TheArmsInertiaIsModelledAndHardAccelerationsWait) {
  Wrist wrist;
  wrist.position = reach_position;
  LoadTrigger trigger = armed(wrist);
  const double largest = feed(trigger, wrist, 0.0, 3.0);
  EXPECT_FALSE(trigger.triggered_at());
  EXPECT_LT(largest, 0.5);
  // a hand mass 0.3 kg off mis-models the inertia by up to 0.4 N: with a low threshold the reach
  // itself would trigger; the acceleration check keeps it from counting
  const auto run = [&](double max_acceleration) {
    LoadTriggerParams p;
    p.hand_mass = 0.85;
    p.threshold = 0.15;
    p.max_acceleration = max_acceleration;
    Wrist w;
    w.position = wrist.position;
    w.rotation = [](Seconds) { return Mat3(Mat3::Identity()); };
    LoadTrigger t{p};
    feed(t, w, -0.1, 0.0, 0.55);
    t.rearm(kObjectMass);
    feed(t, w, 0.0, 3.0, 0.55);
    return t.triggered_at();
  };
  EXPECT_TRUE(run(20.0));
  EXPECT_FALSE(run(0.3));
}

// An early taker pulls the object from the hand while the arm still decelerates at the end of its
// reach (minimum jerk, peak 1.3 m/s^2): the default limit lets the change count while the reach
// is on (an in-motion handover); the old 0.6 m/s^2 waited until the arm had almost stopped.
TEST(LoadTrigger, APullWhileTheArmStillMovesCountsBeforeItStops) {
  const auto pull_at = [&](double max_acceleration) {
    Wrist wrist;
    wrist.position = reach_position;
    wrist.person = [](Seconds t) { return Vec3(t > 1.4 ? 3.0 : 0.0, 0, 0); };  // a 3 N pull at 60 %
    LoadTriggerParams p;
    p.max_acceleration = max_acceleration;
    LoadTrigger trigger{p};
    feed(trigger, wrist, -0.1, 0.0);
    trigger.rearm(kObjectMass);
    feed(trigger, wrist, 0.0, 3.0);
    return trigger.triggered_at();
  };
  const auto now = pull_at(LoadTriggerParams{}.max_acceleration), before = pull_at(0.6);
  ASSERT_TRUE(now && before);
  EXPECT_LT(*now, 1.85) << "while the arm still moves (it stops at 2.0 s)";
  EXPECT_GT(*before, *now + 0.1);
}

TEST(LoadTrigger, NothingBeforeTheReferenceNorWhenDisarmed) {
  Wrist wrist;
  // held from the start (the wrist still): the reference takes it in; only a change counts
  wrist.person = [](Seconds) { return Vec3(0, 0, 2.0); };
  wrist.rotation = [](Seconds) { return Mat3(Mat3::Identity()); };
  LoadTrigger trigger = armed(wrist);
  feed(trigger, wrist, 0.0, 2.0);
  EXPECT_FALSE(trigger.triggered_at());
  Wrist later;
  later.person = [](Seconds t) { return Vec3(0, 0, t > 1.0 ? 2.0 : 0.0); };
  LoadTrigger off = armed(later);
  off.disarm();
  feed(off, later, 0.0, 2.0);
  EXPECT_FALSE(off.armed());
  EXPECT_FALSE(off.triggered_at());
  LoadTriggerParams disabled;
  disabled.enabled = false;
  LoadTrigger watching{disabled};
  Wrist third;
  third.person = later.person;
  feed(watching, third, -0.1, 0.0);
  watching.rearm(kObjectMass);
  feed(watching, third, 0.0, 2.0);
  EXPECT_GT(watching.change(), 1.5);  // measured
  EXPECT_FALSE(watching.triggered_at());  // but not acted on
}

}  // namespace
}  // namespace hs
