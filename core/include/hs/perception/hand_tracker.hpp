// Hand tracking in depth point clouds (HANDOVER.md §5, thesis 8.3.2).
//
//   initialisation  from skeleton keypoints; the depth frames that arrive while the detector works
//                   (0.3-0.4 s) are queued and processed to catch up; without keypoints, from depth
//                   alone through the recovery search
//   tracking        per frame: seed from position + velocity, crop radius r, normals, angle-based
//                   boundary points, second crop, mean shift (eq 8.1), a minimum point count (else the
//                   track keeps its place), self-filtered robot links and carried object
//   recovery        while lost and the keypoints see a hand: from them, re-tracking the depth frames
//                   since their image; once they have been silent for `depth_recovery_after`, every
//                   n-th frame: boundary points in the handover box, the one nearest the
//                   giver-receiver midpoint seeds the tracker if its region is hand-like
//
// The per-frame step exists twice behind one interface: on the organised cloud (pixel windows,
// cheap) and with PCL's generic unorganised components (kd-tree, NormalEstimation,
// BoundaryEstimation), selectable by `perception.tracker.backend` and compared in the benchmarks.
#pragma once

#include "hs/common/scene.hpp"
#include "hs/common/sensors.hpp"
#include "hs/params/params.hpp"
#include "hs/perception/self_filter.hpp"

#include <deque>
#include <memory>
#include <optional>

namespace hs {

/// What one tracking step found.
struct TrackStep {
  bool ok = false;
  Vec3 position = Vec3::Zero();  ///< refined hand position (base frame)
  int crop_points = 0;           ///< points within the inner radius (after the self-filter)
  int boundary_points = 0;       ///< boundary points used by the mean shift
  int filtered_points = 0;       ///< points removed by the self-filter in the crop
};

/// The per-frame step: one implementation per backend.
class TrackStepper {
 public:
  virtual ~TrackStepper() = default;
  /// `body`: where the person's torso is (base frame), when known: the hand is the end of the
  /// limb that points away from it.
  virtual TrackStep step(const PointCloud& cloud, const SelfFilter& filter, const Vec3& seed,
                         const HandTrackerParams& params, const std::optional<Vec3>& body = std::nullopt) = 0;
};
std::unique_ptr<TrackStepper> make_organized_stepper();
std::unique_ptr<TrackStepper> make_pcl_stepper();

struct HandTrackResult {
  TrackState state = TrackState::kOff;
  Side hand = Side::kRight;
  Vec3 position = Vec3::Zero();  ///< base frame
  Vec3 velocity = Vec3::Zero();
  double confidence = 0.0;       ///< 0..1
  Seconds stamp = -1;            ///< capture time of the cloud behind the estimate
  Seconds latency = 0.0;         ///< capture to output
  std::optional<Vec3> init_position;
  int boundary_points = 0;
  long frames = 0;               ///< clouds processed since start()
  int queued = 0;                ///< clouds waiting (catch-up)
  int hand_switches = 0;         ///< times the keypoints showed the other hand held out
  int restarts = 0;              ///< times the keypoints showed the track had drifted
};

class HandTracker {
 public:
  /// Throws InputError when a self-filter link is not in the model.
  HandTracker(const RobotModel& model, const Params& params);

  /// Begins the initialisation: clouds are queued until keypoints arrive (or the timeout).
  void start(Seconds now);
  void stop();
  bool running() const { return result_.state != TrackState::kOff; }
  void set_params(const Params& params);

  /// The robot's link poses (base frame) and the object it carries, for the self-filter.
  void set_robot(const std::vector<Iso3>& link_poses, const std::optional<Iso3>& carried_object);
  /// Where the other person stands (base frame), for the recovery's giver-receiver midpoint.
  void set_person(const Vec3& position);
  /// Skeleton keypoints; `camera_pose` is the camera's pose at their capture time (base frame).
  void add_keypoints(const SkeletonDetection& detection, const Iso3& camera_pose);
  /// A depth cloud that arrived at `now` (its own stamp is the capture time).
  void add_cloud(const CloudPtr& cloud, Seconds now);

  const HandTrackResult& result() const { return result_; }
  /// The track as the Scene shows it (with the recent path).
  SceneHandTrack scene() const;
  /// (capture stamp, position) of the recently tracked frames, oldest first; rewritten when the
  /// track restarts from the keypoints.
  const std::deque<std::pair<Seconds, Vec3>>& track_history() const { return track_history_; }
  /// Wall time of the last processed frame [ms].
  double last_step_ms() const { return last_step_ms_; }

 private:
  void process(const CloudPtr& cloud, Seconds now);
  bool recover(const PointCloud& cloud, Seconds now);
  void accept(const Vec3& surface, int boundary, const PointCloud& cloud, Seconds now, bool fresh);
  /// Restarts the track at `position` as it was at `stamp`, re-tracking the frames kept since.
  void restart_from(const Vec3& position, Seconds stamp, Side side);
  /// False when a hand estimate is farther from its shoulder (keypoints) than an arm reaches: than
  /// this person's arm plus arm_margin once it was measured, and never than max_arm_reach.
  bool within_arm_reach(const Vec3& position, Seconds stamp) const;
  /// The arm's length (shoulder to hand keypoint along the limb), median of the recent detections.
  std::optional<double> arm_length(Side side) const { return arm_[static_cast<std::size_t>(side)]; }
  /// Where the track was at `stamp` (interpolated; where it held its place through a gap or since its
  /// newest estimate), if it was tracking then.
  std::optional<Vec3> position_at(Seconds stamp) const;

  const RobotModel& model_;
  Params params_;
  SelfFilter filter_;
  std::unique_ptr<TrackStepper> stepper_;
  TrackerBackend backend_;
  int torso_link_ = -1;
  Vec3 robot_torso_ = Vec3(0.44, 0, 1.0);
  std::optional<Vec3> person_;
  std::array<std::optional<std::pair<Seconds, Vec3>>, 2> shoulder_;  // (capture stamp, base frame) per side
  std::array<std::deque<double>, 2> arm_lengths_;  // per side: the last kArmSamples measured from keypoints
  std::array<std::optional<double>, 2> arm_;       // per side: their median, once there are five
  static constexpr std::size_t kArmSamples = 21;
  HandTrackResult result_;
  Seconds start_time_ = 0;
  std::deque<CloudPtr> queue_;
  double catchup_budget_ = 0.0;
  bool catching_up_ = false;
  int misses_ = 0;
  long frames_lost_ = 0;
  std::deque<Vec3> history_;
  double last_step_ms_ = 0.0;
  Seconds switch_checked_ = -1;
  std::deque<CloudPtr> recent_;                        // processed frames, for re-tracking
  std::deque<std::pair<Seconds, Vec3>> track_history_;  // (capture stamp, position)
  std::deque<Seconds> segment_starts_;  // stamps in track_history_ where the track began anew (lost before)
  bool anew_ = false;                   // the next estimate begins anew (initialised from keypoints)
  static constexpr double kHistoryGap = 0.2;  // [s] longer between two estimates: the track held its place or was lost
  int drift_count_ = 0;
  Seconds hand_keypoints_stamp_ = -1;  // capture time of the newest detection that saw a hand
};

}  // namespace hs
