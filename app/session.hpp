// A handover session: a Source (the built-in simulator, a recording, or the live robot) stepped
// tick by tick, and the Scene it produces. Single-threaded and deterministic; the GUI runs one on its
// own thread (LiveSession) and `snapshot`, `sim`, `record`, `rerun` and the evaluations run one
// directly. A session can write what it consumes, sends and decides to a recording (hs/io/recording.hpp).
#pragma once

#include "commands.hpp"

#include "hs/common/scene.hpp"
#include "hs/io/recording.hpp"
#include "hs/sim/world.hpp"
#include "hs/stack/handover_stack.hpp"

#include <memory>
#include <variant>

namespace hs::app {

/// The built-in simulator running a scenario.
struct SimulatedSource {
  Scenario scenario;
  std::uint64_t seed = 0;
};
/// A recording replayed into the stack. `overrides` (a parameter YAML text, may be empty) is laid
/// over every parameter revision the recording holds: a re-run with other parameters.
struct RecordedSource {
  std::shared_ptr<const Recording> recording;
  std::string overrides;
  std::string overrides_name;  ///< where the overrides came from, for errors
};
/// A Source made elsewhere (the live robot).
struct ExternalSource {
  std::shared_ptr<Source> source;
};
using SessionSource = std::variant<SimulatedSource, RecordedSource, ExternalSource>;

class Session {
 public:
  /// `bt_directory`: the base trajectories (params.motion.bt.directory resolved against the assets).
  /// For a recording, `params` are only the fallback when the recording holds none.
  Session(const RobotModel& model, const Params& params, SessionSource source, const std::filesystem::path& bt_directory);
  Session(const RobotModel& model, const Params& params, const Scenario& scenario, std::uint64_t seed,
          const std::filesystem::path& bt_directory)
      : Session(model, params, SimulatedSource{scenario, seed}, bt_directory) {}
  ~Session();

  /// One tick of the stack (10 ms); returns what the sensors delivered in it.
  const SensorBatch& tick();
  Seconds now() const { return source_->now(); }
  bool finished() const { return source_->finished(); }
  double tick_period() const { return 0.01; }

  Scene scene() const;
  /// Live parameter edits, applied between ticks.
  void set_params(const Params& params, int revision);
  int param_revision() const { return revision_; }
  /// The operator's buttons (start / trigger, emergency stop, release): they act through the
  /// behaviour at the next tick, like the thesis's remote. Presses between ticks add up.
  void press(const OperatorInput& op);
  /// A face seen by another sensor than the robot's (a participant's headset): delivered with the
  /// next tick's sensors, stamped with that tick's time, like a face detection.
  void add_face(const FaceDetection& face);

  /// Starts writing everything the session consumes, sends and decides to `file` (from the next
  /// tick on; the current parameters first). Throws InputError when the file cannot be written.
  void start_recording(const std::filesystem::path& file, BagCompression compression = BagCompression::kLz4);
  /// Closes the recording; returns what was written (nothing when none ran).
  std::optional<RecordingStats> stop_recording();
  bool recording() const { return writer_ != nullptr; }
  const RecordingWriter* recorder() const { return writer_.get(); }

  bool simulated() const { return world_ != nullptr; }
  const SimWorld& world() const;
  /// The replay source when the session replays a recording, else null.
  const ReplaySource* replay() const { return replay_; }
  const Source& source() const { return *source_; }
  const HandoverStack& stack() const { return *stack_; }
  const PerceptionStage& perception() const { return stack_->perception(); }
  const PredictionStage& prediction() const { return stack_->prediction(); }
  const MotionStage& motion() const { return stack_->motion(); }
  const TransferStage& transfer() const { return stack_->transfer(); }
  const Params& params() const { return params_; }
  const RobotModel& model() const { return model_; }

 private:
  Params stack_params(const Params& params) const;
  void apply_recorded_revisions();

  const RobotModel& model_;
  Params params_;
  SessionSource spec_;
  std::shared_ptr<Source> source_;
  SimWorld* world_ = nullptr;       // source_ when simulated
  ReplaySource* replay_ = nullptr;  // source_ when replaying
  std::unique_ptr<HandoverStack> stack_;
  SensorBatch batch_;
  OperatorInput pending_;
  std::vector<FaceDetection> pending_faces_;
  int revision_ = 0;
  std::size_t next_recorded_revision_ = 0;
  std::unique_ptr<RecordingWriter> writer_;
  std::size_t sim_events_written_ = 0;
};

/// What a command runs on: the scenario (simulator), a recording, or the live robot, and the name the
/// stream gives it. Throws InputError for both a recording and the robot, a bad recording, or no robot.
struct ChosenSource {
  SessionSource source;
  std::string label;  ///< "sim:NAME", "recording:FILE", "robot"
};
ChosenSource choose_source(const Context& ctx, const RobotModel& model, const Scenario& scenario, std::uint64_t seed,
                           const std::filesystem::path& recording, bool robot);

/// The parameters a recording ran with at its start (its first revision), with `overrides` (YAML
/// text) laid over them; `fallback` when it holds none. Throws InputError naming the recording or
/// the overrides.
Params recorded_params(const Recording& recording, const ParamRegistry& registry, const Params& fallback,
                       const std::string& overrides = {}, const std::string& overrides_name = {});

}  // namespace hs::app
