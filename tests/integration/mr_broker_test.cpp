// The MQTT bridge against a real Mosquitto (the repository's config, ACL and passwords) on a free
// loopback port: a subscriber reconstructs the simulator's Scenes, retained topics survive a
// publisher restart, a broker restart is survived, bad messages are refused with a log line, and
// only the operator may change parameters or send commands.
#include "mr_broker_fixture.hpp"

#include "../unit/model/model_fixture.hpp"
#include "session.hpp"

#include "hs/mr/bridge.hpp"
#include "hs/mr/http_server.hpp"
#include "hs/sim/scenario.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <map>
#include <optional>

namespace hs::mr {
namespace {

using nlohmann::json;
using test::MosquittoBroker;
using test::TestClient;
using test::wait_until;

/// Log lines of a bridge.
class LogCapture {
 public:
  LogSink sink() {
    return [this](LogLevel, const std::string& line) {
      std::lock_guard lock(mutex_);
      lines_.push_back(line);
    };
  }
  std::vector<std::string> lines() const {
    std::lock_guard lock(mutex_);
    return lines_;
  }
  std::size_t count(const std::string& part) const {
    std::size_t n = 0;
    for (const auto& l : lines())
      if (l.find(part) != std::string::npos) ++n;
    return n;
  }
  std::string all() const {
    std::string out;
    for (const auto& l : lines()) out += l + "\n";
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
};

MqttSettings studio_settings(const MosquittoBroker& broker, const std::string& client_id) {
  MqttSettings s;
  s.host = "127.0.0.1";
  s.port = broker.port();
  s.client_id = client_id;
  s.username = "studio";
  s.password_file = broker.password_file("studio").string();
  s.backoff_min = 0.1;
  s.backoff_max = 1.0;
  s.connect_timeout = 10;
  s.rates.cloud = 5;
  s.http.enabled = false;
  return s;
}

RobotDescription description() {
  RobotDescription d;
  d.robot = "floka";
  d.urdf = {"floka.urdf", "http://127.0.0.1:1/robot/floka.urdf", "fnv1a64:0000000000000001", 1};
  d.joints = test::floka().variable_names();
  return d;
}

/// A small scene that changes with `i` (for the tests that do not need the simulator).
ScenePtr synthetic_scene(int i) {
  auto s = std::make_shared<Scene>();
  s->time = 0.01 * i;
  s->joint_positions = VecX::Constant(5, 0.001 * i);
  s->phase = "approach";
  return s;
}

const TopicTree kTopics{"lab", "floka"};

TEST(MrBroker, ASubscriberReconstructsTheSimulatedScene) {
  MosquittoBroker broker;
  TestClient observer(broker, "experimenter", "observer");
  ASSERT_TRUE(observer.connected()) << broker.log();
  observer.subscribe(kTopics.root() + "/#");

  const ParamRegistry registry;
  MqttBridge bridge(studio_settings(broker, "studio-a"), kTopics, registry);
  bridge.set_description(description());
  bridge.set_params(Params{}, 0, 0, "http://127.0.0.1:1/params.json");
  bridge.start();
  ASSERT_TRUE(bridge.wait_connected(30)) << broker.log();

  const Params params;
  const Scenario scenario = load_scenario(std::filesystem::path(HS_SOURCE_DIR) / "config/scenarios/task01_random_give.yaml");
  app::Session session(test::floka(), params, scenario, 7, std::filesystem::path(HS_SOURCE_DIR) / params.motion.bt.directory);
  std::map<long, ScenePtr> by_time;  // what was offered, by its time in ms
  std::vector<CloudPtr> clouds;
  // at least 3 s of simulation, paced so the bridge sees many Scenes; then until enough arrived
  for (int tick = 0; tick < 3000 && !session.finished(); ++tick) {
    session.tick();
    auto scene = std::make_shared<const Scene>(session.scene());
    by_time[std::lround(scene->time * 1000)] = scene;
    if (scene->cloud && (clouds.empty() || clouds.back() != scene->cloud)) clouds.push_back(scene->cloud);
    bridge.offer(scene);
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
    if (tick > 300 && observer.count(kTopics.state()) >= 20 && observer.count(kTopics.cloud()) >= 10) break;
  }
  ASSERT_TRUE(wait_until([&] { return observer.count(kTopics.state()) >= 20 && observer.count(kTopics.cloud()) >= 10; }))
      << observer.count(kTopics.state()) << " states, " << observer.count(kTopics.cloud()) << " chunks";

  // every state message is one of the offered Scenes, within the quantisation
  int matched = 0;
  for (const auto& m : observer.messages(kTopics.state())) {
    EXPECT_LT(m.payload.size() + m.topic.size(), kMaxClientMessage);
    const DecodedState d = decode_state(m.payload, m.topic);
    const auto it = by_time.find(std::lround(d.scene.time * 1000));
    ASSERT_NE(it, by_time.end()) << "no Scene at t = " << d.scene.time;
    const Scene& s = *it->second;
    ++matched;
    EXPECT_EQ(d.scene.phase, s.phase);
    ASSERT_EQ(d.scene.joint_positions.size(), s.joint_positions.size());
    EXPECT_LE((d.scene.joint_positions - s.joint_positions).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-9);
    EXPECT_LE((d.scene.base_pose.translation() - s.base_pose.translation()).norm(), 1e-4);
    EXPECT_EQ(d.scene.object.known, s.object.known);
    if (s.object.known) {
      EXPECT_LE((d.scene.object.pose.translation() - s.object.pose.translation()).norm(), 1e-4);
    }
    EXPECT_EQ(d.scene.otp.integrated_otp.has_value(), s.otp.integrated_otp.has_value());
    EXPECT_EQ(d.scene.hand.state, s.hand.state);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(d.scene.wrenches[k].valid, s.wrenches[k].valid);
      if (s.wrenches[k].valid) {
        EXPECT_LE((d.scene.wrenches[k].force - s.wrenches[k].force).norm(), 0.01);
      }
    }
    EXPECT_EQ(d.scene.robot_gaze_target.has_value(), s.robot_gaze_target.has_value());
    if (s.robot_gaze_target) {
      EXPECT_LE((*d.scene.robot_gaze_target - *s.robot_gaze_target).norm(), 1e-4);
    }
    EXPECT_EQ(d.ready.release, readiness(s).release);
  }
  EXPECT_GE(matched, 20);

