// The robot's gaze behaviour (HANDOVER.md §9, thesis 6.2 and 9.2.1): which target to look at, and
// where that target is. Two parts, called one after the other every gaze tick:
//
//   GazePlanner  the pattern of Table 6.1: per handover phase a main gaze (state and intent) and
//                sub gazes (glances) that interrupt it so the robot does not stare. Durations are
//                Gaussian deviates clamped to bounds, plus a transition time (thesis 6.2.2). A phase
//                (or role) change restarts the pattern at once.
//   GazeRelay    the thesis's gaze_relay (9.2.1): takes the wanted target kind and the newest
//                positions of all targets, holds every gaze for a minimum duration without
//                blocking the caller, forwards a moving target's newest position every tick, drops
//                stale positions and falls back to the neutral point.
//
// The head controller (head_controller.hpp) turns the relay's point into neck, eye and lid motion.
// This module owns the pattern state (with its seeded generator) and the relay's commitment; it
// reads targets, it never looks them up itself.
#pragma once

#include "hs/common/math.hpp"
#include "hs/common/rng.hpp"
#include "hs/common/types.hpp"
#include "hs/params/gaze.hpp"

#include <array>
#include <cstddef>
#include <deque>
#include <optional>
#include <string_view>
#include <vector>

namespace hs {

/// What the robot looks at.
enum class GazeTargetKind {
  kNeutral,  ///< the neutral point (relay fallback)
  kPersonFace,
  kPersonLeftHand,
  kPersonRightHand,
  kPersonChest,
  kObject,        ///< the handed-over object
  kOtp,           ///< the predicted (integrated) OTP
  kRobotLeftEef,  ///< the robot's own end effector (handover frame)
  kRobotRightEef,
  kLookLeft,  ///< searching for someone (idle)
  kLookRight,
  kStraight,  ///< straight ahead (end of the retreat)
};
inline constexpr std::size_t kGazeTargetKindCount = 12;
inline constexpr std::string_view kGazeTargetKindNames[kGazeTargetKindCount] = {
    "neutral", "person_face",    "person_left_hand", "person_right_hand", "person_chest", "object",
    "otp",     "robot_left_eef", "robot_right_eef",  "look_left",         "look_right",   "straight"};
inline std::string_view to_string(GazeTargetKind k) {
  return kGazeTargetKindNames[static_cast<std::size_t>(k)];
}

/// The handover phases as far as the gaze cares (Table 6.1). Reach covers Base Reach 2(a) and the
/// Adapt 2(b) that repeats its pattern; keep the phase at kReach across that boundary so the
/// pattern goes on rather than restarting.
enum class GazePhase { kIdle, kApproach, kReach, kReachDone, kTransfer, kRetreat };
inline constexpr std::string_view kGazePhaseNames[] = {"idle",       "approach", "reach",
                                                       "reach_done", "transfer", "retreat"};
inline std::string_view to_string(GazePhase p) {
  return kGazePhaseNames[static_cast<int>(p)];
}

/// The robot's role in the handover.
enum class GazeRole { kGiver, kReceiver };
inline constexpr std::string_view kGazeRoleNames[] = {"giver", "receiver"};
inline std::string_view to_string(GazeRole r) {
  return kGazeRoleNames[static_cast<int>(r)];
}

/// What the planner needs to know each tick.
struct GazeContext {
  GazePhase phase = GazePhase::kIdle;
  GazeRole role = GazeRole::kGiver;
  bool otp_available = false;       ///< an OTP prediction exists (the human started to reach)
  Side robot_arm = Side::kRight;    ///< the arm that reaches: "EEF" means its end effector
  Side person_hand = Side::kRight;  ///< the person's tracked hand: "hand" means that one
};

/// One gaze of the pattern: the target kind from `start` until `end` (= start + duration +
/// transition).
struct GazeEntry {
  GazeTargetKind kind = GazeTargetKind::kNeutral;
  bool main = true;  ///< main gaze, or a sub gaze (glance)
  Seconds start = 0;
  Seconds end = 0;
  Seconds duration = 0;  ///< the clamped Gaussian draw, without the transition time
  GazePhase phase = GazePhase::kIdle;
};

/// A Gaussian deviate with the parameters' mean and sd, clamped to [min, max] (thesis 6.2.2).
double draw_gaze_duration(Rng& rng, const GazeDurationParams& p);

/// The gaze pattern of a phase (Table 6.1, with the Base Reach order of thesis 9.2.3).
struct GazePattern {
  std::vector<GazeTargetKind> mains;  ///< main gazes in order ("face -> object")
  bool cycle = false;                 ///< repeat the main sequence (else the last one repeats)
  std::vector<GazeTargetKind> subs;   ///< glances, taken in turn
};
GazePattern gaze_pattern(const GazeContext& context);

class GazePlanner {
 public:
  explicit GazePlanner(std::uint64_t seed) : rng_(seed), glance_rng_(Rng(seed).fork("glance")) {}

