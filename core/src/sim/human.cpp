#include "hs/sim/human.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

namespace {

constexpr double kGravity = 9.81;
constexpr double kClosestStop = 0.75;         // [m] nobody stands closer to the robot torso
// [m] nobody plans to hand over nearer the robot torso than this (its arms' reach, and where its
// chest camera, 0.15 m ahead of the torso, still sees hands), nor steps the hand nearer
constexpr double kOtpClearance = 0.5;
// a robot hand coming this fast is on its way (a reach: up to 0.55 m/s; the readiness motion: 0.35)
constexpr double kRobotReachSpeed = 0.42;     // [m/s]
constexpr double kRobotReachDistance = 0.1;   // [m] ... and has come this much closer since the person stood and reached
constexpr double kLungeDuration = 0.6;        // [s] an early person's step towards the robot's coming hand
// a taker closing in on the object
constexpr double kPursuitLead = 0.12;         // [s] the hand lags its goal by this (first order): it aims this far ahead
constexpr double kTakeReach = 0.97;           // [arm lengths] goes for the object within this of the shoulder
constexpr double kEarlyTakeReach = 1.4;       // [arm lengths] an early taker, leaning in for what the arm lacks
constexpr double kHandSpeed = 0.8;            // [m/s] the hand's top speed closing in
constexpr double kEarlyHandSpeed = 1.2;       // [m/s] an early taker's
constexpr double kGripDistance = 0.035;       // [m] the hand closes on the object within this of it
constexpr double kAnticipatedGrip = 0.1;      // [m] an early taker starts closing this far off at the most

// Time warp that moves the speed peak `skew` (share of the duration) before half the reach.
double warp(double tau, double skew) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau + 4.0 * skew * tau * (1.0 - tau);
}

Vec3 horizontal(const Vec3& v) { return {v.x(), v.y(), 0.0}; }

Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Vec3(v / n) : fallback;
}

// Elbow of a two-link arm from shoulder s to wrist w, bent towards `hint`.
Vec3 elbow_of(const Vec3& s, Vec3& w, double a, double b, const Vec3& hint) {
  Vec3 d = w - s;
  double len = d.norm();
  const double reach = a + b - 1e-3;
  if (len > reach) {  // out of reach: the arm stretches as far as it can
    w = s + d * (reach / len);
    d = w - s;
    len = reach;
  }
  len = std::max(len, std::abs(a - b) + 1e-3);
  const Vec3 u = unit_or(d, -Vec3::UnitZ());
  const double along = (a * a - b * b + len * len) / (2.0 * len);
  const double radius = std::sqrt(std::max(0.0, a * a - along * along));
  const Vec3 n = unit_or(hint - hint.dot(u) * u, unit_or(u.cross(Vec3::UnitX()), Vec3::UnitY()));
  return s + along * u + radius * n;
}

}  // namespace

