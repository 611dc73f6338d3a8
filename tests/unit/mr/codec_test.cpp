// The protocol's encoders and decoders in memory (docs/mr_protocol.md): round trips within the
// quantisation, sizes below the WebSocket limit, and every kind of bad incoming message refused.
#include "hs/common/error.hpp"
#include "hs/mr/bridge.hpp"
#include "hs/mr/codec.hpp"
#include "hs/mr/http_server.hpp"
#include "hs/mr/settings.hpp"
#include "hs/mr/topics.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

namespace hs::mr {
namespace {

using nlohmann::json;

Scene sample_scene() {
  Scene s;
  s.time = 3.217;
  s.phase = "adapt";
  s.param_revision = 4;
  s.base_pose = make_pose({0.1, -0.2, 0.0}, {0, 0, 0.3});
  s.joint_positions = VecX::LinSpaced(31, -1.2, 1.3);
  s.hand_closure = {0.25, 1.0};
  s.object.known = true;
  s.object.holder = "robot";
  s.object.pose = make_pose({0.55, -0.21, 1.02}, {0.1, 0.2, 0.3});
  s.otp.static_otp = Vec3(0.6, -0.2, 1.0);
  s.otp.integrated_otp = Vec3(0.61234, -0.19876, 1.05432);
  s.otp.stage = OtpStage::kBlended;
  s.otp.predicted_end = 4.1234;
  s.hand.state = TrackState::kTracking;
  s.hand.position = {0.9, -0.1, 1.1};
  s.hand.velocity = {-0.4, 0.0, 0.1};
  s.hand.confidence = 0.92;
  s.hand.init_position = Vec3(1.1, -0.1, 0.9);
  s.hand.latency = 0.033;
  s.wrenches[0].side = Side::kRight;
  s.wrenches[0].origin = {0.5, -0.3, 1.0};
  s.wrenches[0].force = {0.123, -2.345, 0.4};
  s.wrenches[0].torque = {0.0123, 0, -0.02};
  s.wrenches[0].valid = true;
  s.wrenches[1].side = Side::kLeft;
  s.wrenches[1].valid = false;
  s.robot_gaze_origin = Vec3(0.05, 0, 1.6);
  s.robot_gaze_target = Vec3(1.2, -0.1, 1.5);
  s.person.face = Vec3(1.2, -0.1, 1.55);
  return s;
}

void expect_near(const Vec3& a, const Vec3& b, double tol) { EXPECT_LT((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose(); }

TEST(MrCodec, StateRoundTripsWithinQuantisation) {
  const Scene s = sample_scene();
  const std::string msg = encode_state(s, 17, 1766041735.1234);
  EXPECT_LT(msg.size() + TopicTree("site", "robot").state().size(), kMaxClientMessage);
  const DecodedState d = decode_state(msg);
  EXPECT_EQ(d.seq, 17u);
  EXPECT_NEAR(d.wall, 1766041735.123, 1e-6);
  EXPECT_NEAR(d.scene.time, s.time, 5e-4);
  EXPECT_EQ(d.scene.phase, "adapt");
  EXPECT_EQ(d.scene.param_revision, 4);
  ASSERT_EQ(d.scene.joint_positions.size(), s.joint_positions.size());
  EXPECT_LT((d.scene.joint_positions - s.joint_positions).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-12);
  expect_near(d.scene.base_pose.translation(), s.base_pose.translation(), 1e-4);
  EXPECT_LT((d.scene.base_pose.linear() - s.base_pose.linear()).norm(), 1e-4);
  EXPECT_TRUE(d.scene.object.known);
  EXPECT_EQ(d.scene.object.holder, "robot");
  EXPECT_LT((d.scene.object.pose.linear() - s.object.pose.linear()).norm(), 1e-4);
  expect_near(*d.scene.otp.integrated_otp, *s.otp.integrated_otp, 1e-4);
  EXPECT_FALSE(d.scene.otp.dynamic_otp);
  EXPECT_EQ(d.scene.otp.stage, OtpStage::kBlended);
  EXPECT_NEAR(*d.scene.otp.predicted_end, 4.1234, 1e-3);
  EXPECT_EQ(d.scene.hand.state, TrackState::kTracking);
  expect_near(d.scene.hand.position, s.hand.position, 1e-4);
  expect_near(*d.scene.hand.init_position, *s.hand.init_position, 1e-4);
  EXPECT_TRUE(d.scene.wrenches[0].valid);
  EXPECT_FALSE(d.scene.wrenches[1].valid);
  expect_near(d.scene.wrenches[0].force, s.wrenches[0].force, 0.01);
  expect_near(d.scene.wrenches[0].torque, s.wrenches[0].torque, 0.001);
  expect_near(*d.scene.robot_gaze_target, *s.robot_gaze_target, 1e-4);
  expect_near(*d.scene.person.face, *s.person.face, 1e-4);
  EXPECT_TRUE(d.ready.release);  // adapt, the robot holds the object
  EXPECT_FALSE(d.ready.grasp);
}

TEST(MrCodec, ADefaultSceneRoundTrips) {
  const DecodedState d = decode_state(encode_state(Scene{}, 0, 0));  // no joints, nothing known
  EXPECT_EQ(d.scene.joint_positions.size(), 0);
  EXPECT_FALSE(d.scene.object.known);
  EXPECT_FALSE(d.scene.wrenches[0].valid);
  EXPECT_FALSE(d.scene.wrenches[1].valid);
  EXPECT_EQ(d.scene.wrenches[1].side, Side::kLeft);
}

TEST(MrCodec, EveryMessageCarriesVersionTimeAndFrame) {
  const Scene s = sample_scene();
  RobotDescription desc{"floka", {"floka.urdf", "http://h/robot/floka.urdf", "fnv1a64:0", 10}, "http://h/robot/",
                        "http://h/robot/manifest.json", "fnv1a64:1", 3, {"a", "b"}};
  const ParamRegistry registry;
  for (const std::string& m : {encode_state(s, 1, 1.0), encode_overlay(s, 1.0), encode_status(true, 1, 1, "sim"),
                               encode_description(desc, 1.0), encode_anchor(Anchor{}, 1.0),
                               encode_params(registry, Params{}, 0, 0, 1, "http://h/params.json")}) {
    const json j = json::parse(m);
    EXPECT_EQ(j.at("v"), 1) << m;
    EXPECT_TRUE(j.at("t").is_number()) << m;
    EXPECT_TRUE(j.at("wall").is_number()) << m;
    EXPECT_TRUE(j.at("frame").is_string()) << m;
    EXPECT_LT(m.size(), kMaxClientMessage - 100) << m;
  }
  const json o = json::parse(encode_overlay(s, 1.0));
  EXPECT_EQ(o.at("otp"), json::parse("[0.6123,-0.1988,1.0543]"));
  EXPECT_EQ(o.at("robot_gives"), true);
  EXPECT_EQ(o.at("ready").at("release"), true);
}

TEST(MrCodec, ParamsStateHoldsChangedLiveValuesAndRevision) {
  const ParamRegistry registry;
  Params p;
  p.transfer.force.threshold = 0.31;
  const json j = json::parse(encode_params(registry, p, 7, 2.0, 1.0, "http://h/params.json"));
  EXPECT_EQ(j.at("revision"), 7);
  ASSERT_EQ(j.at("changed").size(), 1u) << j.dump();
  EXPECT_DOUBLE_EQ(j.at("changed").at("transfer.force.threshold").get<double>(), 0.31);
  EXPECT_EQ(j.at("table").at("version"), "rev7");
  const json table = json::parse(encode_params_table(registry, p, 7));
  EXPECT_GT(table.at("params").size(), 50u);
}

TEST(MrCodec, StateDecoderRejectsBrokenMessages) {
  const std::string good = encode_state(sample_scene(), 1, 1.0);
  EXPECT_NO_THROW(decode_state(good));
  EXPECT_THROW(decode_state("{"), InputError);
  EXPECT_THROW(decode_state("[1,2]"), InputError);
  json j = json::parse(good);
  j["v"] = 2;
  EXPECT_THROW(decode_state(j.dump()), InputError);
  j = json::parse(good);
  j["otp"]["stage"] = "sideways";
  EXPECT_THROW(decode_state(j.dump()), InputError);
  j = json::parse(good);
  j.erase("q");
  try {
    decode_state(j.dump(), "hs/v1/a/b/state");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hs/v1/a/b/state"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'q'"), std::string::npos) << e.what();
  }
}

// ---- the cloud ----------------------------------------------------------------------------------

PointCloud grid_cloud(int w, int h) {
  PointCloud c;
  c.stamp = 2.5;
  c.width = w;
  c.height = h;
  c.camera_pose = make_pose({0.1, 0, 1.5}, {-1.5, 0, -1.57});
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if ((u + v) % 17 == 0) {
        c.points.emplace_back(NAN, NAN, NAN);
        continue;
      }
      c.points.emplace_back(0.004f * (u - w / 2), 0.004f * (v - h / 2), 1.5f + 0.3f * std::sin(0.05f * u));
    }
  return c;
}

TEST(MrCodec, CloudChunksDecodeToTheDecimatedPointsWithinQuantisation) {
  const PointCloud cloud = grid_cloud(320, 240);
  const Iso3 base = make_pose({0.3, 0.1, 0}, {0, 0, 0.5});
  const CloudOptions opt;
  const auto points = decimate_cloud(cloud, base, opt);
  ASSERT_GT(points.size(), 500u);
  ASSERT_LE(static_cast<int>(points.size()), opt.max_points);
  // one point per occupied voxel: no two points share a voxel
  std::set<std::array<long, 3>> voxels;
  for (const auto& p : points)
    EXPECT_TRUE(voxels.insert({std::lround(std::floor(p.x() / opt.voxel)), std::lround(std::floor(p.y() / opt.voxel)),
                               std::lround(std::floor(p.z() / opt.voxel))})
                    .second);
  const auto chunks = encode_cloud(points, cloud.stamp, 1766041735.5, 42, opt);
  const std::string topic = TopicTree("a-long-site-name", "a-long-robot-name").cloud();
  std::vector<Eigen::Vector3f> decoded;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    EXPECT_LT(chunks[i].size() + topic.size(), kMaxClientMessage);
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(chunks[i].data());
    const CloudChunk c = decode_cloud_chunk({bytes, chunks[i].size()});
    EXPECT_EQ(c.seq, 42u);
    EXPECT_EQ(c.index, static_cast<int>(i));
    EXPECT_EQ(c.count, static_cast<int>(chunks.size()));
    EXPECT_EQ(c.total_points, points.size());
    EXPECT_EQ(c.frame, "world");
    EXPECT_DOUBLE_EQ(c.t, 2.5);
    decoded.insert(decoded.end(), c.points.begin(), c.points.end());
  }
  ASSERT_EQ(decoded.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_LE((decoded[i] - points[i]).cwiseAbs().maxCoeff(), 0.0006f);
  // the points are in the world frame: the first valid point transformed by hand
  const Eigen::Vector3f first = ((base * cloud.camera_pose).cast<float>()) * cloud.points[1];
  EXPECT_LT((points.front() - first).norm(), 1e-5f);
}

TEST(MrCodec, CloudDecoderRejectsCorruptChunks) {
  const auto chunks = encode_cloud({{0, 0, 0}, {1, 1, 1}}, 0, 0, 1, CloudOptions{});
  ASSERT_EQ(chunks.size(), 1u);
  const std::string good = chunks[0];
  auto decode = [](const std::string& b) {
    return decode_cloud_chunk({reinterpret_cast<const std::uint8_t*>(b.data()), b.size()}, "cloud");
  };
  EXPECT_EQ(decode(good).points.size(), 2u);
  EXPECT_THROW(decode(good.substr(0, 20)), InputError);            // truncated header
  EXPECT_THROW(decode(good.substr(0, good.size() - 1)), InputError);  // truncated points
  EXPECT_THROW(decode(good + "xx"), InputError);                   // trailing bytes
  std::string bad = good;
  bad[0] = 'X';
  EXPECT_THROW(decode(bad), InputError);
  bad = good;
  bad[4] = 2;  // version
  EXPECT_THROW(decode(bad), InputError);
  bad = good;
  bad[12] = 5;  // chunk index beyond the count
  EXPECT_THROW(decode(bad), InputError);
  // an empty cloud still sends one chunk (clients clear their points)
  EXPECT_EQ(encode_cloud({}, 0, 0, 2, CloudOptions{}).size(), 1u);
}

// ---- incoming -----------------------------------------------------------------------------------

class MrIncoming : public ::testing::Test {
 protected:
  const ParamRegistry registry;
  const TopicTree topics{"lab", "floka"};
  IncomingValidator v{topics.root(), registry};
  double now = 1000.0;

