// Annotation of a recording: per handover, when each phase began, the trigger modality, the
// reaction and transfer times — the measures of the thesis's studies (HANDOVER.md §3, §11) — from the
// decisions the stack recorded (or made again in a re-run). And the comparison of two decision
// streams of the same sensor data, handover by handover (the re-run report).
//
// A handover is the stretch from the robot turning to a person (idle -> approach) to its return to
// idle, when a reach happened in it. Its measures:
//   reaction  = reach start - approach start: how long the person took to start the handover once
//               the robot was facing them (the robot's proactive reach counts too);
//   reach     = transfer start - reach start (base reach and adaption until a trigger);
//   transfer  = retreat start - transfer start (trigger to released / verified, regrasps included);
//   retreat   = back at idle - retreat start.
#pragma once

#include "hs/io/recording.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hs {

struct HandoverAnnotation {
  int index = 0;  ///< 1-based, in time order
  std::optional<Seconds> approach, reach, adapt, transfer, retreat, end;
  std::string reach_cause;     ///< why the reach began: onset, operator, ...
  std::string trigger;         ///< modality of the first trigger into transfer: visual, force, both, operator
  std::string transfer_cause;  ///< why the transfer ended: released, verified, ...
  int regrasps = 0;
  std::string outcome;  ///< success, stopped (emergency stop), held (stuck), aborted (back to idle early), open (recording ended)

  std::optional<Seconds> reaction_time() const { return diff(reach, approach); }
  std::optional<Seconds> reach_time() const { return diff(transfer, reach); }
  std::optional<Seconds> transfer_time() const { return diff(retreat, transfer); }
  std::optional<Seconds> retreat_time() const { return diff(end, retreat); }

 private:
  static std::optional<Seconds> diff(const std::optional<Seconds>& a, const std::optional<Seconds>& b) {
    if (!a || !b) return std::nullopt;
    return *a - *b;
  }
};

/// Splits decisions (phase transitions; transfer triggers are ignored) into handovers.
std::vector<HandoverAnnotation> annotate(const std::vector<RecordedDecision>& decisions);

/// One row per handover: index, outcome, phase start times, the four measures, trigger, causes,
/// regrasps (empty fields where a phase did not happen). Throws InputError when it cannot write.
void write_annotation_csv(const std::filesystem::path& file, const std::vector<HandoverAnnotation>& handovers);

/// A recorded handover next to the re-run's decisions on the same data.
struct HandoverComparison {
  HandoverAnnotation recorded;
  std::optional<HandoverAnnotation> rerun;  ///< none: the re-run did not reach in this stretch
  bool same = false;                        ///< identical phase times, causes and trigger
  std::optional<Seconds> trigger_shift;     ///< re-run transfer start - recorded [s]
  /// The robot gave and the re-run would have released before the person held the object (before
  /// the recorded first contact — the simulator's truth when recorded, else the recorded trigger).
  bool premature_release = false;
  std::vector<std::string> differences;  ///< readable, e.g. "trigger force -> visual", "transfer 0.42 s earlier"
};

/// `robot_gives`: per recorded handover, whether the robot held the object at the reach start;
/// `first_contact`: per recorded handover, when the person first held the object, if known.
std::vector<HandoverComparison> compare_handovers(const std::vector<HandoverAnnotation>& recorded,
                                                  const std::vector<HandoverAnnotation>& rerun,
                                                  const std::vector<bool>& robot_gives,
                                                  const std::vector<std::optional<Seconds>>& first_contact);

}  // namespace hs
