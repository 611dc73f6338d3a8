// A joint trajectory controller with the semantics of ROS control's JTC as the Meka uses it
// (HANDOVER.md §4, thesis Fig 7.3): a new trajectory with start time zero replaces the running one
// and blends from the current desired state (position and velocity continuous); a trajectory that
// ends before the next one arrives stops the joints at its last point.
//
// Segments are cubic Hermite splines. Missing point velocities are filled in: interior points get
// the mean of the neighbouring slopes (zero where the slope changes sign), the last point zero.
#pragma once

#include "hs/common/commands.hpp"

#include <vector>

namespace hs {

struct JtcSample {
  VecX position, velocity, acceleration;
};

class JointTrajectoryController {
 public:
  explicit JointTrajectoryController(VecX initial_position);

  int size() const { return static_cast<int>(hold_.size()); }
  /// Replaces whatever runs at `now`. `points` are full-size (every joint of the controller).
  void replace(Seconds now, const std::vector<TrajectoryPoint>& points);
  /// Drops the trajectory and holds `position` (emergency stop, hold in place).
  void hold(Seconds now, const VecX& position);
  /// The desired state at time t (t must not go backwards between calls that matter).
  JtcSample sample(Seconds t) const;

  /// True while a trajectory is being followed at `t`.
  bool active(Seconds t) const { return !segments_.empty() && t < segments_.back().t1; }
  Seconds end_time() const { return segments_.empty() ? 0.0 : segments_.back().t1; }
  /// How often a new trajectory arrived shortly (< 0.5 s) after the previous one had ended: the
  /// sender was late and the JTC stopped the joints in between.
  int starved_count() const { return starved_; }

 private:
  struct Segment {
    Seconds t0, t1;
    VecX p0, v0, p1, v1;
  };
  std::vector<Segment> segments_;
  VecX hold_;
  int starved_ = 0;
};

}  // namespace hs
