// The transfer logic (HANDOVER.md §8, thesis 9.2.3.2): either trigger — visual, force, both, or the
// operator's — starts the transfer, and the trigger is recorded with its cause and time. The giver
// opens its hand. The receiver closes with reduced finger stiffness (a power grasp) and verifies
// the object by the fingers' resistance; a hand that closes without meeting the object asks the
// adaption for a regrasp (no new base trajectory) and monitors again.
#pragma once

#include "hs/common/commands.hpp"
#include "hs/params/transfer.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hs {

enum class TransferCause { kVisual, kForce, kBoth, kOperator };
inline constexpr std::string_view kTransferCauseNames[] = {"visual", "force", "both", "operator"};

enum class TransferState { kIdle, kMonitoring, kReleasing, kReleased, kGrasping, kVerified };
inline constexpr std::string_view kTransferStateNames[] = {"idle", "monitoring", "releasing", "released",
                                                           "grasping", "verified"};

struct TransferTrigger {
  Seconds t = 0;
  TransferCause cause = TransferCause::kForce;
};

class TransferLogic {
 public:
  /// Starts monitoring for a handover with `hand`; `giving`: the robot hands the object over.
  void start(Seconds now, Side hand, bool giving);
  void stop() { state_ = TransferState::kIdle; }

  struct Inputs {
    std::optional<Seconds> visual, force;  ///< when each trigger fired (nothing: not yet)
    bool operator_trigger = false;
    double hand_effort = 0;    ///< the fingers' resistance [Nm]
    bool hand_closed = false;  ///< the hand reached its fully closed position
  };
  /// One cycle; returns the hand commands to send now.
  std::vector<HandCommand> step(Seconds now, const Inputs& in, const GraspParams& p);

  TransferState state() const { return state_; }
  bool giving() const { return giving_; }
  /// Every trigger of this handover, in order (a regrasp adds one).
  const std::vector<TransferTrigger>& triggers() const { return triggers_; }
  /// Set once per closing that met no object: the adaption should reach again; cleared by take_regrasp().
  bool regrasp_requested() const { return regrasp_; }
  bool take_regrasp();
  int regrasps() const { return regrasps_; }

 private:
  TransferState state_ = TransferState::kIdle;
  Side hand_ = Side::kRight;
  bool giving_ = true;
  Seconds since_ = 0;  ///< entry time of the current state
  std::vector<TransferTrigger> triggers_;
  bool regrasp_ = false;
  int regrasps_ = 0;
};

}  // namespace hs