  // one complete cloud matches the decimated cloud of its capture within the quantisation
  std::map<std::uint32_t, std::vector<CloudChunk>> chunks;
  for (const auto& m : observer.messages(kTopics.cloud())) {
    EXPECT_LT(m.payload.size() + m.topic.size(), kMaxClientMessage);
    const CloudChunk c = decode_cloud_chunk({reinterpret_cast<const std::uint8_t*>(m.payload.data()), m.payload.size()});
    chunks[c.seq].push_back(c);
  }
  bool compared = false;
  for (const auto& [seq, parts] : chunks) {
    if (static_cast<int>(parts.size()) != parts.front().count) continue;
    const auto cloud = std::find_if(clouds.begin(), clouds.end(), [&](const CloudPtr& c) { return c->stamp == parts.front().t; });
    ASSERT_NE(cloud, clouds.end());
    // the base pose of the Scene the cloud was published with
    const auto scene = std::find_if(by_time.begin(), by_time.end(), [&](const auto& kv) { return kv.second->cloud == *cloud; });
    const auto expected = decimate_cloud(**cloud, scene->second->base_pose, CloudOptions{});
    std::vector<Eigen::Vector3f> got;
    for (const auto& p : parts) got.insert(got.end(), p.points.begin(), p.points.end());
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_LE((got[i] - expected[i]).cwiseAbs().maxCoeff(), 0.0006f) << i;
    compared = true;
    break;
  }
  EXPECT_TRUE(compared) << "no complete cloud among " << chunks.size();

