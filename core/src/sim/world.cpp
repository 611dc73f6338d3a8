#include "hs/sim/world.hpp"

#include "hs/common/error.hpp"
#include "hs/model/chain.hpp"
#include "hs/sim/detectors.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace hs {

namespace {

constexpr double kGravity = 9.81;
const Vec3 kGravityVec(0.0, 0.0, -kGravity);

VecX initial_state(const RobotModel& model, const Params& p) {
  VecX q = model.zero_state();
  for (int i = 0; i < model.num_variables(); ++i) {
    const Joint& j = model.joints()[static_cast<std::size_t>(model.variable_joints()[static_cast<std::size_t>(i)])];
    if (j.type == JointType::kPrismatic && j.name.find("lift") != std::string::npos)
      q[i] = std::clamp(p.sim.robot.lift_height, j.limits.lower, j.limits.upper);
  }
  return q;
}

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

SimWorld::SimWorld(const RobotModel& model, const Params& params, const Scenario& scenario, std::uint64_t seed)
    : model_(model),
      params_(params),
      scenario_(scenario),
      dt_ns_(ns_from_seconds(1.0 / params.sim.robot.rate)),
      dt_(seconds_from_ns(dt_ns_)),
      rng_(seed),
      ft_rng_(rng_.fork("ft")),
      detector_rng_(rng_.fork("detector")),
      lidar_rng_(rng_.fork("lidar")),
      robot_(model, params, initial_state(model, params)),
      human_(params.sim.human, scenario, params.object.mass, rng_.fork("human")),
      camera_(params.sim.camera, rng_.fork("camera").next()),
      hf_chain_{model.chain(params.model.frames.base, handover_frame(params.model.frames, Side::kRight)),
                model.chain(params.model.frames.base, handover_frame(params.model.frames, Side::kLeft))},
      ft_chain_{model.chain(params.model.frames.base, params.model.frames.ft_right),
                model.chain(params.model.frames.base, params.model.frames.ft_left)},
      camera_chain_(model.chain(params.model.frames.base, params.model.frames.camera_hands)) {
  joint_state_every_ = std::max(1L, std::lround(params.sim.robot.rate / params.sim.robot.joint_state_rate));
  for (int s = 0; s < 2; ++s) {
    const double bf = params.sim.ft.bias_force, bt = params.sim.ft.bias_torque;
    bias_force_[s] = Vec3(ft_rng_.uniform(-bf, bf), ft_rng_.uniform(-bf, bf), ft_rng_.uniform(-bf, bf));
    bias_torque_[s] = Vec3(ft_rng_.uniform(-bt, bt), ft_rng_.uniform(-bt, bt), ft_rng_.uniform(-bt, bt));
  }
  update_kinematics();
  if (scenario.giver == Giver::kRobot) {
    // acquired before the scenario starts: the object sits in the closed right hand
    object_.holder = ObjectHolder::kRobot;
    object_.robot_side = Side::kRight;
    object_in_hand_ = Iso3::Identity();
    object_.pose = hf_pose_[0];
    Commands close;
    close.hands.push_back({Side::kRight, HandCommand::Action::kClose, 1.0});
    robot_.command(0.0, close.hands.front());
    // start already closed on the object
    const std::optional<double> limits[2] = {contact_closure(Side::kRight), std::nullopt};
    for (int k = 0; k < 4000 && !robot_.hand_blocked(Side::kRight); ++k) robot_.step(0.0, dt_, limits);
  } else {
    object_.holder = ObjectHolder::kHuman;
  }
  // place the person
  model_.link_poses(robot_.q(), link_poses_);
  human_.step(dt_, dt_, view());
  if (object_.holder == ObjectHolder::kHuman) object_.pose = human_.object_in_hand();
  last_holder_ = object_.holder;
  human_gripped_ = human_.grips_object();
  update_kinematics();
}

double SimWorld::contact_closure(Side side) const {
  // the fingers meet a 5 cm bottle at about 77 % of their travel; thinner objects close further
  const double r = params_.object.radius;
  return robot_.hand_max(side) * std::clamp(0.77 + 6.0 * (0.025 - r), 0.3, 0.98);
}

void SimWorld::event(Seconds t, std::string what) { events_.push_back({t, std::move(what)}); }

HumanView SimWorld::view() const {
  HumanView v;
  for (int s = 0; s < 2; ++s) {
    auto& rh = v.robot_hands[static_cast<std::size_t>(s)];
    rh.handover = hf_pose_[s];
    rh.velocity = hf_vel_[s];
    const Side side = s == 0 ? Side::kRight : Side::kLeft;
    rh.closure = robot_.hand_closure(side) / robot_.hand_max(side);
    rh.holds_object = (object_.holder == ObjectHolder::kRobot || object_.holder == ObjectHolder::kBoth) &&
                      object_.robot_side == side;
  }
  const auto gaze = model_.link_index(params_.model.frames.gaze);
  v.robot_face = gaze && !link_poses_.empty() ? link_poses_[static_cast<std::size_t>(*gaze)].translation() : Vec3(0.4, 0, 1.5);
  const auto torso = model_.link_index(params_.model.frames.torso_upper);
  v.robot_torso = torso && !link_poses_.empty() ? link_poses_[static_cast<std::size_t>(*torso)].translation() : Vec3(0.44, 0, 0);
  v.robot_torso.z() = 0.0;
  v.object = object_.pose;
  v.object_held_by_robot = object_.holder == ObjectHolder::kRobot || object_.holder == ObjectHolder::kBoth;
  v.object_free = object_.holder == ObjectHolder::kFalling || object_.holder == ObjectHolder::kFloor;
  return v;
}

void SimWorld::update_kinematics() {
  const VecX& q = robot_.q();
  for (int s = 0; s < 2; ++s) {
    const Iso3 before = hf_pose_[s];
    hf_pose_[s] = hf_chain_[s].fk(hf_chain_[s].extract(q));
    ft_pose_[s] = ft_chain_[s].fk(ft_chain_[s].extract(q));
    if (tick_ > 0) hf_vel_[s] = (hf_pose_[s].translation() - before.translation()) / dt_;
  }
}

bool SimWorld::in_grasp_region(Side side) const {
  if (object_.holder == ObjectHolder::kFalling || object_.holder == ObjectHolder::kFloor) return false;
  const Iso3& hf = hf_pose_[static_cast<int>(side)];
  if ((hf.translation() - object_.pose.translation()).norm() > params_.sim.robot.grasp_radius) return false;
  const double c = std::abs(hf.linear().col(2).dot(object_.pose.linear().col(2)));
  return std::acos(std::clamp(c, 0.0, 1.0)) <= params_.sim.robot.grasp_angle;
}

void SimWorld::update_object(Seconds t) {
  const bool robot_had = object_.holder == ObjectHolder::kRobot || object_.holder == ObjectHolder::kBoth;
  // the robot: closed around the object, or opened
  bool robot_has = robot_had;
  Side side = object_.robot_side;
  if (robot_had) {
    if (robot_.hand_closure(side) < contact_closure(side) - 0.1) {
      robot_has = false;
      event(t, "robot released the object (" + std::string(to_string(side)) + " hand)");
    }
  } else {
    for (Side s : {Side::kRight, Side::kLeft}) {
      if (robot_.hand_closure(s) >= contact_closure(s) - 0.02 && in_grasp_region(s)) {
        robot_has = true;
        side = s;
        object_in_hand_ = hf_pose_[static_cast<int>(s)].inverse() * object_.pose;
        event(t, "robot grasped the object (" + std::string(to_string(s)) + " hand)");
        break;
      }
    }
  }
  const bool human_has = human_.grips_object();
  if (human_has != human_gripped_) {
    event(t, human_has ? "person gripped the object" : "person let go of the object");
    human_gripped_ = human_has;
  }
  const ObjectHolder before = object_.holder;
  if (robot_has && human_has) object_.holder = ObjectHolder::kBoth;
  else if (robot_has) object_.holder = ObjectHolder::kRobot;
  else if (human_has) object_.holder = ObjectHolder::kHuman;
  else if (before != ObjectHolder::kFloor) object_.holder = ObjectHolder::kFalling;
  object_.robot_side = side;

  if (object_.holder == ObjectHolder::kFalling && before != ObjectHolder::kFalling) {
    drop_time_ = t;
    event(t, "object dropped: nobody holds it");
  }
  const Vec3 previous = object_.pose.translation();
  switch (object_.holder) {
    case ObjectHolder::kRobot:
    case ObjectHolder::kBoth:
      object_.pose = hf_pose_[static_cast<int>(side)] * object_in_hand_;
      break;
    case ObjectHolder::kHuman:
      object_.pose = human_.object_in_hand();
      break;
    case ObjectHolder::kFalling: {
      object_.velocity += kGravityVec * dt_;
      object_.pose.translation() += object_.velocity * dt_;
      const double r = params_.object.radius;
      if (object_.pose.translation().z() <= r) {
        object_.pose.translation().z() = r;
        // it ends up lying on the floor
        const Vec3 axis = object_.pose.linear().col(2);
        const Vec3 flat = Vec3(axis.x(), axis.y(), 0.0).norm() > 1e-6 ? Vec3(axis.x(), axis.y(), 0.0).normalized() : Vec3::UnitX();
        object_.pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), flat).toRotationMatrix();
        object_.velocity.setZero();
        object_.holder = ObjectHolder::kFloor;
        event(t, "object on the floor");
      }
      return;
    }
    case ObjectHolder::kFloor:
      return;
  }
  object_.velocity = (object_.pose.translation() - previous) / dt_;
}

