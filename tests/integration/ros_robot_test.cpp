// The live robot source (core/src/io/ros_robot.cpp) against a real ROS master (Debian's rosmaster
// on a free loopback port) and a small fake robot (fake_robot.py, rospy): joint states in, arm
// trajectories out, limits enforced before anything is published, a safe stop when the inputs go
// stale, and a fast, clear failure without a master.
//
// roscpp talks to one master per process, so the tests of one process share one master; the
// no-master test runs in a fresh child process (a threadsafe death test).
#include "hs/common/error.hpp"
#include "hs/io/ros_robot.hpp"
#include "hs/model/trajectory_check.hpp"
#include "hs/mr/local_broker.hpp"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <thread>

namespace hs {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// -- small process and network helpers -----------------------------------------------------------------

using mr::free_loopback_port;  // the network helpers of the broker tests
using mr::poll_until;
using mr::port_accepts;

/// A child process; SIGTERM and reaped when this goes, and killed with the test process.
class Child {
 public:
  explicit Child(std::vector<std::string> args) : args_(std::move(args)) {
    std::vector<char*> argv;
    for (auto& a : args_) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  /// SIGTERM, then SIGKILL after 5 s.
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    if (!poll_until([&] { return ::waitpid(pid_, nullptr, WNOHANG) == pid_; }, 5.0)) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }

 private:
  std::vector<std::string> args_;
  pid_t pid_ = -1;
};

fs::path temp_dir(const std::string& stem) {
  std::string tmpl = (fs::temp_directory_path() / (stem + "_XXXXXX")).string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

// -- the master, the model, the fake robot --------------------------------------------------------------

/// This process's ROS master, started on first use; the environment points roscpp and the fake
/// robots at it.
struct Master {
  Master() : home(temp_dir("hs_ros_test")), port(free_loopback_port()) {
    ::setenv("ROS_MASTER_URI", uri().c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::setenv("ROS_HOME", home.c_str(), 1);
    process = std::make_unique<Child>(std::vector<std::string>{HS_ROSMASTER, "--core", "-p", std::to_string(port)});
    if (!poll_until([&] { return port_accepts(port); }, 20.0)) throw std::runtime_error("rosmaster did not start");
  }
  ~Master() {
    process.reset();
    std::error_code ec;
    fs::remove_all(home, ec);
  }
  std::string uri() const { return "http://127.0.0.1:" + std::to_string(port); }

  fs::path home;
  int port;
  std::unique_ptr<Child> process;
};

const Master& master() {
  static const Master m;
  return m;
}

const RobotModel& model() {
  static const RobotModel m = RobotModel::load_file(fs::path(HS_SOURCE_DIR) / Params{}.model.urdf);
  return m;
}

Params test_params() {
  Params p;
  // generous for a loaded 2-core machine running a Python publisher; the default is 0.2 s
  p.ros.stale_timeout = 0.5;
  p.ros.connect_timeout = 5.0;
  return p;
}

std::string right_arm_topic(const Params& p) {
  std::string t = p.ros.topics.trajectory_command;
  t.replace(t.find("{controller}"), 12, "right_arm");
  return t;
}

/// A value for every variable, distinct and well inside the limits: `at` in (0, 1) across each range.
VecX inside_limits(double at, double spread) {
  const RobotModel& m = model();
  VecX q(m.num_variables());
  for (int i = 0; i < m.num_variables(); ++i) {
    const JointLimits& l = m.variable_limits(i);
    const double frac = at + spread * i / m.num_variables();
    q[i] = std::isfinite(l.lower) && std::isfinite(l.upper) ? l.lower + frac * (l.upper - l.lower) : 0.01 * i;
  }
  return q;
}

std::string joined(const std::vector<std::string>& parts) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : ",") + p;
  return out;
}

std::string joined(const VecX& v) {
  std::ostringstream os;
  os.precision(17);
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? "," : "") << v[i];
  return os.str();
}

