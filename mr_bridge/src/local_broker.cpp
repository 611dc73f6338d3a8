#include "hs/mr/local_broker.hpp"

#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace hs::mr {

namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

sockaddr_in loopback(int port) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  return addr;
}

}  // namespace

bool poll_until(const std::function<bool()>& done, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr = loopback(0);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

bool port_accepts(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr = loopback(port);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return ok;
}

LocalBroker::LocalBroker(const std::filesystem::path& config_dir, std::filesystem::path mosquitto, bool tls)
    : mosquitto_(std::move(mosquitto)) {
  char tmpl[] = "/tmp/hs_mr_broker_XXXXXX";
  if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot create a temporary folder for the broker");
  dir_ = tmpl;
  const std::string script = (config_dir / "make_passwords.sh").string() + " " + dir_.string() + " >/dev/null";
  if (std::system(script.c_str()) != 0) throw std::runtime_error("make_passwords.sh failed");
  port_ = free_loopback_port();
  ws_port_ = free_loopback_port();
  // the configuration from the repository's template, filled by run_broker.sh (its one filler)
  std::string fill = (config_dir / "run_broker.sh").string() + " --config-only --mqtt-port " + std::to_string(port_) +
                     " --ws-port " + std::to_string(ws_port_) + " --dir " + dir_.string();
  if (tls) {
    tls_port_ = free_loopback_port();
    fill += " --tls-port " + std::to_string(tls_port_) + " --certs " + (dir_ / "certs").string();
  }
  fill += " >/dev/null";
  if (std::system(fill.c_str()) != 0)
    throw std::runtime_error(std::string("run_broker.sh --config-only failed") +
                             (tls ? " (is openssl installed?)" : ""));
  start();
}

LocalBroker::~LocalBroker() {
  stop();
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void LocalBroker::start() {
  if (pid_ > 0) return;
  const std::string conf = (dir_ / "mosquitto.conf").string(), log_file = (dir_ / "broker.log").string();
  std::fflush(nullptr);  // the child must not write our buffered output again
  pid_ = ::fork();
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlives a crashed parent
    if (!std::freopen(log_file.c_str(), "a", stderr) || !std::freopen("/dev/null", "w", stdout)) std::_Exit(126);
    ::execl(mosquitto_.c_str(), "mosquitto", "-c", conf.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // the port may still be held for a moment after a restart: poll, and fail with the log
  const bool up = poll_until([&] {
                    return (port_accepts(port_) && port_accepts(ws_port_) && (tls_port_ == 0 || port_accepts(tls_port_))) ||
                           exited();
                  },
                  30) &&
                  !exited();
  if (!up) throw std::runtime_error("mosquitto (" + mosquitto_.string() + ") did not start: " + log());
}

void LocalBroker::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  if (!poll_until([&] { return exited(); }, 10)) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  pid_ = -1;
}

std::string LocalBroker::password(const std::string& user) const {
  std::string pw = read_all(password_file(user));
  while (!pw.empty() && pw.back() == '\n') pw.pop_back();
  return pw;
}

std::string LocalBroker::log() const { return read_all(dir_ / "broker.log"); }

bool LocalBroker::exited() {
  if (pid_ <= 0) return true;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    pid_ = -1;
    return true;
  }
  return false;
}

}  // namespace hs::mr
