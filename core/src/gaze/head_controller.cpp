#include "hs/gaze/head_controller.hpp"

#include "hs/common/error.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

namespace {

constexpr double kAxisTolerance = 1e-6;
constexpr int kNeckIterations = 12;          // the neck solve converges in 3-5 for targets beyond 0.3 m
constexpr double kNeckConverged = 1e-9;      // [rad]
constexpr double kDisengageFraction = 0.25;  // the neck stops chasing within this part of the deadband
constexpr double kSettledSpeed = 0.02;       // [rad/s] neck reference speed that counts as stopped
constexpr double kMaxTiltIterate = 1.5;      // [rad] the neck tilt iterate stays short of straight down
constexpr int kMaxPoints = 20;               // forecast points per command
constexpr double kMaxTick = 0.1;             // [s] longer gaps count as this (no leaps after pauses)

// The largest speed v1 to take on in this tick (from speed v0 towards a point `distance` ahead)
// that still stops there at deceleration `amax`: the tick itself covers (v0 + v1) dt / 2, the
// stop v1^2 / (2 amax) after it.
double braking_speed(double distance, double v0, double amax, double dt) {
  const double half = 0.5 * amax * dt;
  const double left = distance - 0.5 * v0 * dt;
  return left <= 0 ? 0.0 : std::sqrt(half * half + 2.0 * amax * left) - half;
}

// One tick of a speed- and acceleration-limited reference towards `goal`, which moves at
// `goal_speed` (the eyes' goals move while the neck turns: without it the eyes would trail them),
// never heading for [lo, hi]'s ends faster than it could stop there (a goal that moves away
// from its reference must not let it overshoot into a joint stop): at most `vmax`, at most `amax`
// of acceleration, positions integrated exactly for the tick's constant acceleration, so x and v
// agree.
void limited_step(double goal, double goal_speed, double vmax, double amax, double dt, double lo, double hi, double& x,
                  double& v) {
  if (dt <= 0) return;
  if (std::abs(goal_speed) > vmax) goal_speed = 0;  // a jump to a new target, not a motion
  // the error left once the goal's own motion of this tick is taken out: the lag to close
  const double e = goal - x - goal_speed * dt;
  const double dir = e >= 0 ? 1.0 : -1.0;
  const double closing = std::min(braking_speed(std::abs(e), dir * (v - goal_speed), amax, dt), std::abs(e) / dt);
  const double want = std::clamp(std::clamp(goal_speed + dir * closing, -vmax, vmax),
                                 -braking_speed(x - lo, -v, amax, dt), braking_speed(hi - x, v, amax, dt));
  const double before = v;
  v += std::clamp(want - v, -amax * dt, amax * dt);
  x += 0.5 * (before + v) * dt;
}

}  // namespace

HeadController::HeadController(const RobotModel& model, const FrameNames& frames) : model_(model) {
  const auto fail = [&](const std::string& what) { throw InputError({model.source()}, "head controller: " + what); };
  for (int h = 0; h < kHeadJointCount; ++h) {
    const auto j = model.joint_index(kHeadJointNames[h]);
    if (!j) fail(std::string("no joint '") + kHeadJointNames[h] + "'");
    const Joint& joint = model.joints()[static_cast<std::size_t>(*j)];
    if (joint.type != JointType::kRevolute || joint.variable < 0)
      fail(std::string("joint '") + kHeadJointNames[h] + "' is not an actuated revolute joint");
    joint_[static_cast<std::size_t>(h)] = *j;
    var_[static_cast<std::size_t>(h)] = joint.variable;
    lower_[h] = joint.limits.lower;
    upper_[h] = joint.limits.upper;
    vmax_urdf_[h] = joint.limits.velocity > 0 ? joint.limits.velocity : 1.0;
  }
  const auto jt = [&](int h) -> const Joint& {
    return model.joints()[static_cast<std::size_t>(joint_[static_cast<std::size_t>(h)])];
  };
  // the closed-form eye solve and the neck iteration assume pan about +-z and tilt about +-y
  const auto sign_along = [&](int h, int axis) {
    const Vec3& a = jt(h).axis;
    if (std::abs(std::abs(a[axis]) - 1.0) > kAxisTolerance)
      fail(std::string("joint '") + kHeadJointNames[h] + "' must turn about the " + "xyz"[axis] + " axis");
    return a[axis] > 0 ? 1.0 : -1.0;
  };
  pan_sign_ = sign_along(kNeckPan, 2);
  tilt_sign_ = sign_along(kNeckTilt, 1);
  eyes_tilt_sign_ = sign_along(kEyesTilt, 1);
  eye_pan_sign_ = {sign_along(kLeftEyePan, 2), sign_along(kRightEyePan, 2)};
  // the chain: mount -neck_pan-> -neck_tilt-> -eyes_tilt-> gaze frame -eye pans-> eyes
  mount_link_ = jt(kNeckPan).parent_link;
  if (jt(kNeckTilt).parent_link != jt(kNeckPan).child_link) fail("neck_tilt does not follow neck_pan");
  if (jt(kEyesTilt).parent_link != jt(kNeckTilt).child_link) fail("eyes_tilt does not sit on the neck_tilt link");
  head_base_link_ = model.require_link(frames.head_base);
  head_variables_ = model.subtree_variables(head_base_link_, true);
  const int gaze = model.require_link(frames.gaze);
  if (jt(kEyesTilt).child_link != gaze) fail("the gaze frame '" + frames.gaze + "' is not moved by eyes_tilt");
  for (int e = 0; e < 2; ++e) {
    const Joint& pan = jt(e == 0 ? kLeftEyePan : kRightEyePan);
    if (pan.parent_link != gaze) fail(std::string(pan.name) + " does not sit on the gaze frame");
    eye_offset_[static_cast<std::size_t>(e)] = pan.origin.translation();
  }
}