  mr::Incoming in(const std::string& topic, const std::string& payload, bool retained = false) {
    now += 1.0;  // well within every rate
    return v.decode(topic, payload, retained, now);
  }
  std::string problem(const mr::Incoming& r) {
    const auto* rej = std::get_if<Rejection>(&r);
    return rej ? rej->problem : std::string();
  }
};

TEST_F(MrIncoming, AcceptsAValidParameterEditWithEveryValueChecked) {
  const auto r = in(topics.params_set(), R"({"v":1,"t":1.5,"frame":"","id":"op-1","set":{"transfer.force.threshold":0.3}})");
  const auto* e = std::get_if<ParamEdit>(&r);
  ASSERT_TRUE(e) << problem(r);
  EXPECT_EQ(e->id, "op-1");
  ASSERT_EQ(e->values.size(), 1u);
  EXPECT_EQ(e->values[0].first, "transfer.force.threshold");
  EXPECT_DOUBLE_EQ(std::get<double>(e->values[0].second), 0.3);
  // the edit applies through the registry without any further check failing
  Params p;
  for (const auto& [name, value] : e->values) registry.set(p, name, value);
  EXPECT_DOUBLE_EQ(p.transfer.force.threshold, 0.3);
}

TEST_F(MrIncoming, RejectsBadParameterEditsNamingTheProblem) {
  const std::string t = topics.params_set();
  const ParamSpec* threshold = registry.find("transfer.force.threshold");
  ASSERT_TRUE(threshold && threshold->live);
  // a parameter that is not live-tunable
  std::string fixed;
  for (const auto& s : registry.specs())
    if (!s.live && s.type == ParamType::kDouble) fixed = s.name;
  ASSERT_FALSE(fixed.empty());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not json", "not valid JSON"},
      {"[1]", "expected a JSON object"},
      {R"({"t":1,"set":{"transfer.force.threshold":0.3}})", "protocol version"},
      {R"({"v":1,"set":{"transfer.force.threshold":0.3}})", "missing field 't'"},
      {R"({"v":1,"t":1,"set":{}})", "non-empty object"},
      {R"({"v":1,"t":1,"set":{"transfer.force.threshol":0.3}})", "unknown parameter"},
      {R"({"v":1,"t":1,"set":{")" + fixed + R"(":0.3}})", "not live-tunable"},
      {R"({"v":1,"t":1,"set":{"transfer.force.threshold":"high"}})", "must be"},
      {R"({"v":1,"t":1,"set":{"transfer.force.threshold":1e9}})", "transfer.force.threshold"},
      {R"({"v":1,"t":1,"set":{"transfer.force.threshold":0.3},"id":7})", "'id' must be a string"},
      {R"({"v":1,"t":1,"set":{"transfer.force.threshold":0.3,"transfer.force.threshol":1}})", "unknown parameter"},
  };
  for (const auto& [payload, expected] : cases) {
    const auto r = in(t, payload);
    EXPECT_NE(problem(r).find(expected), std::string::npos) << payload << " -> '" << problem(r) << "'";
  }
  // oversized, and retained
  const std::string big = R"({"v":1,"t":1,"id":")" + std::string(3000, 'x') + R"(","set":{"transfer.force.threshold":0.3}})";
  EXPECT_NE(problem(in(t, big)).find("exceeds the limit"), std::string::npos);
  EXPECT_NE(problem(in(t, R"({"v":1,"t":1,"set":{"transfer.force.threshold":0.3}})", true)).find("retained"),
            std::string::npos);
}

