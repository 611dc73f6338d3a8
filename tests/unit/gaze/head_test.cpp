// The head controller in the simulated robot: gaze rays checked with the model's own forward
// kinematics (each eye looks along its camera frame's x axis), head-eye coordination, limits, lids.
#include "hs/gaze/gaze.hpp"
#include "hs/gaze/head_controller.hpp"
#include "hs/params/params.hpp"
#include "hs/sim/sim_robot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <vector>

namespace hs {
namespace {

const RobotModel& floka() {
  static const RobotModel model = RobotModel::load_file(std::filesystem::path(HS_SOURCE_DIR) / Params{}.model.urdf);
  return model;
}

int link(const char* name) {
  return floka().require_link(name);
}

double angle_to(const Vec3& direction, const Vec3& origin, const Vec3& target) {
  const Vec3 to = target - origin;
  return std::atan2(direction.cross(to).norm(), direction.dot(to));
}

// Gaze errors at joints q (base frame = world here), from the model's link poses alone.
struct GazeErrors {
  double left = 0, right = 0;  // each eye camera's x ray vs the target [rad]
  double cyclopean = 0;        // from the gaze frame along x turned by the mean eye pan
  double worst() const { return std::max(left, right); }
};
GazeErrors gaze_errors(const VecX& q, const Vec3& target) {
  std::vector<Iso3> poses;
  floka().link_poses(q, poses);
  GazeErrors e;
  const Iso3& l = poses[static_cast<std::size_t>(link("left_eye_camera"))];
  const Iso3& r = poses[static_cast<std::size_t>(link("right_eye_camera"))];
  e.left = angle_to(l.linear().col(0), l.translation(), target);
  e.right = angle_to(r.linear().col(0), r.translation(), target);
  const Iso3& g = poses[static_cast<std::size_t>(link(Params{}.model.frames.gaze.c_str()))];
  const double pan = 0.5 * (q[*floka().variable_index("left_eye_pan")] + q[*floka().variable_index("right_eye_pan")]);
  e.cyclopean = angle_to(g.linear() * Vec3(std::cos(pan), std::sin(pan), 0), g.translation(), target);
  return e;
}

Vec3 eye_centre_at_zero() {
  std::vector<Iso3> poses;
  floka().link_poses(floka().zero_state(), poses);
  return poses[static_cast<std::size_t>(link("eyes_tilt_link"))].translation();
}

// The simulated robot at 1 kHz, the head controller at the gaze rate (100 Hz).
struct HeadRig {
  Params p;
  SimRobot robot;
  HeadController head;
  Seconds t = 0;
  int rejected = 0;
  HeadController::Step last;
  // per physics step, for the checks
  std::function<void(Seconds, const VecX& q, const VecX& qd)> on_step;
  std::function<void(const HeadController::Step&)> on_command;

  HeadRig() : robot(floka(), p, floka().zero_state()), head(floka(), p.model.frames) {}