/// fake_robot.py publishing `start` for the model's joints; its trajectory log in `log`.
struct FakeRobot {
  FakeRobot(const Params& p, const VecX& start, std::vector<std::string> extra = {})
      : dir(temp_dir("hs_fake_robot")), log(dir / "trajectories.jsonl") {
    (void)master();
    std::vector<std::string> args = {"/usr/bin/python3", HS_FAKE_ROBOT,
                                     "--joints", joined(model().variable_names()),
                                     "--positions", joined(start),
                                     "--joint-states-topic", p.ros.topics.joint_states,
                                     "--wrench-topic", p.ros.topics.wrench_right,
                                     "--command-topic", right_arm_topic(p),
                                     "--log", log.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    process = std::make_unique<Child>(args);
  }
  ~FakeRobot() {
    process.reset();
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  /// The trajectories it received, one JSON line each.
  std::vector<std::string> received() const {
    std::ifstream in(log);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }

  fs::path dir, log;
  std::unique_ptr<Child> process;
};

/// Everything spdlog's default logger writes while this lives.
struct LogCapture {
  LogCapture() : sink(std::make_shared<spdlog::sinks::ostream_sink_mt>(out)) {
    spdlog::default_logger()->sinks().push_back(sink);
  }
  ~LogCapture() {
    auto& sinks = spdlog::default_logger()->sinks();
    sinks.erase(std::remove(sinks.begin(), sinks.end(), sink), sinks.end());
  }
  std::string text() {
    sink->flush();
    return out.str();
  }
  std::ostringstream out;
  std::shared_ptr<spdlog::sinks::ostream_sink_mt> sink;
};

/// Advances the source in 20 ms steps until `done` holds for a batch, for up to `seconds`.
bool advance_until(RosRobotSource& source, const std::function<bool(const SensorBatch&)>& done, double seconds) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < until)
    if (done(source.advance(source.now() + 0.02))) return true;
  return false;
}

bool right_arm_at(const SensorBatch& b, const std::vector<int>& vars, const VecX& target) {
  if (b.joints.empty()) return false;
  const VecX& q = b.joints.back().position;
  return std::all_of(vars.begin(), vars.end(), [&](int v) { return std::abs(q[v] - target[v]) < 1e-12; });
}

JointTrajectory right_arm_trajectory(const std::vector<int>& vars, const VecX& target, double seconds = 0.5) {
  JointTrajectory t;
  t.controller = "right_arm";
  TrajectoryPoint p;
  p.positions.resize(static_cast<Eigen::Index>(vars.size()));
  for (std::size_t i = 0; i < vars.size(); ++i) {
    t.joints.push_back(model().variable_names()[static_cast<std::size_t>(vars[i])]);
    p.positions[static_cast<Eigen::Index>(i)] = target[vars[i]];
  }
  p.time_from_start = seconds;
  t.points.push_back(p);
  return t;
}

bool contains(const std::vector<CommandRejection>& rs, const std::string& text) {
  return std::any_of(rs.begin(), rs.end(), [&](const CommandRejection& r) { return r.what.find(text) != std::string::npos; });
}

std::string describe(const std::vector<CommandRejection>& rs) {
  std::string out;
  for (const auto& r : rs) out += "\n  " + r.what;
  return out;
}

// -- the tests ---------------------------------------------------------------------------------------------

