// serve: the simulator session streamed headless over MQTT (docs/mr_protocol.md). The session runs
// on its own thread (LiveSession) at wall-clock pace; the bridge (hs_mr) streams its Scenes on its
// own thread; this loop only hands over Scenes, applies validated parameter edits and operator
// commands between ticks, and restarts the scenario (next seed) when it ends.
#include "commands.hpp"
#include "live_session.hpp"

#include "hs/mr/anchor.hpp"
#include "hs/mr/bridge.hpp"
#include "hs/mr/http_server.hpp"
#include "hs/mr/settings.hpp"
#include "hs/mr/topics.hpp"
#include "hs/sim/scenario.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

namespace hs::app {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

OperatorInput to_operator_input(mr::CommandKind kind) {
  OperatorInput op;
  switch (kind) {
    case mr::CommandKind::kStart: op.start = true; break;
    case mr::CommandKind::kEmergencyStop: op.emergency_stop = true; break;
    case mr::CommandKind::kRelease: op.release = true; break;
  }
  return op;
}

}  // namespace

int serve(const Context& ctx, const ServeArgs& args) {
  mr::MqttSettings settings = mr::load_mqtt_settings(ctx.resolve(args.mqtt_config));
  mr::apply_mqtt_url(settings, args.mqtt_url);
  if (args.http_port) settings.http.port = *args.http_port;
  const mr::TopicTree topics(args.site, args.robot_id);
  const RobotModel model = load_robot(ctx);
  const Scenario scenario = load_scenario(ctx.resolve(args.scenario));
  std::uint64_t seed = args.seed ? *args.seed : static_cast<std::uint64_t>(scenario.seed);

  Params params = ctx.params;
  int revision = 0;
  mr::MqttBridge bridge(settings, topics, ctx.registry);

  // the large things over HTTP, their URLs in the retained description
  std::unique_ptr<mr::HttpServer> http;
  std::string table_url;
  mr::RobotDescription description;
  description.robot = args.robot_id;
  description.joints = model.variable_names();
  if (settings.http.enabled) {
    http = std::make_unique<mr::HttpServer>(settings.http.bind, settings.http.port);
    const std::string host = settings.http.public_host.empty() ? settings.host : settings.http.public_host;
    description = mr::serve_robot_assets(*http, ctx.resolve(params.model.urdf), host, args.robot_id, model.variable_names());
    table_url = "http://" + host + ":" + std::to_string(http->port()) + "/params.json";
    http->set_document("/params.json", mr::encode_params_table(ctx.registry, params, revision), "application/json");
    std::printf("serve: robot assets and parameter table on http://%s:%d/ (%zu files)\n", host.c_str(), http->port(),
                description.asset_count);
    // the reference headset client (docs/web_client.md) from the same server
    if (!settings.http.web_client.empty()) {
      try {
        const std::size_t files = mr::serve_web_client(*http, ctx.resolve(settings.http.web_client));
        const std::string ws = settings.http.ws_url.empty() ? "ws://" + host + ":9001" : settings.http.ws_url;
        std::printf("serve: web client (%zu files), open http://%s:%d/client/?broker=%s&site=%s&robot=%s&view=operator\n"
                    "       (add &user=NAME&pass=PASSWORD for the broker's ACL; view=participant for the participant's overlay)\n",
                    files, host.c_str(), http->port(), ws.c_str(), args.site.c_str(), args.robot_id.c_str());
      } catch (const InputError& e) {
        spdlog::warn("serve: the web client is not served: {}", e.what());
      }
    }
  }
  bridge.set_source("sim:" + scenario.name);
  bridge.set_description(description);
  // the anchor: a stored one (anchor detect / set) if named, else the hand-entered one of the config
  mr::Anchor anchor = mr::manual_anchor(settings);
  const std::filesystem::path anchor_file =
      !args.anchor_file.empty() ? args.anchor_file
                                : settings.anchor.file.empty() ? std::filesystem::path() : ctx.resolve(settings.anchor.file);
  if (!anchor_file.empty()) {
    anchor = mr::to_anchor(mr::load_anchor_file(anchor_file));
    std::printf("serve: anchor (%s) from %s\n", std::string(mr::kAnchorSourceNames[static_cast<int>(anchor.source)]).c_str(),
                anchor_file.string().c_str());
  }
  bridge.set_anchor(anchor);
  bridge.set_params(params, revision, 0, table_url);
  bridge.start();

  LiveSession live(model, params, scenario, seed, ctx.resolve(params.motion.bt.directory));
  std::printf("serve: scenario %s (seed %llu) streaming to %s on %s/ (Ctrl-C stops)\n", scenario.name.c_str(),
              static_cast<unsigned long long>(seed), settings.server_uri().c_str(), topics.root().c_str());
  std::fflush(stdout);

  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto next_report = start + std::chrono::seconds(5);
  ScenePtr last;
  bool restarting = false, ever_connected = false;
  long edits_applied = 0, commands = 0, poses = 0, faces = 0;
  std::string participant;  // the headset last taken as the participant's
  while (!g_stop) {
    const auto now = Clock::now();
    if (args.duration && std::chrono::duration<double>(now - start).count() >= *args.duration) break;
    ever_connected |= bridge.connected();

    // the latest Scene to the bridge (a pointer swap)
    ScenePtr scene = live.scene();
    if (scene && scene != last) {
      bridge.offer(scene);
      last = scene;
    }
    // validated edits: applied between ticks with a new revision
    for (const mr::ParamEdit& edit : bridge.take_param_edits()) {
      Params edited = params;
      try {
        for (const auto& [name, value] : edit.values) ctx.registry.set(edited, name, value, {topics.params_set()});
      } catch (const InputError& e) {
        spdlog::warn("mqtt: rejected {}: {}", topics.params_set(), e.what());
        continue;
      }
      params = edited;
      revision = live.set_params(params);
      ++edits_applied;
      spdlog::info("mqtt: parameter edit '{}' ({} values) becomes revision {}", edit.id, edit.values.size(), revision);
      if (http) http->set_document("/params.json", mr::encode_params_table(ctx.registry, params, revision), "application/json");
      bridge.set_params(params, revision, scene ? scene->time : 0, table_url);
    }
    for (const mr::OperatorCommand& c : bridge.take_commands()) {
      live.press(to_operator_input(c.kind));
      ++commands;
      spdlog::info("mqtt: operator command '{}' ({})", mr::kCommandNames[static_cast<int>(c.kind)], c.id);
    }
    // headset poses: the participant's (the headset at the tracked person) is the face the robot
    // looks at; an experimenter's elsewhere in the room is only counted
    for (const mr::HeadsetPose& pose : bridge.take_headset_poses()) {
      ++poses;
      if (!scene) continue;
      if (const auto face = mr::participant_face(pose, *scene, settings.participant_distance, scene->time)) {
        live.add_face(*face);
        ++faces;
        if (participant != pose.headset) {
          participant = pose.headset;
          spdlog::info("mqtt: headset '{}' is at the tracked person: its pose is the person's face", pose.headset);
        }
      }
    }

    // the scenario ended: the next seed
    if (scene && !restarting && scene->time >= scenario.duration - 1e-6) {
      live.restart(scenario, ++seed);
      restarting = true;
      spdlog::info("serve: scenario ended at {:.2f} s; again with seed {}", scene->time, seed);
    } else if (restarting && scene && scene->time < scenario.duration - 1.0) {
      restarting = false;
    }
    if (now >= next_report) {
      next_report += std::chrono::seconds(5);
      const mr::BridgeStats s = bridge.stats();
      std::printf("serve: t %.1f s, %s, %ld state, %ld overlay, %ld clouds (%ld chunks), %.1f kB/s, %ld dropped, "
                  "%ld received (%ld rejected)\n",
                  scene ? scene->time : 0.0, s.connected ? "connected" : "NOT CONNECTED", s.state_sent, s.overlay_sent,
                  s.clouds_sent, s.chunks_sent, s.bytes_sent / 1000.0 / std::chrono::duration<double>(now - start).count(),
                  s.dropped, s.received, s.rejected);
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  bridge.stop();
  const mr::BridgeStats s = bridge.stats();
  std::printf("serve: done: %ld state, %ld overlay, %ld clouds, %ld retained messages sent; %ld connects; "
              "%ld parameter edits, %ld commands, %ld headset poses received (%ld as the participant's face); %ld rejected\n",
              s.state_sent, s.overlay_sent, s.clouds_sent, s.retained_sent, s.connects, edits_applied, commands, poses,
              faces, s.rejected);
  if (!ever_connected) {
    std::fprintf(stderr, "error: never connected to the broker at %s\n", settings.server_uri().c_str());
    return kFailed;
  }
  return kOk;
}

}  // namespace hs::app
