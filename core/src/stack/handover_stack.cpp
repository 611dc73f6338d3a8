#include "hs/stack/handover_stack.hpp"

#include "hs/model/chain.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

namespace {
void append(Commands& to, const Commands& from) {
  to.trajectories.insert(to.trajectories.end(), from.trajectories.begin(), from.trajectories.end());
  to.hands.insert(to.hands.end(), from.hands.begin(), from.hands.end());
}
}  // namespace

HandoverStack::HandoverStack(const RobotModel& model, const Params& params, const std::filesystem::path& bt_directory)
    : model_(model),
      params_(params),
      perception_(model, params),
      prediction_(model, params),
      motion_(model, params, bt_directory),
      transfer_(model, params),
      gaze_(model, params),
      gestures_(model, params, motion_.database()),
      behavior_(params.behavior),
      hand_left_link_(model.require_link(handover_frame(params.model.frames, Side::kLeft))),
      hand_right_link_(model.require_link(handover_frame(params.model.frames, Side::kRight))) {
  // the torso's own joints (yaw, then pitch; the coupled hip joint mimics the pitch)
  const KinematicChain body = model.chain(params.model.frames.base, params.model.frames.torso_upper);
  for (int v : body.model_variables()) {
    const Joint& j = model.joints()[static_cast<std::size_t>(model.variable_joints()[static_cast<std::size_t>(v)])];
    if (j.type == JointType::kRevolute) {
      torso_vars_.push_back(v);
      torso_joints_.push_back(model.variable_names()[static_cast<std::size_t>(v)]);
    }
  }
}

BehaviorInputs HandoverStack::behavior_inputs(Seconds now, bool carrying, bool regrasp, const OperatorInput& op) const {
  const auto& person = perception_.person_track();
  const auto& face = perception_.face();
  BehaviorInputs in;
  in.now = now;
  if (person && now - person->stamp <= params_.behavior.lost_timeout) {
    in.person_distance = perception_.person_distance();
    in.person_bearing = std::atan2(person->position.y(), person->position.x());
  }
  if (face && now - face->stamp <= params_.behavior.lost_timeout) in.face_height = face->position.z();
  in.person_engaged = perception_.started_at().has_value();
  in.robot_carries = carrying;
  const OtpPrediction& latest = prediction_.latest();
  in.onset = prediction_.initiated() && (latest.reaching || prediction_.presented());
  in.static_otp = prediction_.initiated() && latest.static_otp.has_value();
  const Reach& r = motion_.reach();
  in.reach_base = r.status() == ReachStatus::kBaseTrajectory;
  in.reach_adapting = r.status() == ReachStatus::kAdapting || r.status() == ReachStatus::kReached;
  in.reach_reached = r.status() == ReachStatus::kReached;
  in.reach_failed = motion_.failed();
  if (in.reach_failed) in.reach_reason = std::string(to_string(r.status())) + ": " + r.reason();
  // the transfer logic's newest trigger while its outcome is pending or done
  const TransferLogic& logic = transfer_.logic();
  const TransferState ts = logic.state();
  const bool triggered = ts == TransferState::kReleasing || ts == TransferState::kGrasping ||
                         ts == TransferState::kReleased || ts == TransferState::kVerified;
  if (triggered && !logic.triggers().empty()) {
    switch (logic.triggers().back().cause) {
      case TransferCause::kVisual: in.trigger = TransitionCause::kVisual; break;
      case TransferCause::kForce: in.trigger = TransitionCause::kForce; break;
      case TransferCause::kBoth: in.trigger = TransitionCause::kBoth; break;
      case TransferCause::kOperator: in.trigger = TransitionCause::kOperator; break;
    }
  }
  in.released = logic.state() == TransferState::kReleased;
  in.verified = logic.state() == TransferState::kVerified;
  in.regrasp = regrasp;
  const RetreatPlan& plan = motion_.retreat();
  in.retreat_planned = plan.status == RetreatPlan::Status::kPlanned;
  if (in.retreat_planned && !plan.trajectory.points.empty())
    in.retreat_duration = plan.trajectory.points.back().time_from_start;
  in.retreat_safe_stop = behavior_.phase() == HandoverPhase::kRetreat && plan.status == RetreatPlan::Status::kSafeStop &&
                         !plan.reason.empty();
  in.retreat_reason = plan.reason;
  in.arm_at_ready = motion_.at_ready(perception_.scene_builder().joint_positions(), params_.behavior.ready_tolerance);
  in.operator_start = op.start;
  in.emergency_stop = op.emergency_stop;
  in.emergency_release = op.release;
  return in;
}

