// serve: the simulator session streamed headless over MQTT (docs/mr_protocol.md). The session runs
// on its own thread (LiveSession) at wall-clock pace; the Stream (stream.hpp) hands its Scenes to
// the bridge and the network's edits, commands and headset to it; this loop also restarts the
// scenario (next seed) when it ends. With --recording it streams a recording replayed into the
// stack, looped.
#include "commands.hpp"
#include "live_session.hpp"
#include "stream.hpp"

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

}  // namespace

int serve(const Context& ctx, const ServeArgs& args) {
  const RobotModel model = load_robot(ctx);
  const bool replaying = !args.recording.empty();
  const Scenario scenario = replaying || args.robot ? Scenario{} : load_scenario(ctx.resolve(args.scenario));
  std::uint64_t seed = args.seed ? *args.seed : static_cast<std::uint64_t>(scenario.seed);
  ChosenSource chosen = choose_source(ctx, model, scenario, seed, args.recording, args.robot);
  const std::string label = chosen.label;
  // the session first: the stream reads it until it is stopped (destroyed first)
  LiveSession live(model, ctx.params, std::move(chosen.source), ctx.resolve(ctx.params.motion.bt.directory));
  live.set_loop(replaying);  // a recording plays again from its start when it ends
  Stream stream(ctx, model,
                {.mqtt_url = args.mqtt_url,
                 .mqtt_config = args.mqtt_config,
                 .site = args.site,
                 .robot_id = args.robot_id,
                 .http_port = args.http_port,
                 .anchor_file = args.anchor_file},
                live.initial_params(), label);
  stream.start(live);
  if (args.robot)
    std::printf("serve: the live robot streaming to %s on %s/ (Ctrl-C stops)\n", stream.settings().server_uri().c_str(),
                stream.topics().root().c_str());
  else if (replaying)
    std::printf("serve: recording %s (%.1f s, looped) streaming to %s on %s/ (Ctrl-C stops)\n",
                args.recording.string().c_str(), live.replay_span().second, stream.settings().server_uri().c_str(),
                stream.topics().root().c_str());
  else
    std::printf("serve: scenario %s (seed %llu) streaming to %s on %s/ (Ctrl-C stops)\n", scenario.name.c_str(),
                static_cast<unsigned long long>(seed), stream.settings().server_uri().c_str(), stream.topics().root().c_str());
  std::fflush(stdout);

  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto next_report = start + std::chrono::seconds(5);
  bool restarting = false, ever_connected = false;
  while (!g_stop) {
    const auto now = Clock::now();
    if (args.duration && std::chrono::duration<double>(now - start).count() >= *args.duration) break;
    ever_connected |= stream.connected();
    stream.step(live);

    // the scenario ended: the next seed
    const ScenePtr scene = live.scene();
    if (!replaying && !args.robot && scene && !restarting && scene->time >= scenario.duration - 1e-6) {
      live.restart(scenario, ++seed);
      restarting = true;
      spdlog::info("serve: scenario ended at {:.2f} s; again with seed {}", scene->time, seed);
    } else if (restarting && scene && scene->time < scenario.duration - 1.0) {
      restarting = false;
    }
    if (now >= next_report) {
      next_report += std::chrono::seconds(5);
      std::printf("serve: %s\n", stream.report(std::chrono::duration<double>(now - start).count()).c_str());
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  stream.stop();
  std::printf("serve: done: %s\n", stream.summary().c_str());
  if (!ever_connected) {
    std::fprintf(stderr, "error: never connected to the broker at %s\n", stream.settings().server_uri().c_str());
    return kFailed;
  }
  return kOk;
}

}  // namespace hs::app
