#include "hs/io/ros_robot.hpp"

#include "hs/common/error.hpp"
#include "hs/model/trajectory_check.hpp"
#include "io/ros_messages.hpp"

#include <ros/callback_queue.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <spdlog/spdlog.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>

namespace hs {

namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

/// The master named by ROS_MASTER_URI. roscpp aborts the whole process on a missing or malformed
/// one, so it is checked here first.
std::string master_uri_from_environment() {
  const char* env = std::getenv("ROS_MASTER_URI");
  if (!env || !*env)
    throw InputError({"ROS_MASTER_URI"}, "not set: name the robot's ROS master, e.g. ROS_MASTER_URI=http://robot:11311");
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(env, host, port) || port == 0 || host.empty())
    throw InputError({"ROS_MASTER_URI"}, "'" + std::string(env) + "' is not a master URI like http://HOST:PORT");
  return env;
}

/// One getPid call to the master at host:port that gives up after `seconds`. roscpp's own calls
/// (ros::master::check() too) wait without limit for an answer once a connection stands, so a host
/// that accepts connections but never answers would block them for good.
bool master_answers(const std::string& host, std::uint32_t port, double seconds) {
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue args, result;
  args[0] = std::string("/handover_studio_probe");
  if (!client.executeNonBlock("getPid", args)) return false;
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(seconds);
  do {
    client._disp.work(0.02);  // [s] drives the request until it is answered, fails or time is up
    if (client.executeCheckDone(result)) return result.valid();
  } while (ros::WallTime::now() < until);
  return false;
}

/// Joins ROS as this process's one node and waits for the master. roscpp allows one node (and one
/// master) per process and cannot be initialised twice, so a second source reuses the first's.
void join_ros(const std::string& uri, const RosParams& p) {
  std::string host;
  std::uint32_t port = 0;
  ros::network::splitURI(uri, host, port);
  if (!ros::isInitialized()) {
    try {
      // no SIGINT handler: the application owns its signals; anonymous: two studios do not evict
      // each other; no rosout: the studio logs through spdlog
      ros::init(ros::M_string{}, p.node_name,
                ros::init_options::NoSigintHandler | ros::init_options::AnonymousName | ros::init_options::NoRosout);
    } catch (const ros::Exception& e) {
      throw InputError({"ros.node_name"}, "'" + p.node_name + "' is not a ROS node name: " + e.what());
    }
  } else if (ros::master::getURI() != uri) {
    throw InputError({"ROS_MASTER_URI"}, "this process already talks to the ROS master at " + ros::master::getURI() +
                                             " and roscpp cannot switch to " + uri);
  }
  // without a retry timeout every call to an absent master retries forever
  ros::master::setRetryTimeout(ros::WallDuration(p.connect_timeout));
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(p.connect_timeout);
  for (;;) {
    const double left = (give_up - ros::WallTime::now()).toSec();
    if (left > 0 && master_answers(host, port, left) && ros::master::check()) break;
    if (ros::WallTime::now() >= give_up)
      throw InputError({"ROS_MASTER_URI"}, fmt::format("no ROS master answers at {} within {} s (is roscore running there?)",
                                                       uri, p.connect_timeout));
    ros::WallDuration(std::min(0.1, left)).sleep();
  }
  // started here rather than by the first NodeHandle, so the node outlives this source
  ros::start();
  if (ros::Time::isSimTime())
    throw InputError({"/use_sim_time"}, "the master runs on simulated time; the live robot source needs the wall clock");
}

/// tf frame names may carry tf1's leading slash.
std::string frame_name(const rosmsg::String& f) {
  std::string s = rosmsg::str(f);
  return !s.empty() && s.front() == '/' ? s.substr(1) : s;
}

/// Overwrites the entries of `into` that `from` knows (finite); `from` of another size is ignored.
void merge_known(VecX& into, const VecX& from) {
  if (from.size() != into.size()) return;
  for (Eigen::Index i = 0; i < into.size(); ++i)
    if (std::isfinite(from[i])) into[i] = from[i];
}