void SimWorld::sample_wrenches(Seconds t) {
  const SimFtParams& ft = params_.sim.ft;
  const double sd = std::sqrt(dt_);
  const bool robot_holds = object_.holder == ObjectHolder::kRobot || object_.holder == ObjectHolder::kBoth;
  // object acceleration (second difference of its centre)
  const Vec3 oc = object_.pose.translation();
  Vec3 object_acc = Vec3::Zero();
  if (object_history_count_ >= 2) object_acc = (oc - 2.0 * object_history_[1] + object_history_[0]) / (dt_ * dt_);
  object_history_[0] = object_history_[1];
  object_history_[1] = oc;
  object_history_count_ = std::min(object_history_count_ + 1, 2);
  for (int s = 0; s < 2; ++s) {
    const Side side = s == 0 ? Side::kRight : Side::kLeft;
    const Iso3& sensor = ft_pose_[s];
    const Vec3 com = sensor * ft.hand_com;
    auto& hist = com_history_[static_cast<std::size_t>(s)];
    Vec3 acc = Vec3::Zero();
    if (history_count_[s] >= 2) acc = (com - 2.0 * hist[1] + hist[0]) / (dt_ * dt_);
    hist[0] = hist[1];
    hist[1] = com;
    history_count_[s] = std::min(history_count_[s] + 1, 2);
    // what the hand side exerts on the sensor: its own inertia and weight, plus the object's
    Vec3 force = ft.hand_mass * (kGravityVec - acc);
    Vec3 torque = (com - sensor.translation()).cross(force);
    if (robot_holds && object_.robot_side == side) {
      Vec3 f_obj = params_.object.mass * (kGravityVec - object_acc);
      if (object_.holder == ObjectHolder::kBoth) f_obj += human_.force_on_object();
      force += f_obj;
      torque += (oc - sensor.translation()).cross(f_obj);
    } else if (object_.holder == ObjectHolder::kHuman && in_grasp_region(side)) {
      const Vec3 press = human_.press_on_robot();  // the offered object pressed into the open hand
      force += press;
      torque += (oc - sensor.translation()).cross(press);
    }
    bias_force_[s] += Vec3(ft_rng_.normal(), ft_rng_.normal(), ft_rng_.normal()) * ft.drift_force * sd;
    bias_torque_[s] += Vec3(ft_rng_.normal(), ft_rng_.normal(), ft_rng_.normal()) * ft.drift_torque * sd;
    WrenchSample w;
    w.stamp = t;
    w.side = side;
    w.force = sensor.linear().transpose() * force + bias_force_[s] +
              Vec3(ft_rng_.normal(), ft_rng_.normal(), ft_rng_.normal()) * ft.force_noise;
    w.torque = sensor.linear().transpose() * torque + bias_torque_[s] +
               Vec3(ft_rng_.normal(), ft_rng_.normal(), ft_rng_.normal()) * ft.torque_noise;
    pending_.wrenches.push_back(w);
  }
}

