#include "commands.hpp"
#include "progress.hpp"
#include "session.hpp"

#include "hs/model/robot_model.hpp"
#include "hs/sim/world.hpp"
#include "hs/viz/image.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace hs::app {

RobotModel load_robot(const Context& ctx) {
  std::vector<std::string> warnings;
  RobotModel model = RobotModel::load_file(ctx.resolve(ctx.params.model.urdf), &warnings);
  for (const auto& w : warnings) spdlog::warn("{}", w);
  return model;
}

namespace {

// The last depth frame, false-coloured by what each pixel shows and shaded by depth.
void write_depth_png(const SimWorld& world, const std::filesystem::path& file) {
  const DepthFrameTruth& f = world.last_frame_labels();
  const int w = world.camera().width(), h = world.camera().height();
  static const std::uint8_t kColours[][3] = {{0, 0, 0},      {90, 90, 96},  {214, 168, 140}, {196, 110, 80},
                                             {40, 220, 60},  {40, 90, 240}, {170, 180, 220}, {250, 220, 40}};
  viz::Image img(w, h, 0x000000ffu);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + static_cast<std::size_t>(u);
      if (f.labels.empty() || !std::isfinite(f.true_depth[i])) continue;
      const double shade = std::clamp(1.15 - f.true_depth[i] / 4.5, 0.25, 1.0);
      const auto* c = kColours[static_cast<int>(f.labels[i])];
      for (int k = 0; k < 3; ++k) img.pixel(u, v)[k] = static_cast<std::uint8_t>(c[k] * shade);
    }
  viz::write_png(file, img);
}

}  // namespace

int sim(const Context& ctx, const SimArgs& args) {
  const RobotModel model = load_robot(ctx);
  Scenario scenario = load_scenario(ctx.resolve(args.scenario));
  if (args.duration) scenario.duration = *args.duration;
  const std::uint64_t seed = args.seed ? *args.seed : static_cast<std::uint64_t>(scenario.seed);
  Session session(model, ctx.params, scenario, seed, ctx.resolve(ctx.params.motion.bt.directory));
  const SimWorld& world = session.world();
  if (!args.record.empty()) session.start_recording(args.record);

  std::printf("scenario   %s (task %d): %s\n", scenario.name.c_str(), scenario.task, scenario.description.c_str());
  const HumanTruth& h = world.human().truth();
  std::printf("person     %s, %s hand, %s, transfer '%s'%s, seed %llu\n",
              std::string(kPersonaNames[static_cast<int>(h.persona)]).c_str(), std::string(to_string(h.hand)).c_str(),
              world.human().is_giver() ? "gives" : "takes",
              std::string(kTransferStyleNames[static_cast<int>(h.style)]).c_str(),
              h.tests_robot ? " (tests the robot)" : "", static_cast<unsigned long long>(seed));

  long joints = 0, wrenches = 0, clouds = 0, skeletons = 0, faces = 0, people = 0;
  double points = 0;
  Progress progress("sim", scenario.duration);
  const auto start = std::chrono::steady_clock::now();
  while (!world.finished()) {
    const SensorBatch& b = session.tick();
    joints += static_cast<long>(b.joints.size());
    wrenches += static_cast<long>(b.wrenches.size());
    skeletons += static_cast<long>(b.skeletons.size());
    faces += static_cast<long>(b.faces.size());
    people += static_cast<long>(b.people.size());
    for (const auto& c : b.clouds) {
      ++clouds;
      for (const auto& p : c->points) points += std::isfinite(p.z()) ? 1 : 0;
    }
    progress.update(world.now());
  }
  const auto recorded = session.stop_recording();
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf("\nTIMELINE\n");
  // the simulator's events and the robot's phase transitions, in time order
  std::vector<std::pair<Seconds, std::string>> timeline;
  for (const auto& e : world.events()) timeline.emplace_back(e.t, e.what);
  for (const auto& t : session.stack().behavior().transitions())
    timeline.emplace_back(t.t, "robot: " + std::string(to_string(t.from)) + " -> " + std::string(to_string(t.to)) + " (" +
                                   std::string(to_string(t.cause)) + (t.detail.empty() ? "" : ": " + t.detail) + ")");
  std::stable_sort(timeline.begin(), timeline.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [t, what] : timeline) std::printf("  %7.3f s  %s\n", t, what.c_str());
  std::printf("\nPERSON     stopped at %.2f m (t %.2f s); reach %.2f..%.2f s, planned OTP (%.3f, %.3f, %.3f) m\n",
              h.stop_distance, h.stop_time, h.reach_start, h.reach_end, h.planned_otp.x(), h.planned_otp.y(),
              h.planned_otp.z());
  std::printf("OBJECT     %s at (%.3f, %.3f, %.3f) m%s\n",
              std::string(kObjectHolderNames[static_cast<int>(world.object().holder)]).c_str(),
              world.object().pose.translation().x(), world.object().pose.translation().y(),
              world.object().pose.translation().z(), world.drop_time() ? "  DROPPED" : "");
  std::printf("SENSORS    %ld joint states, %ld wrenches, %ld clouds (%.0f valid points each), %ld skeletons, "
              "%ld faces, %ld person tracks\n",
              joints, wrenches, clouds, clouds ? points / clouds : 0.0, skeletons, faces, people);
  if (!args.depth_png.empty()) {
    write_depth_png(world, args.depth_png);
    std::printf("DEPTH      last camera frame written to %s\n", args.depth_png.c_str());
  }
  if (recorded)
    std::printf("RECORDING  %s: %zu messages, %zu clouds, %.1f MB\n", args.record.string().c_str(), recorded->messages,
                recorded->clouds, recorded->bytes / 1e6);
  const SimStats& s = world.stats();
  std::printf("SPEED      %.1f s simulated in %.2f s wall: %.1fx real time; %.2f ms per %dx%d camera frame\n",
              world.now(), wall, world.now() / wall, s.camera_frames ? s.camera_ms / s.camera_frames : 0.0,
              ctx.params.sim.camera.width, ctx.params.sim.camera.height);
  return kOk;
}

}  // namespace hs::app
