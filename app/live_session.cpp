#include "live_session.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

namespace hs::app {

LiveSession::LiveSession(const RobotModel& model, const Params& params, Scenario scenario, std::uint64_t seed,
                         std::filesystem::path bt_directory)
    : model_(model),
      params_(params),
      bt_directory_(std::move(bt_directory)),
      session_(std::make_unique<Session>(model, params, scenario, seed, bt_directory_)) {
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
  restart_ = std::pair{scenario, seed};
  wake_.notify_all();
}

void LiveSession::set_paused(bool paused) {
  paused_ = paused;
  wake_.notify_all();
}

void LiveSession::set_speed(double speed) { speed_ = std::clamp(speed, 0.05, 20.0); }

void LiveSession::run() {
  using Clock = std::chrono::steady_clock;
  auto next = Clock::now();
  while (!stop_) {
    // 1. what the GUI and the network asked for, between ticks
    std::deque<std::pair<Params, int>> params;
    std::deque<OperatorInput> presses;
    std::vector<FaceDetection> faces;
    std::optional<std::pair<Scenario, std::uint64_t>> restart;
    {
      std::lock_guard lock(mutex_);
      params.swap(param_queue_);
      presses.swap(operator_queue_);
      faces.swap(face_queue_);
      restart.swap(restart_);
    }
    for (auto& [p, revision] : params) {
      params_ = p;
      session_->set_params(p, revision);
      applied_revision_ = revision;
    }
    if (restart) {
      try {
        auto fresh = std::make_unique<Session>(model_, params_, restart->first, restart->second, bt_directory_);
        fresh->set_params(params_, applied_revision_);
        session_ = std::move(fresh);
      } catch (const std::exception& e) {
        spdlog::error("restart failed, the session keeps running: {}", e.what());
      }
      next = Clock::now();
    }
    for (const auto& op : presses) session_->press(op);
    for (const auto& f : faces) session_->add_face(f);

    if (paused_ || session_->finished()) {
      std::unique_lock lock(mutex_);
      scene_ = std::make_shared<Scene>(session_->scene());
      wake_.wait_for(lock, std::chrono::milliseconds(30));
      next = Clock::now();
      continue;
    }
    // 2. one tick, then the Scene for the readers
    const auto start = Clock::now();
    session_->tick();
    auto scene = std::make_shared<Scene>(session_->scene());
    tick_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    {
      std::lock_guard lock(mutex_);
      scene_ = std::move(scene);
    }
    // 3. sleep to the absolute deadline of the next tick
    next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(session_->tick_period() / speed_));
    const auto now = Clock::now();
    if (next < now - std::chrono::milliseconds(200)) next = now;  // fell behind: do not try to catch up
    std::this_thread::sleep_until(next);
  }
}

}  // namespace hs::app