std::vector<RayPrimitive> SimWorld::scene_primitives() const {
  std::vector<RayPrimitive> prims;
  prims.reserve(120);
  for (std::size_t l = 0; l < model_.links().size(); ++l) {
    for (const Shape& s : model_.links()[l].collisions) {
      const Iso3 pose = link_poses_[l] * s.origin;
      switch (s.type) {
        case ShapeType::kBox: prims.push_back(RayPrimitive::box(pose, 0.5 * s.size, SurfaceLabel::kRobot)); break;
        case ShapeType::kSphere:
          prims.push_back(RayPrimitive::sphere(pose.translation(), s.size.x(), SurfaceLabel::kRobot));
          break;
        case ShapeType::kCylinder: {
          const Vec3 half = pose.linear().col(2) * 0.5 * s.size.y();
          prims.push_back(RayPrimitive::cylinder(pose.translation() - half, pose.translation() + half, s.size.x(),
                                                 SurfaceLabel::kRobot));
          break;
        }
        case ShapeType::kMesh:
          if (s.mesh) {
            const Eigen::AlignedBox3f& b = s.mesh->bounds;
            Iso3 box = pose;
            box.translation() = pose * Vec3(b.center().cast<double>());
            prims.push_back(RayPrimitive::box(box, 0.5 * b.sizes().cast<double>(), SurfaceLabel::kRobot));
          }
          break;
      }
    }
  }
  human_primitives(human_.body(), prims);
  const Vec3 half = object_.pose.linear().col(2) * 0.5 * params_.object.length;
  prims.push_back(RayPrimitive::cylinder(object_.pose.translation() - half, object_.pose.translation() + half,
                                         params_.object.radius, SurfaceLabel::kObject));
  return prims;
}