SimHuman::SimHuman(const SimHumanParams& params, const Scenario& scenario, double object_mass, Rng rng)
    : p_(params), rng_(std::move(rng)), giver_(scenario.giver == Giver::kHuman), initiative_(scenario.initiative),
      object_mass_(object_mass), posture_(scenario.posture) {
  // who this person is
  switch (scenario.persona) {
    case PersonaChoice::kNaive: truth_.persona = Persona::kNaive; break;
    case PersonaChoice::kSemi: truth_.persona = Persona::kSemi; break;
    case PersonaChoice::kExpert: truth_.persona = Persona::kExpert; break;
    case PersonaChoice::kMix: {
      const double total = p_.mix_naive + p_.mix_semi + p_.mix_expert;
      const double r = rng_.uniform() * (total > 0 ? total : 1.0);
      truth_.persona = r < p_.mix_naive ? Persona::kNaive : (r < p_.mix_naive + p_.mix_semi ? Persona::kSemi : Persona::kExpert);
      break;
    }
  }
  const PersonaParams& persona = truth_.persona == Persona::kNaive ? p_.naive
                                 : truth_.persona == Persona::kSemi ? p_.semi
                                                                    : p_.expert;
  truth_.hand = scenario.handedness == Handedness::kLeft ? Side::kLeft
                : scenario.handedness == Handedness::kMix && rng_.chance(scenario.left_share) ? Side::kLeft
                                                                                               : Side::kRight;
  const double h = rng_.clamped_normal(p_.height_mean, p_.height_sd, 1.45, 2.0);
  body_.height = h;
  upper_arm_ = 0.186 * h;
  forearm_ = 0.146 * h;
  hand_len_ = 0.045 * h;
  shoulder_half_ = 0.129 * h;

  // how this person hands over
  TransferStyle style = scenario.transfer;
  double force = 0.0;
  if (style == TransferStyle::kRandom) {
    if (rng_.chance(persona.early_share)) {
      style = TransferStyle::kEarly;  // takes the in-motion shortcut, unprompted: pushes gently
      force = giver_ ? rng_.uniform(0.3, p_.gentle_pull) : rng_.uniform(p_.strong_force_min, p_.strong_force_max);
    } else if (rng_.chance(persona.no_force_share)) {
      style = TransferStyle::kHold;
    } else if (giver_) {
      style = TransferStyle::kPush;
      force = rng_.chance(0.4) ? rng_.uniform(p_.strong_force_min, p_.strong_force_max) : rng_.uniform(0.3, p_.gentle_pull);
    } else {
      style = TransferStyle::kPull;
      force = rng_.chance(0.4) ? rng_.uniform(p_.strong_force_min, p_.strong_force_max) : rng_.uniform(0.3, p_.gentle_pull);
    }
    truth_.tests_robot = giver_ && rng_.chance(persona.test_share);
  } else if (style == TransferStyle::kPush || style == TransferStyle::kPull) {
    force = rng_.uniform(p_.strong_force_min, p_.strong_force_max);
    if (style == TransferStyle::kPush && !giver_) style = TransferStyle::kHold;  // one cannot push when taking
    if (style == TransferStyle::kPull && giver_) style = TransferStyle::kHold;
  } else if (style == TransferStyle::kEarly) {
    // asked to hand over in motion (task 7, 8), the object is pressed into (or pulled from) a
    // moving hand firmly, as the thesis found in-motion handovers to need more of the person's force
    force = rng_.uniform(p_.strong_force_min, p_.strong_force_max);
  } else if (style == TransferStyle::kRegrasp && !giver_) {
    style = TransferStyle::kHold;
  }
  truth_.style = style;
  truth_.force = force;

  reaction_ = rng_.clamped_normal(persona.reaction_mean, persona.reaction_sd, -1.5, 6.0);
  // early: 0.6-1.4 s after the robot's arm sets off (below: onset + 1.8 s + reaction)
  if (style == TransferStyle::kEarly) reaction_ = -rng_.uniform(0.4, 1.2);
  truth_.reaction = reaction_;
  extra_delay_ = rng_.chance(persona.delay_share) ? rng_.uniform(0.5, 2.5) : 0.0;
  if (style == TransferStyle::kEarly) extra_delay_ = 0.0;

  truth_.stop_distance = rng_.clamped_normal(p_.stop_distance_mean, p_.stop_distance_sd, kClosestStop, 1.6);
  truth_.reach_duration = rng_.clamped_normal(p_.reach_duration_mean, p_.reach_duration_sd, 0.6, 2.2);
  if (style == TransferStyle::kEarly) truth_.reach_duration *= 0.8;
  // 0.65 m in front of the giver at the usual 1.16 m apart: close to the midpoint, so it scales with
  // the distance the person stopped at, and stays 0.5 m in front of the robot's torso (its arms'
  // reach, and where its chest camera sees hands): a person standing close holds it nearer the body
  const double scale = truth_.stop_distance / p_.stop_distance_mean;
  otp_distance_ = posture_ == Posture::kHandNearBody
                      ? rng_.clamped_normal(0.3, 0.05, 0.2, 0.4)
                      : std::clamp(scale * rng_.clamped_normal(p_.otp_distance_mean, p_.otp_distance_sd, 0.4, 0.9), 0.2,
                                   std::max(0.2, std::min(0.78, truth_.stop_distance - kOtpClearance)));
  otp_lateral_ = rng_.clamped_normal(p_.otp_lateral, p_.otp_lateral_sd, -0.1, 0.3);
  otp_height_ = h * rng_.clamped_normal(p_.otp_height, p_.otp_height_sd, 0.45, 0.7);
  const double speed = rng_.clamped_normal(p_.walk_speed, p_.walk_speed_sd, 0.5, 1.8);
  if (giver_ && initiative_ == Initiative::kHuman && rng_.chance(p_.reach_while_walking))
    reach_distance_ = rng_.clamped_normal(p_.reach_distance_mean, p_.reach_distance_sd, truth_.stop_distance + 0.3,
                                          std::max(truth_.stop_distance + 0.3, scenario.start_distance - 0.2));
  // placed relative to the robot torso by the first step (the start distance is measured from it)
  start_root_ = Vec3(scenario.start_distance, scenario.start_lateral, 0.0);
  walk_duration_ = std::max(0.0, scenario.start_distance - truth_.stop_distance) / speed;
}

Vec3 SimHuman::grip_point(const Iso3& object) const {
  // the palm sits above the object's centre, on the person's side of it
  const Vec3 toward_person = unit_or(horizontal(body_.chest - object.translation()), Vec3::UnitX());
  const Vec3 axis = object.linear().col(2);
  const Vec3 up = axis.z() >= 0 ? axis : Vec3(-axis);
  return object.translation() + 0.06 * up + 0.04 * toward_person;
}

Iso3 SimHuman::object_in_hand() const {
  Iso3 o = Iso3::Identity();
  o.translation() = body_.palm[static_cast<int>(truth_.hand)] + object_offset_;
  // held upright, the frame's x towards the person's front
  const Vec3 f = body_.forward();
  o.linear().col(0) = f;
  o.linear().col(1) = Vec3::UnitZ().cross(f);
  o.linear().col(2) = Vec3::UnitZ();
  return o;
}

