#include "hs/stack/transfer_stage.hpp"

#include "hs/model/chain.hpp"
#include "hs/motion/reach.hpp"

#include <string>

namespace hs {

TransferStage::TransferStage(const RobotModel& model, const Params& params)
    : model_(model),
      params_(params),
      torso_link_(model.require_link(params.model.frames.torso_upper)) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const std::string& frame = handover_frame(params.model.frames, side);
    const std::string& ft = ft_frame(params.model.frames, side);
    Arm a{model.chain(params.model.frames.torso_upper, frame), model.require_link(frame),
          hand_variable(model, params.model.frames, side).value_or(-1), model.require_link(ft), 1.0,
          ForceTrigger(params.transfer.force, params.sim.robot.rate), LoadTrigger(params.transfer.load)};
    if (a.hand_var >= 0) a.hand_max = model.variable_limits(a.hand_var).upper;
    arms_.push_back(std::move(a));
  }
}

void TransferStage::set_params(const Params& params) {
  params_ = params;
  for (Arm& a : arms_) {
    a.force.set_params(params.transfer.force);
    a.load.set_params(params.transfer.load);
  }
}

void TransferStage::start(Seconds now, bool giving, Side arm) {
  carrying_ = giving;
  arm_ = arm;
  started_ = now;
  logic_.start(now, arm, giving);
  wrist_only_ = false;
  for (Arm& a : arms_) a.load.disarm();
  arms_[static_cast<int>(arm)].force.rearm();
  if (giving) arms_[static_cast<int>(arm)].load.rearm(params_.object.mass);
  visual_.rearm();
}

Commands TransferStage::step(Seconds now, const SensorBatch& batch, const PerceptionStage& perception,
                             const Commands& sent, bool operator_trigger) {
  Commands out;
  out.stamp = now;
  // the force chains: every sample of each wrist, its arm's joints and commands
  for (Side side : {Side::kRight, Side::kLeft}) {
    Arm& a = arms_[static_cast<int>(side)];
    if (!batch.joints.empty()) a.force.set_joints(a.chain.extract(batch.joints.back().position));
    if (a.load.armed())
      for (const auto& js : batch.joints) a.load.set_sensor(js.stamp, model_.relative_pose(js.position, a.ft_link));
    const std::string controller = arm_controller(side);
    for (const auto& t : sent.trajectories)
      if (t.controller == controller && !t.points.empty())
        a.force.add_command(now, t.points.back().positions, t.points.back().time_from_start);
    for (const auto& w : batch.wrenches)
      if (w.side == side) {
        a.force.add_wrench(w);
        a.load.add_wrench(w);
      }
    a.force.update(carrying_ && side == arm_);
  }
  // the arm sets off with the reach: its start jolt reaches the wrist before the arm term of the
  // signal (a window mean) has risen; a force trigger that soon is not a person
  Arm& active = arms_[static_cast<int>(arm_)];
  if (active.force.triggered_at() && *active.force.triggered_at() < started_ + params_.transfer.force.start_blank)
    active.force.rearm();
  const Arm& arm = current();
  if (!batch.joints.empty() && arm.hand_var >= 0) {
    const auto& js = batch.joints.back();
    if (js.effort.size() > arm.hand_var) hand_effort_ = js.effort[arm.hand_var];
    hand_closure_ = js.position[arm.hand_var];
  }
  // the visual chain: every frame the tracker tracked since the last tick
  const VecX& q = perception.scene_builder().joint_positions();
  const Iso3 handover = model_.relative_pose(q, arm.handover_link);
  const auto& history = perception.tracker().track_history();
  if (history.size() < seen_history_) seen_history_ = 0;  // the track restarted
  const bool tracking = perception.tracker().result().state == TrackState::kTracking;
  const Vec3 torso = model_.relative_pose(q, torso_link_).translation();
  for (std::size_t i = seen_history_; i < history.size(); ++i)
    if (tracking) visual_.update(now, history[i].first, history[i].second, handover, torso, params_.transfer.visual);
  seen_history_ = history.size();

  TransferLogic::Inputs in;
  if (!wrist_only_) in.visual = visual_.triggered_at();
  // the wrist: a quick change (the force derivative) or a lasting one (the load), the earlier
  in.force = arm.force.triggered_at();
  if (const auto load = arm.load.triggered_at(); load && carrying_ && (!in.force || *load < *in.force)) in.force = load;
  in.operator_trigger = operator_trigger;
  in.hand_effort = hand_effort_;
  in.hand_closed = hand_closure_ >= 0.98 * arm.hand_max;
  const TransferState before = logic_.state();
  out.hands = logic_.step(now, in, params_.transfer.grasp);
  // a regrasp monitors afresh: both triggers re-armed
  if (before == TransferState::kGrasping && logic_.state() == TransferState::kMonitoring) {
    arms_[static_cast<int>(arm_)].force.rearm();
    visual_.rearm();
  }
  return out;
}

void TransferStage::fill(Scene& scene) const {
  if (logic_.state() == TransferState::kIdle) return;
  const ForceTrigger& f = force();
  scene.signals.push_back({"transfer: force signal [N/sample]", f.signal(), f.threshold(carrying_)});
  if (carrying_ && current().load.referenced())
    scene.signals.push_back({"transfer: wrist load change [N]", current().load.change(), current().load.threshold()});
  if (const auto d = visual_.distance())
    scene.signals.push_back({"transfer: hand to handover frame [m]", *d, params_.transfer.visual.distance});
  for (const auto& t : logic_.triggers())
    scene.phase_history.push_back({t.t, "", "transfer triggered", std::string(kTransferCauseNames[static_cast<int>(t.cause)])});
  if (logic_.regrasps() > 0) scene.warnings.push_back("transfer: " + std::to_string(logic_.regrasps()) + " regrasp(s)");
}

}  // namespace hs