void SimWorld::capture(Seconds t) {
  const auto start = std::chrono::steady_clock::now();
  model_.link_poses(robot_.q(), link_poses_);
  const Iso3 cam = camera_chain_.fk(camera_chain_.extract(robot_.q()));
  const auto prims = scene_primitives();
  auto cloud = std::make_shared<PointCloud>(camera_.render(t, params_.model.frames.camera_hands, cam, prims,
                                                           scenario_.camera_noise_scale, &last_labels_));
  FrameTruth truth;
  truth.stamp = t;
  truth.palm = human_.body().palm;
  for (int k = 0; k < 2; ++k) truth.hand_centre[static_cast<std::size_t>(k)] = hand_centre(human_.body(), k);
  truth.active_hand = human_.hand();
  truth.phase = human_.truth().phase;
  for (std::size_t i = 0; i < cloud->points.size(); ++i) {
    if (!std::isfinite(cloud->points[i].z())) continue;
    ++stats_.valid_points;
    switch (last_labels_.labels[i]) {
      case SurfaceLabel::kHumanHandRight: ++truth.hand_pixels[0]; break;
      case SurfaceLabel::kHumanHandLeft: ++truth.hand_pixels[1]; break;
      case SurfaceLabel::kRobot: ++truth.robot_pixels; break;
      case SurfaceLabel::kObject: ++truth.object_pixels; break;
      default: break;
    }
  }
  frame_truth_.push_back(truth);
  while (frame_truth_.size() > 20000) frame_truth_.pop_front();
  clouds_in_flight_.emplace_back(t + params_.sim.camera.latency, std::move(cloud));
  ++stats_.camera_frames;
  stats_.camera_ms += elapsed_ms(start);
}

