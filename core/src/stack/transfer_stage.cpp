#include "hs/stack/transfer_stage.hpp"

#include <string>

namespace hs {

TransferStage::TransferStage(const RobotModel& model, const Params& params)
    : model_(model),
      params_(params),
      arm_(model.chain(params.model.frames.torso_upper, params.model.frames.handover_right)),
      handover_link_(model.require_link(params.model.frames.handover_right)),
      hand_var_(hand_variable(model, params.model.frames, Side::kRight).value_or(-1)),
      force_(params.transfer.force, params.sim.robot.rate) {
  if (hand_var_ >= 0) hand_max_ = model.variable_limits(hand_var_).upper;
}

void TransferStage::set_params(const Params& params) {
  params_ = params;
  force_.set_params(params.transfer.force);
}

void TransferStage::start(Seconds now, bool giving) {
  carrying_ = giving;
  logic_.start(now, Side::kRight, giving);
  force_.rearm();
  visual_.rearm();
}

Commands TransferStage::step(Seconds now, const SensorBatch& batch, const PerceptionStage& perception,
                             const Commands& sent, bool operator_trigger) {
  Commands out;
  out.stamp = now;
  // the force chain: every sample of the right wrist, the joints, the arm commands
  if (!batch.joints.empty()) {
    const auto& js = batch.joints.back();
    force_.set_joints(arm_.extract(js.position));
    if (hand_var_ >= 0) {
      if (js.effort.size() > hand_var_) hand_effort_ = js.effort[hand_var_];
      hand_closure_ = js.position[hand_var_];
    }
  }
  for (const auto& t : sent.trajectories)
    if (t.controller == "right_arm" && !t.points.empty())
      force_.add_command(now, t.points.back().positions, t.points.back().time_from_start);
  for (const auto& w : batch.wrenches)
    if (w.side == Side::kRight) force_.add_wrench(w);
  force_.update(carrying_);
  // the visual chain: every frame the tracker tracked since the last tick
  const VecX& q = perception.scene_builder().joint_positions();
  const Iso3 handover = model_.relative_pose(q, handover_link_);
  const auto& history = perception.tracker().track_history();
  if (history.size() < seen_history_) seen_history_ = 0;  // the track restarted
  const bool tracking = perception.tracker().result().state == TrackState::kTracking;
  for (std::size_t i = seen_history_; i < history.size(); ++i)
    if (tracking) visual_.update(now, history[i].first, history[i].second, handover, params_.transfer.visual);
  seen_history_ = history.size();

  TransferLogic::Inputs in;
  in.visual = visual_.triggered_at();
  in.force = force_.triggered_at();
  in.operator_trigger = operator_trigger;
  in.hand_effort = hand_effort_;
  in.hand_closed = hand_closure_ >= 0.98 * hand_max_;
  const TransferState before = logic_.state();
  out.hands = logic_.step(now, in, params_.transfer.grasp);
  // a regrasp monitors afresh: both triggers re-armed
  if (before == TransferState::kGrasping && logic_.state() == TransferState::kMonitoring) {
    force_.rearm();
    visual_.rearm();
  }
  return out;
}

void TransferStage::fill(Scene& scene) const {
  if (logic_.state() == TransferState::kIdle) return;
  scene.signals.push_back({"transfer: force signal [N/sample]", force_.signal(), force_.threshold(carrying_)});
  if (const auto d = visual_.distance())
    scene.signals.push_back({"transfer: hand to handover frame [m]", *d, params_.transfer.visual.distance});
  for (const auto& t : logic_.triggers())
    scene.phase_history.push_back({t.t, "", "transfer triggered", std::string(kTransferCauseNames[static_cast<int>(t.cause)])});
  if (logic_.regrasps() > 0) scene.warnings.push_back("transfer: " + std::to_string(logic_.regrasps()) + " regrasp(s)");
}

}  // namespace hs
