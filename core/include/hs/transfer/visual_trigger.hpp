// The visual trigger of the transfer (HANDOVER.md §8, thesis 9.2.4): the tracked hand, shifted by
// an offset to where the object is (below the palm, on the robot's side: the hand's centre never
// reaches the robot's handover frame itself), is near the handover frame — closer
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

/// p.hand_offset in the world: where the object is relative to a person's `hand`, in the approach
/// frame (x: horizontally from the hand towards `robot_torso`, z: up, y = z × x). The reach aims
/// the handover frame at the tracked hand plus this offset, too: where the object is when the
/// hands meet.
Vec3 object_from_hand(const VisualTriggerParams& p, const Vec3& hand, const Vec3& robot_torso);

class VisualTrigger {
 public:
  /// One tracker output: the hand (world) captured at `capture`, seen at `now`, the robot's
  /// handover frame and torso (world) now. True once triggered (the time in triggered_at()).
  bool update(Seconds now, Seconds capture, const Vec3& hand, const Iso3& handover_frame, const Vec3& robot_torso,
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