/// "a, b, c and 4 more"
std::string some_names(const std::vector<std::string>& names) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(names.size(), 3);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > shown) out += " and " + std::to_string(names.size() - shown) + " more";
  return out;
}

}  // namespace

struct RosRobotSource::Impl {
  Impl(const RobotModel& m, const Params& p);

  const RobotModel& model;
  const Params params;
  const RosTopics& topics = params.ros.topics;
  const ControllerGroups groups;
  std::string master;
  rosmsg::TimeBase tb;

  // the queue outlives the subscriptions that feed it (members are destroyed in reverse order)
  ros::CallbackQueue queue;
  std::optional<ros::NodeHandle> nh;
  std::vector<ros::Subscriber> subscribers;
  std::map<std::string, ros::Publisher> trajectory_out;  // per controller
  ros::Publisher hand_out, estop_out;

  // what arrived, and the latest known state of every variable
  SensorBatch pending;
  Seconds last_end = 0;
  VecX q, qd, effort;
  std::vector<Seconds> joint_arrival;  // per variable; kNever until first received
  bool complete = false;               // every variable received at least once
  std::optional<Seconds> wrench_arrival[2];
  std::map<std::string, std::pair<std::string, Iso3>> tf;  // child frame -> (parent, child in parent)
  std::optional<rosmsg::msg::CameraInfo> camera_info;

  // safety
  bool holding = false;
  std::string hold_reason;
  bool estop = false;
  std::vector<CommandRejection> rejections;

  // logging: one line per topic and second for bad messages, one per problem for the rest
  struct Throttle {
    Seconds last = kNever;
    int suppressed = 0;
  };
  std::map<std::string, Throttle> throttles;
  std::set<std::string> said;

  Seconds now() const { return tb.from_ros(ros::Time::now()); }

  template <class M>
  void subscribe(const std::string& param, const std::string& topic, std::uint32_t queue_size,
                 std::function<void(const M&, Seconds)> handle);
  template <class M>
  ros::Publisher advertise(const std::string& param, const std::string& topic, bool latch = false);

  void on_joints(const rosmsg::msg::JointState& m, Seconds arrival);
  void on_wrench(Side side, const rosmsg::msg::WrenchStamped& m, Seconds arrival);
  void on_tf(const rosmsg::msg::TFMessage& m);
  void on_cloud(const rosmsg::msg::PointCloud2& m);
  std::optional<Iso3> pose_in_base(const std::string& frame);

  std::optional<std::string> stale_reason(Seconds t) const;
  void update_safety(Seconds t);
  std::optional<std::string> motion_refusal() const;
  bool publish_hold();
  void send_trajectory(Seconds t, const JointTrajectory& trajectory);
  void send_hand(Seconds t, const HandCommand& hand);
  void publish_estop(bool on);

  void skip(const std::string& topic, const std::string& what);
  void say_once(const std::string& what);
};

