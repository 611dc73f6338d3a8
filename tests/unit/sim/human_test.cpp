#include "sim_fixture.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace hs {
namespace {

// A person in front of a still robot, holding the object; records the palm while reaching.
struct Reach {
  HumanTruth truth;
  std::vector<double> t, speed;
  Vec3 end_palm;
};

Reach simulate_reach(std::uint64_t seed, const Scenario& s) {
  SimHuman h(Params{}.sim.human, s, 0.2, Rng(seed));
  HumanView view;
  view.robot_torso = Vec3(0.438, 0, 0);
  view.robot_face = Vec3(0.53, 0, 1.56);
  for (auto& rh : view.robot_hands) rh.handover = make_pose(Vec3(0.4, -0.2, 0.6));
  const double dt = 0.002;
  Reach r;
  Vec3 last = Vec3::Zero();
  for (double t = dt; t < 12.0; t += dt) {
    view.object = h.object_in_hand();
    h.step(t, dt, view);
    const Vec3 palm = h.body().palm[static_cast<int>(h.hand())];
    if (h.truth().reach_start >= 0 && (h.truth().reach_end < 0 || t <= h.truth().reach_end + dt)) {
      r.t.push_back(t);
      r.speed.push_back((palm - last).norm() / dt);
    }
    last = palm;
    if (h.truth().reach_end >= 0 && t > h.truth().reach_end + 0.1) {
      r.end_palm = palm;
      break;
    }
  }
  r.truth = h.truth();
  return r;
}

TEST(SimHuman, ReachDurationsFollowTheHumanFigures) {
  Scenario s = test::task(3);  // the person gives and holds it out
  s.persona = PersonaChoice::kNaive;
  std::vector<double> durations, peaks;
  for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
    const Reach r = simulate_reach(seed, s);
    ASSERT_GE(r.truth.reach_end, 0) << seed << " phase " << static_cast<int>(r.truth.phase) << " stop "
                                    << r.truth.stop_time << " start " << r.truth.reach_start;
    durations.push_back(r.truth.reach_end - r.truth.reach_start);
    if (r.speed.size() > 20 && r.truth.stop_time < r.truth.reach_start) {
      const auto peak = std::max_element(r.speed.begin() + 2, r.speed.end()) - r.speed.begin();
      peaks.push_back((r.t[static_cast<std::size_t>(peak)] - r.truth.reach_start) / durations.back());
    }
  }
  const double mean = std::accumulate(durations.begin(), durations.end(), 0.0) / durations.size();
  double var = 0;
  for (double d : durations) var += (d - mean) * (d - mean);
  const double sd = std::sqrt(var / durations.size());
  EXPECT_NEAR(mean, 1.24, 0.03);
  EXPECT_NEAR(sd, 0.28, 0.03);
  // bell-shaped speed, its peak just before half the reach
  ASSERT_GT(peaks.size(), 500u);
  std::sort(peaks.begin(), peaks.end());
  const double median_peak = peaks[peaks.size() / 2];
  EXPECT_GT(median_peak, 0.40);
  EXPECT_LT(median_peak, 0.50);
}

TEST(SimHuman, SpeedProfileIsBellShaped) {
  Scenario s = test::task(3);
  const Reach r = simulate_reach(42, s);
  ASSERT_GT(r.speed.size(), 100u);
  const double peak = *std::max_element(r.speed.begin(), r.speed.end());
  const std::size_t n = r.speed.size();
  EXPECT_LT(r.speed[n / 20], 0.25 * peak);
  EXPECT_LT(r.speed[n - 1 - n / 20], 0.25 * peak);
  EXPECT_GT(r.speed[n / 2], 0.85 * peak);
}

TEST(SimHuman, ApproachStopsAtTheInterpersonalDistanceAndReachesTheOtp) {
  Scenario s = test::task(1);
  std::vector<double> stops;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const Reach r = simulate_reach(seed, s);
    stops.push_back(r.truth.stop_distance);
    EXPECT_LT((r.end_palm - r.truth.planned_otp).norm(), 0.02)
        << seed << " end " << r.end_palm.transpose() << " planned " << r.truth.planned_otp.transpose() << " stop "
        << r.truth.stop_time << " reach " << r.truth.reach_start << ".." << r.truth.reach_end << " style "
        << static_cast<int>(r.truth.style);
    // OTP in front of the giver, towards the receiver, at about elbow height
    const double otp_from_robot = (Vec3(r.truth.planned_otp.x(), r.truth.planned_otp.y(), 0) - Vec3(0.438, 0, 0)).norm();
    EXPECT_LT(otp_from_robot, r.truth.stop_distance) << seed;
    EXPECT_GT(r.truth.planned_otp.z(), 0.75);
    EXPECT_LT(r.truth.planned_otp.z(), 1.3);
  }
  const double mean = std::accumulate(stops.begin(), stops.end(), 0.0) / stops.size();
  EXPECT_NEAR(mean, 1.16, 0.03);
}