TEST_F(MrIncoming, EnforcesTheRatePerTopic) {
  const std::string msg = R"({"v":1,"t":1,"cmd":"start"})";
  int accepted = 0, limited = 0;
  for (int i = 0; i < 20; ++i) {  // 20 messages in 0.2 s: the burst of 5 passes
    const auto r = v.decode(topics.command(), msg, false, 2000.0 + 0.01 * i);
    if (std::holds_alternative<OperatorCommand>(r)) ++accepted;
    else if (std::get<Rejection>(r).rate_limited) ++limited;
  }
  EXPECT_EQ(accepted, 5);
  EXPECT_EQ(limited, 15);
  EXPECT_TRUE(std::holds_alternative<OperatorCommand>(v.decode(topics.command(), msg, false, 2001.0)));
}

TEST_F(MrIncoming, DecodesCommandsAndRejectsUnknownOnes) {
  const auto r = in(topics.command(), R"({"v":1,"t":1,"frame":"","cmd":"emergency_stop"})");
  ASSERT_TRUE(std::holds_alternative<OperatorCommand>(r)) << problem(r);
  EXPECT_EQ(std::get<OperatorCommand>(r).kind, CommandKind::kEmergencyStop);
  EXPECT_NE(problem(in(topics.command(), R"({"v":1,"t":1,"cmd":"self_destruct"})")).find("unknown value"),
            std::string::npos);
  EXPECT_NE(problem(in(topics.root() + "/state", R"({"v":1})")).find("accepts nothing"), std::string::npos);
  EXPECT_NE(problem(in("hs/v1/other/floka/command", R"({"v":1,"t":1,"cmd":"start"})")).find("not a topic of this studio"),
            std::string::npos);
}

