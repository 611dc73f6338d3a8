// The MQTT connection settings of the studio (config/mqtt/client.yaml): broker, user, where the
// password comes from, TLS, the HTTP asset server, rates, limits and a hand-entered anchor.
// Deliberately not part of the parameter tree: these are deployment settings, not tunables of the
// handover stack, and they name where credentials are. Read through the same schema machinery as
// every YAML file of the project (unknown keys and bad values fail with file and line).
#pragma once

#include "hs/mr/codec.hpp"
#include "hs/params/schema.hpp"

#include <filesystem>
#include <string>

namespace hs::mr {

struct TlsSettings {
  bool enabled = false;
  std::string ca_file;    // trust store (PEM)
  std::string cert_file;  // client certificate (PEM), optional
  std::string key_file;   // client key (PEM), optional
  bool verify = true;     // check the broker's certificate and host name

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.enabled, {.name = "enabled", .doc = "connect with TLS (ssl://)"});
    v(s.ca_file, {.name = "ca_file", .doc = "CA certificates (PEM) the broker's certificate must chain to"});
    v(s.cert_file, {.name = "cert_file", .doc = "client certificate (PEM), optional"});
    v(s.key_file, {.name = "key_file", .doc = "client private key (PEM), optional"});
    v(s.verify, {.name = "verify", .doc = "verify the broker's certificate and host name"});
  }
};

struct HttpSettings {
  bool enabled = true;
  std::string bind = "0.0.0.0";
  int port = 8088;           // 0: any free port
  std::string public_host;   // host name clients use in URLs; empty: the broker host
  std::string ws_url;        // the broker's WebSockets URL the web client link names; empty: ws://HOST:9001
  std::string web_client = "mr_bridge/web_client";  // the reference web client's folder; empty: not served

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.enabled, {.name = "enabled", .doc = "serve the URDF, meshes and parameter table over HTTP"});
    v(s.bind, {.name = "bind", .doc = "address the HTTP server listens on"});
    v(s.port, {.name = "port", .unit = "1", .min = 0, .max = 65535, .doc = "HTTP port (0: any free port)"});
    v(s.public_host, {.name = "public_host", .doc = "host name in the announced URLs (empty: the broker's host)"});
    v(s.web_client,
      {.name = "web_client",
       .doc = "folder of the reference web client served at /client/ (relative: to the asset root; empty: off)"});
    v(s.ws_url, {.name = "ws_url", .doc = "broker WebSockets URL in the printed client link (empty: ws://HOST:9001)"});
  }
};

struct RateSettings {
  double state = 30, overlay = 10, cloud = 2;  // [Hz]

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.state, {.name = "state", .unit = "Hz", .min = 0.1, .max = 200, .doc = "state messages per second at most"});
    v(s.overlay, {.name = "overlay", .unit = "Hz", .min = 0.1, .max = 200, .doc = "overlay messages per second at most"});
    v(s.cloud, {.name = "cloud", .unit = "Hz", .min = 0, .max = 30, .doc = "clouds per second at most (0: none)"});
  }
};

/// The anchor `serve` publishes: a stored one (`handover-studio anchor detect` / `set`), else one
/// entered here by hand: the robot's world frame in the headset's world frame.
struct AnchorSettings {
  std::string file;              // a stored anchor (relative: to the asset root); wins over manual
  bool manual = false;
  Vec3 position = Vec3::Zero();  // [m]
  Vec3 rpy = Vec3::Zero();       // [rad] roll, pitch, yaw

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.file, {.name = "file", .doc = "a stored anchor file (anchor detect / set); empty: the manual one below"});
    v(s.manual, {.name = "manual", .doc = "publish the anchor below (else: unset)"});
    v(s.position, {.name = "position", .unit = "m", .min = -1000, .max = 1000, .doc = "world origin in the headset frame"});
    v(s.rpy, {.name = "rpy", .unit = "rad", .min = -7, .max = 7, .doc = "world orientation in the headset frame"});
  }
};

