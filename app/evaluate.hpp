// One trial of `evaluate` (HANDOVER.md §11, thesis 10.1.2, Figs 10.4–10.8): a whole session on the
// simulator, ticked until the handover is over, and what it gives for the thesis's figures — the
// outcome (success / drop / stuck / missed), the modality of the trigger that started the transfer,
// the durations of the reach, transfer and retreat phases, the in-motion shortcut, the regrasps.
// docs/evaluation.md defines each; cmd_evaluate.cpp runs the trial matrix and writes the report.
#pragma once

#include "eval_common.hpp"

#include "hs/behavior/behavior.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/params.hpp"

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace hs::app {

enum class TrialOutcome { kSuccess, kDrop, kStuck, kMissed };
inline constexpr std::string_view kTrialOutcomeNames[] = {"success", "drop", "stuck", "missed"};
inline constexpr int kTrialOutcomeCount = 4;

/// How a trial is run and scored (fixed by the thesis's protocol; named here, not parameters).
struct EvaluateLimits {
  Seconds max_duration = 40.0;    ///< [s] a trial never runs longer (nor longer than its scenario)
  Seconds settle = 2.0;           ///< [s] held / stopped this long, or this long after the person is done: over
  double close_distance = 0.045;  ///< [m] handover frame to the person's held object: reach over (thesis 10.1.2)
};

/// Why the trial loop stopped.
enum class TrialEnd { kIdle, kHeld, kStopped, kPersonDone, kDuration };
inline constexpr std::string_view kTrialEndNames[] = {"idle", "held", "stopped", "person_done", "duration"};

struct EvaluationRecord {
  Trial trial;
  bool robot_gives = false;  ///< the robot held the object at the start (the person takes it)
  std::string persona;       ///< the simulated person's persona (the trial's choice resolved), kPersonaNames
  std::string hand;          ///< the person's active hand: right / left
  std::string style;         ///< the person's transfer style, kTransferStyleNames
  double person_force = 0;   ///< [N] the push or pull the person means to exert (0: none)
  TrialOutcome outcome = TrialOutcome::kMissed;
  std::string reason;      ///< why this outcome, e.g. "adapt -> retreat: reach_failed (...)"
  std::string reach_note;  ///< the reach's last complaint in the attempt ("rejected: ..."), if any
  std::string arm;         ///< the handover arm of the attempt (right / left) once it moved, else empty
  TrialEnd end = TrialEnd::kDuration;
  Seconds end_time = 0;
  HandoverPhase final_phase = HandoverPhase::kIdle;
  std::string final_holder;  ///< kObjectHolderNames
  std::optional<Seconds> drop_time;

  /// The behaviour's first transition into transfer: its cause (visual, force, both, operator) and time.
  std::optional<TransitionCause> trigger;
  std::optional<Seconds> trigger_time;
  /// The cause of the transition into transfer that led to the release / verify (after regrasps
  /// not the first one); nothing when the object never changed hands that way.
  std::optional<TransitionCause> final_trigger;
  int transfers = 0;       ///< transitions into transfer (more than one after regrasps)
  int logic_triggers = 0;  ///< the transfer logic's triggers in the last monitoring
  bool in_motion = false;  ///< a base_reach -> transfer transition (the in-motion shortcut)
  int regrasps = 0;        ///< the behaviour's regrasps of the last handover

  /// Phase boundaries of the handover that transferred the object (or of the last attempt), as
  /// simulated times; see docs/evaluation.md.
  std::optional<Seconds> base_reach_entry;  ///< the behaviour entered base_reach
  std::optional<Seconds> reach_start;       ///< the arm began to move: max(base_reach entry, the reach's start)
  std::optional<Seconds> adapt_entry;       ///< base_reach -> adapt (the adaption took over), if it came
  std::optional<Seconds> contact_time;      ///< the person's hand took hold of the object (last time; simulated truth)
  std::optional<Seconds> close_time;        ///< handover frame within close_distance of the held point (first time)
  std::optional<Seconds> transfer_entry;    ///< the first transition into transfer of the attempt
  std::optional<Seconds> transfer_end;      ///< transfer -> retreat, released / verified
  std::optional<Seconds> retreat_end;       ///< retreat -> idle, at_ready
  bool reach_end_by_palm = false;           ///< the reach ended by the distance (else: at the transfer entry)
  double min_palm_distance = std::numeric_limits<double>::quiet_NaN();  ///< [m] over the reach and transfer

  /// The reach end: the close time, or the transfer entry when the hand never came that close.
  std::optional<Seconds> reach_end() const;
  /// Phase durations [s]; NaN where a boundary is missing.
  double reach_s() const;
  double transfer_s() const;
  double retreat_s() const;
  /// Visual or both-at-once.
  bool visual_trigger() const {
    return trigger && (*trigger == TransitionCause::kVisual || *trigger == TransitionCause::kBoth);
  }
};

/// `reason` with every number replaced by "#", so that reasons that differ only in a distance or a
/// time fall into one group ("not within # m after # s (# m left)").
std::string reason_group(const std::string& reason);

/// Runs one trial: a Session on trial.scenario with trial.seed, ticked until the handover is over,
/// then classified. Deterministic; thread-safe for a shared `model`. `record`: also write the trial
/// to this bag (empty: not recorded).
EvaluationRecord run_evaluation_trial(const RobotModel& model, const Params& params, const Trial& trial,
                                      const std::filesystem::path& bt_directory, const EvaluateLimits& limits = {},
                                      const std::filesystem::path& record = {});

}  // namespace hs::app