Vec3 SimHuman::rest_palm(int side) const {
  const Vec3 f = body_.forward(), l = body_.left();
  const double sign = side == 0 ? -1.0 : 1.0;  // right hand on the person's right (-left)
  const double h = body_.height;
  const Vec3 base = body_.root + Vec3::UnitZ() * 0.818 * h + l * sign * shoulder_half_;
  const bool active = side == static_cast<int>(truth_.hand);
  if (posture_ == Posture::kFoldedArms && truth_.reach_start < 0) {
    // forearms crossed in front of the chest
    return body_.root + Vec3::UnitZ() * 0.68 * h + f * 0.16 - l * sign * 0.09;
  }
  if (active && giver_ && grip_) {
    // carrying the bottle a little in front of the hip
    return base + f * 0.18 - Vec3::UnitZ() * (0.62 * (upper_arm_ + forearm_)) - l * sign * 0.03;
  }
  return base + f * 0.03 - Vec3::UnitZ() * 0.95 * (upper_arm_ + forearm_ + hand_len_) - l * sign * 0.02;
}

void SimHuman::start_reach(Seconds t, const Vec3& target, double duration) {
  reach_from_ = palm_;
  reach_to_ = target;
  reach_t0_ = t;
  reach_T_ = duration;
  carry_ = Vec3::Zero();  // from the palm where it is now
  // bow outward, to the hand's side
  const Vec3 dir = unit_or(target - reach_from_, body_.forward());
  const double sign = truth_.hand == Side::kRight ? -1.0 : 1.0;
  bow_ = unit_or(body_.left() * sign - dir * dir.dot(body_.left() * sign), Vec3::Zero()) * p_.reach_curvature;
}

Vec3 SimHuman::reach_position(Seconds t) const {
  const double tau = (t - reach_t0_) / reach_T_;
  const double w = warp(tau, p_.reach_skew);
  // the arm's own minimum-jerk motion to where the target was before a step, plus the step as far
  // as the body has taken it (superposed: the hand never jumps when the target moves with the body)
  return reach_from_ + (reach_to_ - carry_ - reach_from_) * min_jerk(w) + (carry_ - carry_ahead(t)) +
         bow_ * (4.0 * w * (1.0 - w));
}

Vec3 SimHuman::carry_ahead(Seconds t) const {
  return carry_ * (1.0 - min_jerk(std::clamp((t - walk_start_) / walk_duration_, 0.0, 1.0)));
}

void SimHuman::step_body(Seconds t, const Vec3& shift, double duration, const Vec3& hand_shift) {
  start_root_ = body_.root;
  stop_root_ = body_.root + shift;
  walk_start_ = t;
  walk_duration_ = duration;
  reach_to_ += hand_shift;  // where the hand ends up; the body takes it there over the step (carry_)
  carry_ = hand_shift;
  truth_.planned_otp += hand_shift;
}

