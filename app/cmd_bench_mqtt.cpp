// bench-mqtt: latency from a Scene to a subscriber's decode, and bytes per second per client, for
// the simulator's Scene stream through the real MqttBridge (30 Hz state, 10 Hz overlay, 2 Hz
// clouds, the rates of config/mqtt/client.yaml) to 1 and 10 subscribers over native MQTT and over
// WebSockets (Paho), each decoding with the project's codec; next to references measured in the
// same run on the same private broker: the same state payload sizes published raw by Paho at
// 30 Hz, and the same sizes through mosquitto_pub -l / mosquitto_sub (native MQTT only: the
// Mosquitto clients do not speak WebSockets).
//
// A latency distribution is not a per-iteration time, so this is a mode of its own rather than a
// Google Benchmark case. The Scenes are simulated first (so the simulator's CPU does not disturb the
// measurement and every case streams the same Scenes), then replayed at the stack's 100 Hz pace;
// a Scene's stamp is the steady-clock time it is handed to the bridge, and a subscriber's
// latency is from that stamp to the end of its decode_state() (same machine, same clock).
#include "commands.hpp"
#include "session.hpp"

#include "hs/common/error.hpp"
#include "hs/mr/bridge.hpp"
#include "hs/mr/local_broker.hpp"
#include "hs/mr/settings.hpp"
#include "hs/sim/scenario.hpp"
#include "hs/viz/plot.hpp"

#include <mqtt/async_client.h>
#include <nlohmann/json.hpp>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

namespace hs::app {

namespace {

using Clock = std::chrono::steady_clock;

double now_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

void sleep_until_s(double t) {
  const double dt = t - now_s();
  if (dt > 0) std::this_thread::sleep_for(std::chrono::duration<double>(dt));
}

/// Send stamps by key (a Scene's tick, a raw message's sequence number), written by the publishing
/// thread before the message leaves and read by the subscribers' threads.
class StampBook {
 public:
  explicit StampBook(std::size_t size) : stamps_(size) {
    for (auto& s : stamps_) s.store(0.0);
  }
  void set(std::size_t key, double t) {
    if (key < stamps_.size()) stamps_[key].store(t, std::memory_order_release);
  }
  /// 0 when the key was never sent.
  double get(std::size_t key) const {
    return key < stamps_.size() ? stamps_[key].load(std::memory_order_acquire) : 0.0;
  }

