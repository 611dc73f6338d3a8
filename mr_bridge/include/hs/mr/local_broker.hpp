// A private Mosquitto for measurements and tests: the repository's broker template
// (config/mqtt/mosquitto.conf.in), ACL and password script, on free loopback ports (plain MQTT and
// WebSockets), started as a child process and killed with this object. Passwords are generated
// into a fresh temporary folder (never on a command line) and removed with it.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string>

namespace hs::mr {

/// Polls `done` every 10 ms for up to `seconds`; true when it became true.
bool poll_until(const std::function<bool()>& done, double seconds);
/// A TCP port on 127.0.0.1 that was free a moment ago.
int free_loopback_port();
/// True when something accepts TCP connections on 127.0.0.1:`port`.
bool port_accepts(int port);

class LocalBroker {
 public:
  /// `config_dir`: the repository's config/mqtt (template, ACL, make_passwords.sh, and
  /// run_broker.sh, which fills the template); `mosquitto`: the broker executable. Starts it;
  /// throws std::runtime_error with the broker's log when it does not. With `tls`, a third listener
  /// speaks MQTT over TLS with a certificate of a private CA made by config_dir/make_certs.sh
  /// (tls_port(), ca_file()).
  LocalBroker(const std::filesystem::path& config_dir, std::filesystem::path mosquitto = "/usr/sbin/mosquitto",
              bool tls = false);
  ~LocalBroker();
  LocalBroker(const LocalBroker&) = delete;
  LocalBroker& operator=(const LocalBroker&) = delete;

  /// Starts the broker again after stop() (same ports and passwords).
  void start();
  /// SIGTERM, then SIGKILL after 10 s. Idempotent.
  void stop();

  int port() const { return port_; }
  int ws_port() const { return ws_port_; }
  std::string uri() const { return "tcp://127.0.0.1:" + std::to_string(port_); }
  std::string ws_uri() const { return "ws://127.0.0.1:" + std::to_string(ws_port_); }
  /// The TLS listener's port (0 without TLS) and the CA certificate that signed the broker's.
  int tls_port() const { return tls_port_; }
  std::filesystem::path ca_file() const { return dir_ / "certs" / "ca.crt"; }
  /// The generated password of a user of config/mqtt/acl, and the file holding it.
  std::string password(const std::string& user) const;
  std::filesystem::path password_file(const std::string& user) const { return dir_ / (user + ".pass"); }
  /// Everything the broker wrote to stderr so far.
  std::string log() const;
  /// The temporary folder (config, passwords, log); removed by the destructor.
  const std::filesystem::path& dir() const { return dir_; }

 private:
  bool exited();

  std::filesystem::path dir_, mosquitto_;
  int port_ = 0, ws_port_ = 0, tls_port_ = 0;
  pid_t pid_ = -1;
};

}  // namespace hs::mr