Iso3 HeadController::joint_tf(int h, double q) const {
  const Joint& j = model_.joints()[static_cast<std::size_t>(joint_[static_cast<std::size_t>(h)])];
  return j.origin * Eigen::AngleAxisd(q, j.axis);
}

Iso3 HeadController::eye_frame(double neck_pan, double neck_tilt) const {
  const Joint& eyes = model_.joints()[static_cast<std::size_t>(joint_[kEyesTilt])];
  return joint_tf(kNeckPan, neck_pan) * joint_tf(kNeckTilt, neck_tilt) * eyes.origin;
}

double HeadController::margin(int h, const HeadControlParams& p) const {
  return std::clamp(p.limit_margin, 0.0, 0.25 * (upper_[h] - lower_[h]));  // never more than the range allows
}

Iso3 HeadController::mount_pose(const VecX& robot_q) const {
  return model_.relative_pose(robot_q, mount_link_);
}

std::array<double, 2> HeadController::neck_angles(const VecX& robot_q, const Vec3& target) const {
  return neck_angles_in(mount_pose(robot_q), target);
}

std::array<double, 3> HeadController::eye_angles(const VecX& robot_q, double neck_pan, double neck_tilt,
                                                 const Vec3& target) const {
  return eye_angles_in(mount_pose(robot_q), neck_pan, neck_tilt, target);
}

std::array<double, 2> HeadController::neck_angles_in(const Iso3& mount, const Vec3& target) const {
  const Vec3 t = mount.inverse() * target;
  // fixed point: turn by the remaining yaw/pitch of the target seen from the (offset) eye frame
  double pan = pan_sign_ * std::atan2(t.y(), t.x());
  double tilt = 0.0;
  for (int k = 0; k < kNeckIterations; ++k) {
    const Vec3 e = eye_frame(pan, tilt).inverse() * t;
    const double yaw = std::atan2(e.y(), e.x());
    const double down = std::atan2(-e.z(), std::hypot(e.x(), e.y()));
    pan += pan_sign_ * yaw;
    tilt = std::clamp(tilt + tilt_sign_ * down, -kMaxTiltIterate, kMaxTiltIterate);  // no wrap past straight down
    if (std::abs(yaw) + std::abs(down) < kNeckConverged) break;
  }
  return {pan, tilt};
}

std::array<double, 3> HeadController::eye_angles_in(const Iso3& mount, double neck_pan, double neck_tilt,
                                                    const Vec3& target) const {
  const Vec3 t = (mount * eye_frame(neck_pan, neck_tilt)).inverse() * target;
  // one tilt about y brings the target into the x-y plane of the eye pan joints (they sit on the
  // tilt frame's y axis), then each eye pans onto it from its own centre: vergence comes free
  const double down = std::atan2(-t.z(), t.x());
  const double ahead = t.x() * std::cos(down) - t.z() * std::sin(down);
  std::array<double, 3> out{};
  out[0] = eyes_tilt_sign_ * down;
  for (int e = 0; e < 2; ++e) {
    const Vec3& o = eye_offset_[static_cast<std::size_t>(e)];
    out[static_cast<std::size_t>(e + 1)] =
        eye_pan_sign_[static_cast<std::size_t>(e)] * std::atan2(t.y() - o.y(), ahead - o.x());
  }
  return out;
}