struct MqttSettings {
  std::string host = "127.0.0.1";
  int port = 1883;
  std::string client_id = "handover-studio";
  std::string username;       // empty: anonymous
  std::string password_file;  // a file whose first line is the password ("~/" expands to $HOME)
  std::string password_env;   // or an environment variable holding it (tried first)
  TlsSettings tls;
  double keepalive = 10;       // [s]
  double connect_timeout = 5;  // [s]
  double backoff_min = 0.25;   // first reconnect delay, doubled per failure [s]
  double backoff_max = 5;      // [s]
  int paho_buffer = 4096;      // Paho's message buffer (its default of 100 overflows: MQTT error -12)
  int max_inflight = 64;       // messages handed to Paho and not yet written
  int queue_depth = 8;         // per topic, drop-oldest (cloud: this many chunks times 8)
  double participant_distance = 0.5;  // [m] a headset this close (floor plane) to the tracked person is theirs
  RateSettings rates;
  CloudOptions cloud;
  IncomingLimits incoming;
  HttpSettings http;
  AnchorSettings anchor;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.host, {.name = "host", .doc = "broker host"});
    v(s.port, {.name = "port", .unit = "1", .min = 1, .max = 65535, .doc = "broker MQTT port"});
    v(s.client_id, {.name = "client_id", .doc = "MQTT client id"});
    v(s.username, {.name = "username", .doc = "MQTT user (empty: anonymous)"});
    v(s.password_file, {.name = "password_file", .doc = "file holding the password (first line)"});
    v(s.password_env, {.name = "password_env", .doc = "environment variable holding the password (tried first)"});
    v.group("tls", s.tls);
    v(s.keepalive, {.name = "keepalive", .unit = "s", .min = 1, .max = 3600, .doc = "MQTT keep-alive"});
    v(s.connect_timeout, {.name = "connect_timeout", .unit = "s", .min = 0.1, .max = 120, .doc = "connect timeout"});
    v(s.backoff_min, {.name = "backoff_min", .unit = "s", .min = 0.01, .max = 60, .doc = "first reconnect delay"});
    v(s.backoff_max, {.name = "backoff_max", .unit = "s", .min = 0.01, .max = 600, .doc = "longest reconnect delay"});
    v(s.paho_buffer, {.name = "paho_buffer", .unit = "1", .min = 100, .max = 1000000, .doc = "Paho's message buffer"});
    v(s.max_inflight, {.name = "max_inflight", .unit = "1", .min = 4, .max = 65535, .doc = "messages in Paho at most"});
    v(s.queue_depth, {.name = "queue_depth", .unit = "1", .min = 1, .max = 1000, .doc = "messages per topic queue"});
    v(s.participant_distance, {.name = "participant_distance", .unit = "m", .min = 0, .max = 5,
                               .doc = "a headset this close to the tracked person (floor plane) is theirs: its pose is the face the robot looks at"});
    v.group("rates", s.rates);
    v.group("cloud", s.cloud);
    v.group("incoming", s.incoming);
    v.group("http", s.http);
    v.group("anchor", s.anchor);
  }

  /// The password from password_env or password_file (empty when neither is set); throws
  /// InputError naming the variable or file when it is named but empty or unreadable.
  std::string password() const;
  /// tcp://host:port or ssl://host:port.
  std::string server_uri() const;
};

using MqttSettingsSchema = BasicRegistry<MqttSettings>;

/// Reads the YAML file over the defaults; throws InputError with file and line.
MqttSettings load_mqtt_settings(const std::filesystem::path& file);
/// Applies "mqtt://HOST:PORT" (mqtts:// turns TLS on); throws InputError naming `option`.
void apply_mqtt_url(MqttSettings& settings, const std::string& url, const std::string& option = "--mqtt");
/// The anchor the settings enter by hand (source unset unless anchor.manual).
Anchor manual_anchor(const MqttSettings& settings);

}  // namespace hs::mr
