#include "sim_fixture.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace hs {
namespace {

using test::floka_model;

// Runs `seconds` of a scenario, the robot presenting its right arm after 1 s; returns everything.
std::vector<SensorBatch> run(const Params& p, const Scenario& s, std::uint64_t seed, double seconds,
                             SimWorld** out_world = nullptr) {
  static std::unique_ptr<SimWorld> keep;
  keep = std::make_unique<SimWorld>(floka_model(), p, s, seed);
  std::vector<SensorBatch> batches;
  bool sent = false;
  while (keep->now() < seconds - 1e-9) {
    if (!sent && keep->now() >= 1.0) {
      Commands c;
      c.trajectories.push_back(test::right_arm_to(floka_model(), test::present_pose(), 3.0));  // 30 deg/s shoulder
      keep->send(c);
      sent = true;
    }
    batches.push_back(keep->advance(keep->now() + 0.01));
  }
  if (out_world) *out_world = keep.get();
  return batches;
}

TEST(SimWorld, SameSeedGivesBitIdenticalRuns) {
  const Params p;
  const Scenario s = test::task(2);
  const auto a = run(p, s, 7, 3.0);
  const auto b = run(p, s, 7, 3.0);
  ASSERT_EQ(a.size(), b.size());
  std::size_t clouds = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].wrenches.size(), b[i].wrenches.size());
    for (std::size_t k = 0; k < a[i].wrenches.size(); ++k) {
      ASSERT_EQ(a[i].wrenches[k].force, b[i].wrenches[k].force);
      ASSERT_EQ(a[i].wrenches[k].torque, b[i].wrenches[k].torque);
    }
    ASSERT_EQ(a[i].joints.size(), b[i].joints.size());
    for (std::size_t k = 0; k < a[i].joints.size(); ++k) ASSERT_EQ(a[i].joints[k].position, b[i].joints[k].position);
    ASSERT_EQ(a[i].clouds.size(), b[i].clouds.size());
    for (std::size_t k = 0; k < a[i].clouds.size(); ++k) {
      const auto& ca = a[i].clouds[k]->points;
      const auto& cb = b[i].clouds[k]->points;
      ASSERT_EQ(ca.size(), cb.size());
      ASSERT_EQ(0, std::memcmp(ca.data(), cb.data(), ca.size() * sizeof(ca[0])));
      ++clouds;
    }
    ASSERT_EQ(a[i].skeletons.size(), b[i].skeletons.size());
  }
  EXPECT_GT(clouds, 80u);
  const auto c = run(p, s, 8, 3.0);
  bool differs = false;
  for (std::size_t i = 0; i < c.size() && !differs; ++i)
    for (std::size_t k = 0; k < c[i].wrenches.size() && !differs; ++k)
      differs = c[i].wrenches[k].force != a[i].wrenches[k].force;
  EXPECT_TRUE(differs) << "another seed must give another run";
}

TEST(SimWorld, DeliversSensorsAtTheirRates) {
  const auto batches = run(Params{}, test::task(1), 3, 4.0);
  std::size_t joints = 0, wrenches = 0, clouds = 0, skeletons = 0, people = 0;
  double max_skeleton_latency = 0, min_skeleton_latency = 1;
  for (const auto& b : batches) {
    joints += b.joints.size();
    wrenches += b.wrenches.size();
    clouds += b.clouds.size();
    people += b.people.size();
    for (const auto& s : b.skeletons) {
      ++skeletons;
      max_skeleton_latency = std::max(max_skeleton_latency, s.arrival - s.stamp);
      min_skeleton_latency = std::min(min_skeleton_latency, s.arrival - s.stamp);
      EXPECT_GE(b.end + 1e-9, s.arrival);
    }
    for (const auto& c : b.clouds) EXPECT_NEAR(b.end - c->stamp, 0.02, 0.011);
  }
  EXPECT_EQ(wrenches, 2u * 4000u);  // two wrists at 1 kHz
  EXPECT_EQ(joints, 400u);
  EXPECT_NEAR(static_cast<double>(clouds), 4.0 * 30, 2);
  EXPECT_NEAR(static_cast<double>(skeletons), 4.0 * 18, 8);
  EXPECT_NEAR(static_cast<double>(people), 40, 1);
  EXPECT_GE(min_skeleton_latency, 0.3 - 1e-9);
  EXPECT_LE(max_skeleton_latency, 0.4 + 0.002);
}

