#include "hs/gaze/gaze.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

namespace {

using K = GazeTargetKind;

K person_hand(Side s) {
  return s == Side::kLeft ? K::kPersonLeftHand : K::kPersonRightHand;
}
K robot_eef(Side s) {
  return s == Side::kLeft ? K::kRobotLeftEef : K::kRobotRightEef;
}

// A planner that was not stepped for this long starts its schedule afresh instead of replaying
// every gaze it missed (a paused session, a seek in a recording).
constexpr Seconds kMaxCatchUp = 30.0;

}  // namespace

double draw_gaze_duration(Rng& rng, const GazeDurationParams& p) {
  const double lo = std::min(p.min, p.max);
  const double hi = std::max(p.min, p.max);
  return rng.clamped_normal(p.mean, std::max(0.0, p.sd), lo, hi);
}

GazePattern gaze_pattern(const GazeContext& c) {
  const K hand = person_hand(c.person_hand);
  const K eef = robot_eef(c.robot_arm);
  switch (c.phase) {
    case GazePhase::kIdle:
      return {{K::kLookLeft, K::kLookRight}, true, {}};
    case GazePhase::kApproach:
      return {{K::kPersonFace, K::kObject}, false, {hand, K::kPersonChest}};
    case GazePhase::kReach: {
      // thesis 9.2.3: the giver looks from its EEF to the human hand into the face, the receiver
      // the other way round; the pattern repeats while the reach lasts
      std::vector<K> mains = {eef, hand, K::kPersonFace};
      if (c.role == GazeRole::kReceiver) std::reverse(mains.begin(), mains.end());
      std::vector<K> subs = {K::kObject};
      if (c.otp_available) subs.push_back(K::kOtp);
      return {mains, true, subs};
    }
    case GazePhase::kReachDone:
      return {{K::kPersonFace, K::kObject}, false, {hand}};
    case GazePhase::kTransfer:
      return {{K::kObject}, false, {hand, K::kPersonFace}};
    case GazePhase::kRetreat:
      return {{eef, K::kStraight}, false, {}};
  }
  return {{K::kNeutral}, false, {}};
}

GazeTargetKind GazePlanner::step(Seconds now, const GazeContext& c, const GazePatternParams& p) {
  if (!started_ || c.phase != context_.phase || c.role != context_.role || now < current_.start ||
      now - current_.end > kMaxCatchUp) {
    restart(now, c, p);
    return current_.kind;
  }
  // an OTP that appears is looked at with the next glance ("as soon as an OTP is available")
  if (c.otp_available && !otp_seen_) otp_next_ = true;
  otp_seen_ = otp_seen_ || c.otp_available;
  context_ = c;
  while (now >= current_.end) {
    current_ = next_entry(current_.end, c, p);
    push_history(current_, p);
  }
  return current_.kind;
}

void GazePlanner::restart(Seconds now, const GazeContext& c, const GazePatternParams& p) {
  started_ = true;
  context_ = c;
  main_index_ = 0;
  sub_index_ = 0;
  otp_seen_ = c.otp_available;
  otp_next_ = c.otp_available;
  current_ = GazeEntry{};
  current_.main = false;  // so the new pattern opens with its first main gaze
  current_ = next_entry(now, c, p);
  push_history(current_, p);
}

GazeEntry GazePlanner::next_entry(Seconds start, const GazeContext& c, const GazePatternParams& p) {
  const GazePattern pattern = gaze_pattern(c);
  GazeEntry e;
  e.start = start;
  e.phase = c.phase;
  // a glance interrupts after each main gaze (with glance_chance), never two glances in a row
  const bool glance = current_.main && !pattern.subs.empty() && glance_rng_.chance(p.glance_chance);
  if (glance) {
    const auto otp = std::find(pattern.subs.begin(), pattern.subs.end(), K::kOtp);
    if (otp_next_ && otp != pattern.subs.end()) {
      e.kind = K::kOtp;
      sub_index_ = static_cast<std::size_t>(otp - pattern.subs.begin()) + 1;
      otp_next_ = false;
    } else {
      e.kind = pattern.subs[sub_index_ % pattern.subs.size()];
      ++sub_index_;
    }
    e.main = false;
    e.duration = draw_gaze_duration(rng_, p.sub);
  } else {
    const std::size_t n = pattern.mains.size();
    e.kind = pattern.mains[std::min(main_index_, n - 1)];
    main_index_ = main_index_ + 1 < n ? main_index_ + 1 : (pattern.cycle ? 0 : n - 1);
    e.main = true;
    e.duration = draw_gaze_duration(rng_, p.main);
  }
  e.end = start + e.duration + std::max(0.0, p.transition);
  return e;
}

void GazePlanner::push_history(const GazeEntry& e, const GazePatternParams& p) {
  history_.push_back(e);
  const auto cap = static_cast<std::size_t>(std::max(1, p.history));
  while (history_.size() > cap) history_.pop_front();
}

bool relay_made_kind(GazeTargetKind k) {
  return k == K::kNeutral || k == K::kStraight || k == K::kLookLeft || k == K::kLookRight;
}

namespace {

// The point of a kind the relay makes itself, in the head base frame.
Vec3 made_point(GazeTargetKind k, const GazeRelayParams& p) {
  switch (k) {
    case K::kLookLeft:
      return Eigen::AngleAxisd(p.search_yaw, Vec3::UnitZ()) * p.neutral;
    case K::kLookRight:
      return Eigen::AngleAxisd(-p.search_yaw, Vec3::UnitZ()) * p.neutral;
    default:
      return p.neutral;  // neutral and straight ahead
  }
}

struct Resolved {
  Vec3 point;
  Seconds age = 0;
};

std::optional<Resolved> resolve(Seconds now, GazeTargetKind k, const GazeTargets& targets, const Iso3& head_base,
                                const GazeRelayParams& p) {
  if (relay_made_kind(k)) return Resolved{head_base * made_point(k, p), 0.0};
  const auto& s = targets.get(k);
  if (!s || !s->position.allFinite()) return std::nullopt;
  const Seconds age = std::max(0.0, now - s->stamp);  // a stamp ahead of now counts as fresh
  if (age > p.stale_age) return std::nullopt;
  return Resolved{s->position, age};
}

}  // namespace

GazeOutput GazeRelay::step(Seconds now, GazeTargetKind wanted, const GazeTargets& targets, const Iso3& head_base,
                           const GazeRelayParams& p) {
  if (!started_) {
    started_ = true;
    committed_ = wanted;
    committed_at_ = now;
  } else if (wanted != committed_) {
    // the minimum duration is kept without blocking anyone: the wish is simply granted later,
    // unless the committed target is gone (then the robot already looks at the neutral point)
    const bool held_long_enough = now - committed_at_ >= p.min_duration;
    const bool committed_missing = !resolve(now, committed_, targets, head_base, p);
    const bool wanted_present = resolve(now, wanted, targets, head_base, p).has_value();
    if (held_long_enough || (committed_missing && wanted_present)) {
      committed_ = wanted;
      committed_at_ = now;
    } else if (!last_ || last_->wanted != wanted) {
      ++held_;  // one count per deferred wish
    }
  }
  GazeOutput out;
  out.kind = committed_;
  out.wanted = wanted;
  out.since = committed_at_;
  if (const auto r = resolve(now, committed_, targets, head_base, p)) {
    out.point = r->point;
    out.age = r->age;
  } else {
    out.point = head_base * p.neutral;
    out.fallback = true;
  }
  last_ = out;
  return out;
}

}  // namespace hs