TEST(RosRobot, JointStatesInTrajectoriesOut) {
  const Params p = test_params();
  const VecX start = inside_limits(0.3, 0.4);
  // with a joint the model lacks, and every 7th message malformed: both must be survived
  FakeRobot robot(p, start, {"--extra-joint", "base_wheel_joint", "--bad-every", "7"});
  LogCapture log;
  RosRobotSource source(model(), p);
  EXPECT_EQ(source.master_uri(), master().uri());
  EXPECT_FALSE(source.finished());

  // joint states in, in the model's order although the robot publishes them reversed
  SensorBatch batch;
  ASSERT_TRUE(advance_until(source, [&](const SensorBatch& b) { return !(batch = b).joints.empty(); }, 15.0))
      << "no joint states from the fake robot";
  const JointStateSample& js = batch.joints.back();
  ASSERT_EQ(js.position.size(), model().num_variables());
  for (int i = 0; i < model().num_variables(); ++i)
    EXPECT_NEAR(js.position[i], start[i], 1e-12) << model().variable_names()[static_cast<std::size_t>(i)];
  EXPECT_LE(std::abs(js.stamp - source.now()), 1.0) << "stamps are session time";
  ASSERT_TRUE(advance_until(source, [](const SensorBatch& b) { return !b.wrenches.empty(); }, 5.0));

  // a valid trajectory goes out, and the robot then reports its target
  const ControllerGroups groups = controller_groups(model(), p.model.frames);
  const std::vector<int>& arm = groups.at("right_arm");
  ASSERT_TRUE(advance_until(source, [&](const SensorBatch&) { return source.command_subscribers("right_arm") > 0; }, 10.0));
  const VecX target = inside_limits(0.6, 0.2);
  Commands c;
  c.trajectories.push_back(right_arm_trajectory(arm, target));
  source.send(c);
  auto rejections = source.take_rejections();
  EXPECT_TRUE(rejections.empty()) << describe(rejections);
  EXPECT_TRUE(advance_until(source, [&](const SensorBatch& b) { return right_arm_at(b, arm, target); }, 5.0))
      << "the fake robot never reached the commanded target";

  // a target outside the joint limits is rejected and never published
  const int first = arm.front();
  VecX beyond = target;
  beyond[first] = model().variable_limits(first).upper + 0.5;
  c.trajectories = {right_arm_trajectory(arm, beyond)};
  source.send(c);
  rejections = source.take_rejections();
  ASSERT_EQ(rejections.size(), 1u) << describe(rejections);
  EXPECT_NE(rejections.front().what.find("outside"), std::string::npos) << rejections.front().what;
  EXPECT_NE(rejections.front().what.find(model().variable_names()[static_cast<std::size_t>(first)]), std::string::npos);
  // a second valid one after it: once it arrived, anything published before it has too (one TCP link)
  const VecX marker = inside_limits(0.45, 0.1);
  c.trajectories = {right_arm_trajectory(arm, marker)};
  source.send(c);
  EXPECT_TRUE(source.take_rejections().empty());
  ASSERT_TRUE(advance_until(source, [&](const SensorBatch& b) { return right_arm_at(b, arm, marker); }, 5.0));
  const auto received = robot.received();
  EXPECT_EQ(received.size(), 2u) << "only the two valid trajectories may reach the robot";

  // the bad messages and the foreign joint were logged, named by topic, and survived
  const std::string text = log.text();
  EXPECT_NE(text.find("skipped a message on " + p.ros.topics.joint_states), std::string::npos) << text;
  EXPECT_NE(text.find("base_wheel_joint"), std::string::npos) << text;
  EXPECT_FALSE(source.holding());
}

TEST(RosRobot, StaleInputsStopSafely) {
  const Params p = test_params();
  const VecX start = inside_limits(0.35, 0.3);
  FakeRobot robot(p, start);
  RosRobotSource source(model(), p);
  const ControllerGroups groups = controller_groups(model(), p.model.frames);
  const std::vector<int>& arm = groups.at("right_arm");
  SensorBatch last;
  ASSERT_TRUE(advance_until(source, [&](const SensorBatch& b) {
    if (!b.joints.empty()) last = b;
    return !b.joints.empty() && !b.wrenches.empty() && source.command_subscribers("right_arm") > 0;
  }, 15.0));
  EXPECT_TRUE(source.take_rejections().empty());

  // the sensor link goes quiet: one safe stop, reported, holding the last known positions
  robot.process->signal(SIGUSR1);
  const auto quiet = Clock::now();
  ASSERT_TRUE(advance_until(source, [&](const SensorBatch& b) {
    if (!b.joints.empty()) last = b;
    return source.holding();
  }, 5.0));
  const double took = std::chrono::duration<double>(Clock::now() - quiet).count();
  EXPECT_GE(took, p.ros.stale_timeout - 0.05);
  EXPECT_LE(took, p.ros.stale_timeout + 0.5);
  auto rejections = source.take_rejections();
  ASSERT_EQ(rejections.size(), 1u) << describe(rejections);
  EXPECT_NE(rejections.front().what.find("safe stop"), std::string::npos) << rejections.front().what;
  EXPECT_NE(rejections.front().what.find(p.ros.topics.joint_states), std::string::npos) << rejections.front().what;
  // the hold reaches the robot (it still listens): the right arm at its last reported positions
  ASSERT_TRUE(poll_until([&] { return robot.received().size() == 1; }, 5.0)) << "no hold trajectory";
  {
    const std::string hold = robot.received().front();
    std::ostringstream expected;
    expected.precision(17);
    expected << last.joints.back().position[arm.front()];
    EXPECT_NE(hold.find("\"points\": 1"), std::string::npos) << hold;
    EXPECT_NE(hold.find(expected.str()), std::string::npos) << hold << " should hold " << expected.str();
  }
  // only once, and motion is refused meanwhile
  source.advance(source.now() + 0.1);
  EXPECT_TRUE(source.take_rejections().empty());
  Commands c;
  c.trajectories.push_back(right_arm_trajectory(arm, inside_limits(0.6, 0.2)));
  c.hands.push_back({Side::kRight, HandCommand::Action::kOpen, 1.0});
  source.send(c);
  rejections = source.take_rejections();
  EXPECT_EQ(rejections.size(), 2u) << describe(rejections);
  EXPECT_TRUE(contains(rejections, "right_arm: refused during the safe stop")) << describe(rejections);
  EXPECT_TRUE(contains(rejections, "right hand: refused during the safe stop")) << describe(rejections);

  // fresh data again: motion is accepted
  robot.process->signal(SIGUSR2);
  ASSERT_TRUE(advance_until(source, [&](const SensorBatch&) { return !source.holding(); }, 5.0));
  const VecX target = inside_limits(0.55, 0.2);
  c = Commands{};
  c.trajectories.push_back(right_arm_trajectory(arm, target));
  source.send(c);
  rejections = source.take_rejections();
  EXPECT_TRUE(rejections.empty()) << describe(rejections);
  EXPECT_TRUE(advance_until(source, [&](const SensorBatch& b) { return right_arm_at(b, arm, target); }, 5.0));
  EXPECT_EQ(robot.received().size(), 2u) << "the hold and the accepted trajectory, not the refused one";

  // the robot dies: stale again, stopped again
  robot.process->stop();
  ASSERT_TRUE(advance_until(source, [&](const SensorBatch&) { return source.holding(); }, 5.0));
  rejections = source.take_rejections();
  EXPECT_TRUE(contains(rejections, "safe stop: joint states")) << describe(rejections);
  EXPECT_FALSE(source.finished());
}

