#include "hs/mr/settings.hpp"

#include "hs/common/error.hpp"
#include "hs/params/yaml.hpp"

#include <cstdlib>
#include <fstream>

namespace hs::mr {

std::string MqttSettings::password() const {
  if (!password_env.empty()) {
    const char* value = std::getenv(password_env.c_str());
    if (value && *value) return value;
    if (password_file.empty())
      throw InputError({"environment " + password_env}, "the MQTT password variable is not set or empty");
  }
  if (password_file.empty()) return {};
  std::string path = password_file;
  if (path.starts_with("~/")) {
    const char* home = std::getenv("HOME");
    if (!home) throw InputError({password_file}, "'~' in the password file but HOME is not set");
    path = std::string(home) + path.substr(1);
  }
  std::ifstream in(path);
  if (!in) throw InputError({path}, "cannot read the MQTT password file (run config/mqtt/make_passwords.sh)");
  std::string line;
  std::getline(in, line);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  if (line.empty()) throw InputError({path, 1}, "the MQTT password file is empty");
  return line;
}

std::string MqttSettings::server_uri() const {
  return std::string(tls.enabled ? "ssl://" : "tcp://") + host + ":" + std::to_string(port);
}

MqttSettings load_mqtt_settings(const std::filesystem::path& file) {
  const MqttSettingsSchema schema;
  return load_yaml_file(file, schema, MqttSettings{}, "mqtt setting");
}

void apply_mqtt_url(MqttSettings& s, const std::string& url, const std::string& option) {
  auto fail = [&](const std::string& what) -> void {
    throw InputError({option}, "'" + url + "': " + what + " (expected mqtt://HOST:PORT or mqtts://HOST:PORT)");
  };
  std::string rest;
  bool tls = false;
  if (url.starts_with("mqtt://")) rest = url.substr(7);
  else if (url.starts_with("mqtts://")) rest = url.substr(8), tls = true;
  else fail("unknown scheme");
  if (!rest.empty() && rest.back() == '/') rest.pop_back();
  const auto colon = rest.rfind(':');
  std::string host = rest;
  int port = tls ? 8883 : 1883;
  if (colon != std::string::npos) {
    host = rest.substr(0, colon);
    const std::string p = rest.substr(colon + 1);
    if (p.empty() || p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos) fail("bad port");
    port = std::stoi(p);
    if (port < 1 || port > 65535) fail("port out of range");
  }
  if (host.empty() || host.find_first_of("/@ ") != std::string::npos) fail("bad host");
  s.host = host;
  s.port = port;
  s.tls.enabled = tls;
}

Anchor manual_anchor(const MqttSettings& s) {
  Anchor a;
  if (!s.anchor.manual) return a;
  a.source = Anchor::Source::kManual;
  a.world_in_headset = make_pose(s.anchor.position, s.anchor.rpy);
  return a;
}

}  // namespace hs::mr
