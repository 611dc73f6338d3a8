// Recordings (hs/io/recording.hpp): write and read throughput with depth clouds, against Debian's
// rosbag library writing and reading the same messages directly; the stack replayed from a bag
// against the stack fed the same batches from memory; and seeking in a 10-minute bag (all topics at
// the robot's rates) against rosbag's own time query.
#include "harness.hpp"

#include "hs/io/recording.hpp"
#include "hs/params/params.hpp"
#include "hs/sim/world.hpp"
#include "hs/stack/handover_stack.hpp"
#include "io/ros_messages.hpp"

#include <benchmark/benchmark.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <filesystem>
#include <unistd.h>

namespace hs::bench {
namespace {

namespace fs = std::filesystem;
namespace rm = rosmsg;

const RobotModel& floka() {
  static const RobotModel model = RobotModel::load_file(asset_root() / Params{}.model.urdf);
  return model;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hs_bench_recording_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// 2 s of a simulated handover approach: 200 ticks with their batches (60 depth clouds at 424x240)
// and the commands of a stack running on them.
struct Stretch {
  std::vector<TickRecord> ticks;
  std::size_t messages = 0;
};

const Stretch& stretch() {
  static const Stretch s = [] {
    Stretch out;
    Params p;
    Scenario scenario = load_scenario(asset_root() / "config/scenarios/task01_random_give.yaml");
    SimWorld world(floka(), p, scenario, 1);
    HandoverStack stack(floka(), p, asset_root() / p.motion.bt.directory);
    while (world.now() < 2.0 - 1e-9) {
      TickRecord t;
      t.batch = world.advance(world.now() + 0.01);
      t.time = world.now();
      t.commands = stack.step(t.time, t.batch, std::nullopt);
      if (!t.commands.empty()) world.send(t.commands);
      out.messages += t.batch.joints.size() + t.batch.wrenches.size() + 3 * t.batch.clouds.size() +
                      t.batch.skeletons.size() + t.batch.faces.size() + (t.batch.people.empty() ? 0 : 1);
      out.ticks.push_back(std::move(t));
    }
    return out;
  }();
  return s;
}

RecordingHeader header() {
  RecordingHeader h;
  h.source = "bench";
  h.joint_names = floka().variable_names();
  h.origin_ns = 1'700'000'000LL * 1'000'000'000LL;
  return h;
}

void set_rates(benchmark::State& state, double bytes, double messages) {
  state.counters["MB/s"] = benchmark::Counter(bytes / 1e6, benchmark::Counter::kIsRate);
  state.counters["msgs/s"] = benchmark::Counter(messages, benchmark::Counter::kIsRate);
}

void BM_write_hs(benchmark::State& state) {
  const Stretch& s = stretch();
  const fs::path file = scratch("write_hs.bag");
  const Params p;
  double bytes = 0, messages = 0;
  for (auto _ : state) {
    RecordingWriter w(file, p.ros.topics, p.model.frames, header(), BagCompression::kLz4);
    for (const TickRecord& t : s.ticks) w.write_tick(t);
    w.close();
    bytes += static_cast<double>(w.stats().bytes);
    messages += static_cast<double>(w.stats().messages);
  }
  set_rates(state, bytes, messages);
}
BENCHMARK(BM_write_hs)->Name("recording/write_2s_lz4/hs")->Unit(benchmark::kMillisecond);

// The same messages, converted beforehand, written by rosbag directly.
void BM_write_rosbag(benchmark::State& state) {
  const Stretch& s = stretch();
  const fs::path file = scratch("write_ref.bag");
  const Params p;
  rm::TimeBase tb;
  tb.origin.fromNSec(static_cast<std::uint64_t>(header().origin_ns));
  std::vector<std::pair<ros::Time, rm::msg::JointState>> joints;
  std::vector<std::pair<ros::Time, rm::msg::WrenchStamped>> wrenches;
  std::vector<std::pair<ros::Time, rm::msg::PointCloud2>> clouds;
  for (const TickRecord& t : s.ticks) {
    for (const auto& j : t.batch.joints) joints.emplace_back(tb.to_ros(t.time), rm::to_msg(j, floka().variable_names(), tb));
    for (const auto& w : t.batch.wrenches) wrenches.emplace_back(tb.to_ros(t.time), rm::to_msg(w, "ft", tb));
    for (const auto& c : t.batch.clouds) clouds.emplace_back(tb.to_ros(t.time), rm::to_msg(*c, tb));
  }
  double bytes = 0, messages = 0;
  for (auto _ : state) {
    rosbag::Bag bag;
    bag.open(file.string(), rosbag::bagmode::Write);
    bag.setCompression(rosbag::compression::LZ4);
    for (const auto& [t, m] : joints) bag.write(p.ros.topics.joint_states, t, m);
    for (const auto& [t, m] : wrenches) bag.write(p.ros.topics.wrench_right, t, m);
    for (const auto& [t, m] : clouds) bag.write(p.ros.topics.depth_points, t, m);
    bag.close();
    bytes += static_cast<double>(fs::file_size(file));
    messages += static_cast<double>(joints.size() + wrenches.size() + clouds.size());
  }
  set_rates(state, bytes, messages);
}
BENCHMARK(BM_write_rosbag)->Name("recording/write_2s_lz4/rosbag_ref")->Unit(benchmark::kMillisecond);

const fs::path& written_bag() {
  static const fs::path file = [] {
    const fs::path f = scratch("read.bag");
    const Params p;
    RecordingWriter w(f, p.ros.topics, p.model.frames, header(), BagCompression::kLz4);
    for (const TickRecord& t : stretch().ticks) w.write_tick(t);
    w.close();
    return f;
  }();
  return file;
}

// Tick by tick, as a replay reads it (one pass, Recording::Cursor): every message back to the
// stack's values.
void BM_read_hs(benchmark::State& state) {
  const fs::path& file = written_bag();
  const Recording rec(file, Params{}.ros.topics, floka().variable_names());
  double messages = 0;
  for (auto _ : state) {
    Recording::Cursor cursor(rec, 0.0);
    for (std::int64_t tick = 1; seconds_from_ns(tick * 10'000'000) <= rec.end() + 1e-9; ++tick) {
      const TickRecord r = cursor.next(seconds_from_ns(tick * 10'000'000));
      messages += static_cast<double>(r.batch.joints.size() + r.batch.wrenches.size() + 3 * r.batch.clouds.size());
      benchmark::DoNotOptimize(r);
    }
  }
  set_rates(state, static_cast<double>(fs::file_size(file)) * static_cast<double>(state.iterations()), messages);
}
BENCHMARK(BM_read_hs)->Name("recording/read_2s_by_tick/hs")->Unit(benchmark::kMillisecond);

// One pass of rosbag's View over the whole bag, deserialising every message.
void BM_read_rosbag(benchmark::State& state) {
  const fs::path& file = written_bag();
  double messages = 0;
  for (auto _ : state) {
    rosbag::Bag bag;
    bag.open(file.string(), rosbag::bagmode::Read);
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& m : view) {
      if (auto c = m.instantiate<rm::msg::PointCloud2>()) benchmark::DoNotOptimize(c);
      else if (auto j = m.instantiate<rm::msg::JointState>()) benchmark::DoNotOptimize(j);
      else if (auto w = m.instantiate<rm::msg::WrenchStamped>()) benchmark::DoNotOptimize(w);
      messages += 1;
    }
  }
  set_rates(state, static_cast<double>(fs::file_size(file)) * static_cast<double>(state.iterations()), messages);
}
BENCHMARK(BM_read_rosbag)->Name("recording/read_2s_by_tick/rosbag_ref")->Unit(benchmark::kMillisecond);

// The stack on the recorded 2 s: from the bag through ReplaySource, and from memory.
void BM_replay_stack(benchmark::State& state) {
  auto rec = std::make_shared<const Recording>(written_bag(), Params{}.ros.topics, floka().variable_names());
  const Params p;
  double simulated = 0;
  for (auto _ : state) {
    ReplaySource source(rec);
    HandoverStack stack(floka(), p, asset_root() / p.motion.bt.directory);
    while (!source.finished()) benchmark::DoNotOptimize(stack.step(source.now() + 0.01, source.advance(source.now() + 0.01), std::nullopt));
    simulated += source.now();
  }
  state.counters["realtime_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_replay_stack)->Name("recording/stack_on_2s/hs_replay")->Unit(benchmark::kMillisecond);

void BM_memory_stack(benchmark::State& state) {
  const Params p;
  double simulated = 0;
  for (auto _ : state) {
    HandoverStack stack(floka(), p, asset_root() / p.motion.bt.directory);
    for (const TickRecord& t : stretch().ticks) benchmark::DoNotOptimize(stack.step(t.time, t.batch, std::nullopt));
    simulated += stretch().ticks.back().time;
  }
  state.counters["realtime_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_memory_stack)->Name("recording/stack_on_2s/memory_ref")->Unit(benchmark::kMillisecond);

// A 10-minute bag at the robot's rates: joint states 100 Hz, both wrists 1 kHz, clouds 30 Hz (small,
// 80x60: seeking depends on the index, not on the cloud size), camera pose and intrinsics with each,
// person tracks 10 Hz — about 1.3 million messages.
const fs::path& ten_minute_bag() {
  static const fs::path file = [] {
    const fs::path f = scratch("ten_minutes.bag");
    const Params p;
    RecordingWriter w(f, p.ros.topics, p.model.frames, header(), BagCompression::kLz4);
    const auto n = static_cast<Eigen::Index>(floka().num_variables());
    auto cloud = std::make_shared<PointCloud>();
    cloud->width = 80;
    cloud->height = 60;
    cloud->frame = p.model.frames.camera_hands;
    cloud->points.assign(80 * 60, Eigen::Vector3f(0.1f, 0.2f, 1.5f));
    for (std::int64_t tick = 1; tick <= 60'000; ++tick) {
      TickRecord t;
      t.time = seconds_from_ns(tick * 10'000'000);
      t.batch.begin = seconds_from_ns((tick - 1) * 10'000'000);
      t.batch.end = t.time;
      t.batch.joints.push_back({t.time, VecX::Zero(n), VecX::Zero(n), VecX::Zero(n)});
      for (int k = 0; k < 10; ++k)
        for (Side side : {Side::kRight, Side::kLeft})
          t.batch.wrenches.push_back({t.batch.begin + 0.001 * (k + 1), side, Vec3(0, 0, -2), Vec3::Zero()});
      if (tick % 3 == 0) {
        cloud->stamp = t.time;
        t.batch.clouds.push_back(std::make_shared<const PointCloud>(*cloud));
      }
      if (tick % 10 == 0) t.batch.people.push_back({t.time, 1, {1.5, 0.1}, {0, 0}});
      w.write_tick(t);
    }
    w.close();
    return f;
  }();
  return file;
}

// Open the recording (its index and metadata) and read the tick at 5 min.
void BM_seek_hs(benchmark::State& state) {
  const fs::path& file = ten_minute_bag();
  for (auto _ : state) {
    const Recording rec(file, Params{}.ros.topics, floka().variable_names());
    const TickRecord r = rec.read(300.0, 300.01);
    benchmark::DoNotOptimize(r);
  }
  state.counters["bag_MB"] = static_cast<double>(fs::file_size(file)) / 1e6;
}
BENCHMARK(BM_seek_hs)->Name("recording/seek_10min_open+tick/hs")->Unit(benchmark::kMillisecond);

// Seeking in an open recording: the tick at a random minute.
void BM_seek_open_hs(benchmark::State& state) {
  const Recording rec(ten_minute_bag(), Params{}.ros.topics, floka().variable_names());
  double t = 7.0;
  for (auto _ : state) {
    t = std::fmod(t * 1.618 + 37.0, 590.0);
    benchmark::DoNotOptimize(rec.read(t, t + 0.01));
  }
}
BENCHMARK(BM_seek_open_hs)->Name("recording/seek_10min_tick/hs")->Unit(benchmark::kMicrosecond);

// rosbag's own: open, then a View of the same 10 ms at 5 min, every message deserialised.
void BM_seek_rosbag(benchmark::State& state) {
  const fs::path& file = ten_minute_bag();
  for (auto _ : state) {
    rosbag::Bag bag;
    bag.open(file.string(), rosbag::bagmode::Read);
    ros::Time at;
    at.fromNSec(static_cast<std::uint64_t>(header().origin_ns) + 300'000'000'000ULL);
    rosbag::View view(bag, at, at + ros::Duration(0.01));
    for (const rosbag::MessageInstance& m : view) {
      if (auto j = m.instantiate<rm::msg::JointState>()) benchmark::DoNotOptimize(j);
    }
  }
}
BENCHMARK(BM_seek_rosbag)->Name("recording/seek_10min_open+tick/rosbag_ref")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hs::bench