TEST_F(MrIncoming, HeadsetPosesAreCheckedAndExpressedInTheWorldFrame) {
  const std::string t = topics.headset_pose("hl2-a");
  auto r = in(t, R"({"v":1,"t":5.0,"frame":"world","p":[1,0.5,1.6],"q":[0,0,0.7071068,0.7071068],"gaze":[0,-1,0]})");
  ASSERT_TRUE(std::holds_alternative<HeadsetPose>(r)) << problem(r);
  const HeadsetPose& p = std::get<HeadsetPose>(r);
  EXPECT_EQ(p.headset, "hl2-a");
  expect_near(p.pose.translation(), {1, 0.5, 1.6}, 1e-9);
  expect_near(*p.gaze, {0, -1, 0}, 1e-9);
  // frame "headset" needs an anchor
  const std::string in_headset = R"({"v":1,"t":5.0,"frame":"headset","p":[1,0,0],"q":[0,0,0,1]})";
  EXPECT_NE(problem(in(t, in_headset)).find("needs an anchor"), std::string::npos);
  Anchor a;
  a.source = Anchor::Source::kManual;
  a.world_in_headset = make_pose({2, 0, 0}, {0, 0, 0});  // the world origin is at x = 2 in the headset frame
  v.set_anchor(a);
  r = in(t, in_headset);
  ASSERT_TRUE(std::holds_alternative<HeadsetPose>(r)) << problem(r);
  expect_near(std::get<HeadsetPose>(r).pose.translation(), {-1, 0, 0}, 1e-9);
  for (const auto& [payload, expected] : std::vector<std::pair<std::string, std::string>>{
           {R"({"v":1,"t":5,"frame":"world","p":[1,0,0],"q":[0,0,0,2]})", "unit quaternion"},
           {R"({"v":1,"t":5,"frame":"world","p":[100,0,0],"q":[0,0,0,1]})", "away"},
           {R"({"v":1,"t":5,"frame":"world","p":[1,0],"q":[0,0,0,1]})", "array of 3"},
           {R"({"v":1,"t":5,"frame":"mars","p":[1,0,0],"q":[0,0,0,1]})", "'frame'"},
           {R"({"v":1,"t":5,"frame":"world","p":[1,0,0],"q":[0,0,0,1],"gaze":[0,0,3]})", "unit vector"},
       })
    EXPECT_NE(problem(in(t, payload)).find(expected), std::string::npos) << payload << " -> " << problem(in(t, payload));
  EXPECT_NE(problem(in(topics.root() + "/headset/a+b/pose", in_headset)).find("invalid headset id"), std::string::npos);
}