// Force in the base frame from a wrench sample (sensor pose from the joint state).
Vec3 world_force(const SimWorld& w, const WrenchSample& s) {
  const KinematicChain c = floka_model().chain("base_link", s.side == Side::kRight ? "ft_sensor_right" : "ft_sensor_left");
  return c.fk(c.extract(w.robot().q())).linear() * s.force;
}

TEST(SimWorld, WristSensorReadsTheWeightOfHandAndObjectAtRest) {
  const Params p = test::quiet_params();
  auto world = std::make_unique<SimWorld>(floka_model(), p, test::task(2), 1);  // the robot holds the object
  world->advance(0.5);
  Vec3 sum_r = Vec3::Zero(), sum_l = Vec3::Zero();
  int n = 0;
  const SensorBatch b = world->advance(1.0);
  for (const auto& s : b.wrenches) {
    (s.side == Side::kRight ? sum_r : sum_l) += world_force(*world, s);
    n += s.side == Side::kRight;
  }
  const double g = 9.81;
  EXPECT_LT((sum_r / n - Vec3(0, 0, -(p.sim.ft.hand_mass + p.object.mass) * g)).norm(), 0.01);
  EXPECT_LT((sum_l / n - Vec3(0, 0, -p.sim.ft.hand_mass * g)).norm(), 0.01);
}

TEST(SimWorld, WristSensorFeelsThePersonPulling) {
  const Params p = test::quiet_params();
  SimWorld* w = nullptr;
  Scenario s = test::task(6);  // pulling take
  s.persona = PersonaChoice::kNaive;
  s.start_distance = 5.0;  // the arm is long at rest when the person arrives
  const auto batches = run(p, s, 4, 12.0, &w);
  const HumanTruth& h = w->human().truth();
  ASSERT_GE(h.contact_time, 0) << "the person must grip the presented object";
  ASSERT_EQ(h.style, TransferStyle::kPull);
  // horizontal force on the robot's wrist before the grip and once the pull has built up
  Vec3 before = Vec3::Zero(), during = Vec3::Zero();
  int nb = 0, nd = 0;
  for (const auto& b : batches)
    for (const auto& ws : b.wrenches) {
      if (ws.side != Side::kRight) continue;
      const double t = ws.stamp;
      // the arm is still at these times: only the pull changes
      if (t > h.contact_time - 0.4 && t < h.contact_time - 0.1) {
        before += world_force(*w, ws);
        ++nb;
      }
      if (t > h.contact_time + 0.8 && t < h.contact_time + 1.1) {
        during += world_force(*w, ws);
        ++nd;
      }
    }
  ASSERT_GT(nb, 100);
  ASSERT_GT(nd, 100);
  const Vec3 delta = during / nd - before / nb;

  EXPECT_NEAR(Vec3(delta.x(), delta.y(), 0).norm(), h.force, 0.15 * h.force) << delta.transpose();
  EXPECT_GT(delta.x(), 0.5 * h.force) << "pulled towards the person, in front of the robot";
  EXPECT_NEAR(delta.z(), p.object.mass * 9.81, 0.2) << "the person carries the weight";
}

TEST(SimWorld, OpeningTheHandWithNobodyElseHoldingDropsTheObject) {
  auto world = std::make_unique<SimWorld>(floka_model(), Params{}, test::task(2), 1);
  world->advance(0.5);
  EXPECT_EQ(world->object().holder, ObjectHolder::kRobot);
  Commands open;
  open.hands.push_back({Side::kRight, HandCommand::Action::kOpen, 1.0});
  world->send(open);
  world->advance(2.5);
  ASSERT_TRUE(world->drop_time());
  EXPECT_GT(*world->drop_time(), 0.5);
  EXPECT_EQ(world->object().holder, ObjectHolder::kFloor);
  EXPECT_NEAR(world->object().pose.translation().z(), Params{}.object.radius, 1e-9);
  bool dropped = false;
  for (const auto& e : world->events()) dropped |= e.what.starts_with("object dropped");
  EXPECT_TRUE(dropped);
}

