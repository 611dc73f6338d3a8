// Recordings: a session written to a ROS 1 bag (Debian's rosbag storage library, standard message
// types, the thesis's topic names by default; docs/recording.md), and read back.
//
// What a recording holds, per tick of the stack: everything the stack consumed (the sensor batch,
// the carried object, the operator's buttons), everything it sent (trajectories, hand commands,
// the emergency stop) and what it decided (phase transitions and transfer triggers with their
// causes, the OTPs, the hand track, the gaze target), plus every parameter revision and, from the
// simulator, its ground truth. Messages carry the time they reached the stack as their bag time, so
// a replay hands the stack the same batches at the same ticks: with the same parameters it makes
// the same decisions, bit for bit (times are kept on the nanosecond grid, see seconds_from_ns).
#pragma once

#include "hs/common/commands.hpp"
#include "hs/common/scene.hpp"
#include "hs/common/sensors.hpp"
#include "hs/common/source.hpp"
#include "hs/params/model.hpp"
#include "hs/params/ros.hpp"
#include "hs/stack/handover_stack.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace hs {

/// What a recording says about itself (its first message, on the `session` topic).
struct RecordingHeader {
  std::string format = "handover-studio recording 1";
  std::string source;      ///< e.g. "simulator: task_01_give_naive"
  std::string scenario;    ///< scenario name, when simulated
  std::uint64_t seed = 0;  ///< simulator seed
  std::vector<std::string> joint_names;  ///< the robot model's variables, in the joint-state order
  Seconds tick_period = 0.01;            ///< the stack's tick
  std::int64_t origin_ns = 0;            ///< session time zero in ROS time [ns]
};

/// What one tick of a session consumed and sent.
struct TickRecord {
  Seconds time = 0;  ///< the stack's time of the tick (the batch's end)
  SensorBatch batch;
  std::optional<Iso3> carried;
  OperatorInput op;
  Commands commands;
  std::optional<Iso3> sim_object;  ///< the simulator's object in this tick, when recorded
};

/// A decision as recorded: a phase transition (from and to set) or a transfer trigger (`from` empty).
struct RecordedDecision {
  Seconds t = 0;
  std::string from, to, cause;
  bool operator==(const RecordedDecision&) const = default;
};

/// The decisions in a stack's Scenes as they come, each once (a Scene lists the behaviour's whole
/// history but only the current handover's transfer triggers): what a recording holds on its
/// `phase` topic, and what a re-run compares with it.
class DecisionLog {
 public:
  /// The decisions of `stack_scene` not seen before (the simulator's own events are not decisions).
  std::vector<RecordedDecision> add(const Scene& stack_scene);
  const std::vector<RecordedDecision>& all() const { return all_; }

 private:
  std::vector<RecordedDecision> all_;
  std::set<std::string> seen_;
};

struct ParamRevision {
  Seconds t = 0;
  int revision = 0;
  std::string yaml;  ///< every parameter, as `params save` writes them
};

struct RecordingStats {
  std::size_t messages = 0;
  std::uintmax_t bytes = 0;  ///< bytes of message data written
  std::size_t clouds = 0;
};

enum class BagCompression { kNone, kLz4, kBz2 };

class RecordingWriter {
 public:
  /// Creates `file` (its folder must exist); throws InputError when it cannot be written.
  RecordingWriter(const std::filesystem::path& file, const RosTopics& topics, const FrameNames& frames,
                  RecordingHeader header, BagCompression compression = BagCompression::kLz4);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  void write_params(Seconds t, int revision, const std::string& yaml);
  /// One tick's inputs and commands.
  void write_tick(const TickRecord& tick);
  /// The stack's decisions and estimates from its Scene: new phase events, OTPs, hand track and
  /// gaze target when they changed.
  void write_outputs(const Scene& stack_scene);
  /// The simulator's truth: the object (holder in the frame id) and what the person did.
  void write_sim_truth(Seconds t, const SceneObject& object, const std::vector<std::pair<Seconds, std::string>>& new_events);
  /// Writes the index and closes the bag (also done by the destructor).
  void close();
  const RecordingStats& stats() const { return stats_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RecordingStats stats_;
  std::filesystem::path file_;
};

/// An open recording: its header, time span, parameter revisions and recorded decisions, and the
/// inputs of any stretch of it, read through the bag's index (seeking costs no scan).
class Recording {
 public:
  /// Throws InputError for a file that is no bag, a truncated or unindexed bag, or one without
  /// joint states; odd content (unknown topics, other message types, messages out of order,
  /// missing optional topics) becomes warnings.
  /// `joint_names`: the robot model's variables; joint states come out in that order (NaN where a
  /// recorded message lacks a joint).
  Recording(const std::filesystem::path& file, const RosTopics& topics, std::vector<std::string> joint_names);
  ~Recording();
  Recording(Recording&&) noexcept;
  Recording& operator=(Recording&&) noexcept;

