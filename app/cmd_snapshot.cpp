#include "commands.hpp"
#include "progress.hpp"
#include "session.hpp"

#include "hs/viz/gl_context.hpp"
#include "hs/viz/renderer.hpp"

#include <cstdio>
#include <regex>

namespace hs::app {

std::optional<std::pair<int, int>> parse_size(const std::string& text) {
  static const std::regex kSize(R"((\d{1,5})x(\d{1,5}))");
  std::smatch m;
  if (!std::regex_match(text, m, kSize)) return std::nullopt;
  const int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 16 || h < 16 || w > 8192 || h > 8192) return std::nullopt;
  return std::pair{w, h};
}

int snapshot(const Context& ctx, const SnapshotArgs& args) {
  const auto preset = viz::parse_camera_preset(args.camera);
  if (!preset) {
    std::fprintf(stderr, "error: --camera: unknown preset '%s' (expected operator, participant, top, side, robot-eye)\n",
                 args.camera.c_str());
    return kBadInput;
  }
  const auto size = parse_size(args.size);
  if (!size) {
    std::fprintf(stderr, "error: --size: '%s' is not WIDTHxHEIGHT with 16..8192 pixels per side (e.g. 1280x720)\n",
                 args.size.c_str());
    return kBadInput;
  }
  const RobotModel model = load_robot(ctx);
  std::optional<Session> replay;
  if (!args.recording.empty()) {
    // a recording: replayed into the stack up to the time (the stack has state: from its start)
    const auto recording = open_recording(ctx, model, args.recording);
    if (!(args.time >= 0.0) || args.time > recording->end()) {
      std::fprintf(stderr, "error: --time: %g s is outside the recording %s (0 to %.3f s)\n", args.time,
                   args.recording.string().c_str(), recording->end());
      return kBadInput;
    }
    replay.emplace(model, ctx.params, RecordedSource{recording, {}, {}}, ctx.resolve(ctx.params.motion.bt.directory));
  } else {
    const Scenario scenario = load_scenario(ctx.resolve(args.scenario));
    if (!(args.time >= 0.0) || args.time > scenario.duration) {
      std::fprintf(stderr, "error: --time: %g s is outside the scenario (0 to %g s)\n", args.time, scenario.duration);
      return kBadInput;
    }
    replay.emplace(model, ctx.params, scenario, args.seed ? *args.seed : static_cast<std::uint64_t>(scenario.seed),
                   ctx.resolve(ctx.params.motion.bt.directory));
  }
  Session& session = *replay;
  Progress progress("snapshot", args.time);
  while (session.now() + 1e-9 < args.time && !session.finished()) {
    session.tick();
    progress.update(session.now());
  }
  progress.finish();
  const Scene scene = session.scene();

  viz::OffscreenContext gl(size->first, size->second);
  viz::Renderer renderer(model, ctx.params.model.frames, gl.proc_address());
  viz::Orbit orbit;
  const viz::CameraView view = viz::preset_view(*preset, scene, orbit, renderer.robot_eye(scene));
  viz::RenderOptions options;
  const viz::Image image = renderer.render_image(scene, view, size->first, size->second, options);
  viz::write_png(args.out, image);
  std::printf("wrote %s (%dx%d, %s view at t = %.2f s; %ld cloud points; %s)\n", args.out.string().c_str(),
              size->first, size->second, args.camera.c_str(), scene.time, renderer.stats().points,
              renderer.gl_description().c_str());
  return kOk;
}

}  // namespace hs::app
