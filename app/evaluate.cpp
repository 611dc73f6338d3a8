#include "evaluate.hpp"

#include "session.hpp"
#include "hs/model/chain.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace hs::app {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool falls(ObjectHolder h) {
  return h == ObjectHolder::kFalling || h == ObjectHolder::kFloor;
}

/// "adapt -> retreat: reach_failed (collision stop)": one transition, short enough to group by.
std::string describe(const PhaseTransition& tr) {
  std::string s = std::string(to_string(tr.from)) + " -> " + std::string(to_string(tr.to)) + ": " +
                  std::string(to_string(tr.cause));
  if (!tr.detail.empty()) s += " (" + tr.detail + ")";
  return s;
}

/// The phase boundaries of one handover attempt (from an entry into base_reach that is not a
/// regrasp's return).
struct Attempt {
  Seconds base_entry = 0;
  std::optional<Seconds> motion_start, adapt_entry, close_time, transfer_entry, transfer_end, retreat_end;
  double min_distance = kNan;
  std::string reach_note;
  std::optional<Side> arm;
  std::optional<TransitionCause> last_trigger;  ///< of the latest transition into transfer
};

double span(const std::optional<Seconds>& a, const std::optional<Seconds>& b) {
  return a && b ? *b - *a : kNan;
}

}  // namespace

std::string reason_group(const std::string& reason) {
  const auto at = [&](std::size_t k) { return k < reason.size() ? static_cast<unsigned char>(reason[k]) : '\0'; };
  const auto digit = [&](std::size_t k) { return std::isdigit(at(k)) != 0; };
  const auto skip_digits = [&](std::size_t k) {
    while (digit(k)) ++k;
    return k;
  };
  std::string out;
  std::size_t i = 0;
  while (i < reason.size()) {
    // a number: [+-]digits[.digits][e[+-]digits], not part of a word such as "j0"
    std::size_t k = (at(i) == '-' || at(i) == '+') && digit(i + 1) ? i + 1 : i;
    const bool in_word = i > 0 && (std::isalnum(at(i - 1)) != 0 || at(i - 1) == '_');
    if (!digit(k) || in_word) {
      out += reason[i++];
      continue;
    }
    k = skip_digits(k);
    if (at(k) == '.' && digit(k + 1)) k = skip_digits(k + 1);
    if (at(k) == 'e' || at(k) == 'E') {
      const std::size_t e = at(k + 1) == '-' || at(k + 1) == '+' ? k + 2 : k + 1;
      if (digit(e)) k = skip_digits(e);
    }
    out += '#';
    i = k;
  }
  return out;
}

std::optional<Seconds> EvaluationRecord::reach_end() const {
  if (reach_end_by_palm) return close_time;
  return transfer_entry;
}
double EvaluationRecord::reach_s() const {
  return span(reach_start, reach_end());
}
double EvaluationRecord::transfer_s() const {
  return span(reach_end(), transfer_end);
}
double EvaluationRecord::retreat_s() const {
  return span(transfer_end, retreat_end);
}

static Vec3 held_point(const SimWorld& world) {
  // where the person's hand holds the object, or would hold it: the object's centre while the
  // person has it, else the palm moved back by the grip offset the person keeps from the centre
  // (6 cm above, 4 cm towards the body). The thesis's "human hand" is the tracked hand shifted by
  // that offset, the same distance the visual trigger measures; the bare palm can never come
  // within 4.5 cm of a robot hand that holds (or is to hold) the object at its handover frame.
  const SimObjectState& object = world.object();
  if (object.holder == ObjectHolder::kHuman) return object.pose.translation();
  const SimHuman& human = world.human();
  const Vec3& palm = human.body().palm[static_cast<std::size_t>(human.hand())];
  return palm - (human.grip_point(object.pose) - object.pose.translation());
}

