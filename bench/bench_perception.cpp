// The hand tracker's per-frame step at 424x240 and 848x480: the organised pipeline against PCL's
// generic unorganised one doing the same steps (crop, normals, boundary, second crop, mean shift),
// on a frame of the simulator with the person reaching towards the robot's held-out arm.
#include "harness.hpp"

#include "hs/perception/hand_tracker.hpp"
#include "hs/sim/world.hpp"

#include <benchmark/benchmark.h>

#include <map>

namespace hs::bench {
namespace {

struct TrackFrame {
  Params params;
  std::unique_ptr<RobotModel> model;
  CloudPtr cloud;
  Vec3 hand;
  std::vector<Iso3> links;
};

const TrackFrame& frame(int width, int height) {
  static std::map<int, TrackFrame> frames;
  auto it = frames.find(width);
  if (it != frames.end()) return it->second;
  TrackFrame f;
  f.params.sim.camera.width = width;
  f.params.sim.camera.height = height;
  f.model = std::make_unique<RobotModel>(RobotModel::load_file(asset_root() / f.params.model.urdf));
  SimWorld world(*f.model, f.params, load_scenario(asset_root() / "config/scenarios/task02_random_take.yaml"), 2);
  while (world.now() < 3.0) {
    const SensorBatch b = world.advance(world.now() + 0.01);
    if (!b.clouds.empty()) f.cloud = b.clouds.back();
  }
  f.hand = hand_centre(world.human().body(), static_cast<int>(world.human().hand()));
  f.links = world.link_poses();
  return frames.emplace(width, std::move(f)).first->second;
}

void track_step(benchmark::State& state, int w, int h, bool pcl) {
  const TrackFrame& f = frame(w, h);
  SelfFilter filter(*f.model, f.params.perception.self_filter);
  filter.update(f.links);
  auto stepper = pcl ? make_pcl_stepper() : make_organized_stepper();
  TrackStep s;
  for (auto _ : state) {
    s = stepper->step(*f.cloud, filter, f.hand, f.params.perception.tracker);
    benchmark::DoNotOptimize(s);
  }
  state.counters["error_m"] = (s.position - f.hand).norm();
  state.counters["boundary_points"] = s.boundary_points;
}
// names "<what>/<implementation>" for the harness's ratio table
const bool kRegistered = [] {
  for (const auto& [w, h] : {std::pair{424, 240}, std::pair{848, 480}}) {
    const std::string what = "perception/track_step/" + std::to_string(w) + "x" + std::to_string(h);
    benchmark::RegisterBenchmark((what + "/organized").c_str(), track_step, w, h, false)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((what + "/pcl_generic_ref").c_str(), track_step, w, h, true)->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace hs::bench
