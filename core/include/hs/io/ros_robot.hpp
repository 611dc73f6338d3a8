// The live robot over ROS 1 (built with HS_WITH_ROS): a Source whose sensor data are the robot's
// topics and whose commands go to its controllers. Topic names are parameters (params.ros.topics).
//
// It owns one ROS node of this process (roscpp allows one node, and one master, per process) and a
// private callback queue that only advance() works off, so every callback runs on the caller's
// thread; roscpp's own network threads only fill that queue.
//
// Safety (DESIGN.md "Errors and bad input"): every trajectory passes the same check as the
// simulator's (joints, sizes, times, limits) before it is published; when joint states, or a wrist
// wrench once seen, go stale the source holds every controller at its last known positions once,
// keeps the grasp, reports why and refuses motion until fresh data arrive again.
//
// This header has no ROS include: the ROS side lives behind a pointer in ros_robot.cpp.
#pragma once

#include "hs/common/source.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/params.hpp"

#include <memory>
#include <string>
#include <vector>

namespace hs {

class RosRobotSource final : public Source {
 public:
  /// Connects to the master named by ROS_MASTER_URI (ROS_IP / ROS_HOSTNAME as usual), advertises
  /// the command topics and subscribes to every input topic. Throws InputError naming the master
  /// URI when ROS_MASTER_URI is unset or malformed or no master answers within
  /// params.ros.connect_timeout, and when this process's ROS node already talks to another master.
  /// `model` must outlive the source.
  RosRobotSource(const RobotModel& model, const Params& params);
  ~RosRobotSource() override;
  RosRobotSource(const RosRobotSource&) = delete;
  RosRobotSource& operator=(const RosRobotSource&) = delete;

  std::string name() const override;
  /// Wall-clock seconds since the source was made.
  Seconds now() const override;
  /// Waits (on the wall clock) until session time `until`, handling messages as they come, and
  /// returns everything that arrived since the last call. Returns at once when `until` has passed.
  SensorBatch advance(Seconds until) override;
  /// Validates, then publishes. Refuses motion (trajectories, hand commands) during a safe stop or
  /// an emergency stop; the emergency stop itself and its release always go out.
  void send(const Commands& commands) override;
  /// Rejected commands and safe-stop reports ("safe stop: ...") since the last call.
  std::vector<CommandRejection> take_rejections() override;
  /// True once ROS shuts down (the master asked this node to, or the process is exiting).
  bool finished() const override;

  /// True while a safe stop holds the robot (stale inputs).
  bool holding() const;
  /// The master this source talks to.
  const std::string& master_uri() const;
  /// How many subscribers listen on a controller's command topic (0 for an unknown controller):
  /// a command published with none is lost, so send() rejects it.
  int command_subscribers(const std::string& controller) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace hs
