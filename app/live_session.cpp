#include "live_session.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

namespace hs::app {

LiveSession::LiveSession(const RobotModel& model, const Params& params, SessionSource source,
                         std::filesystem::path bt_directory)
    : model_(model),
      params_(params),
      bt_directory_(std::move(bt_directory)),
      spec_(std::move(source)),
      session_(std::make_unique<Session>(model, params, spec_, bt_directory_)) {
  params_ = initial_params_ = session_->params();  // a replay runs with the recording's parameters
  if (const auto* rec = std::get_if<RecordedSource>(&spec_)) {
    replaying_ = true;
    replay_span_ = {rec->recording->start(), rec->recording->end()};
  }
  scene_ = std::make_shared<Scene>(session_->scene());
  thread_ = std::thread([this] { run(); });
}

LiveSession::~LiveSession() {
  stop_ = true;
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

ScenePtr LiveSession::scene() const {
  std::lock_guard lock(mutex_);
  return scene_;
}

int LiveSession::set_params(const Params& params) {
  std::lock_guard lock(mutex_);
  const int revision = next_revision_++;
  param_queue_.emplace_back(params, revision);
  return revision;
}

void LiveSession::press(const OperatorInput& op) {
  std::lock_guard lock(mutex_);
  operator_queue_.push_back(op);
  wake_.notify_all();
}

void LiveSession::add_face(const FaceDetection& face) {
  std::lock_guard lock(mutex_);
  face_queue_.push_back(face);
}

void LiveSession::restart(const Scenario& scenario, std::uint64_t seed) {
  std::lock_guard lock(mutex_);
  restart_ = SimulatedSource{scenario, seed};
  wake_.notify_all();
}

void LiveSession::seek(Seconds t) {
  std::lock_guard lock(mutex_);
  seek_ = t;
  wake_.notify_all();
}

void LiveSession::step() {
  std::lock_guard lock(mutex_);
  step_ = true;
  wake_.notify_all();
}

void LiveSession::start_recording(const std::filesystem::path& file) {
  std::lock_guard lock(mutex_);
  record_ = file;
}

void LiveSession::stop_recording() {
  std::lock_guard lock(mutex_);
  record_ = std::filesystem::path();
}

std::filesystem::path LiveSession::recording_file() const {
  std::lock_guard lock(mutex_);
  return recording_file_;
}

void LiveSession::set_paused(bool paused) {
  paused_ = paused;
  wake_.notify_all();
}

void LiveSession::set_speed(double speed) { speed_ = std::clamp(speed, 0.05, 20.0); }

void LiveSession::run() {
  using Clock = std::chrono::steady_clock;
  auto next = Clock::now();
  const auto publish = [this] {
    auto scene = std::make_shared<Scene>(session_->scene());
    std::lock_guard lock(mutex_);
    scene_ = std::move(scene);
  };
  // a fresh session of the same source, with the current parameters (a restart, a seek back)
  const auto rebuild = [this](const SessionSource& source) {
    auto fresh = std::make_unique<Session>(model_, params_, source, bt_directory_);
    if (!std::holds_alternative<RecordedSource>(source)) fresh->set_params(params_, applied_revision_);
    if (session_->recording()) spdlog::warn("recording {} ends with the restart", recording_file_.string());
    session_ = std::move(fresh);
    std::lock_guard lock(mutex_);
    recording_file_.clear();
  };
  while (!stop_) {
    // 1. what the GUI and the network asked for, between ticks
    std::deque<std::pair<Params, int>> params;
    std::deque<OperatorInput> presses;
    std::vector<FaceDetection> faces;
    std::optional<SessionSource> restart;
    std::optional<Seconds> seek;
    std::optional<std::filesystem::path> record;
    bool step = false;
    {
      std::lock_guard lock(mutex_);
      params.swap(param_queue_);
      presses.swap(operator_queue_);
      faces.swap(face_queue_);
      restart.swap(restart_);
      seek.swap(seek_);
      record.swap(record_);
      std::swap(step, step_);
    }
    for (auto& [p, revision] : params) {
      params_ = p;
      session_->set_params(p, revision);
      applied_revision_ = revision;
    }
    if (restart) {
      try {
        spec_ = *restart;
        rebuild(spec_);
      } catch (const std::exception& e) {
        spdlog::error("restart failed, the session keeps running: {}", e.what());
      }
      next = Clock::now();
    }
    if (record) {
      try {
        if (record->empty()) {
          if (const auto stats = session_->stop_recording())
            spdlog::info("recorded {}: {} messages, {:.1f} MB", recording_file_.string(), stats->messages, stats->bytes / 1e6);
          std::lock_guard lock(mutex_);
          recording_file_.clear();
        } else {
          session_->start_recording(*record);
          std::lock_guard lock(mutex_);
          recording_file_ = *record;
        }
      } catch (const std::exception& e) {
        spdlog::error("recording not started, the session keeps running: {}", e.what());
      }
    }
    for (const auto& op : presses) session_->press(op);
    for (const auto& f : faces) session_->add_face(f);
    if (seek && replaying_) {
      // the stack has state: replay from the start (backwards) or from here (forwards), unpaced
      seeking_ = true;
      try {
        if (*seek < session_->now()) rebuild(spec_);
        while (!stop_ && !session_->finished() && session_->now() + 0.5 * session_->tick_period() < *seek) session_->tick();
      } catch (const std::exception& e) {
        spdlog::error("seek failed: {}", e.what());
      }
      seeking_ = false;
      publish();
      next = Clock::now();
    }
    if (replaying_ && loop_ && session_->finished()) {
      rebuild(spec_);
      next = Clock::now();
    }

    if ((paused_ && !step) || session_->finished()) {
      publish();
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(30));
      next = Clock::now();
      continue;
    }
    // 2. one tick, then the Scene for the readers
    const auto start = Clock::now();
    try {
      session_->tick();
    } catch (const std::exception& e) {
      // bad data in a recording must not take the session down: report it and pause
      spdlog::error("tick at {:.3f} s failed, paused: {}", session_->now(), e.what());
      paused_ = true;
    }
    tick_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    publish();
    if (step) continue;
    // 3. sleep to the absolute deadline of the next tick
    next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(session_->tick_period() / speed_));
    const auto now = Clock::now();
    if (next < now - std::chrono::milliseconds(200)) next = now;  // fell behind: do not try to catch up
    std::this_thread::sleep_until(next);
  }
  if (session_->recording()) session_->stop_recording();
}

}  // namespace hs::app
