// The perception stage of the stack: feeds the hand tracker from a Source's sensor batches (depth
// clouds, keypoints with the camera pose of their image, the robot's own links and carried object
// for the self-filter, the laser track of the person) and starts it when the person comes close.
// The behaviour (core/behavior) will decide when to start; until it exists the stage starts on its
// own by the thesis's rule: the person within 1.2 m (or coming to a halt in front of the robot).
#pragma once

#include "hs/common/scene.hpp"
#include "hs/perception/hand_tracker.hpp"
#include "hs/stack/scene_builder.hpp"

#include <optional>

namespace hs {

/// The rule that starts the hand tracking: the person (laser track, `distance` from the robot's
/// torso on the floor, moving at `speed`) within start_distance, or slowing to a stop within
/// start_standing_distance. Not in the first half second, while the track's velocity settles.
bool tracking_should_start(const PerceptionParams& p, double distance, double speed, Seconds now);

class PerceptionStage {
 public:
  PerceptionStage(const RobotModel& model, const Params& params);

  /// One tick: everything that arrived; `carried_object` is the object's pose while the robot holds it.
  void consume(const SensorBatch& batch, Seconds now, const std::optional<Iso3>& carried_object);
  void start(Seconds now);
  void stop();
  void set_params(const Params& params);

  const HandTracker& tracker() const { return tracker_; }
  const SceneBuilder& scene_builder() const { return builder_; }
  /// The Scene of the sensors plus the hand track.
  Scene scene(Seconds now, const std::string& source) const;
  std::optional<Seconds> started_at() const { return started_at_; }
  /// Where the person stands (laser track, floor plane of the base frame), once seen.
  std::optional<Eigen::Vector2d> person() const {
    return person_track_ ? std::optional<Eigen::Vector2d>(person_track_->position) : std::nullopt;
  }
  /// The latest person track (with its stamp), once seen.
  const std::optional<PersonTrack>& person_track() const { return person_track_; }
  /// The latest face detection, once seen.
  const std::optional<FaceDetection>& face() const { return face_; }
  /// Its floor distance from the robot's torso (the interpersonal distance), once seen [m].
  std::optional<double> person_distance() const { return person_distance_; }

 private:
  const RobotModel& model_;
  Params params_;
  SceneBuilder builder_;
  HandTracker tracker_;
  bool auto_start_ = true;
  std::optional<Seconds> started_at_;
  std::optional<PersonTrack> person_track_;
  std::optional<FaceDetection> face_;
  std::optional<double> person_distance_;
  std::vector<Iso3> links_;
};

}  // namespace hs