RosRobotSource::Impl::Impl(const RobotModel& m, const Params& p)
    : model(m), params(p), groups(controller_groups(m, p.model.frames)), master(master_uri_from_environment()) {
  join_ros(master, params.ros);
  tb.origin = ros::Time::now();
  const auto n = static_cast<Eigen::Index>(model.num_variables());
  q = qd = effort = VecX::Zero(n);
  joint_arrival.assign(static_cast<std::size_t>(n), kNever);

  nh.emplace();
  nh->setCallbackQueue(&queue);
  for (const auto& [controller, vars] : groups)
    trajectory_out[controller] = advertise<rosmsg::msg::JointTrajectory>(
        "trajectory_command", rosmsg::controller_topic(topics.trajectory_command, controller));
  hand_out = advertise<rosmsg::msg::StringMsg>("hand_command", topics.hand_command);
  // latched: a controller that (re)connects learns at once whether the stop is on
  estop_out = advertise<rosmsg::msg::Bool>("emergency_stop", topics.emergency_stop, true);

  // queues hold what arrives between two advance() calls, with room for a slow tick
  subscribe<rosmsg::msg::JointState>("joint_states", topics.joint_states, 200,
                                     [this](const auto& msg, Seconds at) { on_joints(msg, at); });
  subscribe<rosmsg::msg::WrenchStamped>("wrench_right", topics.wrench_right, 2000, [this](const auto& msg, Seconds at) {
    on_wrench(Side::kRight, msg, at);
  });
  subscribe<rosmsg::msg::WrenchStamped>("wrench_left", topics.wrench_left, 2000, [this](const auto& msg, Seconds at) {
    on_wrench(Side::kLeft, msg, at);
  });
  subscribe<rosmsg::msg::TFMessage>("tf", topics.tf, 500, [this](const auto& msg, Seconds) { on_tf(msg); });
  subscribe<rosmsg::msg::CameraInfo>("depth_info", topics.depth_info, 5,
                                     [this](const auto& msg, Seconds) { camera_info = msg; });
  // clouds are large and only the newest matter
  subscribe<rosmsg::msg::PointCloud2>("depth_points", topics.depth_points, 2,
                                      [this](const auto& msg, Seconds) { on_cloud(msg); });
  subscribe<rosmsg::msg::PointCloud2>("skeletons", topics.skeletons, 50, [this](const auto& msg, Seconds at) {
    pending.skeletons.push_back(rosmsg::skeleton_from_msg(msg, at, tb));
  });
  subscribe<rosmsg::msg::PointCloud2>("faces", topics.faces, 50, [this](const auto& msg, Seconds at) {
    auto faces = rosmsg::faces_from_msg(msg, at, tb);
    pending.faces.insert(pending.faces.end(), faces.begin(), faces.end());
  });
  subscribe<rosmsg::msg::PointCloud2>("people", topics.people, 50, [this](const auto& msg, Seconds) {
    auto people = rosmsg::people_from_msg(msg, tb);
    pending.people.insert(pending.people.end(), people.begin(), people.end());
  });
  spdlog::info("live robot: node {} on the ROS master {}", ros::this_node::getName(), master);
}

template <class M>
void RosRobotSource::Impl::subscribe(const std::string& param, const std::string& topic, std::uint32_t queue_size,
                                     std::function<void(const M&, Seconds)> handle) {
  if (topic.empty()) {
    spdlog::info("live robot: ros.topics.{} is empty: not subscribed", param);
    return;
  }
  ros::SubscribeOptions ops;
  // the event carries the receipt time: when roscpp's network thread got the message, not when
  // advance() got round to it; staleness is measured on it
  ops.initByFullCallbackType<const ros::MessageEvent<M const>&>(
      topic, queue_size, [this, topic, handle](const ros::MessageEvent<M const>& e) {
        try {
          handle(*e.getConstMessage(), tb.from_ros(e.getReceiptTime()));
        } catch (const std::exception& x) {
          skip(topic, x.what());
        }
      });
  ops.transport_hints = ros::TransportHints().tcpNoDelay();
  try {
    subscribers.push_back(nh->subscribe(ops));
  } catch (const ros::Exception& e) {
    throw InputError({"ros.topics." + param}, "cannot subscribe to '" + topic + "': " + e.what());
  }
}

template <class M>
ros::Publisher RosRobotSource::Impl::advertise(const std::string& param, const std::string& topic, bool latch) {
  try {
    return nh->advertise<M>(topic, 10, latch);
  } catch (const ros::Exception& e) {
    throw InputError({"ros.topics." + param}, "cannot advertise '" + topic + "': " + e.what());
  }
}

// -- inputs -------------------------------------------------------------------------------------------