GazeTargets HandoverStack::gaze_targets(Seconds now, const VecX& q, const std::optional<Iso3>& carried_object) const {
  const auto& person = perception_.person_track();
  const auto& face = perception_.face();
  GazeTargets t;
  if (face) t.set(GazeTargetKind::kPersonFace, face->position, face->stamp);
  const auto& track = perception_.tracker().result();
  if (track.state == TrackState::kTracking) {
    const GazeTargetKind hand = track.hand == Side::kLeft ? GazeTargetKind::kPersonLeftHand : GazeTargetKind::kPersonRightHand;
    t.set(hand, track.position, track.stamp);
    // the other hand kind too, so a pattern naming "the hand" finds the tracked one
    t.set(track.hand == Side::kLeft ? GazeTargetKind::kPersonRightHand : GazeTargetKind::kPersonLeftHand, track.position,
          track.stamp);
  }
  if (person) {
    // below the face, or above the person track at the reference face height while no face is seen
    const double below = params_.behavior.chest_below_face;
    const Vec3 chest = face ? Vec3(face->position - Vec3(0, 0, below))
                            : Vec3(person->position.x(), person->position.y(), params_.behavior.face_reference_height - below);
    t.set(GazeTargetKind::kPersonChest, chest, person->stamp);
  }
  if (carried_object) t.set(GazeTargetKind::kObject, carried_object->translation(), now);
  else if (track.state == TrackState::kTracking) t.set(GazeTargetKind::kObject, track.position, track.stamp);
  if (const auto otp = prediction_.latest().best(); otp && prediction_.initiated())
    t.set(GazeTargetKind::kOtp, *otp, prediction_.latest().t);
  t.set(GazeTargetKind::kRobotRightEef, model_.relative_pose(q, hand_right_link_).translation(), now);
  t.set(GazeTargetKind::kRobotLeftEef, model_.relative_pose(q, hand_left_link_).translation(), now);
  return t;
}

std::optional<JointTrajectory> HandoverStack::torso_command(const VecX& q) const {
  if (!decision_.torso_yaw || torso_vars_.size() < 2) return std::nullopt;
  JointTrajectory t;
  t.controller = "torso";
  t.joints = torso_joints_;
  TrajectoryPoint p;
  p.positions = VecX::Zero(static_cast<Eigen::Index>(torso_vars_.size()));
  double duration = 0.1;
  for (std::size_t i = 0; i < torso_vars_.size(); ++i) {
    const int v = torso_vars_[i];
    const JointLimits lim = model_.variable_limits(v);
    double goal = q[v];
    if (i == 0) goal = *decision_.torso_yaw;
    if (i == 1 && decision_.torso_pitch) goal = *decision_.torso_pitch;
    goal = std::clamp(goal, lim.lower, lim.upper);
    p.positions[static_cast<Eigen::Index>(i)] = goal;
    if (lim.velocity > 0) duration = std::max(duration, 1.2 * std::abs(goal - q[v]) / lim.velocity);
  }
  p.time_from_start = duration;
  t.points.push_back(std::move(p));
  return t;
}

