// The studio's stream to headsets and tools (docs/mr_protocol.md), shared by `serve` and the GUI:
// the MQTT bridge (hs_mr, its own thread), the HTTP server for the robot's assets, the parameter
// table and the reference web client, and the anchor. The app's loop calls step() often (every
// few milliseconds or every frame) to apply validated parameter edits and operator commands between
// the session's ticks and to give the session the participant's headset as the person's face; a
// feeder thread of its own hands the session's newest Scene to the bridge every 5 ms (a pointer
// swap), so the stream keeps its rates however slowly the GUI draws. Nothing here blocks the loop.
#pragma once

#include "commands.hpp"
#include "live_session.hpp"

#include "hs/mr/bridge.hpp"
#include "hs/mr/http_server.hpp"
#include "hs/mr/settings.hpp"
#include "hs/mr/topics.hpp"

#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>

namespace hs::app {

struct StreamOptions {
  std::string mqtt_url;  ///< mqtt://HOST:PORT (mqtts:// for TLS); empty: the config's host and port
  std::filesystem::path mqtt_config = "config/mqtt/client.yaml";
  std::string site = "lab", robot_id = "floka";
  std::optional<int> http_port;       ///< overrides http.port of the config (0: any free port)
  std::filesystem::path anchor_file;  ///< a stored anchor (overrides anchor.file of the config)
  std::string who = "serve";          ///< the prefix of the lines it prints
};

class Stream {
 public:
  /// Reads the connection settings; throws InputError naming the file or option at fault.
  Stream(const Context& ctx, const RobotModel& model, const StreamOptions& options, const Params& params,
         const std::string& source);
  ~Stream();
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;

  /// Connects (in the background) and begins to publish `live`'s Scenes (it must outlive the stream
  /// or stop()).
  void start(LiveSession& live);
  void stop();
  /// One pass of the app's loop. Returns the parameters when an operator's edit came in and was
  /// passed to the session (the caller's copy, e.g. the GUI's panel, follows them).
  std::optional<Params> step(LiveSession& live);
  /// A local edit (the GUI's panel) reached the session as `revision`: republished retained.
  void local_edit(const Params& params, int revision);
  /// The source name in the retained status (after a restart with another scenario).
  void set_source(const std::string& source) { bridge_.set_source(source); }

  bool connected() const { return bridge_.connected(); }
  const mr::MqttSettings& settings() const { return settings_; }
  const mr::TopicTree& topics() const { return topics_; }
  mr::BridgeStats stats() const { return bridge_.stats(); }
  /// The periodic status line and the final summary (without the prefix).
  std::string report(double elapsed_s) const;
  std::string summary() const;
  /// Parameter edits, commands, headset poses received, and those taken as the participant's face.
  long edits() const { return edits_; }
  long commands() const { return commands_; }
  long poses() const { return poses_; }
  long faces() const { return faces_; }

 private:
  const Context& ctx_;
  StreamOptions options_;
  mr::MqttSettings settings_;
  mr::TopicTree topics_;
  mr::MqttBridge bridge_;
  std::unique_ptr<mr::HttpServer> http_;
  std::string table_url_;
  Params params_;
  int revision_ = 0;
  std::thread feeder_;
  std::atomic<bool> feeding_{false};
  std::atomic<double> last_time_{0.0};  ///< of the newest Scene handed over
  std::string participant_;  ///< the headset last taken as the participant's
  long edits_ = 0, commands_ = 0, poses_ = 0, faces_ = 0;
};

}  // namespace hs::app
