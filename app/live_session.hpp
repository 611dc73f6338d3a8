// A Session on its own thread, paced to the wall clock (times a speed factor). The stack thread
// owns the session; readers take the latest Scene through a short lock and work unlocked;
// parameter edits and the operator's buttons are queued and applied at the start of the next tick.
#pragma once

#include "session.hpp"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

namespace hs::app {

class LiveSession {
 public:
  LiveSession(const RobotModel& model, const Params& params, SessionSource source, std::filesystem::path bt_directory);
  LiveSession(const RobotModel& model, const Params& params, Scenario scenario, std::uint64_t seed,
              std::filesystem::path bt_directory)
      : LiveSession(model, params, SimulatedSource{std::move(scenario), seed}, std::move(bt_directory)) {}
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  /// The latest Scene (never blocks for longer than a pointer copy).
  ScenePtr scene() const;
  /// Queued, applied between ticks; returns the revision the edit will carry.
  int set_params(const Params& params);
  /// The operator's buttons, queued and passed to the behaviour at the next tick.
  void press(const OperatorInput& op);
  /// A face from outside the robot's sensors (Session::add_face), queued for the next tick.
  void add_face(const FaceDetection& face);
  /// Starts the scenario again (new seed, other scenario) with the current parameters.
  void restart(const Scenario& scenario, std::uint64_t seed);
  /// Replays only: goes to session time `t`. The stack has state, so a seek replays the recording
  /// from its start (backwards) or from here (forwards) as fast as it can; `seeking()` meanwhile.
  void seek(Seconds t);
  /// While paused: one tick.
  void step();
  /// Replays only: start again at the end.
  void set_loop(bool loop) { loop_ = loop; }
  bool loop() const { return loop_; }
  bool seeking() const { return seeking_; }
  bool replaying() const { return replaying_; }
  /// Start and end of the recording being replayed (0, 0 otherwise).
  std::pair<Seconds, Seconds> replay_span() const { return replay_span_; }
  /// Records the session from the next tick on (queued); errors are logged, the session runs on.
  void start_recording(const std::filesystem::path& file);
  void stop_recording();
  /// The file being recorded to (empty when none).
  std::filesystem::path recording_file() const;
  void set_paused(bool paused);
  bool paused() const { return paused_; }
  void set_speed(double speed);
  double speed() const { return speed_; }
  int applied_revision() const { return applied_revision_; }
  /// The parameters the session started with (a replay: the recording's).
  const Params& initial_params() const { return initial_params_; }
  /// Wall time per tick of the stack thread, for the status line [ms].
  double tick_ms() const { return tick_ms_; }

 private:
  void run();

  const RobotModel& model_;
  mutable std::mutex mutex_;  // guards the queues, the scene pointer and the restart request
  std::condition_variable wake_;
  ScenePtr scene_;
  std::deque<std::pair<Params, int>> param_queue_;
  std::deque<OperatorInput> operator_queue_;
  std::vector<FaceDetection> face_queue_;
  std::optional<SessionSource> restart_;
  std::optional<Seconds> seek_;
  bool step_ = false;
  std::optional<std::filesystem::path> record_;  // empty path: stop
  std::filesystem::path recording_file_;
  Params params_;
  Params initial_params_;
  std::filesystem::path bt_directory_;
  SessionSource spec_;
  int next_revision_ = 1;
  std::atomic<int> applied_revision_{0};
  std::atomic<bool> paused_{false};
  std::atomic<double> speed_{1.0};
  std::atomic<double> tick_ms_{0.0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> loop_{false};
  std::atomic<bool> seeking_{false};
  bool replaying_ = false;
  std::pair<Seconds, Seconds> replay_span_{0, 0};
  std::unique_ptr<Session> session_;  // owned by the thread once it runs
  std::thread thread_;
};

}  // namespace hs::app