Iso3 HeadController::head_base(const VecX& robot_q) const {
  VecX q = robot_q;
  for (int v : head_variables_) q[v] = 0.0;
  return model_.relative_pose(q, head_base_link_);
}

GazeRay HeadController::gaze_ray(const VecX& robot_q) const {
  const Joint& eyes = model_.joints()[static_cast<std::size_t>(joint_[kEyesTilt])];
  const Iso3 gaze = model_.relative_pose(robot_q, eyes.child_link);
  const double mean_pan =
      0.5 * (eye_pan_sign_[0] * robot_q[var_[kLeftEyePan]] + eye_pan_sign_[1] * robot_q[var_[kRightEyePan]]);
  GazeRay ray;
  ray.origin = gaze.translation();
  ray.direction = gaze.linear() * Vec3(std::cos(mean_pan), std::sin(mean_pan), 0.0);
  return ray;
}

void HeadController::advance(const Iso3& mount, const HeadControlParams& p, double dt, HeadVector& x, HeadVector& v,
                             HeadVector& goal, bool& reachable) const {
  const HeadVector previous = goal;
  const auto speed = [&](int h) { return dt > 0 ? (goal[h] - previous[h]) / dt : 0.0; };
  const auto lo = [&](int h) { return lower_[h] + margin(h, p); };
  const auto hi = [&](int h) { return upper_[h] - margin(h, p); };
  const auto clamp_goal = [&](int h, double value) {
    const double c = std::clamp(value, lo(h), hi(h));
    if (std::abs(c - value) > 1e-9) reachable = false;
    return c;
  };
  goal[kNeckPan] = neck_goal_[0];
  goal[kNeckTilt] = neck_goal_[1];
  for (int h : {kNeckPan, kNeckTilt})
    limited_step(goal[h], 0.0, std::min(p.neck_speed, vmax_urdf_[h]), p.neck_acceleration, dt, lo(h), hi(h), x[h],
                 v[h]);
  // eyes: solved against the neck reference of this instant, so they compensate its motion
  if (has_target_) {
    const auto eyes = eye_angles_in(mount, x[kNeckPan], x[kNeckTilt], last_target_);
    goal[kEyesTilt] = clamp_goal(kEyesTilt, eyes[0]);
    goal[kLeftEyePan] = clamp_goal(kLeftEyePan, eyes[1]);
    goal[kRightEyePan] = clamp_goal(kRightEyePan, eyes[2]);
  } else {
    for (int h : {kEyesTilt, kLeftEyePan, kRightEyePan}) goal[h] = x[h];
  }
  // the lids are tied to the eye tilt (lids = lid_offset + lid_gain * eyes_tilt), so the tilt
  // may only move as fast as the lids can follow
  const double lid_cap = p.lid_gain > 0 ? vmax_urdf_[kLids] / p.lid_gain : vmax_urdf_[kEyesTilt];
  for (int h : {kEyesTilt, kLeftEyePan, kRightEyePan}) {
    const double cap = std::min(p.eye_speed, h == kEyesTilt ? std::min(vmax_urdf_[h], lid_cap) : vmax_urdf_[h]);
    limited_step(goal[h], speed(h), cap, p.eye_acceleration, dt, lo(h), hi(h), x[h], v[h]);
  }
  const double lids = p.lid_offset + p.lid_gain * x[kEyesTilt];
  goal[kLids] = std::clamp(lids, lo(kLids), hi(kLids));
  x[kLids] = goal[kLids];
  v[kLids] = goal[kLids] == lids ? p.lid_gain * v[kEyesTilt] : 0.0;
  for (int h = 0; h < kHeadJointCount; ++h) {
    if (x[h] < lower_[h] || x[h] > upper_[h]) {
      x[h] = std::clamp(x[h], lower_[h], upper_[h]);
      v[h] = 0.0;
    }
  }
}