  const std::filesystem::path& file() const;
  /// From the session message when the bag has one (written by handover-studio); otherwise made
  /// up from the joint-state names and the bag's start time.
  const RecordingHeader& header() const;
  bool written_by_studio() const;
  const std::vector<std::string>& warnings() const;
  Seconds start() const;  ///< session time of the first message
  Seconds end() const;    ///< session time of the last message
  const std::vector<ParamRevision>& params() const;
  const std::vector<RecordedDecision>& decisions() const;
  const std::vector<std::pair<Seconds, std::string>>& sim_events() const;
  /// The simulator's truth of who held the object, as changes (robot, human, both, falling, floor).
  const std::vector<std::pair<Seconds, std::string>>& sim_holders() const;

  /// Everything that reached the stack in (begin, end], as one tick. Bad messages are skipped and
  /// reported through `problems` (topic, time and what is wrong).
  TickRecord read(Seconds begin, Seconds end, std::vector<std::string>* problems = nullptr) const;
  /// Who held the object at `t` by the simulator's truth (empty when not recorded).
  std::string sim_holder(Seconds t) const;

  /// Reads on from a time, tick by tick, through one pass over the bag (what a replay does; `read`
  /// queries the index each time). The recording must outlive it.
  class Cursor {
   public:
    Cursor(const Recording& recording, Seconds from);
    ~Cursor();
    Cursor(Cursor&&) noexcept;
    Cursor& operator=(Cursor&&) noexcept;
    /// Everything in (the last end, end].
    TickRecord next(Seconds end, std::vector<std::string>* problems = nullptr);

   private:
    struct State;
    const Recording* recording_;
    Seconds now_;
    std::unique_ptr<State> state_;
  };

 private:
  struct Impl;
  class TickBuilder;
  std::unique_ptr<Impl> impl_;
};

/// A recording as a Source: time advances by replay, the recorded inputs come out tick by tick;
/// commands are checked against nothing and dropped (the recorded robot moved as it did).
class ReplaySource final : public Source {
 public:
  explicit ReplaySource(std::shared_ptr<const Recording> recording, Seconds from = 0);

  std::string name() const override { return "recording: " + recording_->file().filename().string(); }
  Seconds now() const override { return now_; }
  SensorBatch advance(Seconds until) override;
  void send(const Commands&) override {}
  std::vector<CommandRejection> take_rejections() override { return {}; }
  bool finished() const override { return now_ >= recording_->end(); }

  /// The carried object and the operator's buttons of the last advance.
  const std::optional<Iso3>& carried() const { return last_.carried; }
  const OperatorInput& operator_input() const { return last_.op; }
  /// The commands recorded in the last advance (what the recorded stack sent).
  const Commands& recorded_commands() const { return last_.commands; }
  /// The simulator's object as of the last advance (its pose comes tick by tick), if recorded.
  std::optional<SceneObject> sim_object() const;
  /// Bad messages met so far.
  const std::vector<std::string>& problems() const { return problems_; }
  const Recording& recording() const { return *recording_; }

 private:
  std::shared_ptr<const Recording> recording_;
  Recording::Cursor cursor_;
  Seconds now_ = 0;
  TickRecord last_;
  std::optional<Iso3> sim_pose_;
  std::vector<std::string> problems_;
};

}  // namespace hs