// ---- queues, settings, HTTP ---------------------------------------------------------------------

TEST(MrParticipant, TheHeadsetAtTheTrackedPersonIsTheirFace) {
  Scene scene;
  scene.base_pose = make_pose({0.5, 0.0, 0.0}, {0, 0, 0});  // the robot stands 0.5 m along world x
  scene.person.floor_position = Eigen::Vector2d(1.2, 0.2);   // tracked, base frame
  HeadsetPose pose;
  pose.headset = "hl2";
  pose.pose = make_pose({1.75, 0.25, 1.6}, {0, 0, 0});  // world: 1.25 m in front of the base
  const auto face = participant_face(pose, scene, 0.5, 3.0);
  ASSERT_TRUE(face);
  expect_near(face->position, {1.25, 0.25, 1.6}, 1e-9);  // in the base frame
  expect_near(face->gaze, {0, 0, -1}, 1e-9);             // no gaze sent: the headset's forward (-z)
  EXPECT_DOUBLE_EQ(face->stamp, 3.0);
  pose.gaze = Vec3(-1, 0, 0);
  expect_near(participant_face(pose, scene, 0.5, 3.0)->gaze, {-1, 0, 0}, 1e-9);
  // an experimenter's headset across the room, or nobody tracked: no face
  pose.pose = make_pose({3.5, -1.5, 1.7}, {0, 0, 0});
  EXPECT_FALSE(participant_face(pose, scene, 0.5, 3.0));
  pose.pose = make_pose({1.75, 0.25, 1.6}, {0, 0, 0});
  scene.person.floor_position.reset();
  EXPECT_FALSE(participant_face(pose, scene, 0.5, 3.0));
}