void SimHuman::step(Seconds t, double dt, const HumanView& view) {
  last_view_ = view;
  const int side = static_cast<int>(truth_.hand);
  if (phase_start_ == 0 && t <= dt * 1.5) {
    // place the walk relative to the robot torso
    const Vec3 torso = horizontal(view.robot_torso);
    start_root_ = torso + start_root_;
    const Vec3 away = unit_or(horizontal(start_root_ - torso), Vec3::UnitX());
    stop_root_ = torso + away * truth_.stop_distance;
    body_.root = start_root_;
    body_.yaw = std::atan2(-away.y(), -away.x());
    grip_ = giver_;
    support_ = giver_ ? 1.0 : 0.0;
    update_body(t, dt);
    palm_ = rest_palm(side);
    truth_.planned_otp = stop_root_ - away * otp_distance_ + Vec3::UnitZ() * otp_height_ +
                         (truth_.hand == Side::kRight ? -1.0 : 1.0) * otp_lateral_ * body_.left();
    if (giver_) object_offset_ = 0.04 * body_.forward() - 0.06 * Vec3::UnitZ();
    phase_start_ = t;
    walk_start_ = t;
  }

  // what the person notices of the robot's hands
  double robot_speed = 0.0;
  for (const auto& rh : view.robot_hands) robot_speed = std::max(robot_speed, rh.velocity.norm());
  if (robot_speed > 0.05 && robot_motion_onset_ < 0) robot_motion_onset_ = t;
  if (robot_motion_onset_ >= 0) {
    if (robot_speed < 0.02) {
      if (robot_still_since_ < 0) robot_still_since_ = t;
    } else {
      robot_still_since_ = -1;
    }
    if (robot_speed < p_.settled_speed) {
      if (robot_settled_since_ < 0) robot_settled_since_ = t;
    } else {
      robot_settled_since_ = -1;
    }
  }
  const Vec3 object_c = view.object.translation();
  const Vec3 grip_target = grip_point(view.object);
  // the robot hand next to the object / the one that holds it
  int near_hand = 0;
  double near_dist = 1e9;
  for (int k = 0; k < 2; ++k) {
    const double d = (view.robot_hands[static_cast<std::size_t>(k)].handover.translation() - object_c).norm();
    if (d < near_dist) {
      near_dist = d;
      near_hand = k;
    }
  }
  const auto& robot_hand = view.robot_hands[static_cast<std::size_t>(near_hand)];
  const bool robot_holds = view.object_held_by_robot;
  // where a taker's hand goes for the object: ahead of it by the hand's own lag while the robot
  // moves it (people intercept a moving object rather than chase it)
  const Vec3 grip_lead = grip_target + (robot_holds ? Vec3(robot_hand.velocity * kPursuitLead) : Vec3::Zero());

  auto begin_reach = [&](Seconds now) {
    truth_.reach_start = now;
    truth_.reach_start_point = palm_;
    truth_.phase = HumanPhase::kReach;
    start_reach(now, truth_.planned_otp, truth_.reach_duration);
  };
  auto begin_retract = [&](Seconds now) {
    truth_.phase = HumanPhase::kRetract;
    start_reach(now, rest_palm(side), p_.retract_duration);
    bow_ = Vec3::Zero();
  };

  // ---- the walk (it goes on while a reach starts during it) --------------------------------
  {
    const double s = walk_duration_ > 0 ? min_jerk((t - walk_start_) / walk_duration_) : 1.0;
    body_.root = start_root_ + (stop_root_ - start_root_) * s;
  }

  // ---- as early as possible, in motion: standing a metre off with an arm of 0.6 m, the person
  // steps towards the robot as its hand comes (a lunge), to put the object into it (or take it from
  // it) on the way and not where it stops. Only once the robot's reach is on its way (not at the
  // readiness motion, which the person answers with the own reach), not while still walking in,
  // never closer than people stop.
  const bool reaching_out = truth_.phase == HumanPhase::kReach || truth_.phase == HumanPhase::kTransfer;
  const Vec3 towards_robot = horizontal(view.robot_torso) - horizontal(body_.root);
  double coming = 0.0, hand_gap = 1e9;  // the robot's hands: fastest speed towards the person, nearest one
  for (const auto& rh : view.robot_hands) {
    coming = std::max(coming, -rh.velocity.dot(unit_or(towards_robot, Vec3::Zero())));
    hand_gap = std::min(hand_gap, horizontal(rh.handover.translation() - body_.root).norm());
  }
  const bool walking = t - walk_start_ < walk_duration_;
  if (!reaching_out || walking) hand_gap_at_reach_ = hand_gap;  // (the own walk brings it closer too)
  if (truth_.style == TransferStyle::kEarly && p_.early_step > 0 && !stepped_ && reaching_out && !walking &&
      coming >= kRobotReachSpeed && hand_gap < hand_gap_at_reach_ - kRobotReachDistance) {
    const double step = std::min(p_.early_step, towards_robot.norm() - kClosestStop);
    stepped_ = true;
    if (step > 0.02) {
      // the step makes the reach comfortable; the hand's goal comes along only as far as the
      // clearance every plan keeps in front of the robot torso (it would pass the robot's own
      // coming hand, out of its camera's sight)
      const Vec3 dir = unit_or(towards_robot, Vec3::Zero());
      const double ahead = -horizontal(truth_.planned_otp - view.robot_torso).dot(dir);
      const double hand_step = std::clamp(ahead - kOtpClearance, 0.0, step);
      step_body(t, dir * step, kLungeDuration, dir * hand_step);
    }
  }

  // where an early giver's hand brings the object: into the robot's hand (and how far that is)
  const double arm = upper_arm_ + forearm_ + hand_len_;
  const Vec3 early_palm_goal = robot_hand.handover.translation() - object_offset_;
  const double early_to_shoulder = (early_palm_goal - body_.shoulder[static_cast<std::size_t>(side)]).norm();

  // ---- the phases --------------------------------------------------------------------------
  switch (truth_.phase) {
    case HumanPhase::kApproach:
    case HumanPhase::kWait: {
      if (truth_.phase == HumanPhase::kApproach) {
        const double distance = (horizontal(body_.root) - horizontal(view.robot_torso)).norm();
        if (reach_distance_ > 0 && distance <= reach_distance_ && truth_.reach_start < 0) begin_reach(t);
        if (t - walk_start_ >= walk_duration_) {
          truth_.stop_time = t;
          if (truth_.phase == HumanPhase::kApproach && truth_.reach_start < 0) truth_.phase = HumanPhase::kWait;
          if (initiative_ == Initiative::kHuman) {
            const double delay = rng_.clamped_normal(p_.initiative_delay, p_.initiative_delay_sd, 0.1, 1.5);
            decide_at_ = t + (truth_.style == TransferStyle::kEarly ? 0.3 * delay : delay) + extra_delay_;
          }
        }
      }
      if (truth_.phase == HumanPhase::kWait) {
        bool go = false;
        if (initiative_ == Initiative::kHuman) {
          go = decide_at_ >= 0 && t >= decide_at_;
        } else if (robot_motion_onset_ >= 0) {
          if (reaction_ >= 0) go = robot_still_since_ >= 0 && t >= robot_still_since_ + reaction_ + extra_delay_;
          else go = t >= robot_motion_onset_ + std::max(0.2, 1.8 + reaction_);  // reach in before the arm stops
        }
        if (go) begin_reach(t);
        else if (truth_.stop_time >= 0 && t - truth_.stop_time > p_.patience) {
          truth_.gave_up_time = t;
          truth_.phase = HumanPhase::kDone;
        }
        if (truth_.phase == HumanPhase::kWait) palm_ = rest_palm(side);
      }
      if (truth_.phase == HumanPhase::kApproach) palm_ = rest_palm(side);
      break;
    }
    case HumanPhase::kReach:
    case HumanPhase::kReoffer: {
      if (truth_.stop_time < 0 && t - walk_start_ >= walk_duration_) truth_.stop_time = t;
      if (!giver_ && !grip_) {
        // the taker homes in on the object once it is within reach
        const double to_shoulder = (grip_target - body_.shoulder[static_cast<std::size_t>(side)]).norm();
        const double w = std::clamp((0.95 * arm + 0.1 - to_shoulder) / 0.3, 0.0, 1.0);
        reach_to_ = truth_.planned_otp + w * (grip_lead - truth_.planned_otp);
      }
      if (giver_ && grip_ && !robot_holds && truth_.style == TransferStyle::kEarly) {
        // the early giver brings the object to the robot's hand as it comes, once it is within reach
        const double w = std::clamp((0.95 * arm + 0.1 - early_to_shoulder) / 0.3, 0.0, 1.0);
        reach_to_ = truth_.planned_otp + w * (early_palm_goal - truth_.planned_otp);
      }
      palm_ = reach_position(t);
      if (t - reach_t0_ >= reach_T_) {
        if (truth_.phase == HumanPhase::kReach) truth_.reach_end = t;
        truth_.phase = HumanPhase::kTransfer;
        phase_start_ = t;
      }
      break;
    }
    case HumanPhase::kTransfer: {
      // the robot's hand came out and stopped short of the handover (it cannot reach further):
      // step closer once, by the gap, as people do (not while the robot has not moved yet)
      const bool waiting = giver_ ? grip_ : !grip_;  // the object has not changed hands yet
      // (a hand creeping at a few cm/s looks stopped from a metre away)
      const bool robot_stopped =
          robot_motion_onset_ >= 0 && robot_settled_since_ >= 0 && t - robot_settled_since_ >= p_.settled_time;
      if (!stepped_ && waiting && robot_stopped && t - phase_start_ > p_.step_in_after) {
        const Vec3 gap = horizontal(robot_hand.handover.translation() - (giver_ ? object_c : palm_));
        const Vec3 towards = horizontal(view.robot_torso) - horizontal(body_.root);
        const double along = gap.dot(unit_or(towards, Vec3::Zero()));
        if (along > 0.08) {  // the robot's hand stopped this far short, towards the robot: step in
          stepped_ = true;
          const double step = std::min(0.4, along - 0.02);
          const Vec3 shift = unit_or(towards, Vec3::Zero()) * step;
          step_body(t, shift, 0.8, shift);  // to the robot's hand, which waits
        }
      }
      if (giver_) {
        // the robot's hand came close and stopped a little short: bring the object into it,
        // as people meet a partner's hand that waits (a gap of more than meet_distance: see the step)
        const Vec3 gap = robot_hand.handover.translation() - object_c;
        const bool stepping = stepped_ && t - walk_start_ < walk_duration_;  // the step moves the hand already
        // again when the robot's hand moved off and stood still once more (a grasp that missed)
        const bool again = last_meet_ < 0 || t - last_meet_ >= 2.0 * p_.settled_time;
        if (again && !stepping && grip_ && !robot_holds && robot_stopped && gap.norm() < p_.meet_distance &&
            gap.norm() > 0.02) {
          last_meet_ = t;
          reach_to_ += gap;
        }
        // hold still (with sway); a pusher moves the object into the robot's hand; an early giver
        // keeps bringing it to the robot's hand while that is still on its way
        Vec3 hold = reach_to_ - carry_ahead(t);
        if (truth_.style == TransferStyle::kEarly && grip_ && !robot_holds && early_to_shoulder < 0.97 * arm)
          hold = early_palm_goal;
        const double sway = p_.sway;
        hold += Vec3(sway * std::sin(2.7 * t), sway * std::sin(3.3 * t + 1.0), 0.6 * sway * std::sin(2.1 * t + 2.0));
        const bool robot_near = near_dist < 0.06;
        if (truth_.style == TransferStyle::kPush && robot_near && grip_) {
          const Vec3 into = unit_or(robot_hand.handover.translation() - object_c, Vec3::Zero());
          hold += into * std::min(0.015, 0.05 * (t - std::max(phase_start_, both_since_ < 0 ? t : both_since_)));
        }
        palm_ = palm_ + (hold - palm_) * std::min(1.0, dt / 0.08);
        const bool tester = truth_.style == TransferStyle::kRegrasp || truth_.tests_robot;
        if (tester && !withdrew_ && robot_near && robot_hand.closure > 0.2 && !robot_holds) {
          withdrew_ = true;
          truth_.phase = HumanPhase::kWithdraw;
          phase_start_ = t;
          start_reach(t, palm_ + 0.18 * unit_or(horizontal(body_.chest - palm_), -body_.forward()), 0.35);
          bow_ = Vec3::Zero();
          withdraw_wait_ = rng_.uniform(1.0, 2.0);
        } else if (!robot_holds && t - phase_start_ > p_.patience) {
          truth_.gave_up_time = t;
          begin_retract(t);
        }
      } else {
        // the taker holds the hand out and closes in on the object once it is within reach; an early
        // taker goes for it while it still comes, leaning in (update_body) for what the arm lacks
        const double to_shoulder = (grip_target - body_.shoulder[static_cast<std::size_t>(side)]).norm();
        const double within = truth_.style == TransferStyle::kEarly ? kEarlyTakeReach : kTakeReach;
        const bool reachable = to_shoulder < within * arm;
        if (!grip_ && robot_holds) reach_to_ = grip_target;  // lean towards the offered object
        if (!grip_) {
          const Vec3 goal = reachable ? grip_lead : truth_.planned_otp;
          const Vec3 step = (goal - palm_) * std::min(1.0, dt / kPursuitLead);
          const double top = (truth_.style == TransferStyle::kEarly ? kEarlyHandSpeed : kHandSpeed) * dt;
          palm_ += step.norm() > top ? Vec3(step.normalized() * top) : step;
        }
        if (!grip_ && !robot_holds && t - phase_start_ > p_.patience) {
          truth_.gave_up_time = t;
          begin_retract(t);
        }
        if (grip_ && robot_holds && grip_since_ >= 0 && t - grip_since_ > p_.patience) {
          grip_ = false;  // gives up and lets go
          truth_.gave_up_time = t;
          begin_retract(t);
        }
      }
      break;
    }
    case HumanPhase::kWithdraw: {
      palm_ = reach_position(t);
      if (t - reach_t0_ >= reach_T_ + withdraw_wait_) {
        // offer it again somewhere else
        truth_.phase = HumanPhase::kReoffer;
        truth_.reoffers++;
        last_meet_ = -1;
        const double lateral = rng_.chance(0.5) ? 0.12 : -0.12;
        truth_.planned_otp += lateral * body_.left() + Vec3(0, 0, 0.06);
        start_reach(t, truth_.planned_otp, 1.0);
      }
      break;
    }
    case HumanPhase::kRetract: {
      reach_to_ = rest_palm(side);
      palm_ = reach_position(t);
      if (t - reach_t0_ >= reach_T_) truth_.phase = HumanPhase::kDone;
      break;
    }
    case HumanPhase::kDone:
      palm_ = palm_ + (rest_palm(side) - palm_) * std::min(1.0, dt / 0.3);
      break;
  }

  // ---- contact, grip and release -------------------------------------------------------------
  if (view.object_free && grip_ == false && truth_.phase != HumanPhase::kRetract && truth_.phase != HumanPhase::kDone &&
      truth_.reach_start >= 0) {
    begin_retract(t);  // the object fell: nothing left to do
  }
  if (giver_) {
    if (grip_ && robot_holds) {
      if (both_since_ < 0) {
        both_since_ = t;
        if (truth_.contact_time < 0) truth_.contact_time = t;
      }
      support_ = std::max(0.0, 1.0 - (t - both_since_) / p_.load_transfer_time);
      if (t - both_since_ >= p_.load_transfer_time + p_.release_delay) {
        grip_ = false;
        support_ = 0.0;
        truth_.release_time = t;
        begin_retract(t);
      }
    } else if (grip_) {
      both_since_ = -1;
      support_ = 1.0;
    }
    if (grip_ && robot_holds) palm_ = object_c - object_offset_;  // the hand moves with the object
  } else {
    const bool reaching = truth_.phase == HumanPhase::kReach || truth_.phase == HumanPhase::kTransfer;
    if (!grip_ && reaching && robot_holds) {
      const double d = (body_.palm[static_cast<std::size_t>(side)] - grip_target).norm();
      // an early taker times the closing of the hand to the arrival at the coming object (it will
      // be within reach of the fingers by the time they close), as people catching something do
      const double closing_speed = grip_gap_ >= 0 && dt > 0 ? std::max(0.0, (grip_gap_ - d) / dt) : 0.0;
      grip_gap_ = d;
      const bool anticipates = truth_.style == TransferStyle::kEarly && d < kAnticipatedGrip &&
                               d - closing_speed * p_.grasp_time < kGripDistance;
      if (d < kGripDistance || anticipates) {
        if (!closing_) {
          closing_ = true;
          closing_since_ = t;
        }
        if (t - closing_since_ >= p_.grasp_time && d < kGripDistance) {
          grip_ = true;
          grip_since_ = t;
          truth_.contact_time = t;
          object_offset_ = object_c - palm_;
          if (truth_.phase == HumanPhase::kReach) {
            truth_.reach_end = t;
            truth_.phase = HumanPhase::kTransfer;
            phase_start_ = t;
          }
        }
      } else if (closing_ && d > 0.06) {
        closing_ = false;
      }
    } else {
      grip_gap_ = -1;
    }
    if (grip_) {
      support_ = robot_holds ? std::min(1.0, (t - grip_since_) / p_.load_transfer_time) : 1.0;
      if (robot_holds) palm_ = object_c - object_offset_;  // the hand moves with the object
      if (!robot_holds && truth_.release_time < 0 && !view.object_free) {
        truth_.release_time = t;  // the robot let go: the person has it
        begin_retract(t);
      }
    }
  }

  // push / pull while both hold
  // a giver who pushes presses the object into the robot's open hand as soon as it is there
  pressing_ = giver_ && grip_ && !robot_holds && near_dist < p_.press_distance && truth_.phase == HumanPhase::kTransfer &&
              (truth_.style == TransferStyle::kPush || truth_.style == TransferStyle::kEarly);
  const bool both = grip_ && (robot_holds || pressing_);
  if (!both) both_pp_since_ = -1;
  else if (both_pp_since_ < 0) both_pp_since_ = t;
  double target_force = 0.0;
  if (both) {
    if (giver_ && truth_.style == TransferStyle::kPush) target_force = truth_.force;
    if (giver_ && truth_.style == TransferStyle::kEarly) target_force = truth_.force;
    if (!giver_ && (truth_.style == TransferStyle::kPull || truth_.style == TransferStyle::kEarly))
      target_force = -truth_.force;
    // the other does not let go (or take): ease off briefly and tug again, harder each time
    const int tug = static_cast<int>((t - both_pp_since_) / p_.retug_interval);
    if (tug > 0 && target_force != 0.0) {
      const bool easing = t - both_pp_since_ - tug * p_.retug_interval < p_.retug_pause;
      const double harder = std::min(1.0 + p_.retug_gain * tug, p_.retug_max_factor);
      target_force *= easing ? p_.retug_ease : harder;
    }
  }
  pp_force_ += (target_force - pp_force_) * std::min(1.0, dt / p_.force_rise_time);
  if (!both && std::abs(pp_force_) < 1e-3) pp_force_ = 0.0;
  force_ = Vec3::Zero();
  press_ = Vec3::Zero();
  if (grip_) {
    const Vec3 to_person = unit_or(horizontal(body_.chest - object_c), Vec3::UnitX());
    force_ = support_ * object_mass_ * kGravity * Vec3::UnitZ() - pp_force_ * to_person;
    if (pressing_) press_ = -pp_force_ * to_person;
  }
  curl_ += ((grip_ || closing_ ? 1.0 : 0.0) - curl_) * std::min(1.0, dt / 0.12);
  update_body(t, dt);
}