  /// Advances the pattern to `now` and returns the target kind wanted now. A change of phase or
  /// role restarts the pattern at `now`; an OTP that appears makes the next glance go to it.
  GazeTargetKind step(Seconds now, const GazeContext& context, const GazePatternParams& p);
  GazeTargetKind step(Seconds now, GazePhase phase, GazeRole role, bool otp_available, const GazePatternParams& p) {
    GazeContext c;
    c.phase = phase;
    c.role = role;
    c.otp_available = otp_available;
    return step(now, c, p);
  }

  /// The entry that runs now (valid after the first step).
  const GazeEntry& current() const { return current_; }
  /// Finished entries, oldest first (at most p.history), and the current one last.
  const std::deque<GazeEntry>& history() const { return history_; }
  bool started() const { return started_; }

 private:
  void restart(Seconds now, const GazeContext& c, const GazePatternParams& p);
  GazeEntry next_entry(Seconds start, const GazeContext& c, const GazePatternParams& p);
  void push_history(const GazeEntry& e, const GazePatternParams& p);

  Rng rng_;         // durations
  Rng glance_rng_;  // whether a glance follows (its own stream: glance_chance leaves durations alone)
  bool started_ = false;
  GazeContext context_;
  GazeEntry current_;
  std::deque<GazeEntry> history_;
  std::size_t main_index_ = 0;  // next main gaze of the sequence
  std::size_t sub_index_ = 0;   // next glance
  bool otp_seen_ = false;       // the OTP was available at an earlier tick of this phase
  bool otp_next_ = false;       // the next glance goes to the OTP (it just appeared)
};

/// A target position (world frame) and when it was measured.
struct StampedPoint {
  Vec3 position = Vec3::Zero();
  Seconds stamp = 0;
};

/// The newest known position of every target kind (world frame); nothing = unknown. The relay
/// makes the neutral, searching and straight points itself.
struct GazeTargets {
  std::array<std::optional<StampedPoint>, kGazeTargetKindCount> points{};
  void set(GazeTargetKind k, const Vec3& position, Seconds stamp) {
    points[static_cast<std::size_t>(k)] = StampedPoint{position, stamp};
  }
  void clear(GazeTargetKind k) { points[static_cast<std::size_t>(k)].reset(); }
  const std::optional<StampedPoint>& get(GazeTargetKind k) const { return points[static_cast<std::size_t>(k)]; }
};

/// The relay's output for one tick.
struct GazeOutput {
  Vec3 point = Vec3::Zero();                         ///< where to look, world frame
  GazeTargetKind kind = GazeTargetKind::kNeutral;    ///< the target the relay looks at (committed)
  GazeTargetKind wanted = GazeTargetKind::kNeutral;  ///< what was asked for this tick
  bool fallback = false;                             ///< `kind` had no fresh position: `point` is the neutral point
  Seconds since = 0;                                 ///< when the relay committed to `kind`
  Seconds age = 0;                                   ///< age of the forwarded position (0 for points the relay makes)
};

/// True for the kinds whose point the relay makes itself from the head base frame.
bool relay_made_kind(GazeTargetKind k);

class GazeRelay {
 public:
  /// One tick. `head_base` is the head base frame in the world with the head joints at zero (so
  /// the neutral point follows the torso but not the head's own motion, which would chase it).
  GazeOutput step(Seconds now, GazeTargetKind wanted, const GazeTargets& targets, const Iso3& head_base,
                  const GazeRelayParams& p);
  const std::optional<GazeOutput>& last() const { return last_; }
  /// How often the relay held a gaze instead of switching at once (minimum duration).
  int held_count() const { return held_; }

 private:
  std::optional<GazeOutput> last_;
  GazeTargetKind committed_ = GazeTargetKind::kNeutral;
  Seconds committed_at_ = 0;
  bool started_ = false;
  int held_ = 0;
};

}  // namespace hs
