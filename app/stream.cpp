#include "stream.hpp"

#include "hs/mr/anchor.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>

namespace hs::app {

namespace {

OperatorInput to_operator_input(mr::CommandKind kind) {
  OperatorInput op;
  switch (kind) {
    case mr::CommandKind::kStart: op.start = true; break;
    case mr::CommandKind::kEmergencyStop: op.emergency_stop = true; break;
    case mr::CommandKind::kRelease: op.release = true; break;
  }
  return op;
}

mr::MqttSettings load_settings(const Context& ctx, const StreamOptions& o) {
  mr::MqttSettings s = mr::load_mqtt_settings(ctx.resolve(o.mqtt_config));
  if (!o.mqtt_url.empty()) mr::apply_mqtt_url(s, o.mqtt_url);
  if (o.http_port) s.http.port = *o.http_port;
  return s;
}

}  // namespace

Stream::Stream(const Context& ctx, const RobotModel& model, const StreamOptions& options, const Params& params,
               const std::string& source)
    : ctx_(ctx),
      options_(options),
      settings_(load_settings(ctx, options)),
      topics_(options.site, options.robot_id),
      bridge_(settings_, topics_, ctx.registry),
      params_(params) {
  const char* who = options_.who.c_str();
  // the large things over HTTP, their URLs in the retained description
  mr::RobotDescription description;
  description.robot = options_.robot_id;
  description.joints = model.variable_names();
  if (settings_.http.enabled) {
    http_ = std::make_unique<mr::HttpServer>(settings_.http.bind, settings_.http.port);
    const std::string host = settings_.http.public_host.empty() ? settings_.host : settings_.http.public_host;
    description = mr::serve_robot_assets(*http_, ctx.resolve(params.model.urdf), host, options_.robot_id, model.variable_names());
    table_url_ = "http://" + host + ":" + std::to_string(http_->port()) + "/params.json";
    std::printf("%s: robot assets and parameter table on http://%s:%d/ (%zu files)\n", who, host.c_str(), http_->port(),
                description.asset_count);
    // the reference headset client (docs/web_client.md) from the same server
    if (!settings_.http.web_client.empty()) {
      try {
        const std::size_t files = mr::serve_web_client(*http_, ctx.resolve(settings_.http.web_client));
        const std::string ws = settings_.http.ws_url.empty() ? "ws://" + host + ":9001" : settings_.http.ws_url;
        std::printf("%s: web client (%zu files), open http://%s:%d/client/?broker=%s&site=%s&robot=%s&view=operator\n"
                    "       (add &user=NAME&pass=PASSWORD for the broker's ACL; view=participant for the participant's overlay)\n",
                    who, files, host.c_str(), http_->port(), ws.c_str(), options_.site.c_str(), options_.robot_id.c_str());
      } catch (const InputError& e) {
        spdlog::warn("{}: the web client is not served: {}", who, e.what());
      }
    }
  }
  bridge_.set_source(source);
  bridge_.set_description(description);
  // the anchor: a stored one (anchor detect / set) if named, else the hand-entered one of the config
  mr::Anchor anchor = mr::manual_anchor(settings_);
  const std::filesystem::path anchor_file = !options_.anchor_file.empty() ? options_.anchor_file
                                            : settings_.anchor.file.empty() ? std::filesystem::path()
                                                                            : ctx.resolve(settings_.anchor.file);
  if (!anchor_file.empty()) {
    anchor = mr::to_anchor(mr::load_anchor_file(anchor_file));
    std::printf("%s: anchor (%s) from %s\n", who, std::string(mr::kAnchorSourceNames[static_cast<int>(anchor.source)]).c_str(),
                anchor_file.string().c_str());
  }
  bridge_.set_anchor(anchor);
  local_edit(params_, revision_);  // the parameter table and the retained parameter state
}

Stream::~Stream() { stop(); }

void Stream::start(LiveSession& live) {
  if (feeding_) return;
  bridge_.start();
  feeding_ = true;
  feeder_ = std::thread([this, &live] {
    ScenePtr last;
    while (feeding_) {
      const ScenePtr scene = live.scene();
      if (scene && scene != last) {
        bridge_.offer(scene);
        last_time_ = scene->time;
        last = scene;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
}

void Stream::stop() {
  feeding_ = false;
  if (feeder_.joinable()) feeder_.join();
  bridge_.stop();
}

void Stream::local_edit(const Params& params, int revision) {
  params_ = params;
  revision_ = revision;
  if (http_) http_->set_document("/params.json", mr::encode_params_table(ctx_.registry, params_, revision_), "application/json");
  bridge_.set_params(params_, revision_, last_time_, table_url_);
}

std::optional<Params> Stream::step(LiveSession& live) {
  const ScenePtr scene = live.scene();
  // validated edits: applied between ticks with a new revision
  std::optional<Params> edited_out;
  for (const mr::ParamEdit& edit : bridge_.take_param_edits()) {
    Params edited = params_;
    try {
      for (const auto& [name, value] : edit.values) ctx_.registry.set(edited, name, value, {topics_.params_set()});
    } catch (const InputError& e) {
      spdlog::warn("mqtt: rejected {}: {}", topics_.params_set(), e.what());
      continue;
    }
    const int revision = live.set_params(edited);
    local_edit(edited, revision);
    edited_out = edited;
    ++edits_;
    spdlog::info("mqtt: parameter edit '{}' ({} values) becomes revision {}", edit.id, edit.values.size(), revision);
  }
  for (const mr::OperatorCommand& c : bridge_.take_commands()) {
    live.press(to_operator_input(c.kind));
    ++commands_;
    spdlog::info("mqtt: operator command '{}' ({})", mr::kCommandNames[static_cast<int>(c.kind)], c.id);
  }
  // headset poses: the participant's (the headset at the tracked person) is the face the robot
  // looks at; an experimenter's elsewhere in the room is only counted
  for (const mr::HeadsetPose& pose : bridge_.take_headset_poses()) {
    ++poses_;
    if (!scene) continue;
    if (const auto face = mr::participant_face(pose, *scene, settings_.participant_distance, scene->time)) {
      live.add_face(*face);
      ++faces_;
      if (participant_ != pose.headset) {
        participant_ = pose.headset;
        spdlog::info("mqtt: headset '{}' is at the tracked person: its pose is the person's face", pose.headset);
      }
    }
  }
  return edited_out;
}

std::string Stream::report(double elapsed_s) const {
  const mr::BridgeStats s = bridge_.stats();
  char line[400];
  std::snprintf(line, sizeof line,
                "t %.1f s, %s, %ld state, %ld overlay, %ld clouds (%ld chunks), %.1f kB/s, %ld dropped, %ld received (%ld rejected)",
                last_time_.load(), s.connected ? "connected" : "NOT CONNECTED", s.state_sent, s.overlay_sent,
                s.clouds_sent, s.chunks_sent, s.bytes_sent / 1000.0 / std::max(1e-3, elapsed_s), s.dropped, s.received,
                s.rejected);
  return line;
}

std::string Stream::summary() const {
  const mr::BridgeStats s = bridge_.stats();
  char line[400];
  std::snprintf(line, sizeof line,
                "%ld state, %ld overlay, %ld clouds, %ld retained messages sent; %ld connects; %ld parameter edits, "
                "%ld commands, %ld headset poses received (%ld as the participant's face); %ld rejected",
                s.state_sent, s.overlay_sent, s.clouds_sent, s.retained_sent, s.connects, edits_, commands_, poses_,
                faces_, s.rejected);
  return line;
}

}  // namespace hs::app