void SimHuman::update_body(Seconds t, double dt) {
  HumanBody& b = body_;
  const double h = b.height;
  const Vec3 f = b.forward(), l = b.left(), z = Vec3::UnitZ();
  // face the robot while standing in front of it
  const Vec3 to_robot = horizontal(last_view_.robot_torso - b.root);
  if (to_robot.norm() > 0.2) b.yaw = std::atan2(to_robot.y(), to_robot.x());
  const bool reaching = truth_.phase == HumanPhase::kReach || truth_.phase == HumanPhase::kTransfer ||
                        truth_.phase == HumanPhase::kReoffer;
  // bend forward from the hips as far as the hand needs to reach its target: the upper body turns
  // about the hip joint, so the shoulders come forward and down
  const double hip_height = 0.53 * h;
  const auto bent = [&](double height_above_floor, double angle) {
    const double r = height_above_floor - hip_height;
    return Vec3(f * (r * std::sin(angle)) + z * (hip_height + r * std::cos(angle)));
  };
  {
    const std::size_t a = static_cast<std::size_t>(truth_.hand);
    const double sign = a == 0 ? -1.0 : 1.0;
    const double reach = 0.93 * (upper_arm_ + forearm_ + hand_len_);
    // while reaching, the body leans already for where the hand is going
    const Vec3 goal = reaching ? reach_to_ : palm_;
    double target = 0.0;
    for (double angle = 0.0; angle <= 0.7 + 1e-9; angle += 0.05) {
      target = angle;
      const Vec3 shoulder = b.root + bent(0.818 * h, angle) + l * sign * shoulder_half_;
      if ((goal - shoulder).norm() <= reach) break;
    }
    lean_ += (target - lean_) * std::min(1.0, dt / 0.25);
  }
  const double lean = lean_;  // [rad]
  b.pelvis = b.root + z * hip_height;
  b.chest = b.root + bent(0.72 * h, lean);
  b.neck = b.root + bent(0.86 * h, lean);
  b.head = b.root + bent(0.93 * h, 0.8 * lean);  // the head stays a little more upright
  b.face = b.head + f * 0.085 + z * 0.01;
  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? -1.0 : 1.0;
    b.shoulder[static_cast<std::size_t>(s)] = b.root + bent(0.818 * h, lean) + l * sign * shoulder_half_;
    b.hip[static_cast<std::size_t>(s)] = b.pelvis + l * sign * 0.055 * h;
  }
  // legs: a simple gait while walking
  const double walked = (horizontal(b.root) - horizontal(start_root_)).norm();
  const bool walking = truth_.phase == HumanPhase::kApproach || (truth_.stop_time < 0 && truth_.reach_start >= 0);
  const double phase = walked / 1.4 * 2.0 * kPi;
  for (int s = 0; s < 2; ++s) {
    const double swing = walking ? std::sin(phase + (s == 0 ? 0.0 : kPi)) : 0.0;
    const std::size_t k = static_cast<std::size_t>(s);
    b.ankle[k] = horizontal(b.hip[k]) + f * 0.28 * swing + z * (0.06 * std::max(0.0, swing) + 0.05);
    const Vec3 mid = 0.5 * (b.hip[k] + b.ankle[k]);
    b.knee[k] = mid + f * (0.04 + 0.05 * std::abs(swing));
  }
  // arms
  const int active = static_cast<int>(truth_.hand);
  for (int s = 0; s < 2; ++s) {
    Vec3 palm = s == active ? palm_ : rest_palm(s);
    if (s != active && walking && posture_ != Posture::kFoldedArms) palm += f * 0.08 * std::sin(phase + (s == 0 ? kPi : 0.0));
    Vec3 normal = (s == 0 ? 1.0 : -1.0) * l;  // palms face the body's midline
    if (s == active && (grip_ || closing_ || reaching)) {
      const Vec3 target = grip_ && giver_ ? Vec3(palm + object_offset_) : last_view_.object.translation();
      normal = unit_or(horizontal(target - palm), f);
    }
    set_arm(s, palm, normal, s == active ? curl_ : 0.15);
  }
  // gaze: the robot's face, or the object and hands while reaching and handing over
  const Vec3 look = reaching ? last_view_.object.translation() : last_view_.robot_face;
  b.gaze = unit_or(look - b.face, f);
  (void)t;
}

