// The simulated world alone: real-time factor at 424x240 and 848x480 clouds, cost per camera
// frame, and one physics tick without the camera.
#include "harness.hpp"

#include "hs/params/params.hpp"
#include "hs/sim/world.hpp"

#include <benchmark/benchmark.h>

namespace hs::bench {
namespace {

const RobotModel& floka() {
  static const RobotModel model = RobotModel::load_file(asset_root() / Params{}.model.urdf);
  return model;
}

Scenario scenario() { return load_scenario(asset_root() / "config/scenarios/task01_random_give.yaml"); }

// Simulated seconds per wall second of a whole scenario stretch (person walking in, reaching).
void BM_world_realtime(benchmark::State& state) {
  Params p;
  p.sim.camera.width = static_cast<int>(state.range(0));
  p.sim.camera.height = static_cast<int>(state.range(1));
  const Scenario s = scenario();
  double simulated = 0;
  for (auto _ : state) {
    SimWorld world(floka(), p, s, 1);
    while (world.now() < 4.0) benchmark::DoNotOptimize(world.advance(world.now() + 0.01));
    simulated += world.now();
  }
  state.counters["realtime_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_world_realtime)->Name("sim/world_4s/424x240")->Args({424, 240})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_world_realtime)->Name("sim/world_4s/848x480")->Args({848, 480})->Unit(benchmark::kMillisecond);

// One camera frame of the person standing in front of the robot, reaching.
void BM_camera_frame(benchmark::State& state) {
  Params p;
  p.sim.camera.width = static_cast<int>(state.range(0));
  p.sim.camera.height = static_cast<int>(state.range(1));
  SimWorld world(floka(), p, scenario(), 1);
  world.advance(2.2);
  const auto prims = world.scene_primitives();
  const KinematicChain cam = floka().chain(p.model.frames.base, p.model.frames.camera_hands);
  const Iso3 pose = cam.fk(cam.extract(world.robot().q()));
  DepthCamera camera(p.sim.camera, 3);
  long points = 0;
  for (auto _ : state) {
    const PointCloud c = camera.render(0.0, "cam", pose, prims, 1.0);
    points = 0;
    for (const auto& q : c.points) points += std::isfinite(q.z());
    benchmark::DoNotOptimize(c.points.data());
  }
  state.counters["valid_points"] = static_cast<double>(points);
  state.counters["primitives"] = static_cast<double>(prims.size());
}
BENCHMARK(BM_camera_frame)->Name("sim/camera_frame/424x240")->Args({424, 240})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_camera_frame)->Name("sim/camera_frame/848x480")->Args({848, 480})->Unit(benchmark::kMillisecond);

// Physics, F/T, person and object without the camera (the camera's rate set so low it never fires
// within the measured stretch).
void BM_physics_tick(benchmark::State& state) {
  Params p;
  p.sim.camera.rate = 1.0;
  auto world = std::make_unique<SimWorld>(floka(), p, scenario(), 1);
  world->advance(1.01);  // past the first (and only) frame of the stretch
  for (auto _ : state) {
    if (world->now() > 1.9) {
      state.PauseTiming();
      world = std::make_unique<SimWorld>(floka(), p, scenario(), 1);
      world->advance(1.01);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(world->advance(world->now() + 0.001));
  }
}
BENCHMARK(BM_physics_tick)->Name("sim/physics_tick_1kHz");

}  // namespace
}  // namespace hs::bench
