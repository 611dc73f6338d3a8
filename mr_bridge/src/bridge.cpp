#include "hs/mr/bridge.hpp"

#include <mqtt/async_client.h>
#include <spdlog/spdlog.h>

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <set>

namespace hs::mr {

// ---- PublishQueues ------------------------------------------------------------------------------

void PublishQueues::push(OutMessage m, Lane lane, std::size_t capacity) {
  Queue& q = queues_[m.topic];
  if (q.items.empty() && q.capacity == 1) {
    q.lane = lane;
    q.capacity = std::max<std::size_t>(1, capacity);
  }
  while (q.items.size() >= q.capacity) {
    q.items.pop_front();
    ++dropped_;
  }
  q.items.emplace_back(next_++, std::move(m));
}

std::optional<OutMessage> PublishQueues::pop(bool allow_bulk) {
  for (Lane lane : {Lane::kControl, Lane::kSmall, Lane::kBulk}) {
    if (lane == Lane::kBulk && !allow_bulk) break;
    Queue* best = nullptr;
    for (auto& [topic, q] : queues_)
      if (q.lane == lane && !q.items.empty() && (!best || q.items.front().first < best->items.front().first)) best = &q;
    if (best) {
      OutMessage m = std::move(best->items.front().second);
      best->items.pop_front();
      return m;
    }
  }
  return std::nullopt;
}

void PublishQueues::clear() {
  for (auto& [topic, q] : queues_) q.items.clear();
}

bool PublishQueues::empty() const {
  return std::all_of(queues_.begin(), queues_.end(), [](const auto& kv) { return kv.second.items.empty(); });
}

// ---- MqttBridge ---------------------------------------------------------------------------------

namespace {

double steady_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr std::size_t kIncomingDepth = 256;  // per incoming queue, oldest dropped
constexpr int kBulkInflight = 4;             // clouds go only while Paho holds fewer messages

}  // namespace

MqttBridge::MqttBridge(MqttSettings settings, TopicTree topics, const ParamRegistry& registry, LogSink log)
    : settings_(std::move(settings)),
      topics_(std::move(topics)),
      registry_(registry),
      log_(std::move(log)),
      validator_(topics_.root(), registry, settings_.incoming) {
  password_ = settings_.password();  // fails early (InputError) when the named source is missing
  put_retained(topics_.anchor(), encode_anchor(Anchor{}, wall_now()));
}

MqttBridge::~MqttBridge() { stop(); }

void MqttBridge::log(LogLevel level, const std::string& line) const {
  if (log_) return log_(level, line);
  switch (level) {
    case LogLevel::kDebug: spdlog::debug("{}", line); break;
    case LogLevel::kInfo: spdlog::info("{}", line); break;
    case LogLevel::kWarn: spdlog::warn("{}", line); break;
    case LogLevel::kError: spdlog::error("{}", line); break;
  }
}

void MqttBridge::start() {
  if (started_) return;
  started_ = true;
  thread_ = std::thread([this] { run(); });
  cloud_thread_ = std::thread([this] { run_clouds(); });
}

void MqttBridge::stop() {
  if (!started_ || stopped_) return;
  stopped_ = true;
  stop_ = true;
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (cloud_thread_.joinable()) cloud_thread_.join();
}

void MqttBridge::offer(ScenePtr scene) {
  {
    std::lock_guard lock(mutex_);
    scene_ = std::move(scene);
  }
  wake_.notify_all();
}

void MqttBridge::put_retained(const std::string& topic, std::string payload) {
  {
    std::lock_guard lock(mutex_);
    retained_[topic] = payload;
    if (connected_) queues_.push({topic, std::move(payload), 1, true}, PublishQueues::Lane::kControl, 4);
  }
  wake_.notify_all();
}

void MqttBridge::set_source(const std::string& source) {
  std::lock_guard lock(mutex_);
  source_ = source;
}

void MqttBridge::set_description(const RobotDescription& d) { put_retained(topics_.description(), encode_description(d, wall_now())); }

void MqttBridge::set_anchor(const Anchor& a) {
  {
    std::lock_guard lock(in_mutex_);
    validator_.set_anchor(a);
  }
  put_retained(topics_.anchor(), encode_anchor(a, wall_now()));
}

void MqttBridge::set_params(const Params& params, int revision, Seconds t, const std::string& table_url) {
  put_retained(topics_.params(), encode_params(registry_, params, revision, t, wall_now(), table_url));
}

std::vector<ParamEdit> MqttBridge::take_param_edits() {
  std::lock_guard lock(in_mutex_);
  std::vector<ParamEdit> out(std::make_move_iterator(edits_.begin()), std::make_move_iterator(edits_.end()));
  edits_.clear();
  return out;
}

std::vector<OperatorCommand> MqttBridge::take_commands() {
  std::lock_guard lock(in_mutex_);
  std::vector<OperatorCommand> out(commands_.begin(), commands_.end());
  commands_.clear();
  return out;
}

std::vector<HeadsetPose> MqttBridge::take_headset_poses() {
  std::lock_guard lock(in_mutex_);
  std::vector<HeadsetPose> out(poses_.begin(), poses_.end());
  poses_.clear();
  return out;
}

std::map<std::string, HeadsetPose> MqttBridge::latest_headset_poses() const {
  std::lock_guard lock(in_mutex_);
  return latest_poses_;
}

BridgeStats MqttBridge::stats() const {
  std::lock_guard lock(stats_mutex_);
  BridgeStats s = stats_;
  s.connected = connected_;
  {
    std::lock_guard qlock(mutex_);
    s.dropped = queues_.dropped();
  }
  return s;
}

bool MqttBridge::wait_connected(double timeout) const {
  const double until = steady_now() + timeout;
  while (!connected_) {
    if (steady_now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// ---- incoming -----------------------------------------------------------------------------------

void MqttBridge::on_message(const std::string& topic, const std::string& payload, bool retained) {
  std::unique_lock lock(in_mutex_);
  const double now = wall_now();
  Incoming in = validator_.decode(topic, payload, retained, now);
  {
    std::lock_guard slock(stats_mutex_);
    ++stats_.received;
    if (std::holds_alternative<Rejection>(in)) ++stats_.rejected;
  }
  if (auto* r = std::get_if<Rejection>(&in)) {
    std::string line = r->str();
    if (r->rate_limited) {  // one line per second and topic, with the count
      auto& [last, suppressed] = rate_log_[topic];
      if (now - last < 1.0) {
        ++suppressed;
        return;
      }
      if (suppressed > 0) line += " (and " + std::to_string(suppressed) + " more in the last second)";
      last = now;
      suppressed = 0;
    }
    lock.unlock();
    log(LogLevel::kWarn, line);
    return;
  }
  auto bounded = [](auto& queue, auto value) {
    if (queue.size() >= kIncomingDepth) queue.pop_front();
    queue.push_back(std::move(value));
  };
  if (auto* e = std::get_if<ParamEdit>(&in)) {
    bounded(edits_, std::move(*e));
  } else if (auto* c = std::get_if<OperatorCommand>(&in)) {
    bounded(commands_, *c);
  } else if (auto* p = std::get_if<HeadsetPose>(&in)) {
    latest_poses_[p->headset] = *p;
    bounded(poses_, std::move(*p));
  }
}

namespace {

// This process's TCP sockets connected to `port` (file descriptors).
std::set<int> sockets_towards(int port) {
  std::set<int> out;
  DIR* dir = ::opendir("/proc/self/fd");
  if (!dir) return out;
  while (const dirent* e = ::readdir(dir)) {
    char* end = nullptr;
    const long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0') continue;
    struct stat st {};
    if (::fstat(static_cast<int>(fd), &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
    int type = 0;
    socklen_t len = sizeof type;
    if (::getsockopt(static_cast<int>(fd), SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_STREAM) continue;
    sockaddr_storage peer{};
    socklen_t plen = sizeof peer;
    if (::getpeername(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&peer), &plen) != 0) continue;
    int peer_port = -1;
    if (peer.ss_family == AF_INET) peer_port = ntohs(reinterpret_cast<const sockaddr_in*>(&peer)->sin_port);
    else if (peer.ss_family == AF_INET6) peer_port = ntohs(reinterpret_cast<const sockaddr_in6*>(&peer)->sin6_port);
    if (peer_port == port) out.insert(static_cast<int>(fd));
  }
  ::closedir(dir);
  return out;
}

// Paho C (Debian's 1.3) leaves Nagle's algorithm on its socket and has no option for it
// (eclipse-paho/paho.mqtt.c#530): a small state message written after a cloud's chunks then waits
// for the broker's delayed ACK, 30-40 ms. Sets TCP_NODELAY on the sockets to `port` that are not in
// `before` (the connection Paho just opened; other clients of the process are left alone);
// returns how many.
int disable_nagle_on_new(int port, const std::set<int>& before) {
  int count = 0;
  const int one = 1;
  for (int fd : sockets_towards(port))
    if (!before.count(fd) && ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one) == 0) ++count;
  return count;
}

}  // namespace

// ---- the I/O thread -----------------------------------------------------------------------------

bool MqttBridge::connect_once() {
  mqtt::create_options create(MQTTVERSION_3_1_1, settings_.paho_buffer);
  auto client = std::make_unique<mqtt::async_client>(settings_.server_uri(), settings_.client_id, create);
  client->set_connection_lost_handler([this](const std::string&) {
    lost_ = true;
    wake_.notify_all();
  });
  client->set_message_callback([this](mqtt::const_message_ptr m) {
    if (m) on_message(m->get_topic(), m->get_payload_str(), m->is_retained());
  });

  std::string source;
  {
    std::lock_guard lock(mutex_);
    source = source_;
  }
  mqtt::connect_options opts;
  opts.set_mqtt_version(MQTTVERSION_3_1_1);
  opts.set_clean_session(true);
  opts.set_keep_alive_interval(std::chrono::milliseconds(static_cast<long>(settings_.keepalive * 1000)));
  opts.set_connect_timeout(std::chrono::milliseconds(static_cast<long>(settings_.connect_timeout * 1000)));
  opts.set_automatic_reconnect(false);  // ours: with backoff, and the retained topics again after it
  opts.set_max_inflight(settings_.max_inflight);
  if (!settings_.username.empty()) {
    opts.set_user_name(settings_.username);
    opts.set_password(password_);
  }
  mqtt::will_options will(topics_.status(), encode_status(false, 0, wall_now(), source, true), 1, true);
  opts.set_will(std::move(will));
  if (settings_.tls.enabled) {
    mqtt::ssl_options ssl;
    if (!settings_.tls.ca_file.empty()) ssl.set_trust_store(settings_.tls.ca_file);
    if (!settings_.tls.cert_file.empty()) ssl.set_key_store(settings_.tls.cert_file);
    if (!settings_.tls.key_file.empty()) ssl.set_private_key(settings_.tls.key_file);
    ssl.set_enable_server_cert_auth(settings_.tls.verify);
    ssl.set_verify(settings_.tls.verify);
    opts.set_ssl(std::move(ssl));
  }
  try {
    const std::set<int> before = sockets_towards(settings_.port);
    auto tok = client->connect(opts);
    if (!tok->wait_for(std::chrono::milliseconds(static_cast<long>(settings_.connect_timeout * 1000) + 500)))
      throw mqtt::exception(MQTTASYNC_FAILURE, "connect timed out");
    if (disable_nagle_on_new(settings_.port, before) == 0)
      log(LogLevel::kDebug, "mqtt: found no new socket to port " + std::to_string(settings_.port) + " to set TCP_NODELAY on");
    const int qos_in = 1;
    client->subscribe(topics_.params_set(), qos_in)->wait_for(std::chrono::seconds(5));
    client->subscribe(topics_.command(), qos_in)->wait_for(std::chrono::seconds(5));
    client->subscribe(topics_.headset_pose_filter(), 0)->wait_for(std::chrono::seconds(5));
  } catch (const mqtt::exception& e) {
    // the first failure and every new reason at warn level, repeats quietly
    const std::string why = e.what();
    log(why == last_connect_error_ ? LogLevel::kDebug : LogLevel::kWarn,
        "mqtt: connect to " + settings_.server_uri() + " as '" + settings_.username + "' failed: " + why +
            "; retrying with backoff");
    last_connect_error_ = why;
    try {
      if (client->is_connected()) client->disconnect()->wait_for(std::chrono::seconds(1));
    } catch (const mqtt::exception&) {
    }
    return false;
  }
  client_ = std::move(client);
  last_connect_error_.clear();
  return true;
}

void MqttBridge::on_connected() {
  std::lock_guard lock(mutex_);
  queues_.clear();  // what was queued for the old connection is stale now
  retained_[topics_.status()] = encode_status(true, last_scene_ ? last_scene_->time : 0, wall_now(), source_);
  queues_.push({topics_.status(), retained_[topics_.status()], 1, true}, PublishQueues::Lane::kControl, 4);
  for (const auto& [topic, payload] : retained_)
    if (topic != topics_.status()) queues_.push({topic, payload, 1, true}, PublishQueues::Lane::kControl, 4);
}

namespace {

// At `rate` per second: true when `next` is due at `now`, which moves it one period on (keeping the
// rate, never bursting to catch up).
bool due(double& next, double rate, double now) {
  if (rate <= 0 || now < next) return false;
  const double period = 1.0 / rate;
  next = std::max(next + period, now - period);
  return true;
}

}  // namespace

void MqttBridge::produce(const ScenePtr& scene) {
  const double now = steady_now(), wall = wall_now();
  const std::size_t depth = static_cast<std::size_t>(settings_.queue_depth);
  std::vector<OutMessage> out;
  if (due(next_state_, settings_.rates.state, now)) out.push_back({topics_.state(), encode_state(*scene, state_seq_++, wall), 0, false});
  if (due(next_overlay_, settings_.rates.overlay, now)) out.push_back({topics_.overlay(), encode_overlay(*scene, wall), 0, false});
  if (out.empty()) return;
  std::lock_guard lock(mutex_);
  for (auto& m : out) queues_.push(std::move(m), PublishQueues::Lane::kSmall, depth);
}

void MqttBridge::run_clouds() {
  const std::size_t depth = static_cast<std::size_t>(settings_.queue_depth) * 8;
  while (!stop_) {
    ScenePtr scene;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(50), [&] {
        return stop_.load() || (connected_ && scene_ && scene_->cloud && scene_->cloud.get() != last_cloud_);
      });
      if (stop_) return;
      scene = scene_;
    }
    if (!connected_ || !scene || !scene->cloud || scene->cloud.get() == last_cloud_) continue;
    if (!due(next_cloud_, settings_.rates.cloud, steady_now())) {
      // not yet due (or clouds off): look again then, a newer cloud may have come by
      const double wait = settings_.rates.cloud > 0 ? std::max(0.001, next_cloud_ - steady_now()) : 0.2;
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, std::chrono::duration<double>(wait), [&] { return stop_.load(); });
      continue;
    }
    last_cloud_ = scene->cloud.get();
    last_cloud_hold_ = scene->cloud;  // keeps the address unique while compared
    const auto points = decimate_cloud(*scene->cloud, scene->base_pose, settings_.cloud);
    auto chunks = encode_cloud(points, scene->cloud->stamp, wall_now(), cloud_seq_++, settings_.cloud);
    {
      std::lock_guard lock(mutex_);
      if (!connected_) continue;  // lost meanwhile: stale by the time it would go out
      for (auto& chunk : chunks) queues_.push({topics_.cloud(), std::move(chunk), 0, false}, PublishQueues::Lane::kBulk, depth);
      bulk_ready_ = true;
    }
    {
      std::lock_guard slock(stats_mutex_);
      ++stats_.clouds_sent;
    }
    wake_.notify_all();
  }
}

void MqttBridge::drain() {
  std::erase_if(inflight_, [](const auto& tok) { return tok->is_complete(); });
  while (static_cast<int>(inflight_.size()) < settings_.max_inflight) {
    std::optional<OutMessage> m;
    {
      std::lock_guard lock(mutex_);
      m = queues_.pop(static_cast<int>(inflight_.size()) < kBulkInflight);
    }
    if (!m) return;
    try {
      const std::size_t bytes = m->payload.size() + m->topic.size();
      inflight_.push_back(client_->publish(m->topic, m->payload.data(), m->payload.size(), m->qos, m->retained));
      std::lock_guard slock(stats_mutex_);
      stats_.bytes_sent += static_cast<double>(bytes);
      if (m->retained) ++stats_.retained_sent;
      else if (m->topic == topics_.state()) ++stats_.state_sent;
      else if (m->topic == topics_.overlay()) ++stats_.overlay_sent;
      else if (m->topic == topics_.cloud()) ++stats_.chunks_sent;
    } catch (const mqtt::exception& e) {
      {
        std::lock_guard slock(stats_mutex_);
        ++stats_.publish_errors;
      }
      log(LogLevel::kWarn, "mqtt: publish on " + m->topic + " failed: " + e.what());
      if (!client_->is_connected()) lost_ = true;
      return;
    }
  }
}

void MqttBridge::run() {
  double backoff = settings_.backoff_min;
  bool ever_connected = false;
  while (!stop_) {
    if (!client_) {
      if (connect_once()) {
        lost_ = false;
        connected_ = true;
        {
          std::lock_guard slock(stats_mutex_);
          ++stats_.connects;
        }
        log(LogLevel::kInfo, std::string("mqtt: ") + (ever_connected ? "reconnected to " : "connected to ") +
                                 settings_.server_uri() + " as '" + settings_.client_id + "', streaming on " +
                                 topics_.root() + "/");
        ever_connected = true;
        backoff = settings_.backoff_min;
        inflight_.clear();
        on_connected();
      } else {
        std::unique_lock lock(mutex_);
        wake_.wait_for(lock, std::chrono::duration<double>(backoff), [this] { return stop_.load(); });
        backoff = std::min(settings_.backoff_max, backoff * 2);
        continue;
      }
    }
    if (lost_) {
      connected_ = false;
      log(LogLevel::kWarn, "mqtt: connection to " + settings_.server_uri() + " lost; reconnecting");
      client_.reset();
      inflight_.clear();
      continue;
    }
    ScenePtr scene;
    {
      std::lock_guard lock(mutex_);
      scene = scene_;
    }
    if (scene && scene != last_scene_) {
      produce(scene);
      last_scene_ = scene;
    }
    {
      std::lock_guard lock(mutex_);
      bulk_ready_ = false;
    }
    drain();
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, std::chrono::milliseconds(inflight_.empty() ? 20 : 2),
                   [&] { return stop_.load() || lost_.load() || scene_ != last_scene_ || bulk_ready_; });
  }
  // a clean exit: offline (retained), then disconnect
  if (client_ && !lost_) {
    try {
      std::string source;
      {
        std::lock_guard lock(mutex_);
        source = source_;
      }
      const Seconds t = last_scene_ ? last_scene_->time : 0;
      client_->publish(topics_.status(), encode_status(false, t, wall_now(), source), 1, true)
          ->wait_for(std::chrono::seconds(2));
      client_->disconnect()->wait_for(std::chrono::seconds(2));
      log(LogLevel::kInfo, "mqtt: disconnected from " + settings_.server_uri());
    } catch (const mqtt::exception& e) {
      log(LogLevel::kWarn, std::string("mqtt: clean disconnect failed: ") + e.what());
    }
  }
  connected_ = false;
  client_.reset();
}

}  // namespace hs::mr
