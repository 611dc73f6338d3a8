// The gaze stage of the stack: the behaviour's gaze phase and role go through the gaze planner
// (Table 6.1), the relay (with the newest position of every target: the person's face and hands,
// the object, the OTP, the robot's end effectors) and the head controller, which sends the head
// command every gaze tick. Targets come in the world (= base) frame.
#pragma once

#include "hs/common/scene.hpp"
#include "hs/gaze/gaze.hpp"
#include "hs/gaze/head_controller.hpp"
#include "hs/params/params.hpp"

namespace hs {

class GazeStage {
 public:
  GazeStage(const RobotModel& model, const Params& params);

  /// One tick: returns the head command when a gaze tick is due (gaze.rate), else nothing.
  std::optional<JointTrajectory> step(Seconds now, const GazeContext& context, const GazeTargets& targets,
                                      const VecX& robot_q);
  void set_params(const Params& params) { params_ = params; }

  /// The gaze ray's origin and the looked-at point, the target kind as a label.
  void fill(Scene& scene) const;
  const GazePlanner& planner() const { return planner_; }
  const GazeRelay& relay() const { return relay_; }

 private:
  const RobotModel& model_;
  Params params_;
  GazePlanner planner_;
  GazeRelay relay_;
  HeadController head_;
  Seconds last_tick_ = -1e9;
  std::optional<GazeOutput> out_;
  std::optional<Vec3> origin_;
};

}  // namespace hs