void RosRobotSource::Impl::on_joints(const rosmsg::msg::JointState& m, Seconds arrival) {
  // robots publish joints the model lacks (wheels, sensors): those are ignored, named once
  int known = 0;
  for (const auto& ros_name : m.name) {
    const std::string name = rosmsg::str(ros_name);
    if (model.variable_index(name)) ++known;
    else if (!model.joint_index(name)) say_once("live robot: joint '" + name + "' on " + topics.joint_states +
                                                " is not in the robot model; ignored");
  }
  if (known == 0) throw rosmsg::BadMessage("none of its " + std::to_string(m.name.size()) + " joints is a joint of the robot model");
  JointStateSample s = rosmsg::from_msg(m, model.variable_names(), tb);
  if (m.header.stamp.isZero()) s.stamp = arrival;  // an unstamped publisher
  merge_known(q, s.position);
  merge_known(qd, s.velocity);
  merge_known(effort, s.effort);
  for (Eigen::Index i = 0; i < s.position.size(); ++i)
    if (std::isfinite(s.position[i])) joint_arrival[static_cast<std::size_t>(i)] = arrival;
  if (!complete) {
    // the stack needs every variable: nothing goes out before each one was heard of once
    complete = std::none_of(joint_arrival.begin(), joint_arrival.end(), [](Seconds a) { return a == kNever; });
    if (!complete) return;
    spdlog::info("live robot: joint states complete on {}", topics.joint_states);
  }
  s.position = q;
  s.velocity = qd;
  s.effort = effort;
  pending.joints.push_back(std::move(s));
}

void RosRobotSource::Impl::on_wrench(Side side, const rosmsg::msg::WrenchStamped& m, Seconds arrival) {
  WrenchSample w = rosmsg::from_msg(m, side, tb);
  if (m.header.stamp.isZero()) w.stamp = arrival;
  wrench_arrival[static_cast<int>(side)] = arrival;
  pending.wrenches.push_back(w);
}

void RosRobotSource::Impl::on_tf(const rosmsg::msg::TFMessage& m) {
  for (const auto& t : m.transforms) {
    const std::string child = frame_name(t.child_frame_id);
    try {
      tf[child] = {frame_name(t.header.frame_id), rosmsg::from_msg(t.transform)};
    } catch (const rosmsg::BadMessage& e) {
      skip(topics.tf, "transform to '" + child + "': " + e.what());
    }
  }
}

std::optional<Iso3> RosRobotSource::Impl::pose_in_base(const std::string& frame) {
  const std::string& base = params.model.frames.base;
  // the latest transforms, from the frame up its tf parents to the base (a tree has no cycles;
  // the depth bound guards against a publisher that sends one)
  Iso3 pose = Iso3::Identity();
  std::string at = frame;
  for (int depth = 0; depth < 64 && at != base; ++depth) {
    const auto it = tf.find(at);
    if (it == tf.end()) break;
    pose = it->second.second * pose;
    at = it->second.first;
  }
  if (at == base) return pose;
  // no tf: the robot model knows where its own cameras are, given the joint states
  const auto link = model.link_index(frame);
  const auto root = model.link_index(base);
  if (!link || !root || !complete) return std::nullopt;
  say_once("live robot: no transform " + base + " -> " + frame + " on " + topics.tf +
           "; the camera pose comes from the robot model and the joint states");
  return model.relative_pose(q, *link, *root);
}

void RosRobotSource::Impl::on_cloud(const rosmsg::msg::PointCloud2& m) {
  const std::string frame = frame_name(m.header.frame_id);
  const auto pose = pose_in_base(frame);
  if (!pose)
    throw rosmsg::BadMessage("no transform from '" + params.model.frames.base + "' to its frame '" + frame + "' on " +
                             topics.tf);
  // the intrinsics only when they describe this camera
  const rosmsg::msg::CameraInfo* info =
      camera_info && frame_name(camera_info->header.frame_id) == frame ? &*camera_info : nullptr;
  pending.clouds.push_back(std::make_shared<const PointCloud>(rosmsg::from_msg(m, *pose, info, tb)));
}

// -- safety ---------------------------------------------------------------------------------------------

