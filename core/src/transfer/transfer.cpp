#include "hs/transfer/transfer.hpp"

namespace hs {

void TransferLogic::start(Seconds now, Side hand, bool giving) {
  state_ = TransferState::kMonitoring;
  hand_ = hand;
  giving_ = giving;
  since_ = now;
  triggers_.clear();
  regrasp_ = false;
  regrasps_ = 0;
}

bool TransferLogic::take_regrasp() {
  const bool r = regrasp_;
  regrasp_ = false;
  return r;
}

std::vector<HandCommand> TransferLogic::step(Seconds now, const Inputs& in, const GraspParams& p) {
  std::vector<HandCommand> out;
  switch (state_) {
    case TransferState::kIdle:
    case TransferState::kReleased:
    case TransferState::kVerified: break;
    case TransferState::kMonitoring: {
      // a trigger counts when it fired after monitoring (re)started
      const bool visual = in.visual && *in.visual >= since_;
      const bool force = in.force && *in.force >= since_;
      if (!visual && !force && !in.operator_trigger) break;
      TransferTrigger trigger;
      trigger.t = now;
      if (in.operator_trigger) trigger.cause = TransferCause::kOperator;
      else if (visual && force) trigger.cause = TransferCause::kBoth;
      else trigger.cause = visual ? TransferCause::kVisual : TransferCause::kForce;
      if (visual || force) trigger.t = std::min(visual ? *in.visual : now, force ? *in.force : now);
      triggers_.push_back(trigger);
      HandCommand c;
      c.side = hand_;
      if (giving_) {
        c.action = HandCommand::Action::kOpen;
        state_ = TransferState::kReleasing;
      } else {
        c.action = HandCommand::Action::kClose;
        c.stiffness = p.receive_stiffness;
        state_ = TransferState::kGrasping;
      }
      out.push_back(c);
      since_ = now;
      break;
    }
    case TransferState::kReleasing:
      if (now - since_ >= p.release_time) {
        state_ = TransferState::kReleased;
        since_ = now;
      }
      break;
    case TransferState::kGrasping:
      if (in.hand_effort >= p.verify_effort) {
        state_ = TransferState::kVerified;  // the fingers keep closing on the object: a firm grasp
        since_ = now;
      } else if (in.hand_closed || now - since_ >= p.verify_timeout) {
        // nothing between the fingers: open, and let the adaption reach again
        HandCommand open;
        open.side = hand_;
        open.action = HandCommand::Action::kOpen;
        out.push_back(open);
        regrasp_ = true;
        ++regrasps_;
        state_ = TransferState::kMonitoring;
        since_ = now;
      }
      break;
  }
  return out;
}

}  // namespace hs
