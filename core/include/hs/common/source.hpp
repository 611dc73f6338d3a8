// A Source is where sensor data comes from and commands go: the built-in simulator, a recording or
// the live robot. The stack cannot tell them apart (DESIGN.md).
#pragma once

#include "hs/common/commands.hpp"
#include "hs/common/sensors.hpp"

#include <string>
#include <vector>

namespace hs {

/// Why a command was not carried out (the robot holds instead).
struct CommandRejection {
  Seconds stamp = 0;
  std::string what;  ///< e.g. "right_arm: right_arm_j3 target 2.6 rad outside [-0.005, 2.318]"
};

class Source {
 public:
  virtual ~Source() = default;
  virtual std::string name() const = 0;
  /// Current source time.
  virtual Seconds now() const = 0;
  /// Moves time forward to `until` (the simulator in lock-step, a recording by replay, the robot by
  /// waiting) and returns what arrived meanwhile.
  virtual SensorBatch advance(Seconds until) = 0;
  /// Commands take effect at the source's current time; invalid ones are rejected, not clamped.
  virtual void send(const Commands& commands) = 0;
  /// Rejections since the last call.
  virtual std::vector<CommandRejection> take_rejections() = 0;
  /// True when the source has nothing more to give (end of a recording or scenario).
  virtual bool finished() const = 0;
};

}  // namespace hs
