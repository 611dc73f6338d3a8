// A real Mosquitto for the MR tests: the repository's broker template (config/mqtt/mosquitto.conf.in),
// ACL and password script, on free loopback ports, started and killed by the test (RAII), and a
// small Paho subscriber/publisher. Waits poll generously (a loaded 2-core CI machine), they never
// sleep-and-hope.
#pragma once

#include <mqtt/async_client.h>

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifndef HS_MOSQUITTO
#define HS_MOSQUITTO "/usr/sbin/mosquitto"  // tests/CMakeLists.txt passes the one it found
#endif

namespace hs::test {

/// Polls `done` every 10 ms for up to `seconds`.
inline bool wait_until(const std::function<bool()>& done, double seconds = 30) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

inline int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

inline bool port_accepts(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return ok;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// mosquitto on a free loopback port with the repository's ACL and freshly generated passwords.
class MosquittoBroker {
 public:
  MosquittoBroker() {
    char tmpl[] = "/tmp/hs_mr_broker_XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    const std::filesystem::path src = HS_SOURCE_DIR;
    const std::string script = (src / "config/mqtt/make_passwords.sh").string() + " " + dir_.string() + " >/dev/null";
    if (std::system(script.c_str()) != 0) throw std::runtime_error("make_passwords.sh failed");
    port_ = free_loopback_port();
    ws_port_ = free_loopback_port();
    std::string conf = slurp(src / "config/mqtt/mosquitto.conf.in");
    auto fill = [&](const std::string& key, const std::string& value) {
      for (auto at = conf.find(key); at != std::string::npos; at = conf.find(key)) conf.replace(at, key.size(), value);
    };
    fill("@PASSWORD_FILE@", (dir_ / "passwd").string());
    fill("@ACL_FILE@", (src / "config/mqtt/acl").string());
    fill("@USER_LINE@", ::geteuid() == 0 ? "user root" : "");
    fill("@MQTT_PORT@", std::to_string(port_));
    fill("@MQTT_BIND@", "127.0.0.1");
    fill("@WS_PORT@", std::to_string(ws_port_));
    std::ofstream(dir_ / "mosquitto.conf") << conf;
    start();
  }
  ~MosquittoBroker() {
    stop();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  MosquittoBroker(const MosquittoBroker&) = delete;
  MosquittoBroker& operator=(const MosquittoBroker&) = delete;

  void start() {
    const std::string conf = (dir_ / "mosquitto.conf").string(), log = (dir_ / "broker.log").string();
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlives a crashed test
      std::freopen(log.c_str(), "a", stderr);
      std::freopen("/dev/null", "w", stdout);
      ::execl(HS_MOSQUITTO, "mosquitto", "-c", conf.c_str(), static_cast<char*>(nullptr));
      std::_Exit(127);
    }
    // the port may still be held for a moment after a restart: poll, and fail with the log
    const bool up = wait_until([&] { return port_accepts(port_) || exited(); }, 30) && !exited();
    if (!up) throw std::runtime_error("mosquitto did not start: " + slurp(log));
  }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    if (!wait_until([&] { return exited(); }, 10)) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }
  int port() const { return port_; }
  std::string uri() const { return "tcp://127.0.0.1:" + std::to_string(port_); }
  std::string password(const std::string& user) const {
    std::string pw = slurp(dir_ / (user + ".pass"));
    while (!pw.empty() && pw.back() == '\n') pw.pop_back();
    return pw;
  }
  std::filesystem::path password_file(const std::string& user) const { return dir_ / (user + ".pass"); }
  std::string log() const { return slurp(dir_ / "broker.log"); }

 private:
  bool exited() {
    if (pid_ <= 0) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return true;
    }
    return false;
  }
  std::filesystem::path dir_;
  int port_ = 0, ws_port_ = 0;
  pid_t pid_ = -1;
};

/// A Paho client that records what it receives.
class TestClient {
 public:
  struct Msg {
    std::string topic, payload;
    bool retained = false;
  };
  TestClient(const MosquittoBroker& broker, const std::string& user, const std::string& client_id)
      : client_(broker.uri(), client_id, mqtt::create_options(MQTTVERSION_3_1_1, 10000)) {
    client_.set_message_callback([this](mqtt::const_message_ptr m) {
      std::lock_guard lock(mutex_);
      messages_.push_back({m->get_topic(), m->get_payload_str(), m->is_retained()});
    });
    mqtt::connect_options opts;
    opts.set_clean_session(true);
    opts.set_user_name(user);
    opts.set_password(broker.password(user));
    opts.set_connect_timeout(std::chrono::seconds(20));
    client_.connect(opts)->wait_for(std::chrono::seconds(30));
  }
  ~TestClient() {
    try {
      if (client_.is_connected()) client_.disconnect()->wait_for(std::chrono::seconds(5));
    } catch (const mqtt::exception&) {
    }
  }
  bool connected() const { return client_.is_connected(); }
  void subscribe(const std::string& filter, int qos = 0) { client_.subscribe(filter, qos)->wait_for(std::chrono::seconds(20)); }
  /// Publishes and waits until the broker has it (QoS 1: its PUBACK).
  void publish(const std::string& topic, const std::string& payload, bool retained = false) {
    client_.publish(topic, payload.data(), payload.size(), 1, retained)->wait_for(std::chrono::seconds(20));
  }
  std::vector<Msg> messages(const std::string& topic = {}) const {
    std::lock_guard lock(mutex_);
    std::vector<Msg> out;
    for (const auto& m : messages_)
      if (topic.empty() || m.topic == topic) out.push_back(m);
    return out;
  }
  std::size_t count(const std::string& topic) const { return messages(topic).size(); }
  void clear() {
    std::lock_guard lock(mutex_);
    messages_.clear();
  }

 private:
  mqtt::async_client client_;
  mutable std::mutex mutex_;
  std::vector<Msg> messages_;
};

}  // namespace hs::test
