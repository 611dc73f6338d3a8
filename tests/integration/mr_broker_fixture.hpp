// A real Mosquitto for the MR tests: the repository's broker template (config/mqtt/mosquitto.conf.in),
// ACL and password script, on free loopback ports, started and killed by the test (RAII), and a
// small Paho subscriber/publisher. Waits poll generously (a loaded 2-core CI machine), they never
// sleep-and-hope.
#pragma once

#include "hs/mr/local_broker.hpp"

#include <mqtt/async_client.h>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#ifndef HS_MOSQUITTO
#define HS_MOSQUITTO "/usr/sbin/mosquitto"  // tests/CMakeLists.txt passes the one it found
#endif

namespace hs::test {

/// Polls `done` every 10 ms for up to `seconds`.
inline bool wait_until(const std::function<bool()>& done, double seconds = 30) { return mr::poll_until(done, seconds); }

/// mosquitto on free loopback ports with the repository's ACL and freshly generated passwords
/// (with `tls`, also a TLS listener with a certificate of a fresh private CA).
class MosquittoBroker : public mr::LocalBroker {
 public:
  explicit MosquittoBroker(bool tls = false)
      : LocalBroker(std::filesystem::path(HS_SOURCE_DIR) / "config/mqtt", HS_MOSQUITTO, tls) {}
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
