// Turns what a Source delivers into the drawable/streamable Scene: robot link poses from the joint
// states, wrist wrenches in the world frame, the latest cloud, the detected person. The stack's
// modules add their own state on top (hand track, OTPs, traces, phase, signals).
#pragma once

#include "hs/common/scene.hpp"
#include "hs/common/sensors.hpp"
#include "hs/model/chain.hpp"
#include "hs/params/params.hpp"

#include <optional>

namespace hs {

class SceneBuilder {
 public:
  SceneBuilder(const RobotModel& model, const Params& params);

  void consume(const SensorBatch& batch);
  /// The Scene at `now` from everything consumed so far.
  Scene scene(Seconds now, const std::string& source) const;

  const VecX& joint_positions() const { return q_; }
  /// Pose of the depth camera's optical frame in the world now.
  Iso3 camera_pose() const;

 private:
  const RobotModel& model_;
  FrameNames frames_;
  double hand_max_[2] = {1, 1};
  int hand_var_[2] = {-1, -1};
  VecX q_;
  std::vector<Iso3> link_poses_;
  KinematicChain ft_chain_[2], camera_chain_;
  std::optional<WrenchSample> wrench_[2];
  CloudPtr cloud_;
  std::optional<SkeletonDetection> skeleton_;
  Iso3 skeleton_camera_ = Iso3::Identity();
  std::optional<FaceDetection> face_;
  std::optional<PersonTrack> track_;
};

}  // namespace hs