EvaluationRecord run_evaluation_trial(const RobotModel& model, const Params& params, const Trial& trial,
                                      const std::filesystem::path& bt_directory, const EvaluateLimits& limits,
                                      const std::filesystem::path& record) {
  EvaluationRecord r;
  r.trial = trial;
  Session session(model, params, trial.scenario, trial.seed, bt_directory);
  if (!record.empty()) session.start_recording(record);
  const SimWorld& world = session.world();
  const HandoverBehavior& behavior = session.stack().behavior();
  r.robot_gives = world.object().holder == ObjectHolder::kRobot;
  // the handover arm is chosen per handover (when its reach starts): both frames, picked per tick
  const int handover_links[2] = {model.require_link(handover_frame(params.model.frames, Side::kRight)),
                                 model.require_link(handover_frame(params.model.frames, Side::kLeft))};
  const Seconds end = std::min(trial.scenario.duration, limits.max_duration);

  std::size_t seen = 0;                // transitions looked at
  std::optional<Attempt> current;      // the attempt in progress (or the last one)
  std::optional<Attempt> transferred;  // the attempt that released / verified
  std::optional<Seconds> person_done;
  std::optional<HandoverPhase> phase_at_drop;
  bool over = false;
  while (!over) {
    session.tick();
    const Seconds now = session.now();

    // the behaviour's new transitions
    const auto& transitions = behavior.transitions();
    for (; seen < transitions.size(); ++seen) {
      const PhaseTransition& tr = transitions[seen];
      if (tr.to == HandoverPhase::kBaseReach && tr.from != HandoverPhase::kTransfer) current = Attempt{tr.t};
      if (tr.from == HandoverPhase::kBaseReach && tr.to == HandoverPhase::kAdapt && current && !current->adapt_entry)
        current->adapt_entry = tr.t;
      if (tr.to == HandoverPhase::kTransfer) {
        ++r.transfers;
        if (!r.trigger) {
          r.trigger = tr.cause;
          r.trigger_time = tr.t;
        }
        if (tr.from == HandoverPhase::kBaseReach) r.in_motion = true;
        if (current && !current->transfer_entry) current->transfer_entry = tr.t;
        if (current) current->last_trigger = tr.cause;
      }
      if (tr.from == HandoverPhase::kTransfer && tr.to == HandoverPhase::kRetreat &&
          (tr.cause == TransitionCause::kReleased || tr.cause == TransitionCause::kVerified) && current) {
        current->transfer_end = tr.t;
        transferred = current;
      }
      if (tr.from == HandoverPhase::kRetreat && tr.to == HandoverPhase::kIdle &&
          tr.cause == TransitionCause::kAtReady) {
        if (current && current->transfer_end && !current->retreat_end) {
          current->retreat_end = tr.t;
          transferred = current;
        }
        r.end = TrialEnd::kIdle;
        over = true;
      }
    }

    // the arm's motion and how close the handover frame comes to the person's palm
    if (current && in_handover(behavior.phase()) && !current->transfer_end) {
      const Reach& reach = session.motion().reach();
      if (!current->motion_start && reach.active() && reach.started() >= current->base_entry - 1e-9) {
        current->motion_start = std::max(reach.started(), current->base_entry);
        current->arm = session.motion().arm();
      }
      if (!reach.reason().empty() && reach.started() >= current->base_entry - 1e-9)
        current->reach_note = std::string(to_string(reach.status())) + ": " + reach.reason();
      if (current->motion_start) {
        const int link = handover_links[static_cast<int>(session.motion().arm())];
        const Iso3 frame = model.relative_pose(session.perception().scene_builder().joint_positions(), link);
        const double d = (frame.translation() - held_point(world)).norm();
        if (!(current->min_distance <= d)) current->min_distance = d;
        if (!current->close_time && d < limits.close_distance) current->close_time = now;
      }
    }

    const ObjectHolder holder = world.object().holder;
    if (falls(holder) && !phase_at_drop) phase_at_drop = behavior.phase();
    if (!person_done && world.human().truth().phase == HumanPhase::kDone) person_done = now;

    if (over) break;
    const HandoverPhase phase = behavior.phase();
    if ((phase == HandoverPhase::kHeld || phase == HandoverPhase::kStopped) &&
        now - behavior.phase_since() >= limits.settle) {
      r.end = phase == HandoverPhase::kHeld ? TrialEnd::kHeld : TrialEnd::kStopped;
      break;
    }
    // the person is done: over unless the robot is still transferring or retreating (both end by
    // themselves, at the latest by their timeouts)
    if (person_done && now >= *person_done + limits.settle && phase != HandoverPhase::kTransfer &&
        phase != HandoverPhase::kRetreat) {
      r.end = TrialEnd::kPersonDone;
      break;
    }
    if (now >= end - 1e-9) {
      r.end = TrialEnd::kDuration;
      break;
    }
  }

  // ---- what happened -------------------------------------------------------------------------
  r.end_time = session.now();
  r.final_phase = behavior.phase();
  const ObjectHolder holder = world.object().holder;
  r.final_holder = std::string(kObjectHolderNames[static_cast<int>(holder)]);
  r.drop_time = world.drop_time();
  const HumanTruth& truth = world.human().truth();
  r.persona = std::string(kPersonaNames[static_cast<int>(truth.persona)]);
  r.hand = truth.hand == Side::kRight ? "right" : "left";
  r.style = std::string(kTransferStyleNames[static_cast<int>(truth.style)]);
  r.person_force = truth.force;
  r.regrasps = behavior.regrasps();
  if (truth.contact_time >= 0) r.contact_time = truth.contact_time;
  r.logic_triggers = static_cast<int>(session.transfer().logic().triggers().size());

  const Attempt* a = transferred ? &*transferred : current ? &*current : nullptr;
  if (a) {
    r.base_reach_entry = a->base_entry;
    r.reach_start = a->motion_start;
    r.adapt_entry = a->adapt_entry;
    r.transfer_entry = a->transfer_entry;
    r.transfer_end = a->transfer_end;
    r.retreat_end = a->retreat_end;
    r.min_palm_distance = a->min_distance;
    r.reach_note = a->reach_note;
    if (a->transfer_end) r.final_trigger = a->last_trigger;
    if (a->arm) r.arm = *a->arm == Side::kRight ? "right" : "left";
    // the reach ends when the hands meet, or at the transfer's start when a trigger came first
    // (the thesis's Transfer begins at d < 4.5 cm; a force trigger or a regrasp lies inside it)
    if (a->close_time && (!a->transfer_entry || *a->close_time <= *a->transfer_entry)) {
      r.close_time = a->close_time;
      r.reach_end_by_palm = true;
    }
  }

  const auto& transitions = behavior.transitions();
  // the transition that ended the last handover attempt, if any
  const auto exit = std::find_if(transitions.rbegin(), transitions.rend(),
                                 [](const PhaseTransition& tr) { return in_handover(tr.from) && !in_handover(tr.to); });
  const bool dropped = r.drop_time.has_value() || phase_at_drop.has_value() || falls(holder);
  const bool with_receiver = r.robot_gives ? holder == ObjectHolder::kHuman : holder == ObjectHolder::kRobot;
  if (dropped) {
    r.outcome = TrialOutcome::kDrop;
    r.reason = "dropped in " + std::string(to_string(phase_at_drop.value_or(r.final_phase)));
    if (r.trigger) r.reason += " after a " + std::string(to_string(*r.trigger)) + " trigger";
  } else if (r.final_phase == HandoverPhase::kHeld || r.final_phase == HandoverPhase::kStopped) {
    r.outcome = TrialOutcome::kStuck;
    const auto it = std::find_if(transitions.rbegin(), transitions.rend(),
                                 [&](const PhaseTransition& tr) { return tr.to == r.final_phase; });
    r.reason = it != transitions.rend() ? describe(*it) : std::string(to_string(r.final_phase));
  } else if (holder == ObjectHolder::kBoth) {
    r.outcome = TrialOutcome::kStuck;
    r.reason = "held by both at the end (robot " + std::string(to_string(r.final_phase)) + ")";
    if (exit != transitions.rend()) r.reason += " after " + describe(*exit);
  } else if (with_receiver && (r.final_phase == HandoverPhase::kIdle || r.final_phase == HandoverPhase::kRetreat)) {
    r.outcome = TrialOutcome::kSuccess;
    if (!transferred)
      r.reason = "with the receiver without release / verify";
    else
      r.reason = r.robot_gives ? "released" : "verified";
    if (r.final_phase == HandoverPhase::kRetreat) r.reason += ", still retreating at the end";
  } else {
    r.outcome = TrialOutcome::kMissed;
    if (in_handover(r.final_phase))
      r.reason = "still in " + std::string(to_string(r.final_phase)) + " at the end";
    else if (exit != transitions.rend())
      r.reason = describe(*exit);
    else
      r.reason = "no handover started (robot " + std::string(to_string(r.final_phase)) + ")";
    if (with_receiver) r.reason = "object with the receiver but the robot in " + std::string(to_string(r.final_phase));
    if (a && !a->motion_start)
      r.reason += "; the arm never moved" + (r.reach_note.empty() ? "" : " (reach " + r.reach_note + ")");
    if (truth.gave_up_time >= 0) r.reason += "; the person gave up";
  }
  return r;
}

}  // namespace hs::app
