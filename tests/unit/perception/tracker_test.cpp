#include "hs/model/chain.hpp"
#include "hs/perception/hand_tracker.hpp"
#include "hs/sim/depth_camera.hpp"
#include "hs/sim/world.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace hs {
namespace {

const RobotModel& floka() {
  static const RobotModel m = RobotModel::load_file(std::filesystem::path(HS_SOURCE_DIR) / Params{}.model.urdf);
  return m;
}

// The robot at rest (lift 0.3) or with its right arm held out, and its link poses.
struct RobotPose {
  VecX q;
  std::vector<Iso3> links;
  Iso3 camera;
  explicit RobotPose(bool arm_out) {
    const RobotModel& m = floka();
    q = m.zero_state();
    q[*m.variable_index("zlift_joint")] = 0.3;
    if (arm_out) {
      const char* names[] = {"right_arm_j0", "right_arm_j3", "right_arm_j4", "right_hand_close"};
      const double values[] = {0.9, 0.65, 1.5708, 1.0};
      for (int i = 0; i < 4; ++i) q[*m.variable_index(names[i])] = values[i];
    }
    m.link_poses(q, links);
    camera = links[static_cast<std::size_t>(m.require_link("camera_hands_optical_frame"))];
  }
};

// The person's torso behind the hands.
void add_torso(std::vector<RayPrimitive>& prims) {
  prims.push_back(RayPrimitive::ellipsoid(make_pose(Vec3(1.75, 0.05, 1.15)), Vec3(0.12, 0.2, 0.3), SurfaceLabel::kHumanBody));
}

// A hand (palm plate, four fingers, thumb) at `palm` with the forearm coming from `elbow`, plus a torso.
void add_hand(std::vector<RayPrimitive>& prims, const Vec3& palm, const Vec3& elbow, bool torso = true) {
  const Vec3 x = (palm - elbow).normalized();
  const Vec3 side = x.cross(Vec3::UnitZ()).normalized();
  const Vec3 n = side.cross(x);
  Iso3 pose = Iso3::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = n;
  pose.linear().col(2) = side;
  pose.translation() = palm;
  prims.push_back(RayPrimitive::box(pose, Vec3(0.045, 0.014, 0.042), SurfaceLabel::kHumanHandRight));
  for (int f = 0; f < 4; ++f) {
    const Vec3 base = palm + x * 0.045 + side * (f - 1.5) * 0.021;
    prims.push_back(RayPrimitive::capsule(base, base + x * 0.075 + n * 0.01, 0.009, SurfaceLabel::kHumanHandRight));
  }
  prims.push_back(RayPrimitive::capsule(palm - side * 0.04, palm - side * 0.04 + (x - side).normalized() * 0.06, 0.01,
                                        SurfaceLabel::kHumanHandRight));
  prims.push_back(RayPrimitive::capsule(elbow, palm - x * 0.07, 0.035, SurfaceLabel::kHumanArm));
  if (torso) add_torso(prims);
}

struct Rig {
  Params p;
  DepthCamera camera;
  HandTracker tracker;
  RobotPose robot;
  double t = 0.0;
  explicit Rig(Params params = Params{}, bool arm_out = false)
      : p(params), camera(p.sim.camera, 5), tracker(floka(), p), robot(arm_out) {
    tracker.set_robot(robot.links, std::nullopt);
  }
  CloudPtr frame(const std::vector<RayPrimitive>& prims) {
    return std::make_shared<PointCloud>(camera.render(t, "camera", robot.camera, prims, 1.0));
  }
  SkeletonDetection keypoint_at(const Vec3& hand, Seconds stamp) const {
    SkeletonDetection d;
    d.stamp = stamp;
    d.arrival = stamp;
    d[Keypoint::kRightHand].position = robot.camera.inverse() * hand;
    d[Keypoint::kRightHand].confidence = 0.9f;
    return d;
  }
};

Vec3 min_jerk(const Vec3& a, const Vec3& b, double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return a + (b - a) * (tau * tau * tau * (10 - 15 * tau + 6 * tau * tau));
}

// Tracks a hand reaching from 1.45 m to 0.95 m in front of the robot; returns the errors per frame.
std::vector<double> track_reach(TrackerBackend backend, int step = 1) {
  Params p;
  p.perception.tracker.backend = backend;
  Rig rig(p);
  const Vec3 a(1.45, 0.18, 0.85), b(0.95, 0.02, 1.05), shoulder(1.72, 0.2, 1.42);
  rig.tracker.start(0.0);
  rig.tracker.add_keypoints(rig.keypoint_at(a, 0.0), rig.robot.camera);
  std::vector<double> errors;
  for (int k = 0; k <= 60; k += step) {
    rig.t = k / 30.0;
    const Vec3 palm = min_jerk(a, b, rig.t / 1.5);
    std::vector<RayPrimitive> prims;
    add_hand(prims, palm, shoulder + (palm - shoulder) * 0.5 - Vec3(0, 0, 0.12));
    rig.tracker.add_cloud(rig.frame(prims), rig.t + 0.02);
    EXPECT_EQ(rig.tracker.result().state, TrackState::kTracking) << k;
    // the whole hand's centre: a little beyond the palm, towards the fingers
    const Vec3 centre = palm + (palm - (shoulder + (palm - shoulder) * 0.5 - Vec3(0, 0, 0.12))).normalized() * 0.035;
    errors.push_back((rig.tracker.result().position - centre).norm());

  }
  return errors;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(HandTracker, FollowsAHandOnAKnownPath) {
  const auto errors = track_reach(TrackerBackend::kOrganized);
  EXPECT_LT(median(errors), 0.03);
  EXPECT_LT(*std::max_element(errors.begin(), errors.end()), 0.06);
}

TEST(HandTracker, PclBackendDoesTheSameSteps) {
  const auto organized = track_reach(TrackerBackend::kOrganized);
  const auto pcl = track_reach(TrackerBackend::kPcl, 3);  // every 3rd frame: PCL's pipeline is slow
  EXPECT_LT(median(pcl), 0.035);
  EXPECT_NEAR(median(pcl), median(organized), 0.015);
}

TEST(HandTracker, SelfFilterKeepsTheTrackOffTheRobotHandAndTheObject) {
  for (bool filter_on : {true, false}) {
    Params p;
    if (!filter_on) {
      p.perception.self_filter.links.clear();
      p.perception.self_filter.filter_object = false;
    }
    Rig rig(p, true);
    const RobotModel& m = floka();
    const Iso3 hf = rig.robot.links[static_cast<std::size_t>(m.require_link("handover_frame_right"))];
    rig.tracker.set_robot(rig.robot.links, hf);
    // robot links and the object as the camera sees them
    std::vector<RayPrimitive> robot;
    for (std::size_t l = 0; l < m.links().size(); ++l)
      for (const Shape& s : m.links()[l].collisions) {
        const Iso3 pose = rig.robot.links[l] * s.origin;
        if (s.type == ShapeType::kBox) robot.push_back(RayPrimitive::box(pose, 0.5 * s.size, SurfaceLabel::kRobot));
        if (s.type == ShapeType::kSphere) robot.push_back(RayPrimitive::sphere(pose.translation(), s.size.x(), SurfaceLabel::kRobot));
        if (s.type == ShapeType::kCylinder) {
          const Vec3 h = pose.linear().col(2) * 0.5 * s.size.y();
          robot.push_back(RayPrimitive::cylinder(pose.translation() - h, pose.translation() + h, s.size.x(), SurfaceLabel::kRobot));
        }
      }
    const Vec3 axis = hf.linear().col(2) * 0.09;
    robot.push_back(RayPrimitive::cylinder(hf.translation() - axis, hf.translation() + axis, 0.025, SurfaceLabel::kObject));
    // the person's hand comes to the object's side that faces the person
    const Vec3 target = hf.translation() + Vec3(0.08, 0.04, 0.07);
    const Vec3 start = target + Vec3(0.4, 0.15, -0.1);
    rig.tracker.start(0.0);
    rig.tracker.add_keypoints(rig.keypoint_at(start, 0.0), rig.robot.camera);
    double worst = 0;
    for (int k = 0; k <= 75; ++k) {
      rig.t = k / 30.0;
      const Vec3 palm = min_jerk(start, target, rig.t / 1.6);
      std::vector<RayPrimitive> prims = robot;
      const Vec3 elbow = palm + Vec3(0.3, 0.05, -0.12);
      add_hand(prims, palm, elbow);
      rig.tracker.add_cloud(rig.frame(prims), rig.t + 0.02);
      const Vec3 centre = palm + (palm - elbow).normalized() * 0.035;
      worst = std::max(worst, (rig.tracker.result().position - centre).norm());
    }
    if (filter_on) {
      EXPECT_LT(worst, 0.06) << "self-filter on: the track stays on the person's hand";
    } else {
      EXPECT_GT(worst, 0.06) << "without the self-filter the robot hand and the object attract the track";
    }
  }
}

TEST(HandTracker, RecoversAfterAnOcclusion) {
  Rig rig;
  const Vec3 palm(1.1, 0.05, 1.0);
  rig.tracker.set_person(Vec3(1.75, 0.05, 1.2));
  rig.tracker.start(0.0);
  rig.tracker.add_keypoints(rig.keypoint_at(palm, 0.0), rig.robot.camera);
  // a board between camera and hand for 0.6 s
  Iso3 board = Iso3::Identity();
  board.translation() = Vec3(0.85, 0.05, 1.12);
  int lost_frames = 0, recovered_at = -1;
  for (int k = 0; k < 90; ++k) {
    rig.t = k / 30.0;
    std::vector<RayPrimitive> prims;
    const Vec3 hand = palm + Vec3(0, 0.04 * std::sin(rig.t * 3.0), 0);
    const Vec3 elbow = hand + Vec3(0.3, 0.05, -0.12);
    add_hand(prims, hand, elbow);
    const Vec3 centre = hand + (hand - elbow).normalized() * 0.035;
    const bool occluded = k >= 20 && k < 38;
    if (occluded) prims.push_back(RayPrimitive::box(board, Vec3(0.01, 0.25, 0.25), SurfaceLabel::kNone));
    rig.tracker.add_cloud(rig.frame(prims), rig.t + 0.02);
    const auto& r = rig.tracker.result();
    if (r.state != TrackState::kTracking) ++lost_frames;
    if (k >= 38 && recovered_at < 0 && r.state == TrackState::kTracking && (r.position - centre).norm() < 0.05)
      recovered_at = k;
  }
  EXPECT_GT(lost_frames, 3) << "the occluded hand must be lost, not imagined";
  ASSERT_GE(recovered_at, 0) << "the hand must be found again";
  EXPECT_LE(recovered_at - 38, 2 * rig.p.perception.tracker.recovery_every);
}

TEST(HandTracker, KeypointsRestartATrackThatHoldsItsPlace) {
  // The hand leaves faster than a hand moves (a track left on the thigh as the reach sets off, in
  // the simulator): the track holds its place, frame after frame without a believable hand, and the
  // keypoints -- 0.1 s late -- show the hand elsewhere. They restart it before it is lost.
  Rig rig;
  const Vec3 before(1.2, 0.1, 0.95), after(1.05, -0.25, 1.0);  // the arm, too, away from the old place
  const auto& p = rig.p.perception.tracker;
  rig.tracker.start(0.0);
  rig.tracker.add_keypoints(rig.keypoint_at(before, 0.0), rig.robot.camera);
  constexpr int kMove = 15, kLatency = 3;
  int first_on_after = -1;
  for (int k = 0; k < 40; ++k) {
    rig.t = k / 30.0;
    const Vec3 hand = k < kMove ? before : after;
    std::vector<RayPrimitive> prims;
    add_hand(prims, hand, hand + Vec3(0.3, 0.05, -0.12));
    if (k >= kLatency) {
      const double stamp = (k - kLatency) / 30.0;
      rig.tracker.add_keypoints(rig.keypoint_at(k - kLatency < kMove ? before : after, stamp), rig.robot.camera);
    }
    rig.tracker.add_cloud(rig.frame(prims), rig.t + 0.02);
    const auto& r = rig.tracker.result();
    ASSERT_EQ(r.state, TrackState::kTracking) << "frame " << k << ": restarted before it is lost";
    if (k < kMove) {
      EXPECT_EQ(r.restarts, 0) << "keypoints that agree restart nothing";
    }
    if (first_on_after < 0 && (r.position - after).norm() < 0.06) first_on_after = k;
  }
  EXPECT_GE(rig.tracker.result().restarts, 1);
  ASSERT_GE(first_on_after, 0);
  // the first disagreeing image arrives kLatency frames after the move; drift_detections of them restart
  EXPECT_LE(first_on_after, kMove + kLatency + p.drift_detections) << "well before max_misses (" << p.max_misses << ")";
  EXPECT_LT(kMove + kLatency + p.drift_detections, kMove + p.max_misses);
}

// A hand that vanishes from the depth (it hangs against the thigh, where it has no boundary of its
// own) while a hand-like decoy stands nearer the giver-receiver midpoint, and the keypoints go on
// seeing the hand. Returns the frames tracked on the decoy and the first frame back on the hand
// after it reappears (-1: never).
constexpr int kHandGone = 10, kHandBack = 40;  // frames
std::pair<int, int> lost_at_rest_with_a_decoy(double depth_recovery_after) {
  Params p;
  p.perception.tracker.depth_recovery_after = depth_recovery_after;
  Rig rig(p);
  const Vec3 hand(1.45, 0.3, 0.85), hand_elbow = hand + Vec3(0.05, 0.03, 0.28);
  const Vec3 decoy(1.12, -0.2, 1.1), decoy_elbow = decoy + Vec3(0.3, -0.05, -0.1);
  rig.tracker.set_person(Vec3(1.75, 0.05, 1.2));
  rig.tracker.start(0.0);
  rig.tracker.add_keypoints(rig.keypoint_at(hand, 0.0), rig.robot.camera);
  constexpr int kLatency = 3;
  int on_decoy = 0, back = -1;
  for (int k = 0; k < 70; ++k) {
    rig.t = k / 30.0;
    std::vector<RayPrimitive> prims;
    add_hand(prims, decoy, decoy_elbow, false);
    if (k < kHandGone || k >= kHandBack) add_hand(prims, hand, hand_elbow);
    else add_torso(prims);
    rig.tracker.add_cloud(rig.frame(prims), rig.t + 0.02);
    // the detector sees the hand throughout, at a third of the frame rate, its answers 0.1 s late
    if (k >= kLatency && k % 3 == 1) rig.tracker.add_keypoints(rig.keypoint_at(hand, (k - kLatency) / 30.0), rig.robot.camera);
    const auto& r = rig.tracker.result();
    if (r.state != TrackState::kTracking) continue;
    if ((r.position - decoy).norm() < 0.1) ++on_decoy;
    if (k >= kHandBack && back < 0 && (r.position - hand).norm() < 0.06) back = k;
  }
  return {on_decoy, back};
}

TEST(HandTracker, KeypointsNotTheDepthSearchRecoverAHandLostWhileTheyStillSeeIt) {
  const auto [decoy_frames, back] = lost_at_rest_with_a_decoy(Params{}.perception.tracker.depth_recovery_after);
  EXPECT_EQ(decoy_frames, 0) << "the search from depth alone waits while the keypoints see the hand";
  ASSERT_GE(back, 0) << "the hand must be found again once it is seen";
  EXPECT_LE(back - kHandBack, 8) << "a detection, 0.1 s late, and the catch-up";
  // the same with the depth search at once: the decoy is a real trap
  EXPECT_GT(lost_at_rest_with_a_decoy(0.0).first, 0);
}

TEST(HandTracker, TwoHandsAtTheSidesStartOnTheRightOneAndALeftHandHeldOutOnTheLeft) {
  // both hands hang at the sides, the left one 5 cm nearer the robot (the keypoints' noise, or a
  // person standing a little off to one side): the right one; a left hand held out: the left one
  const auto picked = [](const Vec3& right, const Vec3& left) {
    Rig rig;
    rig.tracker.start(0.0);
    SkeletonDetection d;
    d[Keypoint::kRightHand].position = rig.robot.camera.inverse() * right;
    d[Keypoint::kRightHand].confidence = 0.9f;
    d[Keypoint::kLeftHand].position = rig.robot.camera.inverse() * left;
    d[Keypoint::kLeftHand].confidence = 0.9f;
    rig.tracker.add_keypoints(d, rig.robot.camera);
    EXPECT_EQ(rig.tracker.result().state, TrackState::kTracking);
    return rig.tracker.result().hand;
  };
  EXPECT_EQ(picked(Vec3(1.5, 0.2, 0.75), Vec3(1.45, -0.2, 0.75)), Side::kRight);
  EXPECT_EQ(picked(Vec3(1.5, 0.2, 0.75), Vec3(1.3, -0.15, 0.9)), Side::kLeft);
  EXPECT_EQ(picked(Vec3(1.3, 0.15, 0.9), Vec3(1.5, -0.2, 0.75)), Side::kRight);
}

TEST(HandTracker, CatchUpQueueDrainsAfterADelayedInitialisation) {
  Rig rig;
  const Vec3 palm(1.2, 0.1, 0.95);
  rig.tracker.start(0.0);
  std::vector<double> latency;
  for (int k = 0; k < 60; ++k) {
    rig.t = k / 30.0;
    std::vector<RayPrimitive> prims;
    const Vec3 hand = palm + Vec3(-0.1 * rig.t, 0, 0);
    add_hand(prims, hand, hand + Vec3(0.3, 0.05, -0.12));
    const double arrival = rig.t + 0.02;
    // the detector's answer about the first frame arrives 0.35 s later
    if (k == 11) rig.tracker.add_keypoints(rig.keypoint_at(palm, 0.0), rig.robot.camera);
    rig.tracker.add_cloud(rig.frame(prims), arrival);
    if (rig.tracker.result().state == TrackState::kTracking) latency.push_back(rig.tracker.result().latency);
  }
  ASSERT_GT(latency.size(), 30u);
  EXPECT_GT(latency.front(), 0.25) << "the first estimates are about old frames";
  EXPECT_LT(latency.back(), 0.021) << "once caught up, only the camera's delivery latency remains";
  // below 0.1 s within about half a second of the keypoints (thesis 8.3.2.1)
  const auto first_fast = std::find_if(latency.begin(), latency.end(), [](double l) { return l < 0.1; });
  EXPECT_LT(first_fast - latency.begin(), 20);
}

TEST(HandTracker, DepthOnlyInitialisationWhenNoKeypointsCome) {
  Params p;
  p.perception.tracker.init_timeout = 0.5;
  Rig rig(p);
  const Vec3 palm(1.05, 0.0, 1.0);
  rig.tracker.set_person(Vec3(1.75, 0.05, 1.2));
  rig.tracker.start(0.0);
  for (int k = 0; k < 45; ++k) {
    rig.t = k / 30.0;
    std::vector<RayPrimitive> prims;
    add_hand(prims, palm, palm + Vec3(0.3, 0.05, -0.12));
    rig.tracker.add_cloud(rig.frame(prims), rig.t + 0.02);
  }
  ASSERT_EQ(rig.tracker.result().state, TrackState::kTracking);
  const Vec3 centre = palm + (Vec3(-0.3, -0.05, 0.12)).normalized() * 0.035;
  EXPECT_LT((rig.tracker.result().position - centre).norm(), 0.05);
}

TEST(HandTracker, BadCloudsDoNotCrash) {
  Rig rig;
  rig.tracker.start(0.0);
  rig.tracker.add_keypoints(rig.keypoint_at(Vec3(1.2, 0, 1), 0.0), rig.robot.camera);
  auto empty = std::make_shared<PointCloud>();
  rig.tracker.add_cloud(empty, 0.1);
  auto nan = std::make_shared<PointCloud>();
  nan->width = 424;
  nan->height = 240;
  nan->points.assign(424 * 240, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  nan->stamp = 0.2;
  for (int k = 0; k < 40; ++k) {
    auto c = std::make_shared<PointCloud>(*nan);
    c->stamp = 0.2 + k / 30.0;
    rig.tracker.add_cloud(c, c->stamp);
  }
  EXPECT_NE(rig.tracker.result().state, TrackState::kTracking) << "nothing to track in an all-NaN cloud";
  auto short_cloud = std::make_shared<PointCloud>(*nan);
  short_cloud->points.resize(100);  // fewer points than width x height
  short_cloud->stamp = 2.0;
  rig.tracker.add_cloud(short_cloud, 2.0);
  auto no_intrinsics = std::make_shared<PointCloud>(*nan);
  no_intrinsics->fx = 0;
  no_intrinsics->stamp = 2.1;
  rig.tracker.add_cloud(no_intrinsics, 2.1);
  rig.tracker.add_cloud(nullptr, 2.2);
  SUCCEED();
}

// A hand moving away from its shoulder, with keypoints that measured the person's arm (shoulder,
// elbow, wrist, hand) as `arm` long beforehand: the farthest the track got from the shoulder.
double farthest_from_shoulder(double arm, bool* followed) {
  Rig rig;
  const Vec3 shoulder(1.72, 0.2, 1.42), a(1.45, 0.18, 0.85), b(0.95, 0.02, 1.05);
  const Iso3 cam_inv = rig.robot.camera.inverse();
  const auto keypoints = [&](Seconds stamp, bool with_arm, std::optional<Vec3> hand) {
    SkeletonDetection d;
    d.stamp = d.arrival = stamp;
    const auto put = [&](Keypoint k, const Vec3& p) {
      d[k].position = cam_inv * p;
      d[k].confidence = 0.9f;
    };
    put(Keypoint::kRightShoulder, shoulder);
    if (with_arm) {  // a hanging arm: 0.45 of it to the elbow, 0.42 on to the wrist, the rest the hand
      put(Keypoint::kRightElbow, shoulder - Vec3(0, 0, 0.45 * arm));
      put(Keypoint::kRightWrist, shoulder - Vec3(0, 0, 0.87 * arm));
      put(Keypoint::kRightHand, shoulder - Vec3(0, 0, arm));
    }
    if (hand) put(Keypoint::kRightHand, *hand);
    return d;
  };
  for (int k = 0; k < 7; ++k)
    rig.tracker.add_keypoints(keypoints(-0.5 + 0.05 * k, true, std::nullopt), rig.robot.camera);
  rig.tracker.start(0.0);
  rig.tracker.add_keypoints(keypoints(0.0, false, a), rig.robot.camera);
  double farthest = 0.0;
  for (int k = 0; k <= 45; ++k) {
    rig.t = k / 30.0;
    if (k % 3 == 0) rig.tracker.add_keypoints(keypoints(rig.t, false, std::nullopt), rig.robot.camera);
    const Vec3 palm = min_jerk(a, b, rig.t / 1.5);
    std::vector<RayPrimitive> prims;
    add_hand(prims, palm, shoulder + (palm - shoulder) * 0.5 - Vec3(0, 0, 0.12));
    rig.tracker.add_cloud(rig.frame(prims), rig.t + 0.02);
    if (rig.tracker.result().state == TrackState::kTracking)
      farthest = std::max(farthest, (rig.tracker.result().position - shoulder).norm());
  }
  *followed = (rig.tracker.result().position - min_jerk(a, b, 1.0)).norm() < 0.06;
  return farthest;
}

TEST(HandTracker, AnEstimateBeyondThePersonsOwnArmIsNotTheHand) {
  // the path starts 0.63 m from the shoulder and ends 0.87 m from it
  bool followed = false;
  const double margin = Params{}.perception.tracker.arm_margin;
  EXPECT_LE(farthest_from_shoulder(0.66, &followed), 0.66 + margin + 1e-6) << "held at the measured arm";
  EXPECT_FALSE(followed);
  EXPECT_GT(farthest_from_shoulder(0.85, &followed), 0.8) << "a long arm is followed out (up to max_arm_reach)";
}

}  // namespace
}  // namespace hs
