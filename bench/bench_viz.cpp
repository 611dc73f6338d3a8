// Off-screen frame time at 1280x720 with 0, 100k and 400k cloud points (OSMesa / llvmpipe here).
#include "harness.hpp"

#include "hs/params/params.hpp"
#include "hs/sim/world.hpp"
#include "hs/stack/scene_builder.hpp"
#include "hs/viz/gl_context.hpp"
#include "hs/viz/renderer.hpp"

#include <benchmark/benchmark.h>

namespace hs::bench {
namespace {

Scene scene_with_points(long n) {
  static const RobotModel model = RobotModel::load_file(asset_root() / Params{}.model.urdf);
  const Params p;
  SimWorld world(model, p, load_scenario(asset_root() / "config/scenarios/task01_random_give.yaml"), 1);
  SceneBuilder builder(model, p);
  while (world.now() < 2.6) builder.consume(world.advance(world.now() + 0.01));
  Scene s = builder.scene(world.now(), "bench");
  add_simulator_truth(world, s);
  auto cloud = std::make_shared<PointCloud>();
  cloud->camera_pose = builder.camera_pose();
  Rng rng(3);
  for (long i = 0; i < n; ++i)
    cloud->points.emplace_back(static_cast<float>(rng.uniform(-1.5, 1.5)), static_cast<float>(rng.uniform(-1.0, 1.0)),
                               static_cast<float>(rng.uniform(0.5, 4.0)));
  s.cloud = cloud;
  return s;
}

void BM_offscreen_frame(benchmark::State& state) {
  static const RobotModel model = RobotModel::load_file(asset_root() / Params{}.model.urdf);
  const int w = 1280, h = 720;
  std::unique_ptr<viz::OffscreenContext> ctx;
  try {
    ctx = std::make_unique<viz::OffscreenContext>(w, h);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  viz::Renderer renderer(model, Params{}.model.frames, ctx->proc_address());
  Scene scene = scene_with_points(state.range(0));
  const viz::CameraView view = viz::Orbit{}.view();
  viz::RenderOptions options;
  options.samples = static_cast<int>(state.range(1));
  for (auto _ : state) {
    // a new cloud every frame, as from a 30 fps camera at display rate
    auto copy = std::make_shared<PointCloud>(*scene.cloud);
    scene.cloud = copy;
    const viz::Image img = renderer.render_image(scene, view, w, h, options);
    benchmark::DoNotOptimize(img.rgba.data());
  }
  state.counters["points"] = static_cast<double>(renderer.stats().points);
  state.counters["draw_calls"] = renderer.stats().draw_calls;
}
// arguments: points, MSAA samples (the snapshots use 4)
BENCHMARK(BM_offscreen_frame)->Name("viz/offscreen_frame_1280x720")->ArgsProduct({{0, 100000, 400000}, {1, 4}})
    ->ArgNames({"points", "msaa"})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace hs::bench