Commands HandoverStack::step(Seconds now, const SensorBatch& batch, const std::optional<Iso3>& carried_object,
                             const OperatorInput& op) {
  Commands out;
  out.stamp = now;
  perception_.consume(batch, now, carried_object);
  prediction_.consume(batch, perception_);
  const VecX& q = perception_.scene_builder().joint_positions();
  // the hand that holds the object: the one whose handover frame is nearer to it
  std::optional<Side> carrying;
  if (carried_object) {
    const Vec3 o = carried_object->translation();
    carrying = (model_.relative_pose(q, hand_left_link_).translation() - o).norm() <
                       (model_.relative_pose(q, hand_right_link_).translation() - o).norm()
                   ? Side::kLeft
                   : Side::kRight;
  }
  motion_.set_carrying(carrying);

  const bool regrasp = transfer_.take_regrasp();  // once per empty closing
  decision_ = behavior_.step(behavior_inputs(now, carried_object.has_value(), regrasp, op));
  if (decision_.phase == HandoverPhase::kStopped) {
    transfer_.stop();
    if (!stopped_sent_) out.emergency_stop = true;  // hold every joint, keep the grasp
    stopped_sent_ = true;
    return out;
  }
  if (stopped_sent_) {
    out.release_stop = true;
    stopped_sent_ = false;
  }
  if (decision_.new_handover) motion_.new_handover();
  if (decision_.start_monitoring) monitoring_due_ = true;
  const Commands motion = decision_.hold ? Commands{} : motion_.step(now, q, prediction_, decision_.reach);
  append(out, motion);
  // the monitoring watches the arm the motion chose, once the reach started
  if (monitoring_due_ && motion_.reach_started()) {
    transfer_.start(now, carried_object.has_value(), motion_.arm());
    monitoring_due_ = false;
  }
  // the force and visual chains run every tick (their filters stay settled); the logic acts only
  // while the behaviour monitors a handover
  if (!decision_.monitor) transfer_.stop();
  transfer_.set_wrist_only(decision_.wrist_only);
  append(out, transfer_.step(now, batch, perception_, motion, decision_.operator_trigger));
  if (decision_.start_retreat) append(out, motion_.retreat(now, q));

  GestureContext gestures;
  gestures.phase = decision_.phase;
  gestures.giving = carried_object.has_value();
  gestures.reach_started = motion_.reach_started();
  gestures.arm = motion_.arm();
  gestures.reach_error = motion_.reach().error();
  gestures.reached = motion_.reach().status() == ReachStatus::kReached;
  gestures.object = carried_object;
  // not in the tick the reach sets off (its BT command goes to the same arm)
  gestures.readiness = decision_.readiness_motion && motion.trajectories.empty();
  const auto& person = perception_.person_track();
  const bool person_left_of_robot = person && person->position.y() > 0.0;
  gestures.readiness_arm = carrying ? *carrying : person_left_of_robot ? Side::kLeft : Side::kRight;
  append(out, gestures_.step(now, q, gestures));
  if (auto torso = torso_command(q)) out.trajectories.push_back(std::move(*torso));

  GazeContext gaze;
  gaze.phase = decision_.gaze_phase;
  gaze.role = decision_.gaze_role;
  gaze.otp_available = prediction_.initiated() && prediction_.latest().reaching;
  gaze.person_hand = perception_.tracker().result().hand;
  gaze.robot_arm = motion_.arm();
  if (auto head = gaze_.step(now, gaze, gaze_targets(now, q, carried_object), q)) out.trajectories.push_back(std::move(*head));
  return out;
}

void HandoverStack::set_params(const Params& params) {
  params_ = params;
  perception_.set_params(params);
  prediction_.set_params(params);
  motion_.set_params(params);
  transfer_.set_params(params);
  gaze_.set_params(params);
  gestures_.set_params(params);
  behavior_.set_params(params.behavior);
}

Scene HandoverStack::scene(Seconds now, const std::string& source) const {
  Scene s = perception_.scene(now, source);
  s.otp = prediction_.scene();
  motion_.fill(s);
  transfer_.fill(s);
  gaze_.fill(s);
  s.phase = std::string(to_string(behavior_.phase()));
  for (const auto& t : behavior_.transitions())
    s.phase_history.push_back({t.t, std::string(to_string(t.from)), std::string(to_string(t.to)),
                               std::string(to_string(t.cause)) + (t.detail.empty() ? "" : ": " + t.detail)});
  return s;
}

}  // namespace hs
