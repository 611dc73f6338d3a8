// The simulated world as a Source: Floka (SimRobot), the person (SimHuman), the object with an
// explicit holder (robot / human / both / falling / on the floor, so a drop is an event that can be
// scored), the wrist F/T sensors at 1 kHz, the depth camera, the skeleton/face detector and the laser
// person tracker. Lock-step and deterministic: one seed gives bit-identical runs; it runs as fast as
// the machine allows.
#pragma once

#include "hs/common/source.hpp"
#include "hs/model/chain.hpp"
#include "hs/params/params.hpp"
#include "hs/sim/depth_camera.hpp"
#include "hs/sim/human.hpp"
#include "hs/sim/scenario.hpp"
#include "hs/sim/sim_robot.hpp"

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hs {

enum class ObjectHolder { kRobot, kHuman, kBoth, kFalling, kFloor };
inline constexpr std::string_view kObjectHolderNames[] = {"robot", "human", "both", "falling", "floor"};

struct SimObjectState {
  ObjectHolder holder = ObjectHolder::kHuman;
  Side robot_side = Side::kRight;  ///< the robot hand that holds it (kRobot, kBoth)
  Iso3 pose = Iso3::Identity();    ///< centre, z along the object's axis
  Vec3 velocity = Vec3::Zero();
};

struct SimEvent {
  Seconds t = 0;
  std::string what;
};

/// Ground truth at a camera capture.
struct FrameTruth {
  Seconds stamp = 0;
  std::array<Vec3, 2> palm;            ///< the person's palm centres (right, left)
  std::array<Vec3, 2> hand_centre;     ///< centres of the whole hands, fingers included (what a tracker estimates)
  std::array<int, 2> hand_pixels{0, 0};  ///< pixels showing each hand (0: hidden or out of view)
  int robot_pixels = 0, object_pixels = 0;
  Side active_hand = Side::kRight;
  HumanPhase phase = HumanPhase::kApproach;
};

struct SimStats {
  long ticks = 0;
  int camera_frames = 0;
  double camera_ms = 0;    ///< wall time spent rendering clouds
  double physics_ms = 0;   ///< wall time of everything else
  long valid_points = 0;
};

class SimWorld final : public Source {
 public:
  SimWorld(const RobotModel& model, const Params& params, const Scenario& scenario, std::uint64_t seed);

  std::string name() const override { return "simulator: " + scenario_.name; }
  Seconds now() const override { return seconds_from_ns(tick_ * dt_ns_); }
  SensorBatch advance(Seconds until) override;
  void send(const Commands& commands) override;
  std::vector<CommandRejection> take_rejections() override;
  bool finished() const override { return now() >= scenario_.duration; }

  /// Takes over the live-tunable simulator parameters (noise, stiffness, damping) between ticks.
  void update_live_params(const Params& params);
  const Params& params() const { return params_; }
  const Scenario& scenario() const { return scenario_; }
  const RobotModel& model() const { return model_; }
  const SimRobot& robot() const { return robot_; }
  const SimHuman& human() const { return human_; }
  const SimObjectState& object() const { return object_; }
  const std::vector<SimEvent>& events() const { return events_; }
  const SimStats& stats() const { return stats_; }
  const DepthCamera& camera() const { return camera_; }
  /// Truth of the camera frames captured so far (oldest dropped beyond a few minutes).
  const std::deque<FrameTruth>& frame_truth() const { return frame_truth_; }
  /// Pixel labels of the last cloud.
  const DepthFrameTruth& last_frame_labels() const { return last_labels_; }
  /// When the object was dropped (it fell with nobody holding it), if it was.
  std::optional<Seconds> drop_time() const { return drop_time_; }
  /// Robot link poses now (base frame).
  const std::vector<Iso3>& link_poses() const { return link_poses_; }
  /// Handover frame pose of one arm now (base frame).
  Iso3 handover_pose(Side side) const { return hf_pose_[static_cast<int>(side)]; }
  /// The closure at which the robot's fingers meet the object.
  double contact_closure(Side side) const;
  /// Everything the depth camera would see now, as primitives (for tests and the renderer).
  std::vector<RayPrimitive> scene_primitives() const;

 private:
  void tick();
  void update_kinematics();
  void update_object(Seconds t);
  void sample_wrenches(Seconds t);
  void capture(Seconds t);
  HumanView view() const;
  bool in_grasp_region(Side side) const;
  void event(Seconds t, std::string what);

  const RobotModel& model_;
  Params params_;
  Scenario scenario_;
  std::int64_t dt_ns_;  // the physics step on the nanosecond grid (recordings keep times exact)
  double dt_;
  std::int64_t tick_ = 0;
  Rng rng_;
  Rng ft_rng_, detector_rng_, lidar_rng_;
  SimRobot robot_;
  SimHuman human_;
  DepthCamera camera_;
  SimObjectState object_;
  KinematicChain hf_chain_[2], ft_chain_[2], camera_chain_;
  Iso3 hf_pose_[2], ft_pose_[2];
  Vec3 hf_vel_[2] = {Vec3::Zero(), Vec3::Zero()};
  std::vector<Iso3> link_poses_;
  Iso3 object_in_hand_ = Iso3::Identity();  // object pose in the holding handover frame
  // F/T state
  std::array<std::array<Vec3, 2>, 2> com_history_{};  // per side: last two hand COM positions
  std::array<Vec3, 2> object_history_{};
  int history_count_[2] = {0, 0};
  int object_history_count_ = 0;
  Vec3 bias_force_[2], bias_torque_[2];
  // outputs waiting for their arrival time
  SensorBatch pending_;
  std::vector<std::pair<Seconds, CloudPtr>> clouds_in_flight_;
  std::vector<SkeletonDetection> skeletons_in_flight_;
  std::vector<FaceDetection> faces_in_flight_;
  Seconds next_capture_ = 0, next_skeleton_ = 0, next_lidar_ = 0;
  long joint_state_every_ = 10;
  std::optional<PersonTrack> last_track_;
  std::vector<CommandRejection> rejections_;
  std::vector<SimEvent> events_;
  std::optional<Seconds> drop_time_;
  std::deque<FrameTruth> frame_truth_;
  DepthFrameTruth last_labels_;
  SimStats stats_;
  std::optional<ObjectHolder> last_holder_;
  bool human_gripped_ = false;
  HumanPhase last_phase_ = HumanPhase::kApproach;
};

}  // namespace hs

#include "hs/common/scene.hpp"

namespace hs {

/// Adds what only the simulator knows to a Scene: the person's true body, the object and its holder.
void add_simulator_truth(const SimWorld& world, Scene& scene);

}  // namespace hs
