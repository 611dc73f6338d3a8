// The studio's MQTT session (Eclipse Paho C++) on its own thread: streams the latest Scene as
// state / overlay / cloud at their rates, keeps the retained topics (status with a last will,
// description, anchor, parameter state) and re-publishes them after every reconnect, and validates
// what clients send (codec.hpp) into queues the app drains between ticks.
//
// The caller never blocks on the network (STYLE.md habit 5): offer() swaps a pointer under a short
// lock; the I/O thread encodes and publishes. Each topic has a bounded drop-oldest queue, served
// small-first: retained and status before state/overlay, clouds only while Paho holds few messages,
// so a cloud never crowds out the 30 Hz state. Reconnects back off exponentially.
#pragma once

#include "hs/mr/codec.hpp"
#include "hs/mr/settings.hpp"
#include "hs/mr/topics.hpp"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace mqtt {
class async_client;
class delivery_token;
}  // namespace mqtt

namespace hs::mr {

struct OutMessage {
  std::string topic, payload;
  int qos = 0;
  bool retained = false;
};

/// Per-topic bounded drop-oldest queues served by lane: control (retained, status) first, then
/// small (state, overlay), then bulk (cloud chunks) only when asked for; within a lane the oldest
/// message first.
class PublishQueues {
 public:
  enum class Lane { kControl, kSmall, kBulk };
  /// Queues `m` on its topic (capacity fixed at the topic's first push); drops the oldest when full.
  void push(OutMessage m, Lane lane, std::size_t capacity);
  std::optional<OutMessage> pop(bool allow_bulk);
  void clear();
  bool empty() const;
  long dropped() const { return dropped_; }

 private:
  struct Queue {
    Lane lane = Lane::kSmall;
    std::size_t capacity = 1;
    std::deque<std::pair<std::uint64_t, OutMessage>> items;
  };
  std::map<std::string, Queue> queues_;
  std::uint64_t next_ = 0;
  long dropped_ = 0;
};

enum class LogLevel { kDebug, kInfo, kWarn, kError };
/// Where the bridge's log lines go (default: spdlog).
using LogSink = std::function<void(LogLevel, const std::string&)>;

struct BridgeStats {
  bool connected = false;
  long connects = 0, state_sent = 0, overlay_sent = 0, clouds_sent = 0, chunks_sent = 0, retained_sent = 0;
  long dropped = 0, publish_errors = 0, received = 0, rejected = 0;
  double bytes_sent = 0;
};

class MqttBridge {
 public:
  MqttBridge(MqttSettings settings, TopicTree topics, const ParamRegistry& registry, LogSink log = {});
  ~MqttBridge();
  MqttBridge(const MqttBridge&) = delete;
  MqttBridge& operator=(const MqttBridge&) = delete;

  /// Starts the I/O thread (it connects, and reconnects with backoff for as long as it runs).
  void start();
  /// Publishes `status: offline` (retained), disconnects, joins the thread. Idempotent.
  void stop();

  // ---- the studio side: short locks only ----
  /// The latest Scene; the I/O thread publishes from the newest one it sees.
  void offer(ScenePtr scene);
  /// "sim:task01" etc., shown in `status`.
  void set_source(const std::string& source);
  void set_description(const RobotDescription& d);
  void set_anchor(const Anchor& a);
  /// The parameter state (retained `params`) after an edit was applied.
  void set_params(const Params& params, int revision, Seconds t, const std::string& table_url);

  std::vector<ParamEdit> take_param_edits();
  std::vector<OperatorCommand> take_commands();
  /// Every decoded pose since the last call (bounded, oldest dropped).
  std::vector<HeadsetPose> take_headset_poses();
  /// The newest pose of each headset.
  std::map<std::string, HeadsetPose> latest_headset_poses() const;

  BridgeStats stats() const;
  bool connected() const { return connected_; }
  /// Polls until connected or `timeout` seconds passed.
  bool wait_connected(double timeout) const;
  const TopicTree& topics() const { return topics_; }

 private:
  void run();
  bool connect_once();
  void on_connected();
  // The state and overlay of a new Scene, at their rates (I/O thread).
  void produce(const ScenePtr& scene);
  // The cloud thread: the newest Scene's cloud, decimated and chunked, at its rate, while connected.
  void run_clouds();
  void drain();
  void on_message(const std::string& topic, const std::string& payload, bool retained);
  void log(LogLevel level, const std::string& line) const;
  void put_retained(const std::string& topic, std::string payload);

  MqttSettings settings_;
  TopicTree topics_;
  const ParamRegistry& registry_;
  LogSink log_;
  std::string password_;

  // studio -> I/O thread
  mutable std::mutex mutex_;  // guards scene_, retained_, source_, queues_
  std::condition_variable wake_;
  ScenePtr scene_;
  std::map<std::string, std::string> retained_;
  std::string source_;
  PublishQueues queues_;

  bool bulk_ready_ = false;  // the cloud thread queued chunks (guarded by mutex_)

  // I/O thread only
  ScenePtr last_scene_;
  std::uint64_t state_seq_ = 0;
  double next_state_ = 0, next_overlay_ = 0;

  // cloud thread only: decimating and encoding a cloud takes milliseconds, off the I/O thread so
  // that state and overlay never wait for it
  const PointCloud* last_cloud_ = nullptr;
  CloudPtr last_cloud_hold_;
  std::uint32_t cloud_seq_ = 0;
  double next_cloud_ = 0;
  std::vector<std::shared_ptr<mqtt::delivery_token>> inflight_;
  std::string last_connect_error_;

  // clients -> studio
  mutable std::mutex in_mutex_;  // guards validator_ and the incoming queues
  IncomingValidator validator_;
  std::deque<ParamEdit> edits_;
  std::deque<OperatorCommand> commands_;
  std::deque<HeadsetPose> poses_;
  std::map<std::string, HeadsetPose> latest_poses_;
  std::map<std::string, std::pair<double, long>> rate_log_;  // topic -> last log time, suppressed count

  mutable std::mutex stats_mutex_;
  BridgeStats stats_;

  std::atomic<bool> stop_{false}, lost_{false}, connected_{false};
  bool started_ = false, stopped_ = false;
  std::unique_ptr<mqtt::async_client> client_;
  std::thread thread_, cloud_thread_;
};

}  // namespace hs::mr
