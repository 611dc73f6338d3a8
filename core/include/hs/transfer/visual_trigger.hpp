// The visual trigger of the transfer (HANDOVER.md §8, thesis 9.2.4): the tracked hand, shifted by
// an offset in the robot's handover frame (the person's hand closes in from the opening side of the
// robot's hand, so its centre never reaches the frame itself), is near the handover frame — closer
// than `distance` — for `consecutive` tracker updates in a row. A tracker update older than
// `max_age` when it arrives is ignored (neither counted nor breaking the run); so is the same
// update seen twice. The robot's own hand never reaches it: the tracker works on the self-filtered
// cloud (core/perception).
#pragma once

#include "hs/common/math.hpp"
#include "hs/common/types.hpp"
#include "hs/params/transfer.hpp"

#include <optional>

namespace hs {

/// The hand offset of the `arm`'s handover frame (hand_offset, hand_offset_left). The reach aims
/// the handover frame at the tracked hand plus this offset, too: where the object is when the
/// hands meet.
Vec3 hand_offset(const VisualTriggerParams& p, Side arm);

class VisualTrigger {
 public:
  /// One tracker output: the hand (world) captured at `capture`, seen at `now`, and the robot's
  /// handover frame (world) now. True once triggered (the time in triggered_at()).
  bool update(Seconds now, Seconds capture, const Vec3& hand, const Iso3& handover_frame,
              const VisualTriggerParams& p);
  /// Starts afresh (a new handover).
  void rearm();

  std::optional<Seconds> triggered_at() const { return triggered_at_; }
  /// Distance of the shifted hand to the handover frame at the newest fresh update [m].
  std::optional<double> distance() const { return distance_; }
  int run() const { return run_; }
  int ignored_stale() const { return stale_; }

 private:
  std::optional<Seconds> last_capture_, triggered_at_;
  std::optional<double> distance_;
  int run_ = 0, stale_ = 0;
};

}  // namespace hs