// A giver holding the object out; the robot's hand comes out and stops `gap` short of it, towards
// the robot: returns how far the object ends from that hand after `wait` seconds.
double gap_after_waiting(double gap, double meet_distance, double wait, double step_in_after = 1e3) {
  SimHumanParams p = Params{}.sim.human;
  p.meet_distance = meet_distance;
  p.step_in_after = step_in_after;
  const Scenario s = test::task(3);  // visual give: held out, no push
  SimHuman h(p, s, 0.2, Rng(5));
  HumanView view;
  view.robot_torso = Vec3(0.438, 0, 0);
  view.robot_face = Vec3(0.53, 0, 1.56);
  for (auto& rh : view.robot_hands) rh.handover = make_pose(Vec3(0.4, -0.2, 0.6));
  const double dt = 0.002;
  double t = dt;
  for (; t < 12.0 && !(h.truth().reach_end >= 0 && t > h.truth().reach_end + 0.2); t += dt) {
    view.object = h.object_in_hand();
    h.step(t, dt, view);
  }
  // the hand comes out (0.3 s at 0.5 m/s) and stops short of the object, on the robot's side
  const Vec3 object = h.object_in_hand().translation();
  const Vec3 towards_robot = Vec3(view.robot_torso.x() - object.x(), view.robot_torso.y() - object.y(), 0).normalized();
  const Vec3 stop = object + gap * towards_robot;
  for (const double until = t + 0.3; t < until; t += dt) {
    view.robot_hands[0].velocity = Vec3(0.5, 0, 0);
    view.object = h.object_in_hand();
    h.step(t, dt, view);
  }
  view.robot_hands[0].handover = make_pose(stop);
  view.robot_hands[0].velocity = Vec3::Zero();
  for (const double until = t + wait; t < until; t += dt) {
    view.object = h.object_in_hand();
    h.step(t, dt, view);
  }
  return (h.object_in_hand().translation() - stop).norm();
}

TEST(SimHuman, AGiverBringsTheObjectIntoAHandThatStoppedShortOfIt) {
  // people meet a partner's hand that waits (settled_time) close by; not one that is far, which
  // they step towards instead (step_in_after into the transfer)
  EXPECT_LT(gap_after_waiting(0.08, 0.12, 1.5), 0.03);
  EXPECT_GT(gap_after_waiting(0.08, 0.0, 1.5), 0.06) << "with meet_distance 0 the object stays";
  EXPECT_GT(gap_after_waiting(0.2, 0.12, 1.5), 0.15) << "too far to meet";
  const double step_in_after = Params{}.sim.human.step_in_after;
  EXPECT_LT(gap_after_waiting(0.2, 0.12, 3.0, step_in_after), 0.03) << "steps in, then meets it";
  EXPECT_GT(gap_after_waiting(0.2, 0.12, 0.5, step_in_after), 0.15) << "not at once";
}