  // the retained description names the joints of state.q; the status is online
  const auto desc = observer.messages(kTopics.description());
  ASSERT_FALSE(desc.empty());
  EXPECT_EQ(json::parse(desc.back().payload).at("joints").get<std::vector<std::string>>(), test::floka().variable_names());
  const auto status = observer.messages(kTopics.status());
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(json::parse(status.back().payload).at("state"), "online");
  EXPECT_FALSE(observer.messages(kTopics.overlay()).empty());
  bridge.stop();
}

TEST(MrBroker, RetainedTopicsSurviveAPublisherRestart) {
  MosquittoBroker broker;
  const ParamRegistry registry;
  Params edited;
  edited.transfer.force.threshold = 0.33;
  Anchor anchor;
  anchor.source = Anchor::Source::kManual;
  anchor.world_in_headset = make_pose({1, 2, 3}, {0, 0, 0.5});
  {
    MqttBridge first(studio_settings(broker, "studio-1"), kTopics, registry);
    first.set_description(description());
    first.set_params(edited, 3, 1.0, "http://x/params.json");
    first.set_anchor(anchor);
    first.start();
    ASSERT_TRUE(first.wait_connected(30));
    TestClient probe(broker, "operator", "probe");
    probe.subscribe(kTopics.params());
    ASSERT_TRUE(wait_until([&] { return probe.count(kTopics.params()) >= 1; }));
    first.stop();
  }
  // the publisher is gone: a new subscriber still gets every retained topic, status offline
  TestClient late(broker, "experimenter", "late");
  late.subscribe(kTopics.root() + "/#");
  ASSERT_TRUE(wait_until([&] {
    return late.count(kTopics.description()) && late.count(kTopics.params()) && late.count(kTopics.anchor()) &&
           late.count(kTopics.status());
  }));
  for (const auto& topic : {kTopics.description(), kTopics.params(), kTopics.anchor(), kTopics.status()})
    EXPECT_TRUE(late.messages(topic).front().retained) << topic;
  EXPECT_EQ(json::parse(late.messages(kTopics.params()).front().payload).at("revision"), 3);
  EXPECT_EQ(json::parse(late.messages(kTopics.anchor()).front().payload).at("source"), "manual");
  EXPECT_EQ(json::parse(late.messages(kTopics.anchor()).front().payload).at("p"), json::parse("[1,2,3]"));
  EXPECT_EQ(json::parse(late.messages(kTopics.status()).front().payload).at("state"), "offline");

  // a second publisher comes back online
  MqttBridge second(studio_settings(broker, "studio-2"), kTopics, registry);
  second.set_description(description());
  second.start();
  ASSERT_TRUE(wait_until([&] {
    const auto st = late.messages(kTopics.status());
    return !st.empty() && json::parse(st.back().payload).at("state") == "online";
  }));
}

TEST(MrBroker, ABrokerRestartIsSurvived) {
  MosquittoBroker broker;
  const ParamRegistry registry;
  LogCapture logs;
  MqttBridge bridge(studio_settings(broker, "studio-r"), kTopics, registry, logs.sink());
  bridge.set_description(description());
  bridge.start();
  ASSERT_TRUE(bridge.wait_connected(30));
  std::atomic<bool> feeding{true};
  std::thread feeder([&] {  // the stack goes on offering Scenes throughout
    for (int i = 0; feeding; ++i) {
      bridge.offer(synthetic_scene(i));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });

  broker.stop();
  EXPECT_TRUE(wait_until([&] { return !bridge.connected(); })) << logs.all();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // a few failed reconnects on the way
  broker.start();  // a fresh broker: nothing retained any more
  EXPECT_TRUE(wait_until([&] { return bridge.connected() && bridge.stats().connects >= 2; })) << logs.all();

  TestClient after(broker, "experimenter", "after");
  after.subscribe(kTopics.root() + "/#");
  EXPECT_TRUE(wait_until([&] { return after.count(kTopics.description()) && after.count(kTopics.state()) >= 5; }))
      << logs.all();
  ASSERT_FALSE(after.messages(kTopics.description()).empty());
  EXPECT_TRUE(after.messages(kTopics.description()).front().retained) << "re-published after the reconnect";
  EXPECT_EQ(json::parse(after.messages(kTopics.status()).front().payload).at("state"), "online");
  EXPECT_GE(logs.count("lost"), 1u) << logs.all();
  EXPECT_GE(logs.count("reconnected"), 1u) << logs.all();
  feeding = false;
  feeder.join();
}

TEST(MrBroker, BadMessagesAreRejectedWithALogLineAndNothingElseChanges) {
  MosquittoBroker broker;
  const ParamRegistry registry;
  LogCapture logs;
  MqttSettings settings = studio_settings(broker, "studio-v");
  settings.incoming.params_burst = 50;  // this test is about content, not rate
  MqttBridge bridge(settings, kTopics, registry, logs.sink());
  bridge.start();
  ASSERT_TRUE(bridge.wait_connected(30));
  TestClient op(broker, "operator", "operator-console");
  TestClient headset(broker, "experimenter", "hl2-e");

  const std::string set = kTopics.params_set();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"{not json", "not valid JSON"},
      {R"({"v":1,"t":1,"set":{"transfer.force.threshold":1e6}})", "transfer.force.threshold"},
      {R"({"v":1,"t":1,"set":{"transfer.force.threshold":-1}})", "transfer.force.threshold"},
      {R"({"v":1,"t":1,"set":{"no.such.parameter":1}})", "unknown parameter"},
      {R"({"v":9,"t":1,"set":{"transfer.force.threshold":0.3}})", "protocol version"},
      {R"({"v":1,"t":1,"id":")" + std::string(4000, 'x') + R"(","set":{"transfer.force.threshold":0.3}})",
       "exceeds the limit"},
  };
  for (const auto& [payload, problem] : bad) op.publish(set, payload);
  op.publish(kTopics.command(), R"({"v":1,"t":1,"cmd":"dance"})");
  headset.publish(kTopics.headset_pose("hl2-e"), R"({"v":1,"t":1,"frame":"world","p":[0,0,1],"q":[0,0,0,3]})");
  // then one good edit: once it is through, every bad one before it has been handled
  op.publish(set, R"({"v":1,"t":2,"id":"good","set":{"transfer.force.threshold":0.3}})");
  std::vector<ParamEdit> edits;
  ASSERT_TRUE(wait_until([&] {
    for (auto& e : bridge.take_param_edits()) edits.push_back(std::move(e));
    return !edits.empty();
  })) << logs.all();
  ASSERT_EQ(edits.size(), 1u);
  EXPECT_EQ(edits[0].id, "good");
  EXPECT_TRUE(bridge.take_commands().empty());
  EXPECT_TRUE(bridge.take_headset_poses().empty());
  EXPECT_TRUE(wait_until([&] { return bridge.stats().rejected == static_cast<long>(bad.size()) + 2; }))
      << bridge.stats().rejected << "\n" << logs.all();
  for (const auto& [payload, problem] : bad) EXPECT_GE(logs.count(problem), 1u) << problem << "\n" << logs.all();
  EXPECT_EQ(logs.count("mqtt: rejected " + set + ": "), bad.size());
  EXPECT_EQ(logs.count("mqtt: rejected " + kTopics.command() + ": 'cmd' has an unknown value 'dance'"), 1u) << logs.all();
  EXPECT_EQ(logs.count("mqtt: rejected " + kTopics.headset_pose("hl2-e") + ": 'q' must be a unit quaternion"), 1u)
      << logs.all();