 private:
  std::vector<std::atomic<double>> stamps_;
};

/// Raw payloads start with this many decimal digits of their sequence number (same size as the
/// message they replace).
constexpr std::size_t kSeqDigits = 8;

std::string with_seq(std::string payload, std::size_t seq) {
  char digits[kSeqDigits + 1];
  std::snprintf(digits, sizeof digits, "%0*zu", static_cast<int>(kSeqDigits), seq);
  payload.replace(0, kSeqDigits, digits, kSeqDigits);
  return payload;
}

std::optional<std::size_t> seq_of(std::string_view payload) {
  if (payload.size() < kSeqDigits) return std::nullopt;
  std::size_t v = 0;
  for (std::size_t i = 0; i < kSeqDigits; ++i) {
    const char c = payload[i];
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + static_cast<std::size_t>(c - '0');
  }
  return v;
}

/// What one subscriber saw during a run.
struct Received {
  std::vector<double> latency_ms;  ///< one per matched state message
  double bytes = 0;                ///< payload + topic of every non-retained message
  double state_bytes = 0;          ///< the same of the state messages alone
  long messages = 0, states = 0, decode_errors = 0;
};

/// Connect options of every Paho client here: MQTT 3.1.1, clean session, user and password.
mqtt::connect_options client_options(const std::string& user, const std::string& password) {
  mqtt::connect_options opts;
  opts.set_mqtt_version(MQTTVERSION_3_1_1);
  opts.set_clean_session(true);
  opts.set_user_name(user);
  opts.set_password(password);
  opts.set_keep_alive_interval(std::chrono::seconds(30));
  opts.set_connect_timeout(std::chrono::seconds(20));
  return opts;
}

/// One Paho subscriber. Scene mode decodes state (latency) and cloud chunks with the codec; raw
/// mode reads the sequence number of each message on the state topic. The mode and the stamp book
/// are set per case (the connection is kept: Paho connects a second client of a process slowly).
class Subscriber {
 public:
  Subscriber(const std::string& uri, const std::string& id, const std::string& user, const std::string& password,
             std::string state_topic, std::string cloud_topic)
      : client_(uri, id, mqtt::create_options(MQTTVERSION_3_1_1, 20000)),
        state_topic_(std::move(state_topic)),
        cloud_topic_(std::move(cloud_topic)) {
    client_.set_message_callback([this](mqtt::const_message_ptr m) { on_message(*m); });
    connecting_ = client_.connect(client_options(user, password));
  }
  ~Subscriber() {
    try {
      if (client_.is_connected()) client_.disconnect()->wait_for(std::chrono::seconds(5));
    } catch (const mqtt::exception&) {
    }
  }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  /// Waits for the connection started by the constructor, then subscribes.
  void subscribe(const std::string& filter) {
    if (!connecting_->wait_for(std::chrono::seconds(30)) || !client_.is_connected())
      throw std::runtime_error("subscriber " + client_.get_client_id() + " did not connect to " + client_.get_server_uri());
    client_.subscribe(filter, 0)->wait_for(std::chrono::seconds(20));
  }
  void unsubscribe(const std::string& filter) { client_.unsubscribe(filter)->wait_for(std::chrono::seconds(20)); }
  /// Starts a case: what arrives from now on counts, against `book`.
  void begin(bool raw, const StampBook* book) {
    std::lock_guard lock(mutex_);
    raw_ = raw;
    book_ = book;
    got_ = {};
  }
  /// Ends the case: what arrived since begin().
  Received end() {
    std::lock_guard lock(mutex_);
    book_ = nullptr;
    Received out = std::move(got_);
    got_ = {};
    return out;
  }

 private:
  void on_message(const mqtt::message& m) {
    if (m.is_retained()) return;
    bool raw = false;
    const StampBook* book = nullptr;
    {
      std::lock_guard lock(mutex_);
      raw = raw_;
      book = book_;
    }
    if (!book) return;  // between cases
    const std::string& payload = m.get_payload_str();
    const std::string& topic = m.get_topic();
    double latency = -1;
    bool error = false;
    if (topic == state_topic_) {
      try {
        std::size_t key = 0;
        if (raw) {
          const auto seq = seq_of(payload);
          if (!seq) return;  // a warm-up message
          key = *seq;
        } else {
          const mr::DecodedState d = mr::decode_state(payload, topic);
          key = static_cast<std::size_t>(std::max(0L, std::lround(d.scene.time * 100.0)));
        }
        const double sent = book->get(key);
        if (sent > 0) latency = (now_s() - sent) * 1000.0;
      } catch (const InputError&) {
        error = true;
      }
    } else if (!raw && topic == cloud_topic_) {
      try {
        mr::decode_cloud_chunk({reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size()}, topic);
      } catch (const InputError&) {
        error = true;
      }
    }
    std::lock_guard lock(mutex_);
    if (book_ != book) return;  // the case ended meanwhile
    ++got_.messages;
    got_.bytes += static_cast<double>(payload.size() + topic.size());
    if (topic == state_topic_) {
      ++got_.states;
      got_.state_bytes += static_cast<double>(payload.size() + topic.size());
    }
    if (latency >= 0) got_.latency_ms.push_back(latency);
    if (error) ++got_.decode_errors;
  }