void SimWorld::tick() {
  const Seconds t = seconds_from_ns((tick_ + 1) * dt_ns_);
  // the person reacts to what was there a moment ago
  human_.step(t, dt_, view());
  // hands stop on the object
  std::optional<double> limits[2];
  for (Side s : {Side::kRight, Side::kLeft}) {
    const bool holding = (object_.holder == ObjectHolder::kRobot || object_.holder == ObjectHolder::kBoth) &&
                         object_.robot_side == s;
    if (holding || in_grasp_region(s)) limits[static_cast<int>(s)] = contact_closure(s);
  }
  robot_.step(t, dt_, limits);
  ++tick_;
  update_kinematics();
  update_object(t);
  sample_wrenches(t);
  if (tick_ % joint_state_every_ == 0)
    pending_.joints.push_back({t, robot_.q(), robot_.qd(), robot_.effort()});
  if (t + 1e-9 >= next_capture_) {
    capture(t);
    next_capture_ += 1.0 / params_.sim.camera.rate;
  }
  if (t + 1e-9 >= next_skeleton_) {
    next_skeleton_ += 1.0 / params_.sim.detectors.skeleton_rate;
    const Iso3 cam = camera_chain_.fk(camera_chain_.extract(robot_.q()));
    const Seconds arrival = t + detector_rng_.uniform(params_.sim.detectors.latency_min, params_.sim.detectors.latency_max);
    if (auto s = detect_skeleton(human_.body(), cam, params_.model.frames.camera_hands, camera_, params_.sim.detectors,
                                 detector_rng_, t, arrival))
      skeletons_in_flight_.push_back(*s);
    if (auto f = detect_face(human_.body(), cam, camera_, params_.sim.detectors, detector_rng_, t, arrival))
      faces_in_flight_.push_back(*f);
  }
  if (t + 1e-9 >= next_lidar_) {
    next_lidar_ += 1.0 / params_.sim.detectors.lidar_rate;
    last_track_ = track_person(human_.body(), last_track_, params_.sim.detectors, lidar_rng_, t);
    if (last_track_) pending_.people.push_back(*last_track_);
  }
  // deliver what has arrived
  const auto deliver = [t](auto& in_flight, auto& out, auto arrival_of) {
    for (auto it = in_flight.begin(); it != in_flight.end();) {
      if (arrival_of(*it) <= t + 1e-9) {
        out.push_back(std::move(*it));
        it = in_flight.erase(it);
      } else {
        ++it;
      }
    }
  };
  std::vector<std::pair<Seconds, CloudPtr>> arrived;
  deliver(clouds_in_flight_, arrived, [](const auto& c) { return c.first; });
  for (auto& [arrival, cloud] : arrived) pending_.clouds.push_back(std::move(cloud));
  deliver(skeletons_in_flight_, pending_.skeletons, [](const SkeletonDetection& s) { return s.arrival; });
  deliver(faces_in_flight_, pending_.faces, [](const FaceDetection& f) { return f.arrival; });
  // person events
  const HumanPhase phase = human_.truth().phase;
  if (phase != last_phase_) {
    event(t, "person: " + std::string(kHumanPhaseNames[static_cast<int>(phase)]));
    last_phase_ = phase;
  }
  ++stats_.ticks;
}

SensorBatch SimWorld::advance(Seconds until) {
  const auto start = std::chrono::steady_clock::now();
  const double camera_before = stats_.camera_ms;
  pending_.begin = now();
  while (now() + 0.5 * dt_ < until) tick();
  pending_.end = now();
  SensorBatch out = std::move(pending_);
  pending_ = SensorBatch{};
  stats_.physics_ms += elapsed_ms(start) - (stats_.camera_ms - camera_before);
  return out;
}