TEST(MrPublishQueues, DropOldestPerTopicAndServeSmallBeforeBulk) {
  PublishQueues q;
  using Lane = PublishQueues::Lane;
  for (int i = 0; i < 10; ++i) q.push({"cloud", "c" + std::to_string(i)}, Lane::kBulk, 4);
  for (int i = 0; i < 5; ++i) q.push({"state", "s" + std::to_string(i)}, Lane::kSmall, 2);
  q.push({"status", "online", 1, true}, Lane::kControl, 4);
  EXPECT_EQ(q.dropped(), 6 + 3);
  EXPECT_EQ(q.pop(true)->payload, "online");
  EXPECT_EQ(q.pop(true)->payload, "s3");  // the oldest state kept
  EXPECT_EQ(q.pop(false)->payload, "s4");
  EXPECT_FALSE(q.pop(false));  // only clouds left, and bulk not allowed now
  EXPECT_EQ(q.pop(true)->payload, "c6");
  q.clear();
  EXPECT_TRUE(q.empty());
}

TEST(MrSettings, LoadsTheRepositoryClientFileAndRejectsBadOnes) {
  const MqttSettings s = load_mqtt_settings(std::string(HS_SOURCE_DIR) + "/config/mqtt/client.yaml");
  EXPECT_EQ(s.username, "studio");
  EXPECT_EQ(s.port, 1883);
  EXPECT_DOUBLE_EQ(s.rates.state, 30);
  EXPECT_GE(s.paho_buffer, 1000);
  const std::string dir = ::testing::TempDir();
  const std::string bad = dir + "/bad_client.yaml";
  std::ofstream(bad) << "host: x\nrates:\n  stat: 30\n";
  try {
    load_mqtt_settings(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_client.yaml:3"), std::string::npos) << e.what();
  }
  std::ofstream(bad) << "rates: {state: 1000}\n";
  EXPECT_THROW(load_mqtt_settings(bad), InputError);
}

TEST(MrSettings, UrlsAndPasswords) {
  MqttSettings s;
  apply_mqtt_url(s, "mqtt://broker.lab:1999");
  EXPECT_EQ(s.server_uri(), "tcp://broker.lab:1999");
  apply_mqtt_url(s, "mqtts://broker.lab");
  EXPECT_EQ(s.server_uri(), "ssl://broker.lab:8883");
  for (const char* bad : {"http://x:1", "mqtt://:1883", "mqtt://x:99999", "mqtt://x:12a"})
    EXPECT_THROW(apply_mqtt_url(s, bad), InputError) << bad;
  const std::string file = ::testing::TempDir() + "/studio.pass";
  std::ofstream(file) << "s3cret\n";
  s.password_file = file;
  EXPECT_EQ(s.password(), "s3cret");
  s.password_env = "HS_TEST_MQTT_PASSWORD_UNSET";
  EXPECT_EQ(s.password(), "s3cret");  // the variable is unset: the file
  ::setenv("HS_TEST_MQTT_PASSWORD_SET", "from-env", 1);
  s.password_env = "HS_TEST_MQTT_PASSWORD_SET";
  EXPECT_EQ(s.password(), "from-env");
  s.password_env.clear();
  s.password_file = file + ".missing";
  EXPECT_THROW(s.password(), InputError);
}

TEST(MrHttp, ServesGivenDocumentsOnly) {
  HttpServer server("127.0.0.1", 0);
  ASSERT_GT(server.port(), 0);
  const auto refs = server.add_directory("/robot/", std::string(HS_SOURCE_DIR) + "/assets/robots/floka",
                                         "http://127.0.0.1:" + std::to_string(server.port()) + "/robot/");
  ASSERT_GT(refs.size(), 5u);
  const auto urdf = std::find_if(refs.begin(), refs.end(), [](const AssetRef& r) { return r.path == "floka.urdf"; });
  ASSERT_NE(urdf, refs.end());
  const HttpResponse r = http_get(server.port(), "/robot/floka.urdf");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body.size(), urdf->bytes);
  EXPECT_EQ(content_version(r.body), urdf->version);
  EXPECT_NE(r.headers.find("Access-Control-Allow-Origin: *"), std::string::npos);
  EXPECT_EQ(http_get(server.port(), "/robot/../../etc/passwd").status, 404);
  EXPECT_EQ(http_get(server.port(), "/robot/meshes/base.stl", "HEAD").body.size(), 0u);
  EXPECT_EQ(http_get(server.port(), "/robot/floka.urdf", "POST").status, 405);
  server.set_document("/params.json", "{}", "application/json");
  EXPECT_EQ(http_get(server.port(), "/params.json").body, "{}");
}

