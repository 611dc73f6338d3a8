#include "hs/stack/handover_stack.hpp"

namespace hs {

namespace {
void append(Commands& to, const Commands& from) {
  to.trajectories.insert(to.trajectories.end(), from.trajectories.begin(), from.trajectories.end());
  to.hands.insert(to.hands.end(), from.hands.begin(), from.hands.end());
}
}  // namespace

HandoverStack::HandoverStack(const RobotModel& model, const Params& params, const std::filesystem::path& bt_directory)
    : perception_(model, params), prediction_(model, params), motion_(model, params, bt_directory), transfer_(model, params) {}

Commands HandoverStack::step(Seconds now, const SensorBatch& batch, const std::optional<Iso3>& carried_object,
                             bool operator_trigger) {
  Commands out;
  out.stamp = now;
  perception_.consume(batch, now, carried_object);
  prediction_.consume(batch, perception_);
  motion_.set_carrying(carried_object.has_value());
  const VecX& q = perception_.scene_builder().joint_positions();
  const Commands motion = motion_.step(now, q, prediction_);
  append(out, motion);
  if (!prediction_.initiated()) transfer_started_ = false;
  if (!transfer_started_ && motion_.reach().active()) {
    transfer_.start(now, carried_object.has_value());
    transfer_started_ = true;
  }
  append(out, transfer_.step(now, batch, perception_, motion, operator_trigger));
  const TransferState ts = transfer_.logic().state();
  if ((ts == TransferState::kReleased || ts == TransferState::kVerified) && motion_.reach().active())
    append(out, motion_.retreat(now, q));
  return out;
}

void HandoverStack::set_params(const Params& params) {
  perception_.set_params(params);
  prediction_.set_params(params);
  motion_.set_params(params);
  transfer_.set_params(params);
}

Scene HandoverStack::scene(Seconds now, const std::string& source) const {
  Scene s = perception_.scene(now, source);
  s.otp = prediction_.scene();
  motion_.fill(s);
  transfer_.fill(s);
  return s;
}

}  // namespace hs