std::optional<std::string> RosRobotSource::Impl::stale_reason(Seconds t) const {
  const double timeout = params.ros.stale_timeout;
  if (!complete) {
    // reaching the publishers is part of connecting; motion is refused meanwhile anyway
    const double grace = std::max(timeout, params.ros.connect_timeout);
    if (t < grace) return std::nullopt;
    std::vector<std::string> missing;
    for (std::size_t i = 0; i < joint_arrival.size(); ++i)
      if (joint_arrival[i] == kNever) missing.push_back(model.variable_names()[i]);
    return fmt::format("no complete joint states on {} within {} s of connecting (missing {})", topics.joint_states,
                       grace, some_names(missing));
  }
  std::vector<std::string> old;
  Seconds oldest = t;
  for (std::size_t i = 0; i < joint_arrival.size(); ++i)
    if (t - joint_arrival[i] > timeout) {
      old.push_back(model.variable_names()[i]);
      oldest = std::min(oldest, joint_arrival[i]);
    }
  if (!old.empty())
    return fmt::format("joint states on {} are {:.3f} s old ({}; stale_timeout {} s)", topics.joint_states, t - oldest,
                       old.size() == joint_arrival.size() ? "all joints" : some_names(old), timeout);
  for (Side side : {Side::kRight, Side::kLeft}) {
    const auto& at = wrench_arrival[static_cast<int>(side)];
    if (at && t - *at > timeout)
      return fmt::format("the {} wrist wrench on {} is {:.3f} s old (stale_timeout {} s)", to_string(side),
                         side == Side::kRight ? topics.wrench_right : topics.wrench_left, t - *at, timeout);
  }
  return std::nullopt;
}

void RosRobotSource::Impl::update_safety(Seconds t) {
  const auto why = stale_reason(t);
  if (why && !holding) {
    holding = true;
    hold_reason = *why;
    const bool held = publish_hold();
    const std::string what = "safe stop: " + *why +
                             (held ? "; every controller holds its last known positions" : "; nothing known to hold") +
                             ", the grasp is kept and motion is refused until fresh data arrive";
    spdlog::warn("live robot: {}", what);
    rejections.push_back({t, what});
  } else if (!why && holding) {
    holding = false;
    spdlog::info("live robot: inputs are fresh again after the safe stop ({}); motion commands are accepted",
                 hold_reason);
  }
}

std::optional<std::string> RosRobotSource::Impl::motion_refusal() const {
  if (estop) return "emergency stop active";
  if (holding) return "refused during the safe stop (" + hold_reason + ")";
  if (!complete) return "refused: no complete joint states on " + topics.joint_states + " yet";
  return std::nullopt;
}

bool RosRobotSource::Impl::publish_hold() {
  if (!complete) return false;
  // the measured positions can lie a hair outside the limits; a hold must pass the check
  const VecX here = model.clamp(q);
  for (const auto& [controller, vars] : groups) {
    JointTrajectory t;
    t.controller = controller;
    TrajectoryPoint p;
    p.positions.resize(static_cast<Eigen::Index>(vars.size()));
    for (std::size_t i = 0; i < vars.size(); ++i) {
      t.joints.push_back(model.variable_names()[static_cast<std::size_t>(vars[i])]);
      p.positions[static_cast<Eigen::Index>(i)] = here[vars[i]];
    }
    p.time_from_start = params.ros.hold_time;
    t.points.push_back(std::move(p));
    if (auto why = check_trajectory(model, groups, t)) {
      spdlog::error("live robot: hold for {} fails its check: {}", controller, *why);
      continue;
    }
    trajectory_out.at(controller).publish(rosmsg::to_msg(t));
  }
  return true;
}

void RosRobotSource::Impl::send_trajectory(Seconds t, const JointTrajectory& trajectory) {
  if (auto why = motion_refusal()) {
    rejections.push_back({t, trajectory.controller + ": " + *why});
    return;
  }
  if (auto why = check_trajectory(model, groups, trajectory)) {
    rejections.push_back({t, *why});
    return;
  }
  ros::Publisher& out = trajectory_out.at(trajectory.controller);
  if (out.getNumSubscribers() == 0) {
    rejections.push_back({t, trajectory.controller + ": no controller listens on " + out.getTopic()});
    return;
  }
  out.publish(rosmsg::to_msg(trajectory));
}