// The web client's folder: only what files.json lists (page files and the node_modules files the
// page imports), with types a browser accepts for module scripts; nothing else of the folder.
TEST(MrHttp, ServesTheWebClientsListedFilesOnly) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("hs_web_client_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "node_modules/lib/dist");
  auto write = [&](const fs::path& rel, const std::string& text) { std::ofstream(dir / rel) << text; };
  write("index.html", "<!doctype html><title>c</title>");
  write("client.js", "export const x = 1;");
  write("secret.txt", "not listed");
  write("node_modules/lib/dist/lib.js", "export default 2;");
  write("node_modules/lib/package.json", "{}");
  write("files.json", R"({"page":["index.html","client.js"],"node_modules":["lib/dist/lib.js"]})");
  HttpServer server("127.0.0.1", 0);
  EXPECT_EQ(serve_web_client(server, dir), 3u);
  const HttpResponse page = http_get(server.port(), "/client/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.body, "<!doctype html><title>c</title>");
  EXPECT_NE(page.headers.find("Content-Type: text/html"), std::string::npos);
  EXPECT_EQ(http_get(server.port(), "/client/index.html?broker=ws://x:9001&site=lab").status, 200);
  const HttpResponse js = http_get(server.port(), "/client/node_modules/lib/dist/lib.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_NE(js.headers.find("Content-Type: text/javascript"), std::string::npos);
  const HttpResponse moved = http_get(server.port(), "/client");
  EXPECT_EQ(moved.status, 301);
  EXPECT_NE(moved.headers.find("Location: /client/"), std::string::npos);
  for (const char* path : {"/client/secret.txt", "/client/files.json", "/client/node_modules/lib/package.json",
                           "/client/../secret.txt", "/client/node_modules/../secret.txt", "/secret.txt"})
    EXPECT_EQ(http_get(server.port(), path).status, 404) << path;
  // a list that names anything outside, or a file that is not there, is refused whole
  for (const char* bad : {R"({"page":["../secret.txt"]})", R"({"page":["/etc/passwd"]})",
                          R"({"page":["index.html"],"node_modules":["lib/../../secret.txt"]})",
                          R"({"page":["node_modules/lib/package.json"]})", R"({"page":["missing.js"]})",
                          R"({"page":"index.html"})", "not json"}) {
    write("files.json", bad);
    HttpServer other("127.0.0.1", 0);
    EXPECT_THROW(serve_web_client(other, dir), InputError) << bad;
    EXPECT_EQ(http_get(other.port(), "/client/").status, 404) << bad;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hs::mr