// An in-motion giver (task 7) and the robot's hand coming towards them: the person steps towards
// it during the reach (early_step), and the body carries the hand along over the step. The hand
// never jumps to the stepped target (it did, by up to the whole step, when the target moved alone),
// nor when it sets off anew from where the step brought it (the retract after giving up). Nor does
// the step take the hand's goal nearer the robot torso than any plan's 0.5 m: it did, to 0.25 m,
// past the robot's coming hand and out of its chest camera's sight.
TEST(SimHuman, AnEarlyPersonsStepCarriesTheHandWithoutAJump) {
  const Scenario s = test::task(7);
  int stepped = 0;
  double nearest_goal = 1e9, nearest_end = 1e9;  // of the steppers: from the robot torso, on the floor
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SimHuman h(Params{}.sim.human, s, 0.2, Rng(seed));
    HumanView view;
    view.robot_torso = Vec3(0.438, 0, 0);
    view.robot_face = Vec3(0.53, 0, 1.56);
    Vec3 robot = Vec3(0.5, -0.2, 0.7);
    const double dt = 0.002;
    Vec3 last = Vec3::Zero(), root_at_reach = Vec3::Zero();
    double fastest = 0.0, travel = 0.0;
    for (double t = dt; t < 40.0; t += dt) {
      // the arm sets off at 1 s and comes at 0.5 m/s until it is 0.75 m out
      const bool moving = t > 1.0 && robot.x() < 1.25;
      const Vec3 v = moving ? Vec3(0.5, 0, 0) : Vec3::Zero();
      robot += v * dt;
      for (auto& rh : view.robot_hands) {
        rh.handover = make_pose(robot);
        rh.velocity = v;
      }
      view.object = h.object_in_hand();
      h.step(t, dt, view);
      const Vec3 palm = h.body().palm[static_cast<int>(h.hand())];
      const HumanTruth& truth = h.truth();
      if (truth.reach_start >= 0 && truth.reach_start < t - dt) {
        if (root_at_reach.isZero()) root_at_reach = h.body().root;
        fastest = std::max(fastest, (palm - last).norm() / dt);
        travel = std::max(travel, (h.body().root - root_at_reach).norm());
      }
      last = palm;
      if (truth.reach_end >= 0 && std::abs(t - truth.reach_end) < dt / 2 && travel > 0.1) {
        nearest_goal = std::min(nearest_goal, (truth.planned_otp - view.robot_torso).head<2>().norm());
        nearest_end = std::min(nearest_end, (palm - view.robot_torso).head<2>().norm());
      }
      if (truth.phase == HumanPhase::kDone) break;  // (nobody takes it: the person gives up, retracts)
    }
    ASSERT_EQ(h.truth().style, TransferStyle::kEarly) << seed;
    if (h.truth().stop_time < 0 || h.truth().reach_start < h.truth().stop_time) continue;  // reached walking
    if (travel > 0.1) ++stepped;
    EXPECT_LT(fastest, 2.5) << "seed " << seed << ": the hand jumped (body travel " << travel << " m)";
  }
  EXPECT_GE(stepped, 25) << "most early givers step towards the coming hand";
  EXPECT_GE(nearest_goal, 0.5 - 1e-6) << "the step took the hand's goal into the robot";
  EXPECT_GE(nearest_end, 0.45) << "the hand came this close to the robot torso at the end of the reach";
}

TEST(SimHuman, PersonasReactLikeTheFirstStudy) {
  // reaction time = reaching for the object minus robot ready (Table 5.2), when the robot leads
  const Params p;
  struct Expect {
    PersonaChoice choice;
    const PersonaParams& figures;
  };
  for (const auto& e : {Expect{PersonaChoice::kNaive, p.sim.human.naive}, Expect{PersonaChoice::kSemi, p.sim.human.semi},
                        Expect{PersonaChoice::kExpert, p.sim.human.expert}}) {
    Scenario s = test::task(2);
    s.initiative = Initiative::kRobot;
    s.persona = e.choice;
    s.transfer = TransferStyle::kHold;
    double sum = 0;
    int negative = 0;
    const int n = 2000;
    for (int seed = 0; seed < n; ++seed) {
      const SimHuman h(p.sim.human, s, 0.2, Rng(static_cast<std::uint64_t>(seed)));
      sum += h.truth().reaction;
      negative += h.truth().reaction < 0;
    }
    // the clamp to [-1.5, 6] s and the early share move the mean a little
    EXPECT_NEAR(sum / n, e.figures.reaction_mean, 0.35) << static_cast<int>(e.choice);
    if (e.choice == PersonaChoice::kExpert) {
      EXPECT_GT(negative, n / 4) << "experts often reach in before the arm stops";
    }
  }
}

TEST(SimHuman, HandednessAndPostureChangeTheBody) {
  Scenario s = test::task(1);
  s.handedness = Handedness::kLeft;
  EXPECT_EQ(SimHuman(Params{}.sim.human, s, 0.2, Rng(1)).hand(), Side::kLeft);
  s.handedness = Handedness::kMix;
  s.left_share = 0.5;
  int left = 0;
  for (int k = 0; k < 400; ++k) left += SimHuman(Params{}.sim.human, s, 0.2, Rng(static_cast<std::uint64_t>(k))).hand() == Side::kLeft;
  EXPECT_NEAR(left, 200, 40);
}

}  // namespace
}  // namespace hs