  // a flood is rate-limited and summarised, not logged line by line
  for (int i = 0; i < 80; ++i) op.publish(kTopics.command(), R"({"v":1,"t":1,"cmd":"start"})");
  EXPECT_TRUE(wait_until([&] { return bridge.stats().received >= static_cast<long>(bad.size()) + 3 + 80; }));
  const auto commands = bridge.take_commands();
  EXPECT_GE(commands.size(), 4u);  // the burst of 5, one spent on the bad command above
  EXPECT_LT(commands.size(), 80u);
  EXPECT_LE(logs.count("rate limit exceeded"), 10u) << logs.all();
  EXPECT_GE(logs.count("rate limit exceeded"), 1u) << logs.all();
}

TEST(MrBroker, AWrongPasswordIsRefusedAndSaidSo) {
  MosquittoBroker broker;
  const ParamRegistry registry;
  LogCapture logs;
  MqttSettings settings = studio_settings(broker, "studio-wrong");
  settings.password_file = broker.password_file("participant").string();  // studio's name, another's password
  MqttBridge bridge(settings, kTopics, registry, logs.sink());
  bridge.start();
  EXPECT_TRUE(wait_until([&] { return logs.count("failed") >= 1; })) << logs.all();
  EXPECT_FALSE(bridge.connected());
  EXPECT_NE(logs.all().find("as 'studio' failed"), std::string::npos) << logs.all();
}

// TLS (config/mqtt/make_certs.sh, the broker's TLS listener, tls.* of the client config): the
// studio streams through the TLS listener when it trusts the broker's CA, and is refused, saying
// so, when it trusts another one.
TEST(MrBroker, StreamsOverTlsAndRefusesABrokerItDoesNotTrust) {
  MosquittoBroker broker(true);
  ASSERT_GT(broker.tls_port(), 0);
  const ParamRegistry registry;
  LogCapture logs;
  MqttSettings settings = studio_settings(broker, "studio-tls");
  settings.port = broker.tls_port();
  settings.tls.enabled = true;
  settings.tls.ca_file = broker.ca_file().string();
  EXPECT_EQ(settings.server_uri().rfind("ssl://", 0), 0u);
  MqttBridge bridge(settings, kTopics, registry, logs.sink());
  bridge.set_description(description());
  bridge.start();
  ASSERT_TRUE(bridge.wait_connected(30)) << logs.all() << broker.log();
  TestClient sub(broker, "experimenter", "sub-plain");  // the plain listener: the same broker
  sub.subscribe(kTopics.state());
  for (int i = 0; i < 200 && sub.count(kTopics.state()) < 5; ++i) {
    bridge.offer(synthetic_scene(i));
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  EXPECT_GE(sub.count(kTopics.state()), 5u) << logs.all();
  bridge.stop();

  // another CA: the broker's certificate is not trusted
  const std::filesystem::path other = broker.dir() / "other_ca";
  const std::string make = std::string(HS_SOURCE_DIR) + "/config/mqtt/make_certs.sh " + other.string() + " >/dev/null";
  ASSERT_EQ(std::system(make.c_str()), 0);
  LogCapture refused;
  MqttSettings untrusting = settings;
  untrusting.client_id = "studio-untrusting";
  untrusting.tls.ca_file = (other / "ca.crt").string();
  MqttBridge stranger(untrusting, kTopics, registry, refused.sink());
  stranger.start();
  EXPECT_TRUE(wait_until([&] { return refused.count("failed") >= 1; })) << refused.all();
  EXPECT_FALSE(stranger.connected());
  EXPECT_NE(refused.all().find(settings.server_uri()), std::string::npos) << refused.all();
}

TEST(MrBroker, OnlyTheOperatorMayChangeParametersOrSendCommands) {
  MosquittoBroker broker;
  const ParamRegistry registry;
  MqttBridge bridge(studio_settings(broker, "studio-acl"), kTopics, registry);
  bridge.set_description(description());
  bridge.start();
  ASSERT_TRUE(bridge.wait_connected(30));
  TestClient participant(broker, "participant", "hl2-p");
  TestClient experimenter(broker, "experimenter", "hl2-x");
  TestClient op(broker, "operator", "operator-console");
  participant.subscribe(kTopics.root() + "/#");

  const std::string edit = R"({"v":1,"t":1,"id":"ID","set":{"transfer.force.threshold":0.4}})";
  auto with_id = [&](const std::string& id) { return std::string(edit).replace(edit.find("ID"), 2, id); };
  participant.publish(kTopics.params_set(), with_id("participant"));
  experimenter.publish(kTopics.params_set(), with_id("experimenter"));
  participant.publish(kTopics.command(), R"({"v":1,"t":1,"cmd":"emergency_stop"})");
  experimenter.publish(kTopics.command(), R"({"v":1,"t":1,"cmd":"start"})");
  // a headset may publish its own pose only (its client id), never another's
  const std::string pose = R"({"v":1,"t":1,"frame":"world","p":[1,0,1.6],"q":[0,0,0,1]})";
  participant.publish(kTopics.headset_pose("hl2-x"), pose);
  participant.publish(kTopics.headset_pose("hl2-p"), pose);
  op.publish(kTopics.params_set(), with_id("operator"));

  std::vector<ParamEdit> edits;
  ASSERT_TRUE(wait_until([&] {
    for (auto& e : bridge.take_param_edits()) edits.push_back(std::move(e));
    return !edits.empty();
  }));
  ASSERT_TRUE(wait_until([&] { return !bridge.latest_headset_poses().empty(); }));
  EXPECT_EQ(edits.size(), 1u);
  EXPECT_EQ(edits[0].id, "operator");
  EXPECT_TRUE(bridge.take_commands().empty());
  const auto poses = bridge.latest_headset_poses();
  EXPECT_EQ(poses.size(), 1u);
  EXPECT_TRUE(poses.count("hl2-p"));

  // the participant sees the overlay (and what places it), never the state
  for (int i = 0; i < 100 && participant.count(kTopics.overlay()) < 3; ++i) {
    bridge.offer(synthetic_scene(i));
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  ASSERT_TRUE(wait_until([&] { return participant.count(kTopics.overlay()) >= 3; }));
  EXPECT_GE(participant.count(kTopics.description()), 1u);
  EXPECT_EQ(participant.count(kTopics.state()), 0u);
  EXPECT_EQ(participant.count(kTopics.params_set()), 0u);
  EXPECT_GT(bridge.stats().state_sent, 0);
}

#ifdef HS_EXE
/// `handover-studio serve` streaming the simulator to `broker` for `seconds` (or another command
/// line that streams to it), run in a thread of its own (the studio's password through
/// client.yaml's password_env); join() waits for its end.
class ServeRun {
 public:
  ServeRun(const MosquittoBroker& broker, int seconds)
      : ServeRun(broker, std::string(HS_EXE) + " serve --mqtt mqtt://127.0.0.1:" + std::to_string(broker.port()) +
                             " --site lab --robot-id floka --duration " + std::to_string(seconds) + " --http-port 0 2>&1") {}
  ServeRun(const MosquittoBroker& broker, const std::string& cmd) {
    ::setenv("HS_MQTT_PASSWORD", broker.password("studio").c_str(), 1);
    thread_ = std::thread([this, cmd] {
      FILE* p = ::popen(cmd.c_str(), "r");
      char buf[512];
      while (p && std::fgets(buf, sizeof buf, p)) {
        std::lock_guard lock(mutex_);
        output_ += buf;
      }
      status_ = p ? ::pclose(p) : -1;
    });
  }
  ~ServeRun() { join(); }
  void join() {
    if (thread_.joinable()) thread_.join();
    ::unsetenv("HS_MQTT_PASSWORD");
  }
  std::string output() const {
    std::lock_guard lock(mutex_);
    return output_;
  }
  int status() const { return status_; }

 private:
  mutable std::mutex mutex_;
  std::string output_;
  std::atomic<int> status_{-1};
  std::thread thread_;
};

// An operator's edit of the force threshold; true once the retained parameter state shows revision 1.
bool edit_becomes_revision_one(TestClient& op, TestClient& observer, const std::string& id, double threshold) {
  op.publish(kTopics.params_set(),
             json{{"v", 1}, {"t", 1}, {"id", id}, {"set", {{"transfer.force.threshold", threshold}}}}.dump());
  return wait_until([&] {
    const auto ps = observer.messages(kTopics.params());
    return !ps.empty() && json::parse(ps.back().payload).at("revision") == 1;
  });
}

// The state of the last retained status the observer saw, if any.
std::optional<std::string> last_status(TestClient& observer) {
  const auto msgs = observer.messages(kTopics.status());
  if (msgs.empty()) return std::nullopt;
  return json::parse(msgs.back().payload).at("state").get<std::string>();
}

// `handover-studio serve` as a user runs it: streams the simulator, serves the URDF over HTTP,
// applies an operator's edit with a new revision, stops cleanly after --duration.
TEST(MrServe, StreamsTheSimulatorHeadless) {
  MosquittoBroker broker;
  TestClient observer(broker, "experimenter", "observer");
  observer.subscribe(kTopics.root() + "/#");
  TestClient op(broker, "operator", "operator-console");
  ServeRun serve(broker, 10);
  const bool streaming = wait_until([&] { return observer.count(kTopics.state()) >= 10 && observer.count(kTopics.description()); });
  if (streaming) {
    // the URDF behind the description's URL
    const json desc = json::parse(observer.messages(kTopics.description()).back().payload);
    const std::string url = desc.at("urdf").at("url");
    const int port = std::stoi(url.substr(url.rfind(':') + 1));
    const HttpResponse r = http_get(port, "/robot/floka.urdf");
    EXPECT_EQ(r.status, 200);
    EXPECT_EQ(r.body.size(), desc.at("urdf").at("bytes").get<std::size_t>());
    EXPECT_EQ(content_version(r.body), desc.at("urdf").at("version"));
    EXPECT_TRUE(edit_becomes_revision_one(op, observer, "e1", 0.3));
    const auto ps = observer.messages(kTopics.params());
    EXPECT_DOUBLE_EQ(json::parse(ps.back().payload).at("changed").at("transfer.force.threshold").get<double>(), 0.3);
  }
  serve.join();
  const std::string output = serve.output();
  ASSERT_TRUE(streaming) << output << broker.log();
  EXPECT_EQ(serve.status(), 0) << output;
  EXPECT_NE(output.find("serve: done"), std::string::npos) << output;
  EXPECT_NE(output.find("1 parameter edits"), std::string::npos) << output;
  EXPECT_EQ(last_status(observer), "offline");
}

// serve --recording: a recording replayed into the stack streams like the simulator, its source named.
TEST(MrServe, StreamsARecording) {
  char tmpl[] = "/tmp/hs_serve_rec_XXXXXX";
  const std::string dir = ::mkdtemp(tmpl);
  const std::string bag = dir + "/r.bag";
  const std::string record = std::string(HS_EXE) + " record --duration 3 --out " + bag + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(record.c_str()), 0);
  MosquittoBroker broker;
  TestClient observer(broker, "experimenter", "observer");
  observer.subscribe(kTopics.root() + "/#");
  ServeRun serve(broker, std::string(HS_EXE) + " serve --mqtt mqtt://127.0.0.1:" + std::to_string(broker.port()) +
                             " --site lab --robot-id floka --duration 6 --http-port 0 --recording " + bag + " 2>&1");
  const bool streaming = wait_until([&] { return observer.count(kTopics.state()) >= 20; });
  serve.join();
  const std::string output = serve.output();
  ASSERT_TRUE(streaming) << output << broker.log();
  EXPECT_EQ(serve.status(), 0) << output;
  EXPECT_NE(output.find("serve: recording " + bag), std::string::npos) << output;
  const json state = json::parse(observer.messages(kTopics.state()).back().payload);
  EXPECT_LE(state.at("t").get<double>(), 3.0 + 1e-6) << "a recording of 3 s loops";
  std::system(("rm -rf " + dir).c_str());
}

// A participant's headset (config/mqtt/acl: each headset publishes its own pose) at the person the
// robot tracks becomes the face the robot looks at: the streamed state's face is the headset's.
TEST(MrServe, AParticipantsHeadsetIsThePersonsFace) {
  MosquittoBroker broker;
  TestClient observer(broker, "experimenter", "observer");
  observer.subscribe(kTopics.state());
  TestClient headset(broker, "participant", "hl2");
  ServeRun serve(broker, 12);
  // where the robot sees the person's face (the simulated camera's), newest first
  const double headset_height = 1.93;  // taller than any simulated face
  const auto camera_face = [&]() -> std::optional<json> {
    const auto states = observer.messages(kTopics.state());
    for (auto m = states.rbegin(); m != states.rend(); ++m) {
      const json j = json::parse(m->payload);
      if (j.contains("face") && j.at("face").is_array() && std::abs(j.at("face")[2].get<double>() - headset_height) > 0.01)
        return j.at("face");
    }
    return std::nullopt;
  };
  ASSERT_TRUE(wait_until([&] { return camera_face().has_value(); })) << serve.output();
  // the headset follows the person (as one worn would), at 20 Hz, until its height is the state's face
  bool seen = false;
  for (int i = 0; i < 200 && !seen; ++i) {
    const json at = *camera_face();
    headset.publish(kTopics.headset_pose("hl2"), json{{"v", 1}, {"t", 0.05 * i}, {"frame", "world"},
                                                      {"p", {at[0], at[1], headset_height}}, {"q", {0, 0, 0, 1}}}.dump());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& m : observer.messages(kTopics.state())) {
      const json j = json::parse(m.payload);
      if (j.contains("face") && j.at("face").is_array() && std::abs(j.at("face")[2].get<double>() - headset_height) < 0.01)
        seen = true;
    }
  }
  serve.join();
  const std::string output = serve.output();
  EXPECT_TRUE(seen) << "the state's face is the headset's";
  EXPECT_EQ(serve.status(), 0) << output;
  EXPECT_NE(output.find("headset 'hl2' is at the tracked person"), std::string::npos) << output;
  EXPECT_EQ(output.find("(0 as the participant's face)"), std::string::npos) << output;
}

#ifdef HS_XVFB_RUN
// The studio window streams like serve when it is given a broker: headsets get the state at its
// rate however slowly the window draws (llvmpipe here), and an operator's edit over MQTT reaches
// the session and the window's parameter panel.
TEST(MrGui, TheStudioWindowStreamsWhenGivenABroker) {
  MosquittoBroker broker;
  TestClient observer(broker, "experimenter", "observer");
  observer.subscribe(kTopics.root() + "/#");
  TestClient op(broker, "operator", "operator-console");
  ServeRun gui(broker, std::string(HS_XVFB_RUN) + " -a -s '-screen 0 800x600x24' " + HS_EXE +
                           " gui --frames 120 --width 800 --height 600 --no-vsync --mqtt mqtt://127.0.0.1:" +
                           std::to_string(broker.port()) + " --site lab --robot-id floka --http-port 0 2>&1");
  const bool streaming = wait_until([&] { return observer.count(kTopics.state()) >= 10 && observer.count(kTopics.description()); });
  if (streaming) {
    EXPECT_TRUE(edit_becomes_revision_one(op, observer, "g1", 0.31)) << gui.output();
  }
  gui.join();
  const std::string output = gui.output();
  ASSERT_TRUE(streaming) << output << broker.log();
  EXPECT_EQ(gui.status(), 0) << output;
  EXPECT_NE(output.find("gui: streaming to tcp://127.0.0.1:"), std::string::npos) << output;
  EXPECT_NE(output.find("1 parameter edits"), std::string::npos) << output;
  EXPECT_NE(output.find("parameter revision 1"), std::string::npos) << "the session got the edit\n" << output;
  EXPECT_EQ(last_status(observer), "offline");
}
#endif

// A studio that dies without a goodbye: the broker publishes its last will (status offline, lost).
TEST(MrServe, TheLastWillMarksAKilledStudioOffline) {
  MosquittoBroker broker;
  TestClient observer(broker, "experimenter", "observer");
  observer.subscribe(kTopics.status());
  const std::string port = std::to_string(broker.port()), password = broker.password("studio");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("HS_MQTT_PASSWORD", password.c_str(), 1);
    std::freopen("/dev/null", "w", stdout);
    const std::string url = "mqtt://127.0.0.1:" + port;
    ::execl(HS_EXE, HS_EXE, "serve", "--mqtt", url.c_str(), "--http-port", "0", "--duration", "120",
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  auto last_status = [&] {
    const auto st = observer.messages(kTopics.status());
    return st.empty() ? json::object() : json::parse(st.back().payload);
  };
  struct Reaper {  // the child never outlives the test, whatever fails
    pid_t pid;
    ~Reaper() {
      if (pid > 0 && ::kill(pid, SIGKILL) == 0) ::waitpid(pid, nullptr, 0);
    }
  } reaper{pid};
  const bool online = wait_until([&] { return last_status().value("state", "") == "online"; });
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  reaper.pid = -1;
  ASSERT_TRUE(online) << broker.log();
  ASSERT_TRUE(wait_until([&] { return last_status().value("state", "") == "offline"; })) << broker.log();
  EXPECT_EQ(last_status().value("cause", ""), "lost");
  // and it stays retained for whoever comes later
  TestClient late(broker, "participant", "late");
  late.subscribe(kTopics.status());
  ASSERT_TRUE(wait_until([&] { return late.count(kTopics.status()) >= 1; }));
  EXPECT_EQ(json::parse(late.messages(kTopics.status()).back().payload).value("cause", ""), "lost");
}
#endif

}  // namespace
}  // namespace hs::mr