  mqtt::async_client client_;
  mqtt::token_ptr connecting_;
  std::string state_topic_, cloud_topic_;
  std::mutex mutex_;  // guards raw_, book_, got_
  bool raw_ = false;
  const StampBook* book_ = nullptr;
  Received got_;
};

using Subscribers = std::vector<std::unique_ptr<Subscriber>>;

/// One row of the table.
struct CaseResult {
  std::string name, transport;
  int subscribers = 0;
  double seconds = 0;
  long sent = 0;            ///< state messages published
  long received = 0;        ///< state messages received, all subscribers
  long decode_errors = 0;
  double p50 = NAN, p99 = NAN, max = NAN, mean = NAN;  ///< [ms]
  double bytes_per_s = 0;   ///< per client (mean over the subscribers)
  double state_bytes_per_s = 0;  ///< the state messages' share
  double payload_bytes = 0; ///< mean state payload size
  std::vector<double> first_subscriber_ms;  ///< the first subscriber's latencies in arrival order
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void summarise(CaseResult& r, const std::vector<Received>& got, double seconds) {
  std::vector<double> all;
  double bytes = 0, state_bytes = 0;
  for (const Received& g : got) {
    all.insert(all.end(), g.latency_ms.begin(), g.latency_ms.end());
    bytes += g.bytes;
    state_bytes += g.state_bytes;
    r.received += g.states;
    r.decode_errors += g.decode_errors;
  }
  r.seconds = seconds;
  if (!got.empty()) r.first_subscriber_ms = got.front().latency_ms;
  r.p50 = quantile(all, 0.5);
  r.p99 = quantile(all, 0.99);
  r.max = all.empty() ? NAN : *std::max_element(all.begin(), all.end());
  double sum = 0;
  for (double x : all) sum += x;
  r.mean = all.empty() ? NAN : sum / static_cast<double>(all.size());
  r.bytes_per_s = got.empty() ? 0 : bytes / static_cast<double>(got.size()) / seconds;
  r.state_bytes_per_s = got.empty() ? 0 : state_bytes / static_cast<double>(got.size()) / seconds;
}

/// The Scenes of the first `seconds` of the scenario, one per 10 ms tick; clouds thinned to the
/// bridge's cloud rate (in between, a Scene keeps the last kept cloud, which the bridge does not
/// send again), so the recording stays small.
std::vector<ScenePtr> record_scenes(const Context& ctx, const RobotModel& model, const Scenario& scenario,
                                    std::uint64_t seed, double seconds, double cloud_rate) {
  Session session(model, ctx.params, scenario, seed, ctx.resolve(ctx.params.motion.bt.directory));
  std::vector<ScenePtr> out;
  CloudPtr kept, last_seen;
  const double period = cloud_rate > 0 ? 1.0 / cloud_rate : 1e9;
  while (session.now() < seconds && !session.finished()) {
    session.tick();
    Scene s = session.scene();
    if (s.cloud && s.cloud != last_seen) {
      last_seen = s.cloud;
      if (!kept || s.cloud->stamp - kept->stamp >= period - 1e-6) kept = s.cloud;
    }
    s.cloud = kept;
    out.push_back(std::make_shared<const Scene>(std::move(s)));
  }
  return out;
}

struct Broker {
  mr::LocalBroker& local;
  std::string uri(const std::string& transport) const { return transport == "ws" ? local.ws_uri() : local.uri(); }
};

/// `n` experimenters, connecting (they subscribe when their group's cases run).
Subscribers make_subscribers(const Broker& broker, const std::string& transport, int n, const mr::TopicTree& topics) {
  Subscribers subs;
  const std::string password = broker.local.password("experimenter");
  for (int i = 0; i < n; ++i)
    subs.push_back(std::make_unique<Subscriber>(broker.uri(transport), "bench-" + transport + std::to_string(n) + "-" +
                                                    std::to_string(i), "experimenter", password, topics.state(), topics.cloud()));
  return subs;
}

std::vector<Received> end_case(Subscribers& subs) {
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last messages arrive
  std::vector<Received> got;
  for (auto& s : subs) got.push_back(s->end());
  return got;
}

/// Streamed before every case and not counted: the publishers' first messages after idling (and
/// the bridge's first cloud of the stream) are not the steady state.
constexpr double kWarmUp = 0.4;  // [s]

/// The Scene stream through the real bridge (`bridge`: connected, idle between cases).
CaseResult run_bridge(mr::MqttBridge& bridge, Subscribers& subs, const std::vector<ScenePtr>& scenes,
                      const std::string& transport, double seconds) {
  CaseResult r{.name = "scene via bridge", .transport = transport, .subscribers = static_cast<int>(subs.size())};
  long max_key = 0;
  for (const auto& s : scenes) max_key = std::max(max_key, std::lround(s->time * 100.0));
  StampBook book(static_cast<std::size_t>(max_key) + 1);
  const auto warm = static_cast<std::size_t>(kWarmUp * 100);
  const double start = now_s();
  for (std::size_t i = 0; i < warm && i < scenes.size(); ++i) {
    sleep_until_s(start + 0.01 * static_cast<double>(i));
    bridge.offer(scenes[i]);
  }
  for (auto& s : subs) s->begin(false, &book);
  const long sent_before = bridge.stats().state_sent;
  const double t0 = start + 0.01 * static_cast<double>(warm);
  double t_end = t0;
  for (std::size_t i = warm; i < scenes.size(); ++i) {
    const double at = start + 0.01 * static_cast<double>(i);
    if (at - t0 >= seconds) break;
    sleep_until_s(at);
    book.set(static_cast<std::size_t>(std::lround(scenes[i]->time * 100.0)), now_s());
    bridge.offer(scenes[i]);
    t_end = now_s();
  }
  const std::vector<Received> got = end_case(subs);
  r.sent = bridge.stats().state_sent - sent_before;
  summarise(r, got, std::max(1e-3, t_end - t0));
  double size = 0;
  for (std::size_t i = 0; i < scenes.size(); i += 10) size += static_cast<double>(mr::encode_state(*scenes[i], 0, 0).size());
  r.payload_bytes = size / static_cast<double>((scenes.size() + 9) / 10);
  return r;
}

double mean_size(const std::vector<std::string>& payloads) {
  double size = 0;
  for (const auto& p : payloads) size += static_cast<double>(p.size());
  return payloads.empty() ? 0 : size / static_cast<double>(payloads.size());
}

/// The same state payload sizes published raw by Paho (`pub`: connected) at 30 Hz.
CaseResult run_paho_raw(mqtt::async_client& pub, Subscribers& subs, const mr::TopicTree& topics,
                        const std::vector<std::string>& payloads, const std::string& transport, double seconds) {
  CaseResult r{.name = "raw paho (same sizes)", .transport = transport, .subscribers = static_cast<int>(subs.size())};
  StampBook book(payloads.size());
  const auto warm = static_cast<std::size_t>(kWarmUp * 30);
  const double start = now_s();
  for (std::size_t k = 0; k < warm && k < payloads.size(); ++k) {
    sleep_until_s(start + static_cast<double>(k) / 30.0);
    pub.publish(topics.state(), payloads[k].data(), payloads[k].size(), 0, false);  // no sequence number: not counted
  }
  for (auto& s : subs) s->begin(true, &book);
  const double t0 = start + static_cast<double>(warm) / 30.0;
  double t_end = t0;
  for (std::size_t k = warm; k < payloads.size(); ++k) {
    const double at = start + static_cast<double>(k) / 30.0;
    if (at - t0 >= seconds) break;
    const std::string msg = with_seq(payloads[k], k);
    sleep_until_s(at);
    book.set(k, now_s());
    pub.publish(topics.state(), msg.data(), msg.size(), 0, false);
    ++r.sent;
    t_end = now_s();
  }
  summarise(r, end_case(subs), std::max(1e-3, t_end - t0));
  r.payload_bytes = mean_size(payloads);
  return r;
}

/// A child process with pipes to its stdin and/or from its stdout; killed with this object.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& xdg_config_home, bool pipe_in, bool pipe_out) {
    int in[2] = {-1, -1}, out[2] = {-1, -1};
    if ((pipe_in && ::pipe(in) != 0) || (pipe_out && ::pipe(out) != 0)) throw std::runtime_error("pipe() failed");
    std::fflush(nullptr);  // the child must not write our buffered output again
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork() failed");
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (pipe_in) ::dup2(in[0], STDIN_FILENO);
      if (pipe_out) ::dup2(out[1], STDOUT_FILENO);
      for (int fd : {in[0], in[1], out[0], out[1]})
        if (fd >= 0) ::close(fd);
      ::setenv("XDG_CONFIG_HOME", xdg_config_home.c_str(), 1);  // the clients' option files (-u, -P)
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      std::_Exit(127);
    }
    if (pipe_in) {
      ::close(in[0]);
      in_ = in[1];
    }
    if (pipe_out) {
      ::close(out[1]);
      out_ = out[0];
    }
  }
  ~Child() {
    if (in_ >= 0) ::close(in_);
    if (out_ >= 0) ::close(out_);
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  int in() const { return in_; }
  int out() const { return out_; }

 private:
  pid_t pid_ = -1;
  int in_ = -1, out_ = -1;
};

/// The same state payload sizes through mosquitto_pub -l (one message per line on its stdin) to
/// mosquitto_sub processes (one line per message on their stdout), native MQTT.
CaseResult run_mosquitto_clients(const Broker& broker, const mr::TopicTree& topics,
                                 const std::vector<std::string>& payloads, int n, double seconds) {
  CaseResult r{.name = "mosquitto_pub/sub (same sizes)", .transport = "mqtt", .subscribers = n};
  // the clients read their options (user, password) from $XDG_CONFIG_HOME/mosquitto_{pub,sub}
  const std::filesystem::path xdg = broker.local.dir() / "clients";
  std::filesystem::create_directories(xdg);
  std::ofstream(xdg / "mosquitto_pub") << "-u studio\n-P " << broker.local.password("studio") << "\n";
  std::ofstream(xdg / "mosquitto_sub") << "-u experimenter\n-P " << broker.local.password("experimenter") << "\n";
  std::filesystem::permissions(xdg / "mosquitto_pub", std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  std::filesystem::permissions(xdg / "mosquitto_sub", std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const std::string port = std::to_string(broker.local.port());
  std::vector<std::unique_ptr<Child>> subs;
  for (int i = 0; i < n; ++i)
    subs.push_back(std::make_unique<Child>(
        std::vector<std::string>{"mosquitto_sub", "-h", "127.0.0.1", "-p", port, "-t", topics.state(), "-q", "0",
                                 "-i", "bench-sub-" + std::to_string(i)},
        xdg.string(), false, true));
  Child pub({"mosquitto_pub", "-h", "127.0.0.1", "-p", port, "-t", topics.state(), "-q", "0", "-l", "-i", "bench-pub"},
            xdg.string(), true, false);

  StampBook book(payloads.size() + 1);
  std::vector<Received> got(static_cast<std::size_t>(n));
  std::vector<std::string> partial(static_cast<std::size_t>(n));
  std::vector<bool> warm(static_cast<std::size_t>(n), false);
  const std::size_t warm_key = payloads.size();  // the warm-up messages' sequence number
  auto read_available = [&](int timeout_ms) {
    std::vector<pollfd> fds;
    for (const auto& s : subs) fds.push_back({s->out(), POLLIN, 0});
    if (::poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
    char buf[65536];
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (!(fds[i].revents & POLLIN)) continue;
      const ssize_t len = ::read(fds[i].fd, buf, sizeof buf);
      if (len <= 0) continue;
      const double t = now_s();
      partial[i].append(buf, static_cast<std::size_t>(len));
      for (auto nl = partial[i].find('\n'); nl != std::string::npos; nl = partial[i].find('\n')) {
        const std::string line = partial[i].substr(0, nl);
        partial[i].erase(0, nl + 1);
        const auto seq = seq_of(line);
        if (!seq) {
          ++got[i].decode_errors;
          continue;
        }
        if (*seq == warm_key) {
          warm[i] = true;
          continue;
        }
        ++got[i].messages;
        ++got[i].states;
        got[i].bytes += static_cast<double>(line.size() + topics.state().size());
        got[i].state_bytes += static_cast<double>(line.size() + topics.state().size());
        const double sent = book.get(*seq);
        if (sent > 0) got[i].latency_ms.push_back((t - sent) * 1000.0);
      }
    }
  };
  auto write_line = [&](const std::string& msg) {
    const std::string line = msg + "\n";
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t w = ::write(pub.in(), line.data() + done, line.size() - done);
      if (w <= 0) throw std::runtime_error("mosquitto_pub stopped reading its input");
      done += static_cast<std::size_t>(w);
    }
  };
  // warm up until every mosquitto_sub has subscribed and mosquitto_pub is connected
  const std::string warm_msg = with_seq(payloads.front(), warm_key);
  const double warm_until = now_s() + 20;
  while (!std::all_of(warm.begin(), warm.end(), [](bool b) { return b; })) {
    if (now_s() > warm_until) throw std::runtime_error("mosquitto_pub/mosquitto_sub did not come up: " + broker.local.log());
    write_line(warm_msg);
    const double until = now_s() + 0.1;
    while (now_s() < until) read_available(10);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  read_available(0);
  for (auto& g : got) g = {};

  const double t0 = now_s();
  double t_end = t0;
  for (std::size_t k = 0; k < payloads.size(); ++k) {
    const double at = t0 + static_cast<double>(k) / 30.0;
    if (at - t0 >= seconds) break;
    const std::string msg = with_seq(payloads[k], k);
    while (now_s() < at - 0.001) read_available(static_cast<int>(std::max(0.0, (at - now_s()) * 1000.0 - 1.0)));
    sleep_until_s(at);
    book.set(k, now_s());
    write_line(msg);
    ++r.sent;
    t_end = now_s();
  }
  const double played = std::max(1e-3, t_end - t0);
  const double drain_until = now_s() + 0.5;
  while (now_s() < drain_until) read_available(20);
  summarise(r, got, played);
  r.payload_bytes = mean_size(payloads);
  return r;
}

nlohmann::json to_json(const CaseResult& r) {
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {{"case", r.name},           {"transport", r.transport}, {"subscribers", r.subscribers},
          {"seconds", r.seconds},     {"sent", r.sent},           {"received", r.received},
          {"expected", r.sent * r.subscribers},
          {"decode_errors", r.decode_errors},
          {"p50_ms", num(r.p50)},     {"p99_ms", num(r.p99)},     {"max_ms", num(r.max)},
          {"mean_ms", num(r.mean)},   {"bytes_per_s_per_client", r.bytes_per_s},
          {"state_bytes_per_s_per_client", r.state_bytes_per_s},
          {"state_payload_bytes", r.payload_bytes},
          {"first_subscriber_latencies_ms", r.first_subscriber_ms}};
}

std::string label_of(const CaseResult& r) {
  const std::string kind = r.name.starts_with("scene") ? "bridge" : r.name.starts_with("raw") ? "paho raw" : "mosq pub/sub";
  return kind + " " + r.transport + " x" + std::to_string(r.subscribers);
}

}  // namespace

int bench_mqtt(const Context& ctx, const BenchMqttArgs& args) {
  const double t_start = now_s();
  if (!(args.seconds > 0)) throw InputError({"--seconds"}, "must be positive");
  std::vector<int> counts;
  for (double v : parse_number_list(args.subscribers, "--subscribers", "subscriber counts like 1,10")) {
    if (v < 1 || v > 100 || v != std::floor(v))
      throw InputError({"--subscribers"}, "'" + args.subscribers + "': counts must be whole numbers from 1 to 100");
    counts.push_back(static_cast<int>(v));
  }
  const mr::MqttSettings settings = mr::load_mqtt_settings(ctx.resolve(args.mqtt_config));
  const RobotModel model = load_robot(ctx);
  const Scenario scenario = load_scenario(ctx.resolve(args.scenario));
  const std::uint64_t seed = args.seed ? *args.seed : static_cast<std::uint64_t>(scenario.seed);

  // 1. the Scenes, simulated ahead
  const double t_sim = now_s();
  const std::vector<ScenePtr> scenes =
      record_scenes(ctx, model, scenario, seed, args.seconds + kWarmUp + 0.2, settings.rates.cloud);
  if (scenes.empty()) throw InputError({args.scenario.string()}, "the scenario produced no Scenes");
  std::printf("bench-mqtt: %zu Scenes (%.2f s of %s) simulated in %.1f s\n", scenes.size(), scenes.back()->time,
              scenario.name.c_str(), now_s() - t_sim);
  // the raw references' payloads: the state messages of the same Scenes at 30 Hz
  std::vector<std::string> payloads;
  for (double t = 0; t < scenes.back()->time; t += 1.0 / 30.0) {
    const auto i = std::min(scenes.size() - 1, static_cast<std::size_t>(t * 100.0));
    payloads.push_back(mr::encode_state(*scenes[i], payloads.size(), mr::wall_now()));
  }

  // 2. a private broker from the repository's template (MQTT + WebSockets on free loopback ports)
  mr::LocalBroker local(ctx.resolve("config/mqtt"), args.mosquitto);
  const Broker broker{local};
  const mr::TopicTree topics("bench", "floka");
  std::printf("bench-mqtt: broker on %s and %s; %.1f s per case\n", local.uri().c_str(), local.ws_uri().c_str(),
              args.seconds);
  std::fflush(stdout);

  // the publishers, connected once and idle between cases: the bridge (the studio's settings on
  // this broker) and the raw Paho publisher; both connect while the other does (Paho is slow at
  // connecting a second client of a process otherwise)
  mr::MqttSettings studio = settings;
  studio.host = "127.0.0.1";
  studio.port = local.port();
  studio.username = "studio";
  studio.password_env.clear();
  studio.password_file = local.password_file("studio").string();
  studio.client_id = "bench-studio";
  studio.tls.enabled = false;
  mr::MqttBridge bridge(studio, topics, ctx.registry, [](mr::LogLevel level, const std::string& line) {
    if (level >= mr::LogLevel::kWarn) std::fprintf(stderr, "%s\n", line.c_str());
  });
  bridge.set_source("bench");
  bridge.start();
  mqtt::async_client raw_pub(local.uri(), "bench-raw-pub", mqtt::create_options(MQTTVERSION_3_1_1, 20000));
  auto raw_connect = raw_pub.connect(client_options("studio", local.password("studio")));
  if (!bridge.wait_connected(30)) throw std::runtime_error("the bridge did not connect: " + local.log());
  if (!raw_connect->wait_for(std::chrono::seconds(30)) || !raw_pub.is_connected())
    throw std::runtime_error("the raw publisher did not connect: " + local.log());

  std::vector<CaseResult> results;
  double t_case = now_s();
  auto report = [&](const CaseResult& r) {
    std::printf("  %-32s %-4s x%-3d  p50 %7.3f ms  p99 %7.3f ms  %7.1f kB/s per client  (%ld/%ld; %.1f s)\n",
                r.name.c_str(), r.transport.c_str(), r.subscribers, r.p50, r.p99, r.bytes_per_s / 1000.0, r.received,
                r.sent * r.subscribers, now_s() - t_case);
    std::fflush(stdout);
    t_case = now_s();
    results.push_back(r);
  };
  // every subscriber group connects now, at once (Paho connects one client after another slowly);
  // a group subscribes only while its cases run
  std::vector<std::pair<std::string, Subscribers>> groups;
  for (const std::string transport : {"mqtt", "ws"})
    for (int n : counts) groups.emplace_back(transport, make_subscribers(broker, transport, n, topics));
  const std::string everything = topics.root() + "/#";
  for (auto& [transport, subs] : groups) {
    for (auto& s : subs) s->subscribe(everything);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // retained messages out of the way
    report(run_bridge(bridge, subs, scenes, transport, args.seconds));
    report(run_paho_raw(raw_pub, subs, topics, payloads, transport, args.seconds));
    for (auto& s : subs) s->unsubscribe(everything);
    if (transport == "mqtt" && !args.no_mosquitto_clients)
      report(run_mosquitto_clients(broker, topics, payloads, static_cast<int>(subs.size()), args.seconds));
  }
  groups.clear();
  bridge.stop();
  try {
    raw_pub.disconnect()->wait_for(std::chrono::seconds(5));
  } catch (const mqtt::exception&) {
  }

  // 3. the table, the JSON, the plot
  std::printf("\n%-32s %-5s %5s %11s %9s %9s %9s %12s %12s %8s\n", "CASE", "TRANS", "SUBS", "RECV/EXP", "P50 ms",
              "P99 ms", "MAX ms", "kB/s/CLIENT", "(of state)", "STATE B");
  for (const CaseResult& r : results) {
    const std::string recv = std::to_string(r.received) + "/" + std::to_string(r.sent * r.subscribers);
    std::printf("%-32s %-5s %5d %11s %9.3f %9.3f %9.3f %12.1f %12.1f %8.0f\n", r.name.c_str(), r.transport.c_str(),
                r.subscribers, recv.c_str(), r.p50, r.p99, r.max, r.bytes_per_s / 1000.0, r.state_bytes_per_s / 1000.0,
                r.payload_bytes);
  }
  std::filesystem::create_directories(args.out);
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseResult& r : results) cases.push_back(to_json(r));
  const nlohmann::json summary = {{"scenario", scenario.name},
                                  {"seed", seed},
                                  {"seconds_per_case", args.seconds},
                                  {"rates_hz", {{"state", settings.rates.state}, {"overlay", settings.rates.overlay}, {"cloud", settings.rates.cloud}}},
                                  {"latency", "steady clock: Scene handed to the bridge (raw: publish call) -> end of the subscriber's decode"},
                                  {"cases", cases},
                                  {"total_seconds", now_s() - t_start}};
  std::ofstream(args.out / "summary.json") << summary.dump(2) << "\n";

  viz::Figure fig(1400, 1000, 2, 1);
  fig.title("MQTT latency and traffic, " + scenario.name + " (" + std::to_string(static_cast<int>(args.seconds)) +
            " s per case)");
  std::vector<std::string> labels;
  std::vector<double> p50, p99, kbps, state_kbps;
  for (const CaseResult& r : results) {
    labels.push_back(label_of(r));
    p50.push_back(r.p50);
    p99.push_back(r.p99);
    kbps.push_back(r.bytes_per_s / 1000.0);
    state_kbps.push_back(r.state_bytes_per_s / 1000.0);
  }
  fig.at(0, 0).title("Scene -> decoded (state), per message").ylabel("latency [ms]").log_y().bars(labels, {p50, p99}, {"p50", "p99"});
  fig.at(1, 0).title("Traffic per client").ylabel("kB/s").bars(labels, {kbps, state_kbps}, {"everything received", "of it state"});
  fig.save(args.out / "latency.png");
  std::printf("\nbench-mqtt: wrote %s/{summary.json, latency.png} in %.1f s\n", args.out.string().c_str(),
              now_s() - t_start);
  return kOk;
}

}  // namespace hs::app