TEST(SimWorld, NoDropWhileThePersonHoldsIt) {
  auto world = std::make_unique<SimWorld>(floka_model(), Params{}, test::task(3), 1);
  world->advance(6.0);
  EXPECT_FALSE(world->drop_time());
  EXPECT_EQ(world->object().holder, ObjectHolder::kHuman);
}

TEST(SimWorld, CommandsOutsideTheLimitsAreRejectedWithAReason) {
  auto world = std::make_unique<SimWorld>(floka_model(), Params{}, test::task(1), 1);
  Commands c;
  VecX q = test::present_pose();
  q[0] = 5.0;
  c.trajectories.push_back(test::right_arm_to(floka_model(), q, 1.0));
  c.arm_stiffness = 3.0;
  world->send(c);
  const auto r = world->take_rejections();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NE(r[0].what.find("stiffness"), std::string::npos);
  EXPECT_NE(r[1].what.find("right_arm_j0 target 5 outside"), std::string::npos) << r[1].what;
  EXPECT_TRUE(world->take_rejections().empty());
}

TEST(SimCamera, NoiseFreePointsLieOnTheSimulatedSurfaces) {
  Params p;
  p.sim.camera.noise_k = 0;
  p.sim.camera.dropout = 0;
  p.sim.camera.edge_dropout = 0;
  auto world = std::make_unique<SimWorld>(floka_model(), p, test::task(2), 1);
  Commands c;
  c.trajectories.push_back(test::right_arm_to(floka_model(), test::present_pose(), 1.0));
  world->send(c);
  CloudPtr last;
  while (world->now() < 2.5) {
    const auto b = world->advance(world->now() + 0.01);
    if (!b.clouds.empty()) last = b.clouds.back();
  }
  ASSERT_TRUE(last);
  const auto prims = world->scene_primitives();  // the scene a frame later: the person and arm moved < 2 cm
  std::size_t checked = 0, far_off = 0;
  bool saw_robot = false, saw_person = false;
  for (std::size_t i = 0; i < last->points.size(); i += 7) {
    const Eigen::Vector3f& pc = last->points[i];
    if (!std::isfinite(pc.z())) continue;
    const Vec3 pw = last->camera_pose * pc.cast<double>();
    float best = static_cast<float>(std::abs(pw.z()));  // the floor
    for (const auto& prim : prims) best = std::min(best, std::abs(prim.signed_distance(pw.cast<float>())));
    ++checked;
    far_off += best > 0.03f;
  }
  for (auto l : world->last_frame_labels().labels) {
    saw_robot |= l == SurfaceLabel::kRobot;
    saw_person |= l == SurfaceLabel::kHumanBody;
  }
  EXPECT_GT(checked, 4000u);
  EXPECT_LT(static_cast<double>(far_off) / checked, 0.02);
  EXPECT_TRUE(saw_robot) << "the presented arm is in view";
  EXPECT_TRUE(saw_person);
}

TEST(SimCamera, DepthNoiseGrowsWithDistanceSquared) {
  Params p;
  p.sim.camera.dropout = 0;
  p.sim.camera.edge_dropout = 0;
  DepthCamera cam(p.sim.camera, 11);
  // a wall of spheres? simpler: the floor seen from 1.32 m, every pixel a known depth
  const KinematicChain chain = floka_model().chain("base_link", "camera_hands_optical_frame");
  VecX q = floka_model().zero_state();
  q[*floka_model().variable_index("zlift_joint")] = 0.3;
  const Iso3 pose = chain.fk(chain.extract(q));
  DepthFrameTruth truth;
  const PointCloud c = cam.render(0, "cam", pose, {}, 1.0, &truth);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    if (!std::isfinite(c.points[i].z())) continue;
    const double z = truth.true_depth[i];
    const double r = (c.points[i].z() - z) / (p.sim.camera.noise_k * z * z);
    sum += r;
    sum2 += r * r;
    ++n;
  }
  ASSERT_GT(n, 20000);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.03);
  EXPECT_NEAR(sd, 1.0, 0.05);
}

}  // namespace
}  // namespace hs