HeadController::Step HeadController::step(Seconds now, const Vec3& target_world, const Iso3& base, const VecX& robot_q,
                                          const HeadControlParams& p) {
  HS_ASSERT(robot_q.size() == model_.num_variables(), "joint vector of the wrong size");
  HeadVector measured;
  for (int h = 0; h < kHeadJointCount; ++h) measured[h] = robot_q[var_[static_cast<std::size_t>(h)]];
  double dt = std::clamp(now - last_, 0.0, kMaxTick);
  // start (or restart after an emergency stop or a foreign command) from where the head is
  if (!started_ || (measured - ref_).cwiseAbs().maxCoeff() > p.resync_error) {
    if (started_) ++restarts_;
    ref_ = measured.cwiseMax(lower_).cwiseMin(upper_);
    vel_.setZero();
    neck_goal_ = {ref_[kNeckPan], ref_[kNeckTilt]};
    goal_ = ref_;
    engaged_ = false;
    started_ = true;
    dt = 0;
  }
  if (dt > 0) tick_ = dt;
  last_ = now;
  if (target_world.allFinite()) {
    last_target_ = base.inverse() * target_world;
    has_target_ = true;
  }
  const Iso3 mount = mount_pose(robot_q);

  Step out;
  bool neck_reachable = true;
  if (has_target_) {
    // neck: a share of the full turn; shifts within the deadband stay with the eyes
    const auto full = neck_angles_in(mount, last_target_);
    const double want_pan = std::clamp(p.neck_share * full[0], lower_[kNeckPan] + margin(kNeckPan, p),
                                       upper_[kNeckPan] - margin(kNeckPan, p));
    const double want_tilt = std::clamp(p.neck_share * full[1], lower_[kNeckTilt] + margin(kNeckTilt, p),
                                        upper_[kNeckTilt] - margin(kNeckTilt, p));
    neck_reachable = want_pan == p.neck_share * full[0] && want_tilt == p.neck_share * full[1];
    if (!engaged_ && std::hypot(want_pan - neck_goal_[0], want_tilt - neck_goal_[1]) > p.neck_deadband) engaged_ = true;
    if (engaged_) {
      neck_goal_ = {want_pan, want_tilt};
      const bool caught_up =
          std::hypot(want_pan - ref_[kNeckPan], want_tilt - ref_[kNeckTilt]) <= kDisengageFraction * p.neck_deadband;
      if (caught_up && std::hypot(vel_[kNeckPan], vel_[kNeckTilt]) < kSettledSpeed) engaged_ = false;
    }
  }
  HeadVector goal = goal_;  // the previous goals: their change gives the eyes' goal speed
  bool reachable = true;
  advance(mount, p, dt, ref_, vel_, goal, reachable);
  goal_ = goal;

  // the command: this tick's references one tick ahead (where the JTC will be when the next
  // command comes), then their forecast over the horizon with the same limits and goals, one
  // point per tick, so the JTC follows the planned profile instead of guessing between points
  JointTrajectory& cmd = out.command;
  cmd.controller = "head";
  cmd.joints.assign(std::begin(kHeadJointNames), std::end(kHeadJointNames));
  const int points = std::clamp(static_cast<int>(std::ceil(p.command_horizon / tick_ - 1e-9)), 1, kMaxPoints);
  HeadVector x = ref_, v = vel_, g = goal;
  bool ignored = true;
  for (int k = 1; k <= points; ++k) {
    // the tick's own step is the first point: the JTC is at the previous one now
    if (k > 1) advance(mount, p, tick_, x, v, g, ignored);
    TrajectoryPoint point;
    point.time_from_start = k * tick_;
    point.positions = x;
    point.velocities = v;
    cmd.points.push_back(std::move(point));
  }

  out.goal = goal;
  out.reference = ref_;
  out.velocity = vel_;
  out.reachable = reachable;
  out.neck_reachable = neck_reachable;
  out.neck_engaged = engaged_;
  VecX q_ref = robot_q;
  for (int h = 0; h < kHeadJointCount; ++h) q_ref[var_[static_cast<std::size_t>(h)]] = ref_[h];
  const GazeRay root_ray = gaze_ray(q_ref);
  out.gaze.origin = base * root_ray.origin;
  out.gaze.direction = base.linear() * root_ray.direction;
  if (has_target_) {
    const Vec3 to = last_target_ - root_ray.origin;
    out.reference_error = std::atan2(root_ray.direction.cross(to).norm(), root_ray.direction.dot(to));
  }
  return out;
}

}  // namespace hs