  void run(double seconds, const std::function<Vec3(Seconds)>& target) {
    const double dt = 1.0 / p.sim.robot.rate;
    const int every = static_cast<int>(std::lround(p.sim.robot.rate / p.gaze.rate));
    const std::optional<double> limits[2] = {std::nullopt, std::nullopt};
    const int n = static_cast<int>(std::lround(seconds / dt));
    for (int k = 0; k < n; ++k) {
      if (k % every == 0) {
        last = head.step(t, target(t), Iso3::Identity(), robot.q(), p.gaze.head);
        if (robot.command(t, last.command)) ++rejected;
        if (on_command) on_command(last);
      }
      t += dt;
      robot.step(t, dt, limits);
      if (on_step) on_step(t, robot.q(), robot.qd());
    }
  }
  void run_to(double seconds, const Vec3& target) {
    run(seconds, [&](Seconds) { return target; });
  }
  double q(const char* joint) const { return robot.q()[*floka().variable_index(joint)]; }
};

// A point at horizontal distance `d` and bearing `yaw` from the eyes (zero pose), `dz` above them.
Vec3 around_eyes(double d, double yaw_deg, double dz) {
  return eye_centre_at_zero() + Vec3(d * std::cos(deg_to_rad(yaw_deg)), d * std::sin(deg_to_rad(yaw_deg)), dz);
}

TEST(HeadController, GazeRayHitsTargetsAcrossTheWorkspace) {
  double worst_eye = 0, worst_cyc = 0, worst_settle = 0, sum_settle = 0;
  int n = 0;
  for (double d : {0.5, 1.0, 2.0}) {
    for (double yaw : {-60.0, -30.0, 0.0, 30.0, 60.0}) {
      for (double dz : {-0.5, -0.2, 0.0, 0.3}) {
        const Vec3 target = around_eyes(d, yaw, dz);
        HeadRig rig;
        Seconds settled = 0;
        rig.on_step = [&](Seconds t, const VecX& q, const VecX&) {
          if (gaze_errors(q, target).worst() > deg_to_rad(1.0)) settled = t;
        };
        rig.run_to(2.5, target);
        ASSERT_EQ(rig.rejected, 0);
        EXPECT_EQ(rig.head.restarts(), 0);
        const GazeErrors e = gaze_errors(rig.robot.q(), target);
        EXPECT_LT(e.worst(), deg_to_rad(0.2)) << "d " << d << " yaw " << yaw << " dz " << dz;
        EXPECT_LT(e.cyclopean, deg_to_rad(0.5)) << "d " << d << " yaw " << yaw << " dz " << dz;
        EXPECT_LT(settled, 0.6) << "d " << d << " yaw " << yaw << " dz " << dz;
        EXPECT_TRUE(rig.last.reachable);
        EXPECT_LT(rig.last.reference_error, deg_to_rad(0.5));
        worst_eye = std::max(worst_eye, e.worst());
        worst_cyc = std::max(worst_cyc, e.cyclopean);
        worst_settle = std::max(worst_settle, settled);
        sum_settle += settled;
        ++n;
      }
    }
  }
  std::printf(
      "[ figures  ] %d targets 0.5-2 m, +-60 deg, -0.5..+0.3 m: residual per eye <= %.2e deg, cyclopean "
      "<= %.2e deg; gaze within 1 deg after %.3f s mean, %.3f s worst\n",
      n, rad_to_deg(worst_eye), rad_to_deg(worst_cyc), sum_settle / n, worst_settle);
}

TEST(HeadController, EyesLeadTheNeckAndRecentreAsItFollows) {
  HeadRig rig;
  const int eye = *floka().variable_index("left_eye_pan");
  const int neck = *floka().variable_index("neck_pan");
  std::vector<double> times, eye_speed, neck_speed;
  Seconds on_target = -1;
  const Vec3 target = around_eyes(1.5, 40.0, 0.0);
  rig.on_step = [&](Seconds t, const VecX& q, const VecX& qd) {
    times.push_back(t);
    eye_speed.push_back(std::abs(qd[eye]));
    neck_speed.push_back(std::abs(qd[neck]));
    if (on_target < 0 && gaze_errors(q, target).worst() < deg_to_rad(1.0)) on_target = t;
  };
  rig.run_to(2.5, target);
  // peak time (first sample at the maximum) and onset (first sample above half of it)
  const auto timing = [&](const std::vector<double>& v) {
    const auto peak = std::max_element(v.begin(), v.end());
    const auto onset = std::find_if(v.begin(), v.end(), [&](double x) { return x > 0.5 * *peak; });
    return std::array<double, 3>{*peak, times[static_cast<std::size_t>(peak - v.begin())],
                                 times[static_cast<std::size_t>(onset - v.begin())]};
  };
  const auto e = timing(eye_speed), n = timing(neck_speed);
  EXPECT_LT(e[1], n[1]) << "eye velocity must peak before the neck's";
  EXPECT_LT(e[2], n[2]) << "eyes must start first";
  EXPECT_GT(e[0], 3.0 * n[0]);  // eyes several times faster
  // the gaze is on the target long before the neck has arrived
  ASSERT_GT(on_target, 0);
  EXPECT_LT(on_target, 0.3);
  // settled: the neck has taken the turn, the eyes are back near centre (vergence only)
  EXPECT_NEAR(rig.q("neck_pan"), deg_to_rad(40.0), deg_to_rad(3.0));
  EXPECT_LT(std::abs(rig.q("left_eye_pan") + rig.q("right_eye_pan")) / 2, deg_to_rad(2.0));
  std::printf(
      "[ figures  ] 40 deg saccade: eye peak %.0f deg/s at %.3f s (onset %.3f s), neck peak %.0f deg/s at "
      "%.3f s (onset %.3f s), gaze on target (1 deg) after %.3f s\n",
      rad_to_deg(e[0]), e[1], e[2], rad_to_deg(n[0]), n[1], n[2], on_target);
}

TEST(HeadController, NoJointLeavesItsPositionOrSpeedLimits) {
  HeadRig rig;
  const HeadController& h = rig.head;
  const HeadControlParams& p = rig.p.gaze.head;
  HeadVector peak_speed = HeadVector::Zero();
  int violations = 0;
  rig.on_step = [&](Seconds, const VecX& q, const VecX& qd) {
    for (int j = 0; j < kHeadJointCount; ++j) {
      const int v = h.variables()[static_cast<std::size_t>(j)];
      if (q[v] < h.lower()[j] - 1e-9 || q[v] > h.upper()[j] + 1e-9) ++violations;
      peak_speed[j] = std::max(peak_speed[j], std::abs(qd[v]));
    }
  };
  HeadVector peak_ref = HeadVector::Zero();
  rig.on_command = [&](const HeadController::Step& s) {
    for (int j = 0; j < kHeadJointCount; ++j) {
      const double x = s.command.points.at(0).positions[j];
      if (x < h.lower()[j] || x > h.upper()[j]) ++violations;
      peak_ref[j] = std::max(peak_ref[j], std::abs(s.velocity[j]));
    }
  };
  // saccades across and beyond the reachable range: far left, behind, high, low, near, a mover
  const Vec3 e = eye_centre_at_zero();
  for (const Vec3& target : {around_eyes(1.0, 100, 0), around_eyes(1.0, -170, 0), Vec3(e + Vec3(0.5, 0, 3.0)),
                             Vec3(e + Vec3(0.3, 0.0, -1.2)), around_eyes(0.25, -80, -0.2), around_eyes(2.0, 0, 0)}) {
    rig.run_to(1.0, target);
  }
  rig.run(3.0, [&](Seconds t) { return around_eyes(0.8, 70 * std::sin(3 * t), 0.4 * std::sin(5 * t)); });
  EXPECT_EQ(rig.rejected, 0);
  EXPECT_EQ(violations, 0);
  const double eye_cap = std::min(p.eye_speed, 8.0), neck_cap = p.neck_speed;
  for (int j = 0; j < kHeadJointCount; ++j) {
    const double cap = j <= kNeckTilt ? neck_cap : (j == kLids ? std::max(1.0, p.lid_gain) * eye_cap : eye_cap);
    EXPECT_LE(peak_ref[j], std::min(cap, h.max_velocity()[j]) + 1e-9) << kHeadJointNames[j];
    // the servos follow the limited references: they stay near the reference's speed, well
    // below the URDF limit (the simulator's own clamp is never what keeps them in bounds)
    EXPECT_LE(peak_speed[j], 1.05 * std::min(cap, h.max_velocity()[j])) << kHeadJointNames[j];
    EXPECT_LT(peak_speed[j], h.max_velocity()[j]) << kHeadJointNames[j];
  }
  std::printf(
      "[ figures  ] peak joint speeds [deg/s]: neck pan %.0f, neck tilt %.0f, eyes tilt %.0f, eye pans %.0f/%.0f, "
      "lids %.0f\n",
      rad_to_deg(peak_speed[0]), rad_to_deg(peak_speed[1]), rad_to_deg(peak_speed[2]), rad_to_deg(peak_speed[3]),
      rad_to_deg(peak_speed[4]), rad_to_deg(peak_speed[5]));
}

TEST(HeadController, LidsFollowTheEyeTilt) {
  HeadRig rig;
  const HeadControlParams& p = rig.p.gaze.head;
  double worst = 0, tilt_lo = 1e9, tilt_hi = -1e9;
  const int tilt = *floka().variable_index("eyes_tilt");
  const int lids = *floka().variable_index("lids");
  rig.on_step = [&](Seconds, const VecX& q, const VecX&) {
    worst = std::max(worst, std::abs(q[lids] - (p.lid_offset + p.lid_gain * q[tilt])));
    tilt_lo = std::min(tilt_lo, q[tilt]);
    tilt_hi = std::max(tilt_hi, q[tilt]);
  };
  for (double dz : {-0.6, 0.4, -0.3, 0.2}) rig.run_to(0.8, around_eyes(0.7, 10, dz));
  EXPECT_GT(tilt_hi - tilt_lo, 0.3);  // the eyes did tilt a lot
  EXPECT_LT(worst, 0.002);
  EXPECT_NEAR(rig.q("lids"), p.lid_offset + p.lid_gain * rig.q("eyes_tilt"), 1e-3);
  std::printf("[ figures  ] lids vs eye tilt: worst difference %.1e rad over an eye tilt range of %.2f rad\n", worst,
              tilt_hi - tilt_lo);
}

TEST(HeadController, EyesConvergeOnNearTargets) {
  for (double d : {0.3, 0.6, 2.0}) {
    HeadRig rig;
    rig.run_to(2.0, around_eyes(d, 0, 0));
    const double left = rig.q("left_eye_pan"), right = rig.q("right_eye_pan");
    // the left eye (at +y) turns right (negative pan), the right eye left
    EXPECT_LT(left, 0) << d;
    EXPECT_GT(right, 0) << d;
    // vergence angle of two eyes 2 x 0.038 m apart at about the target distance
    const double expected = 2 * std::atan(0.038 / d);
    EXPECT_NEAR(right - left, expected, 0.25 * expected) << d;
  }
}

TEST(HeadController, SmallShiftsMoveOnlyTheEyes) {
  HeadRig rig;
  rig.run_to(2.0, around_eyes(1.5, 20, 0));
  const double neck = rig.q("neck_pan"), eye = rig.q("left_eye_pan");
  rig.run_to(1.0, around_eyes(1.5, 23, 0));  // 3 deg: inside the deadband
  EXPECT_NEAR(rig.q("neck_pan"), neck, 1e-3);
  EXPECT_NEAR(rig.q("left_eye_pan") - eye, deg_to_rad(3.0), deg_to_rad(0.5));
  rig.run_to(2.0, around_eyes(1.5, 40, 0));  // 20 deg: the neck follows
  EXPECT_NEAR(rig.q("neck_pan"), deg_to_rad(40.0), deg_to_rad(3.0));
}

TEST(HeadController, PursuesAMovingHandSmoothly) {
  HeadRig rig;
  // a hand moving sideways at up to 0.4 m/s, 0.8 m in front and 0.4 m below the eyes
  const auto hand = [](Seconds t) -> Vec3 {
    return around_eyes(0.8, 0, -0.4) + Vec3(0, 0.4 / 2.0 * std::sin(2.0 * t), 0);
  };
  double worst = 0;
  rig.on_step = [&](Seconds t, const VecX& q, const VecX&) {
    if (t > 1.0) worst = std::max(worst, gaze_errors(q, hand(t)).worst());
  };
  rig.run(6.0, hand);
  EXPECT_LT(worst, deg_to_rad(1.0));
  std::printf("[ figures  ] pursuit of a hand at up to 0.4 m/s, 0.9 m away: gaze error <= %.2f deg\n",
              rad_to_deg(worst));
}

TEST(HeadController, DeterministicAndRestartsFromTheMeasuredHead) {
  const auto run = [] {
    HeadRig rig;
    rig.run_to(1.0, around_eyes(1.0, 30, -0.2));
    return rig.robot.q();
  };
  EXPECT_EQ(run(), run());
  // a head far from the reference (after an emergency stop, say) restarts there: no jump
  HeadRig rig;
  rig.run_to(1.0, around_eyes(1.0, 30, 0));
  VecX q = rig.robot.q();
  q[rig.head.variables()[kNeckPan]] = -0.8;
  const HeadController::Step s = rig.head.step(rig.t, around_eyes(1.0, 30, 0), Iso3::Identity(), q, rig.p.gaze.head);
  EXPECT_NEAR(s.reference[kNeckPan], -0.8, 1e-9);
}

// The chain the stack runs every tick: planner -> relay -> head controller -> SimRobot.
TEST(HeadController, PlannerRelayAndHeadTogether) {
  HeadRig rig;
  const Params& p = rig.p;
  // the head base frame at zero head joints: on the torso, not turned by the neck
  const Iso3 hb = rig.head.head_base(rig.robot.q());
  VecX turned = rig.robot.q();
  turned[rig.head.variables()[kNeckPan]] = 0.8;
  EXPECT_TRUE(rig.head.head_base(turned).isApprox(hb, 1e-12));
  const Iso3 torso = floka().relative_pose(rig.robot.q(), link("torso_upper"));
  EXPECT_LT((hb.translation() - torso * Vec3(0, 0, 0.2757)).norm(), 1e-9);

  GazePlanner planner(static_cast<std::uint64_t>(p.gaze.pattern.seed));
  GazeRelay relay;
  const GazeTargets none;  // nobody around: idle looks left and right at the searching points
  // at the end of each gaze: the gaze error to the searching point and the neck pan
  std::vector<double> errors, pans;
  GazeOutput out;
  Seconds entry = -1;
  Vec3 looked_at = Vec3::Zero();
  rig.run(8.0, [&](Seconds t) {
    const GazeTargetKind wanted = planner.step(t, GazePhase::kIdle, GazeRole::kGiver, false, p.gaze.pattern);
    if (entry >= 0 && planner.current().start != entry) {
      errors.push_back(gaze_errors(rig.robot.q(), looked_at).worst());
      pans.push_back(rig.q("neck_pan"));
    }
    entry = planner.current().start;
    out = relay.step(t, wanted, none, rig.head.head_base(rig.robot.q()), p.gaze.relay);
    looked_at = out.point;
    return out.point;
  });
  ASSERT_GE(pans.size(), 3u);
  for (std::size_t i = 0; i < pans.size(); ++i) {
    EXPECT_LT(errors[i], deg_to_rad(1.0)) << i;
    // left first, then right, ...; the neck turns that way (a full swing may outlast a gaze)
    EXPECT_GT(i % 2 ? -pans[i] : pans[i], 0.3) << i;
  }
  // a missing target: the neutral point, straight ahead of the head base
  GazeTargets empty;
  rig.run(1.5, [&](Seconds t) {
    out = relay.step(t, GazeTargetKind::kPersonFace, empty, rig.head.head_base(rig.robot.q()), p.gaze.relay);
    return out.point;
  });
  EXPECT_TRUE(out.fallback);
  EXPECT_LT(gaze_errors(rig.robot.q(), hb * p.gaze.relay.neutral).worst(), deg_to_rad(0.2));
  EXPECT_NEAR(rig.q("neck_pan"), 0.0, 1e-3);
  EXPECT_EQ(rig.rejected, 0);
}

}  // namespace
}  // namespace hs