void RosRobotSource::Impl::send_hand(Seconds t, const HandCommand& hand) {
  const std::string who = std::string(to_string(hand.side)) + " hand";
  if (auto why = motion_refusal()) {
    rejections.push_back({t, who + ": " + *why});
    return;
  }
  if (!(hand.stiffness >= 0 && hand.stiffness <= 1)) {
    rejections.push_back({t, who + ": stiffness must be in [0, 1]"});
    return;
  }
  if (hand_out.getNumSubscribers() == 0) {
    rejections.push_back({t, who + ": nothing listens on " + hand_out.getTopic()});
    return;
  }
  hand_out.publish(rosmsg::to_msg(hand));
}

void RosRobotSource::Impl::publish_estop(bool on) {
  rosmsg::msg::Bool m;
  m.data = on;
  estop_out.publish(m);
}

// -- logging --------------------------------------------------------------------------------------------

void RosRobotSource::Impl::skip(const std::string& topic, const std::string& what) {
  Throttle& th = throttles[topic];
  const Seconds t = now();
  if (t - th.last < 1.0) {
    ++th.suppressed;
    return;
  }
  if (th.suppressed > 0)
    spdlog::warn("live robot: skipped a message on {}: {} ({} more skipped in the last second)", topic, what,
                 th.suppressed);
  else
    spdlog::warn("live robot: skipped a message on {}: {}", topic, what);
  th.last = t;
  th.suppressed = 0;
}

void RosRobotSource::Impl::say_once(const std::string& what) {
  if (said.insert(what).second) spdlog::warn("{}", what);
}

// -- the Source -------------------------------------------------------------------------------------------

RosRobotSource::RosRobotSource(const RobotModel& model, const Params& params)
    : impl_(std::make_unique<Impl>(model, params)) {}

RosRobotSource::~RosRobotSource() = default;

std::string RosRobotSource::name() const { return "robot: " + impl_->master; }

Seconds RosRobotSource::now() const { return impl_->now(); }

SensorBatch RosRobotSource::advance(Seconds until) {
  Impl& d = *impl_;
  // work off messages as they come until the wall clock reaches `until`
  for (Seconds left = until - d.now(); left > 0 && ros::ok(); left = until - d.now())
    d.queue.callAvailable(ros::WallDuration(std::min(left, 0.05)));
  d.queue.callAvailable();  // what is already there when `until` has passed
  d.update_safety(d.now());
  SensorBatch out = std::move(d.pending);
  d.pending = SensorBatch{};
  out.begin = d.last_end;
  out.end = std::max(until, d.last_end);
  d.last_end = out.end;
  return out;
}

void RosRobotSource::send(const Commands& c) {
  Impl& d = *impl_;
  // what arrived since advance() decides whether the inputs are stale; it is kept for the next batch
  d.queue.callAvailable();
  const Seconds t = d.now();
  d.update_safety(t);
  if (c.emergency_stop) {
    if (!d.estop) spdlog::warn("live robot: emergency stop");
    d.estop = true;
    d.publish_estop(true);
    d.publish_hold();
  }
  if (c.release_stop && d.estop) {
    spdlog::info("live robot: emergency stop released");
    d.estop = false;
    d.publish_estop(false);
  }
  if (c.arm_stiffness) {
    if (!std::isfinite(*c.arm_stiffness) || *c.arm_stiffness < 0 || *c.arm_stiffness > 1)
      d.rejections.push_back({t, "arm stiffness must be in [0, 1]"});
    else
      d.say_once("live robot: arm stiffness commands have no ROS topic; not sent");
  }
  for (const auto& trajectory : c.trajectories) d.send_trajectory(t, trajectory);
  for (const auto& hand : c.hands) d.send_hand(t, hand);
}

std::vector<CommandRejection> RosRobotSource::take_rejections() {
  std::vector<CommandRejection> out;
  out.swap(impl_->rejections);
  return out;
}

bool RosRobotSource::finished() const { return !ros::ok(); }

bool RosRobotSource::holding() const { return impl_->holding; }

const std::string& RosRobotSource::master_uri() const { return impl_->master; }

int RosRobotSource::command_subscribers(const std::string& controller) const {
  const auto it = impl_->trajectory_out.find(controller);
  return it == impl_->trajectory_out.end() ? 0 : static_cast<int>(it->second.getNumSubscribers());
}

}  // namespace hs
