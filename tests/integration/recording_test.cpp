// Recordings end to end: a simulated handover recorded to a ROS 1 bag and replayed into a fresh
// stack gives the same Scenes tick by tick and the same decisions; a replay with other parameters
// decides differently; a bag written by another tool (Debian's python3 rosbag, driven by the test)
// is read correctly; malformed content is reported, never a crash.
#include "live_session.hpp"
#include "session.hpp"

#include "hs/common/error.hpp"
#include "hs/io/recording.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/yaml.hpp"
#include "hs/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

namespace hs::app {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    char tmpl[] = "/tmp/hs_recording_test_XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

const fs::path kRoot = HS_SOURCE_DIR;

const RobotModel& model() {
  static const RobotModel m = RobotModel::load_file(kRoot / Params{}.model.urdf);
  return m;
}

fs::path bt_directory() { return kRoot / Params{}.motion.bt.directory; }

// What a tick's Scene says that the stack decided or estimated (the simulator's truth aside).
struct TickView {
  Seconds t = 0;
  std::string phase;
  std::vector<std::string> history;
  std::optional<Vec3> static_otp, dynamic_otp, integrated_otp, reach_goal, gaze;
  OtpStage stage = OtpStage::kNone;
  TrackState track = TrackState::kOff;
  Vec3 hand = Vec3::Zero();
  VecX q;
  std::array<double, 2> closure{};
  bool operator==(const TickView&) const = default;
};

void PrintTo(const TickView& v, std::ostream* os) {
  const auto p = [&](const char* name, const std::optional<Vec3>& x) {
    *os << " " << name << "=";
    if (x) *os << x->transpose();
    else *os << "-";
  };
  *os << "t=" << v.t << " phase=" << v.phase << " history=" << v.history.size() << " stage=" << static_cast<int>(v.stage)
      << " track=" << static_cast<int>(v.track) << " hand=" << v.hand.transpose();
  p("static", v.static_otp);
  p("dynamic", v.dynamic_otp);
  p("integrated", v.integrated_otp);
  p("goal", v.reach_goal);
  p("gaze", v.gaze);
  *os << " q0=" << (v.q.size() ? v.q[0] : 0.0);
}

TickView view(const Scene& s) {
  TickView v;
  v.t = s.time;
  v.phase = s.phase;
  for (const auto& e : s.phase_history)
    if (e.cause != "simulator") v.history.push_back(std::to_string(e.t) + " " + e.from + ">" + e.to + " " + e.cause);
  v.static_otp = s.otp.static_otp;
  v.dynamic_otp = s.otp.dynamic_otp;
  v.integrated_otp = s.otp.integrated_otp;
  v.stage = s.otp.stage;
  v.reach_goal = s.reach_goal;
  v.gaze = s.robot_gaze_target;
  v.track = s.hand.state;
  v.hand = s.hand.position;
  v.q = s.joint_positions;
  v.closure = s.hand_closure;
  return v;
}

Scenario short_scenario(const char* file, double duration) {
  Scenario s = load_scenario(kRoot / "config/scenarios" / file);
  s.duration = duration;
  return s;
}

// Runs the scenario, recording it, and returns the Scene of every tick.
std::vector<TickView> run_and_record(const Params& params, const Scenario& scenario, std::uint64_t seed,
                                     const fs::path& bag, RecordingStats* stats = nullptr) {
  Session session(model(), params, scenario, seed, bt_directory());
  session.start_recording(bag);
  std::vector<TickView> out;
  while (!session.finished()) {
    session.tick();
    out.push_back(view(session.scene()));
  }
  const auto s = session.stop_recording();
  if (stats && s) *stats = *s;
  return out;
}

std::vector<TickView> replay(const fs::path& bag, const Params& params, const std::string& overrides = {}) {
  auto recording = std::make_shared<const Recording>(bag, params.ros.topics, model().variable_names());
  Session session(model(), params, RecordedSource{recording, overrides, "overrides"}, bt_directory());
  std::vector<TickView> out;
  while (!session.finished()) {
    session.tick();
    out.push_back(view(session.scene()));
  }
  return out;
}

// Every tick's inputs come back from the bag exactly as the stack got them.
TEST(Recording, HoldsEveryTickExactly) {
  TempDir dir;
  const fs::path bag = dir.path / "ticks.bag";
  Params params;
  Session session(model(), params, short_scenario("task01_random_give.yaml", 4.0), 5, bt_directory());
  session.start_recording(bag);
  std::vector<SensorBatch> batches;
  while (!session.finished()) batches.push_back(session.tick());
  session.stop_recording();
  const Recording rec(bag, params.ros.topics, model().variable_names());
  Seconds t = 0;
  std::size_t clouds = 0, skeletons = 0, faces = 0, people = 0;
  for (std::size_t i = 0; i < batches.size(); ++i) {
    const SensorBatch& a = batches[i];
    std::vector<std::string> problems;
    const TickRecord r = rec.read(t, a.end, &problems);
    const SensorBatch& b = r.batch;
    ASSERT_TRUE(problems.empty()) << problems.front();
    t = a.end;
    SCOPED_TRACE("tick " + std::to_string(i));
    ASSERT_EQ(b.end, a.end);
    ASSERT_EQ(b.joints.size(), a.joints.size());
    for (std::size_t k = 0; k < a.joints.size(); ++k) {
      EXPECT_EQ(b.joints[k].stamp, a.joints[k].stamp);
      EXPECT_EQ(b.joints[k].position, a.joints[k].position);
      EXPECT_EQ(b.joints[k].velocity, a.joints[k].velocity);
      EXPECT_EQ(b.joints[k].effort, a.joints[k].effort);
    }
    ASSERT_EQ(b.wrenches.size(), a.wrenches.size());
    for (std::size_t k = 0; k < a.wrenches.size(); ++k) {
      EXPECT_EQ(b.wrenches[k].stamp, a.wrenches[k].stamp);
      EXPECT_EQ(b.wrenches[k].side, a.wrenches[k].side);
      EXPECT_EQ(b.wrenches[k].force, a.wrenches[k].force);
      EXPECT_EQ(b.wrenches[k].torque, a.wrenches[k].torque);
    }
    ASSERT_EQ(b.clouds.size(), a.clouds.size());
    for (std::size_t k = 0; k < a.clouds.size(); ++k, ++clouds) {
      const PointCloud &x = *a.clouds[k], &y = *b.clouds[k];
      EXPECT_EQ(y.stamp, x.stamp);
      EXPECT_EQ(y.frame, x.frame);
      EXPECT_EQ(std::memcmp(x.points.data(), y.points.data(), x.points.size() * 12), 0);
      EXPECT_TRUE(y.camera_pose.matrix() == x.camera_pose.matrix()) << (y.camera_pose.matrix() - x.camera_pose.matrix()).norm();
      EXPECT_EQ(y.fx, x.fx);
      EXPECT_EQ(y.cy, x.cy);
    }
    ASSERT_EQ(b.skeletons.size(), a.skeletons.size());
    for (std::size_t k = 0; k < a.skeletons.size(); ++k, ++skeletons) {
      EXPECT_EQ(b.skeletons[k].stamp, a.skeletons[k].stamp);
      EXPECT_NEAR(b.skeletons[k].arrival, a.skeletons[k].arrival, 1e-9);
      EXPECT_EQ(b.skeletons[k].frame, a.skeletons[k].frame);
      EXPECT_EQ(b.skeletons[k].person_id, a.skeletons[k].person_id);
      for (int p = 0; p < kNumKeypoints; ++p) {
        EXPECT_EQ(b.skeletons[k].points[p].position, a.skeletons[k].points[p].position);
        EXPECT_EQ(b.skeletons[k].points[p].pixel, a.skeletons[k].points[p].pixel);
        EXPECT_EQ(b.skeletons[k].points[p].confidence, a.skeletons[k].points[p].confidence);
      }
    }
    ASSERT_EQ(b.faces.size(), a.faces.size());
    for (std::size_t k = 0; k < a.faces.size(); ++k, ++faces) {
      EXPECT_EQ(b.faces[k].stamp, a.faces[k].stamp);
      EXPECT_EQ(b.faces[k].position, a.faces[k].position);
      EXPECT_EQ(b.faces[k].gaze, a.faces[k].gaze);
      EXPECT_EQ(b.faces[k].confidence, a.faces[k].confidence);
    }
    ASSERT_EQ(b.people.size(), a.people.size());
    for (std::size_t k = 0; k < a.people.size(); ++k, ++people) {
      EXPECT_EQ(b.people[k].stamp, a.people[k].stamp);
      EXPECT_EQ(b.people[k].id, a.people[k].id);
      EXPECT_EQ(b.people[k].position, a.people[k].position);
      EXPECT_EQ(b.people[k].velocity, a.people[k].velocity);
    }
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(clouds, 100u);
  EXPECT_GT(skeletons, 10u);
  EXPECT_GT(people, 10u);
}

TEST(Recording, AReplayGivesTheSameScenesAsTheRecordedRun) {
  TempDir dir;
  const fs::path bag = dir.path / "give.bag";
  Params params;
  RecordingStats stats;
  const auto recorded = run_and_record(params, short_scenario("task01_random_give.yaml", 9.0), 7, bag, &stats);
  EXPECT_GT(stats.clouds, 200u);
  const auto replayed = replay(bag, Params{});  // the recording's own parameters, not these
  ASSERT_EQ(replayed.size(), recorded.size());
  std::size_t decisions = 0;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    ASSERT_EQ(replayed[i], recorded[i]) << "first difference at tick " << i << " (t " << recorded[i].t << " s), phase "
                                        << recorded[i].phase << " / " << replayed[i].phase;
    decisions = recorded[i].history.size();
  }
  EXPECT_GE(decisions, 3u) << "the scenario should get the robot through several phases";
  // and the decisions written to the bag are those the replay makes
  const Recording rec(bag, params.ros.topics, model().variable_names());
  EXPECT_TRUE(rec.written_by_studio());
  auto shared = std::make_shared<const Recording>(bag, params.ros.topics, model().variable_names());
  Session again(model(), Params{}, RecordedSource{shared, {}, {}}, bt_directory());
  DecisionLog log;
  while (!again.finished()) {
    again.tick();
    log.add(again.stack().scene(again.now(), "replay"));
  }
  EXPECT_EQ(log.all(), rec.decisions());
  EXPECT_GE(rec.decisions().size(), decisions);
  ASSERT_FALSE(rec.params().empty());
  EXPECT_EQ(rec.params().front().revision, 0);
}

TEST(Recording, OtherParametersMakeOtherDecisions) {
  TempDir dir;
  const fs::path bag = dir.path / "receive.bag";
  Params params;
  const auto recorded = run_and_record(params, short_scenario("task01_random_give.yaml", 9.0), 7, bag);
  // the robot approaches a person only within 0.5 m, closer than they stop: it stays idle
  const auto replayed = replay(bag, Params{}, "behavior:\n  approach_distance: 0.5\n");
  ASSERT_EQ(replayed.size(), recorded.size());
  EXPECT_NE(replayed.back().history, recorded.back().history);
}

TEST(Recording, AParameterEditDuringTheRunIsReplayedAtItsTick) {
  TempDir dir;
  const fs::path bag = dir.path / "edit.bag";
  Params params;
  Session session(model(), params, short_scenario("task01_random_give.yaml", 6.0), 3, bt_directory());
  session.start_recording(bag);
  std::vector<TickView> recorded;
  while (!session.finished()) {
    if (recorded.size() == 150) {
      Params edited = session.params();
      edited.transfer.force.threshold = 0.6;
      session.set_params(edited, 1);
    }
    session.tick();
    recorded.push_back(view(session.scene()));
  }
  session.stop_recording();
  const Recording rec(bag, params.ros.topics, model().variable_names());
  ASSERT_EQ(rec.params().size(), 2u);
  EXPECT_NEAR(rec.params()[1].t, 1.5, 1e-9);
  EXPECT_EQ(rec.params()[1].revision, 1);
  auto shared = std::make_shared<const Recording>(bag, params.ros.topics, model().variable_names());
  Session again(model(), Params{}, RecordedSource{shared, {}, {}}, bt_directory());
  std::size_t i = 0;
  while (!again.finished()) {
    again.tick();
    ASSERT_EQ(view(again.scene()), recorded[i]) << "tick " << i;
    if (i == 149) {
      EXPECT_EQ(again.param_revision(), 0);
    }
    if (i == 150) {
      EXPECT_EQ(again.param_revision(), 1);
      EXPECT_DOUBLE_EQ(again.params().transfer.force.threshold, 0.6);
    }
    ++i;
  }
}

// The studio's transport on a replay: paused, a step is one tick; a seek forward and back lands
// on the Scene a straight replay has at that time; at the end a looped replay starts again.
TEST(Recording, TheTransportStepsSeeksAndLoops) {
  TempDir dir;
  const fs::path bag = dir.path / "transport.bag";
  const auto recorded = run_and_record(Params{}, short_scenario("task01_random_give.yaml", 4.0), 5, bag);
  const auto straight = replay(bag, Params{});
  for (std::size_t i = 0; i < recorded.size(); ++i) ASSERT_EQ(straight[i], recorded[i]) << i;
  auto shared = std::make_shared<const Recording>(bag, Params{}.ros.topics, model().variable_names());
  LiveSession live(model(), Params{}, RecordedSource{shared, {}, {}}, bt_directory());
  ASSERT_TRUE(live.replaying());
  EXPECT_NEAR(live.replay_span().second, 4.0, 1e-9);
  live.set_paused(true);
  const auto settle = [&](Seconds t) {
    for (int i = 0; i < 2000 && (live.seeking() || std::abs(live.scene()->time - t) > 1e-9); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return live.scene()->time;
  };
  live.seek(2.5);
  EXPECT_NEAR(settle(2.5), 2.5, 1e-9);
  EXPECT_EQ(view(*live.scene()), recorded[249]);
  live.step();
  EXPECT_NEAR(settle(2.51), 2.51, 1e-9);
  EXPECT_EQ(view(*live.scene()), recorded[250]);
  live.seek(1.0);  // backwards: replayed from the start
  EXPECT_NEAR(settle(1.0), 1.0, 1e-9);
  EXPECT_EQ(view(*live.scene()), recorded[99]);
  live.set_loop(true);
  live.seek(3.99);
  EXPECT_NEAR(settle(3.99), 3.99, 1e-9);
  live.set_speed(20.0);
  live.set_paused(false);
  bool wrapped = false;
  for (int i = 0; i < 400 && !wrapped; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    wrapped = live.scene()->time < 1.0;
  }
  EXPECT_TRUE(wrapped) << "the looped replay started again";
}

// A bag from another tool: Debian's python3 rosbag writes joint states (other order, a joint the
// model lacks), a wrench, a depth cloud with its camera pose on /tf, and some broken messages.
void write_foreign_bag(const fs::path& bag, const std::vector<std::string>& joints) {
  const fs::path script = bag.parent_path() / "write_bag.py";
  std::string names = "[";
  for (auto it = joints.rbegin(); it != joints.rend(); ++it) names += "'" + *it + "',";
  names += "'extra_joint']";
  std::ofstream(script) << "import sys, struct, rosbag, rospy\n"
                           "from sensor_msgs.msg import JointState, PointCloud2, PointField\n"
                           "from geometry_msgs.msg import WrenchStamped, TransformStamped\n"
                           "from tf2_msgs.msg import TFMessage\n"
                           "from std_msgs.msg import String\n"
                           "names = " << names << "\n"
                           "with rosbag.Bag(sys.argv[1], 'w', compression='lz4') as bag:\n"
                           "    for i in range(100):\n"
                           "        t = rospy.Time(1700000000, 0) + rospy.Duration(0.01 * (i + 1))\n"
                           "        js = JointState(); js.header.stamp = t; js.name = names\n"
                           "        js.position = [0.001 * k for k in range(len(names))]\n"
                           "        if i == 50: js.position = js.position[:-3]\n"  // broken: fewer positions than names
                           "        if i == 70: js.header.stamp = t - rospy.Duration(0.2)\n"  // out of order: late
                           "        bag.write('/joint_states', js, t)\n"
                           "        w = WrenchStamped(); w.header.stamp = t; w.wrench.force.z = -2.0 - i\n"
                           "        bag.write('/meka_ros_pub/m3loadx6_ma29_lo/wrench', w, t)\n"
                           "        if i % 10 == 0:\n"
                           "            tf = TransformStamped(); tf.header.stamp = t; tf.header.frame_id = 'base_link'\n"
                           "            tf.child_frame_id = 'cam'; tf.transform.translation.z = 1.5; tf.transform.rotation.w = 1.0\n"
                           "            bag.write('/tf', TFMessage([tf]), t)\n"
                           "            c = PointCloud2(); c.header.stamp = t; c.header.frame_id = 'cam'; c.height = 2; c.width = 3\n"
                           "            c.fields = [PointField('x', 0, 7, 1), PointField('y', 4, 7, 1), PointField('z', 8, 7, 1),\n"
                           "                        PointField('rgb', 12, 7, 1)]\n"
                           "            c.point_step = 16; c.row_step = 48\n"
                           "            c.data = b''.join(struct.pack('<ffff', 0.1 * p, 0.0, 1.0 + p, 0.0) for p in range(6))\n"
                           "            bag.write('/xtion/depth_registered/points', c, t)\n"
                           "        bag.write('/chatter', String('hello'), t)\n"
                           "    bag.write('/openpose/keypoints', String('not a cloud'), rospy.Time(1700000000, 500000000))\n";
  const std::string cmd = "/usr/bin/python3 " + script.string() + " " + bag.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(Recording, ReadsABagWrittenByPythonRosbag) {
  TempDir dir;
  const fs::path bag = dir.path / "foreign.bag";
  const auto& names = model().variable_names();
  write_foreign_bag(bag, names);
  const Recording rec(bag, Params{}.ros.topics, names);
  EXPECT_FALSE(rec.written_by_studio());
  EXPECT_NEAR(rec.start(), 0.01, 1e-12);  // time zero at the whole second before the first message
  EXPECT_NEAR(rec.end(), 1.0, 1e-12);
  std::string warnings;
  for (const auto& w : rec.warnings()) warnings += w + "\n";
  EXPECT_NE(warnings.find("/chatter"), std::string::npos) << warnings;                // unused topic
  EXPECT_NE(warnings.find("/openpose/keypoints: messages of type std_msgs/String"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("no person tracks"), std::string::npos) << warnings;

  std::vector<std::string> problems;
  const TickRecord first = rec.read(0.0, 0.1, &problems);
  ASSERT_EQ(first.batch.joints.size(), 10u);
  // the message lists the joints backwards: they come out in the model's order
  const JointStateSample& js = first.batch.joints.front();
  ASSERT_EQ(js.position.size(), static_cast<Eigen::Index>(names.size()));
  EXPECT_DOUBLE_EQ(js.position[0], 0.001 * static_cast<double>(names.size() - 1));
  EXPECT_DOUBLE_EQ(js.position[static_cast<Eigen::Index>(names.size() - 1)], 0.0);
  EXPECT_NEAR(js.stamp, 0.01, 1e-12);
  ASSERT_EQ(first.batch.wrenches.size(), 10u);
  EXPECT_EQ(first.batch.wrenches[3].side, Side::kRight);
  EXPECT_DOUBLE_EQ(first.batch.wrenches[3].force.z(), -5.0);
  ASSERT_EQ(first.batch.clouds.size(), 1u);
  const PointCloud& c = *first.batch.clouds.front();
  EXPECT_EQ(c.width, 3);
  EXPECT_EQ(c.height, 2);
  EXPECT_FLOAT_EQ(c.at(2, 1).x(), 0.5f);  // the rgb field skipped: point_step 16
  EXPECT_FLOAT_EQ(c.at(2, 1).z(), 6.0f);
  EXPECT_NEAR(c.camera_pose.translation().z(), 1.5, 1e-12);
  EXPECT_TRUE(problems.empty());

  // the broken joint state is skipped with the topic, its time and the problem
  const TickRecord broken = rec.read(0.5, 0.52, &problems);
  EXPECT_EQ(broken.batch.joints.size(), 1u);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("/joint_states at 0.51"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("position has"), std::string::npos) << problems[0];

  // and the whole bag replays through the stack without a crash; the late joint state is said
  auto shared = std::make_shared<const Recording>(bag, Params{}.ros.topics, names);
  Session session(model(), Params{}, RecordedSource{shared, {}, {}}, bt_directory());
  int ticks = 0;
  while (!session.finished()) {
    session.tick();
    ++ticks;
  }
  EXPECT_EQ(ticks, 100);
  std::string replay_problems;
  for (const auto& p : session.replay()->problems()) replay_problems += p + "\n";
  EXPECT_NE(replay_problems.find("/joint_states at 0.71"), std::string::npos) << replay_problems;
  EXPECT_NE(replay_problems.find("older than the previous joint state"), std::string::npos) << replay_problems;
  EXPECT_EQ(session.scene().phase, "idle");
}

// evaluate --record writes a bag per trial from several workers: rosbag's plugin loader is not
// thread-safe, the recorder and the reader must be.
TEST(Recording, BagsAreWrittenAndReadFromSeveralThreads) {
  TempDir dir;
  const Params params;
  RecordingHeader header;
  header.joint_names = model().variable_names();
  const auto work = [&](int worker) {
    for (int i = 0; i < 25; ++i) {
      const fs::path file = dir.path / ("w" + std::to_string(worker) + "_" + std::to_string(i) + ".bag");
      {
        RecordingWriter w(file, params.ros.topics, params.model.frames, header);
        TickRecord t;
        t.time = 0.01;
        t.batch.end = 0.01;
        t.batch.joints.push_back({0.01, VecX::Zero(model().num_variables()), VecX(), VecX()});
        w.write_tick(t);
      }
      const Recording r(file, params.ros.topics, model().variable_names());
      EXPECT_EQ(r.read(0.0, 0.01).batch.joints.size(), 1u);
    }
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
}

TEST(Recording, BadFilesFailWithTheFileAndTheProblem) {
  TempDir dir;
  const RosTopics topics;
  const auto& names = model().variable_names();
  const auto message = [&](const fs::path& file) {
    try {
      Recording r(file, topics, names);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir.path / "missing.bag").find("no such bag file"), std::string::npos);
  std::ofstream(dir.path / "junk.bag") << "hello";
  EXPECT_NE(message(dir.path / "junk.bag").find("not a ROS 1 bag"), std::string::npos);

  // a recording cut short (the recorder was killed): its index is missing
  const fs::path bag = dir.path / "cut.bag";
  run_and_record(Params{}, short_scenario("task01_random_give.yaml", 1.0), 1, bag);
  const auto size = fs::file_size(bag);
  fs::copy_file(bag, dir.path / "truncated.bag");
  fs::resize_file(dir.path / "truncated.bag", size / 2);
  const std::string truncated = message(dir.path / "truncated.bag");
  EXPECT_NE(truncated.find("truncated.bag"), std::string::npos) << truncated;
  EXPECT_EQ(truncated.find("no error"), std::string::npos);

  // a bag without joint states has nothing to replay
  const fs::path script = dir.path / "no_joints.py";
  std::ofstream(script) << "import sys, rosbag, rospy\nfrom std_msgs.msg import String\n"
                           "with rosbag.Bag(sys.argv[1], 'w') as bag:\n"
                           "    bag.write('/chatter', String('x'), rospy.Time(10, 0))\n";
  ASSERT_EQ(std::system(("/usr/bin/python3 " + script.string() + " " + (dir.path / "nojoints.bag").string()).c_str()), 0);
  EXPECT_NE(message(dir.path / "nojoints.bag").find("no joint states on /joint_states"), std::string::npos);
}

}  // namespace
}  // namespace hs::app