void SimWorld::send(const Commands& c) {
  const Seconds t = now();
  if (c.emergency_stop) robot_.emergency_stop(t);
  if (c.release_stop) robot_.release_stop();
  if (c.arm_stiffness) {
    if (!std::isfinite(*c.arm_stiffness) || *c.arm_stiffness < 0 || *c.arm_stiffness > 1)
      rejections_.push_back({t, "arm stiffness must be in [0, 1]"});
    else
      robot_.set_arm_stiffness(*c.arm_stiffness);
  }
  for (const auto& traj : c.trajectories)
    if (auto why = robot_.command(t, traj)) rejections_.push_back({t, *why});
  for (const auto& h : c.hands) robot_.command(t, h);
}

void SimWorld::update_live_params(const Params& p) {
  params_.sim.ft.force_noise = p.sim.ft.force_noise;
  params_.sim.ft.torque_noise = p.sim.ft.torque_noise;
  params_.sim.camera.noise_k = p.sim.camera.noise_k;
  params_.sim.camera.dropout = p.sim.camera.dropout;
  params_.sim.camera.edge_dropout = p.sim.camera.edge_dropout;
  camera_.set_noise(p.sim.camera);
  if (p.sim.robot.stiffness != params_.sim.robot.stiffness) robot_.set_arm_stiffness(p.sim.robot.stiffness);
  params_.sim.robot.stiffness = p.sim.robot.stiffness;
  params_.sim.robot.damping_ratio = p.sim.robot.damping_ratio;
  robot_.set_damping_ratio(p.sim.robot.damping_ratio);
}

std::vector<CommandRejection> SimWorld::take_rejections() {
  std::vector<CommandRejection> out;
  out.swap(rejections_);
  return out;
}

}  // namespace hs

namespace hs {

void add_simulator_truth(const SimWorld& world, Scene& scene) {
  std::vector<RayPrimitive> prims;
  human_primitives(world.human().body(), prims);
  const Eigen::Vector4f skin(0.86f, 0.70f, 0.58f, 1.0f), cloth(0.32f, 0.45f, 0.62f, 1.0f),
      trousers(0.25f, 0.26f, 0.30f, 1.0f);
  scene.person.body.clear();
  for (const RayPrimitive& p : prims) {
    SceneShape s;
    s.a = p.a.cast<double>();
    s.b = p.b.cast<double>();
    s.radius = p.radius;
    s.axes = p.axes.cast<double>();
    s.half = p.half.cast<double>();
    switch (p.type) {
      case RayPrimitive::Type::kSphere: s.type = SceneShape::Type::kSphere; break;
      case RayPrimitive::Type::kCapsule: s.type = SceneShape::Type::kCapsule; break;
      case RayPrimitive::Type::kCylinder: s.type = SceneShape::Type::kCylinder; break;
      case RayPrimitive::Type::kBox: s.type = SceneShape::Type::kBox; break;
      case RayPrimitive::Type::kEllipsoid: s.type = SceneShape::Type::kEllipsoid; break;
    }
    const bool hand = p.label == SurfaceLabel::kHumanHandRight || p.label == SurfaceLabel::kHumanHandLeft;
    const bool head = p.type == RayPrimitive::Type::kSphere;
    const bool leg = p.type == RayPrimitive::Type::kCapsule && p.label == SurfaceLabel::kHumanBody &&
                     std::max(p.a.z(), p.b.z()) < 0.95f * static_cast<float>(world.human().body().pelvis.z());
    s.rgba = hand || head ? skin : (leg ? trousers : cloth);
    scene.person.body.push_back(s);
  }
  scene.person.present = true;
  scene.object.known = true;
  scene.object.pose = world.object().pose;
  scene.object.radius = world.params().object.radius;
  scene.object.length = world.params().object.length;
  scene.object.holder = std::string(kObjectHolderNames[static_cast<int>(world.object().holder)]);
}

}  // namespace hs