void SimHuman::set_arm(int side, const Vec3& palm_target, const Vec3& palm_normal, double curl) {
  HumanBody& b = body_;
  const std::size_t k = static_cast<std::size_t>(side);
  const Vec3& s = b.shoulder[k];
  const double sign = side == 0 ? -1.0 : 1.0;
  const Vec3 dir = unit_or(palm_target - s, -Vec3::UnitZ());
  Vec3 wrist = palm_target - dir * hand_len_;
  const Vec3 hint = -Vec3::UnitZ() + 0.4 * sign * b.left() - 0.2 * b.forward();
  b.elbow[k] = elbow_of(s, wrist, upper_arm_, forearm_, hint);
  b.wrist[k] = wrist;
  const Vec3 x = dir;  // the wrist bends so that the hand points from the shoulder to the target
  b.palm[k] = wrist + x * hand_len_;
  const Vec3 y = unit_or(palm_normal - palm_normal.dot(x) * x, unit_or(x.cross(Vec3::UnitZ()), Vec3::UnitY()));
  b.hand_frame[k].col(0) = x;
  b.hand_frame[k].col(1) = y;
  b.hand_frame[k].col(2) = x.cross(y);
  b.finger_curl[k] = curl;
}

}  // namespace hs

namespace hs {

void human_primitives(const HumanBody& b, std::vector<RayPrimitive>& out) {
  using L = SurfaceLabel;
  const double h = b.height;
  const Vec3 f = b.forward(), l = b.left(), z = Vec3::UnitZ();
  Iso3 torso = Iso3::Identity();
  torso.linear().col(0) = f;
  torso.linear().col(1) = l;
  torso.linear().col(2) = z;
  torso.translation() = 0.5 * (b.chest + b.pelvis) + z * 0.03 * h;
  out.push_back(RayPrimitive::ellipsoid(torso, Vec3(0.065 * h, 0.11 * h, 0.17 * h), L::kHumanBody));
  Iso3 pelvis = torso;
  pelvis.translation() = b.pelvis;
  out.push_back(RayPrimitive::ellipsoid(pelvis, Vec3(0.06 * h, 0.1 * h, 0.06 * h), L::kHumanBody));
  out.push_back(RayPrimitive::capsule(b.chest + z * 0.1 * h, b.head - z * 0.04 * h, 0.03 * h, L::kHumanBody));
  out.push_back(RayPrimitive::sphere(b.head, 0.062 * h, L::kHumanBody));
  for (int s = 0; s < 2; ++s) {
    const std::size_t k = static_cast<std::size_t>(s);
    out.push_back(RayPrimitive::capsule(b.shoulder[k], b.elbow[k], 0.027 * h, L::kHumanArm));
    out.push_back(RayPrimitive::capsule(b.elbow[k], b.wrist[k], 0.022 * h, L::kHumanArm));
    out.push_back(RayPrimitive::capsule(b.hip[k], b.knee[k], 0.04 * h, L::kHumanBody));
    out.push_back(RayPrimitive::capsule(b.knee[k], b.ankle[k], 0.03 * h, L::kHumanBody));
    // hand: palm plate, four fingers and a thumb, curling towards the palm normal
    const L hand = s == 0 ? L::kHumanHandRight : L::kHumanHandLeft;
    const Mat3& fr = b.hand_frame[k];
    const Vec3 x = fr.col(0), y = fr.col(1), t = fr.col(2);
    Iso3 palm = Iso3::Identity();
    palm.linear() = fr;
    palm.translation() = b.palm[k];
    out.push_back(RayPrimitive::box(palm, Vec3(0.025 * h, 0.008 * h, 0.024 * h), L(hand)));
    const double curl = b.finger_curl[k] * 1.3;
    const double len = 0.045 * h;
    for (int fi = 0; fi < 4; ++fi) {
      const double across = (fi - 1.5) * 0.0125 * h;
      const Vec3 base = b.palm[k] + x * 0.025 * h + t * across;
      const Vec3 mid = base + (x * std::cos(curl * 0.6) + y * std::sin(curl * 0.6)) * 0.5 * len;
      const Vec3 tip = mid + (x * std::cos(curl * 1.4) + y * std::sin(curl * 1.4)) * 0.45 * len;
      out.push_back(RayPrimitive::capsule(base, mid, 0.0052 * h, L(hand)));
      out.push_back(RayPrimitive::capsule(mid, tip, 0.0047 * h, L(hand)));
    }
    const Vec3 thumb_base = b.palm[k] - t * 0.022 * h;
    const Vec3 thumb_tip = thumb_base + (x * 0.6 - t * 0.5 + y * (0.3 + 0.5 * b.finger_curl[k])).normalized() * 0.035 * h;
    out.push_back(RayPrimitive::capsule(thumb_base, thumb_tip, 0.006 * h, L(hand)));
  }
}

}  // namespace hs