/// In the child process of a death test: a source for the master at `uri` must throw an
/// InputError naming the URI after about connect_timeout (1 s). Exits 0 when it does.
[[noreturn]] void expect_fast_failure(const std::string& uri) {
  Params p;
  p.ros.connect_timeout = 1.0;
  const fs::path home = temp_dir("hs_ros_no_master");
  ::setenv("ROS_MASTER_URI", uri.c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::setenv("ROS_HOME", home.c_str(), 1);
  int status = 0;
  const auto begin = Clock::now();
  try {
    RosRobotSource source(model(), p);
    status = 4;
  } catch (const InputError& e) {
    const double took = std::chrono::duration<double>(Clock::now() - begin).count();
    std::fprintf(stderr, "after %.2f s: %s\n", took, e.what());
    if (std::string(e.what()).find(uri) == std::string::npos) status = 5;
    if (took < 0.9 * p.ros.connect_timeout || took > p.ros.connect_timeout + 1.0) status = 6;
  }
  std::error_code ec;
  fs::remove_all(home, ec);
  std::exit(status);
}

// roscpp keeps the first master it was given, so these run in fresh processes (threadsafe death
// tests re-execute the test binary).

TEST(RosRobot, NoMasterFailsFast) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        // ROS_MASTER_URI unset: named, and roscpp never gets to abort the process
        ::unsetenv("ROS_MASTER_URI");
        try {
          RosRobotSource source(model(), Params{});
          std::exit(2);
        } catch (const InputError& e) {
          if (std::string(e.what()).find("ROS_MASTER_URI") == std::string::npos) std::exit(3);
        }
        // nothing listens on the port
        expect_fast_failure("http://127.0.0.1:" + std::to_string(free_loopback_port()));
      },
      ::testing::ExitedWithCode(0), "no ROS master answers at http://127.0.0.1:[0-9]+ within 1 s");
}

TEST(RosRobot, SilentMasterFailsFast) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        // something accepts connections (the kernel's backlog) but never answers
        const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
        ::listen(fd, 16);
        socklen_t len = sizeof addr;
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
        expect_fast_failure("http://127.0.0.1:" + std::to_string(ntohs(addr.sin_port)));
      },
      ::testing::ExitedWithCode(0), "no ROS master answers at http://127.0.0.1:[0-9]+ within 1 s");
}

}  // namespace
}  // namespace hs
