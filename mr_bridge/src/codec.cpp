#include "hs/mr/codec.hpp"

#include "hs/common/error.hpp"
#include "hs/mr/topics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <unordered_set>

namespace hs::mr {

using nlohmann::json;

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string content_version(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

// Rounding steps of the protocol (docs: conventions).
constexpr double kPos = 1e4, kJoint = 1e4, kQuat = 1e5, kForce = 1e2, kTorque = 1e3, kTime = 1e3;

json num(double x, double per_unit) {
  if (!std::isfinite(x)) return nullptr;
  return std::round(x * per_unit) / per_unit;
}
json vec(const Vec3& v, double per_unit = kPos) {
  if (!v.allFinite()) return nullptr;
  return json::array({num(v.x(), per_unit), num(v.y(), per_unit), num(v.z(), per_unit)});
}
json vec(const std::optional<Vec3>& v) { return v ? vec(*v) : json(nullptr); }
json quat(const Mat3& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one canonical sign
  return json::array({num(q.x(), kQuat), num(q.y(), kQuat), num(q.z(), kQuat), num(q.w(), kQuat)});
}
json pose(const Iso3& p) { return {{"p", vec(Vec3(p.translation()))}, {"q", quat(p.rotation())}}; }

json envelope(Seconds t, double wall, std::string_view frame) {
  return {{"v", kProtocolVersion}, {"t", num(t, kTime)}, {"wall", num(wall, kTime)}, {"frame", frame}};
}

json param_json(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Vec3>) return json::array({x.x(), x.y(), x.z()});
        else return x;
      },
      v);
}

bool robot_holds(const Scene& s) { return s.object.holder == "robot" || s.object.holder == "both"; }

}  // namespace

Readiness readiness(const Scene& s) {
  Readiness r;
  const bool offering = s.phase == "adapt" || s.phase == "transfer";
  r.release = offering && robot_holds(s);
  r.grasp = offering && s.object.holder == "human";
  return r;
}

std::string encode_status(bool online, Seconds t, double wall, const std::string& source, bool lost) {
  json j = envelope(t, wall, "");
  j["state"] = online ? "online" : "offline";
  j["app"] = "handover-studio";
  j["protocol"] = kProtocolVersion;
  j["source"] = source;
  if (lost) j["cause"] = "lost";
  return j.dump();
}

std::string encode_description(const RobotDescription& d, double wall) {
  json j = envelope(0, wall, "world");
  j["robot"] = d.robot;
  j["urdf"] = {{"url", d.urdf.url}, {"version", d.urdf.version}, {"bytes", d.urdf.bytes}};
  j["assets"] = {{"base", d.assets_base}, {"manifest", d.manifest_url}, {"version", d.manifest_version},
                 {"count", d.asset_count}};
  j["joints"] = d.joints;
  return j.dump();
}

std::string encode_anchor(const Anchor& a, double wall) {
  json j = envelope(a.t, wall, "headset");
  j["source"] = kAnchorSourceNames[static_cast<int>(a.source)];
  const json p = pose(a.world_in_headset);
  j["p"] = p["p"];
  j["q"] = p["q"];
  j["residual"] = a.residual ? num(*a.residual, kPos) : json(nullptr);
  return j.dump();
}

std::string encode_params(const ParamRegistry& registry, const Params& params, int revision, Seconds t, double wall,
                          const std::string& table_url) {
  json j = envelope(t, wall, "");
  j["revision"] = revision;
  json changed = json::object();
  for (std::size_t i = 0; i < registry.specs().size(); ++i) {
    const ParamSpec& spec = registry.specs()[i];
    if (!spec.live) continue;
    const ParamValue v = registry.get(params, i);
    if (v != spec.default_value) changed[spec.name] = param_json(v);
  }
  j["changed"] = changed;
  j["table"] = {{"url", table_url}, {"version", "rev" + std::to_string(revision)}};
  std::string out = j.dump();
  if (out.size() > kMaxClientMessage - 200) {
    j["changed"] = nullptr;
    j["truncated"] = true;
    out = j.dump();
  }
  return out;
}

std::string encode_params_table(const ParamRegistry& registry, const Params& params, int revision) {
  json rows = json::array();
  for (std::size_t i = 0; i < registry.specs().size(); ++i) {
    const ParamSpec& spec = registry.specs()[i];
    if (!spec.live) continue;
    rows.push_back({{"name", spec.name},
                    {"type", to_string(spec.type)},
                    {"unit", spec.unit},
                    {"min", std::isfinite(spec.min) ? json(spec.min) : json(nullptr)},
                    {"max", std::isfinite(spec.max) ? json(spec.max) : json(nullptr)},
                    {"choices", spec.choices},
                    {"doc", spec.doc},
                    {"value", param_json(registry.get(params, i))},
                    {"default", param_json(spec.default_value)}});
  }
  return json{{"v", kProtocolVersion}, {"revision", revision}, {"params", rows}}.dump(1);
}

std::string encode_state(const Scene& s, std::uint64_t seq, double wall) {
  json j = envelope(s.time, wall, "world");
  j["seq"] = seq;
  j["phase"] = s.phase;
  j["param_rev"] = s.param_revision;
  j["base"] = pose(s.base_pose);
  json q = json::array();
  for (Eigen::Index i = 0; i < s.joint_positions.size(); ++i) q.push_back(num(s.joint_positions[i], kJoint));
  j["q"] = q;
  j["hands"] = json::array({num(s.hand_closure[0], kJoint), num(s.hand_closure[1], kJoint)});
  if (s.object.known) {
    json o = pose(s.object.pose);
    o["holder"] = s.object.holder;
    j["object"] = o;
  } else {
    j["object"] = nullptr;
  }
  j["otp"] = {{"static", vec(s.otp.static_otp)},
              {"dynamic", vec(s.otp.dynamic_otp)},
              {"integrated", vec(s.otp.integrated_otp)},
              {"stage", kOtpStageNames[static_cast<int>(s.otp.stage)]},
              {"end", s.otp.predicted_end ? num(*s.otp.predicted_end, kTime) : json(nullptr)}};
  j["hand"] = {{"state", kTrackStateNames[static_cast<int>(s.hand.state)]},
               {"p", vec(s.hand.position)},
               {"v", vec(s.hand.velocity)},
               {"conf", num(s.hand.confidence, 1e3)},
               {"init", vec(s.hand.init_position)},
               {"latency", num(s.hand.latency, kTime)}};
  json w = json::object();
  for (std::size_t k = 0; k < s.wrenches.size(); ++k) {  // index = side (right, left), as the SceneBuilder fills them
    const SceneWrench& sw = s.wrenches[k];
    json e = {{"valid", sw.valid}};
    if (sw.valid) {
      e["o"] = vec(sw.origin);
      e["f"] = vec(sw.force, kForce);
      e["tau"] = vec(sw.torque, kTorque);
    }
    w[std::string(kSideNames[k])] = e;
  }
  j["wrench"] = w;
  j["gaze"] = {{"origin", vec(s.robot_gaze_origin)}, {"target", vec(s.robot_gaze_target)}};
  j["face"] = vec(s.person.face);
  j["reach_goal"] = vec(s.reach_goal);
  const Readiness r = readiness(s);
  j["ready"] = {{"release", r.release}, {"grasp", r.grasp}};
  return j.dump();
}

std::string encode_overlay(const Scene& s, double wall) {
  json j = envelope(s.time, wall, "world");
  j["phase"] = s.phase;
  const auto& otp = s.otp.integrated_otp ? s.otp.integrated_otp : s.otp.static_otp;
  j["otp"] = vec(otp);
  j["otp_stage"] = kOtpStageNames[static_cast<int>(s.otp.stage)];
  const bool tracking = s.hand.state == TrackState::kTracking || s.hand.state == TrackState::kRecovering;
  j["hand"] = tracking ? vec(s.hand.position) : json(nullptr);
  j["object"] = s.object.known ? vec(Vec3(s.object.pose.translation())) : json(nullptr);
  const Readiness r = readiness(s);
  j["ready"] = {{"release", r.release}, {"grasp", r.grasp}};
  if (robot_holds(s)) j["robot_gives"] = true;
  else if (s.object.holder == "human") j["robot_gives"] = false;
  else j["robot_gives"] = nullptr;
  return j.dump();
}

// ---- decoding state -----------------------------------------------------------------------------

namespace {

/// Field access that throws InputError naming the topic and the field.
struct Reader {
  const std::string& topic;

  [[noreturn]] void fail(const std::string& what) const { throw InputError({topic}, what); }

  const json& at(const json& obj, const char* key) const {
    if (!obj.is_object()) fail("expected an object holding '" + std::string(key) + "'");
    const auto it = obj.find(key);
    if (it == obj.end()) fail("missing field '" + std::string(key) + "'");
    return *it;
  }
  double number(const json& v, const std::string& name) const {
    if (!v.is_number()) fail("'" + name + "' must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail("'" + name + "' must be finite");
    return x;
  }
  std::string string(const json& v, const std::string& name) const {
    if (!v.is_string()) fail("'" + name + "' must be a string");
    return v.get<std::string>();
  }
  bool boolean(const json& v, const std::string& name) const {
    if (!v.is_boolean()) fail("'" + name + "' must be true or false");
    return v.get<bool>();
  }
  template <int N>
  Eigen::Matrix<double, N, 1> array(const json& v, const std::string& name) const {
    if (!v.is_array() || v.size() != N) fail("'" + name + "' must be an array of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = number(v[static_cast<std::size_t>(i)], name);
    return out;
  }
  std::optional<Vec3> opt_vec(const json& v, const std::string& name) const {
    if (v.is_null()) return std::nullopt;
    return array<3>(v, name);
  }
  Iso3 pose(const json& obj, const std::string& name) const {
    const Vec3 p = array<3>(at(obj, "p"), name + ".p");
    const Eigen::Vector4d q = array<4>(at(obj, "q"), name + ".q");
    if (std::abs(q.norm() - 1.0) > 0.02) fail("'" + name + ".q' must be a unit quaternion");
    Iso3 out = Iso3::Identity();
    out.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
    out.translation() = p;
    return out;
  }
  template <std::size_t N>
  int name_index(const json& v, const std::string& name, const std::string_view (&names)[N]) const {
    const std::string s = string(v, name);
    for (std::size_t i = 0; i < N; ++i)
      if (names[i] == s) return static_cast<int>(i);
    fail("'" + name + "' has an unknown value '" + s + "'");
  }
};

json parse_object(std::string_view payload, const std::string& topic) {
  json j = json::parse(payload, nullptr, false);
  if (j.is_discarded()) throw InputError({topic}, "not valid JSON");
  if (!j.is_object()) throw InputError({topic}, "expected a JSON object");
  const auto v = j.find("v");
  if (v == j.end() || !v->is_number_integer() || v->get<std::int64_t>() != kProtocolVersion)
    throw InputError({topic}, "missing or unsupported protocol version 'v' (expected 1)");
  return j;
}

}  // namespace

DecodedState decode_state(std::string_view payload, const std::string& topic) {
  const json j = parse_object(payload, topic);
  const Reader r{topic};
  DecodedState out;
  Scene& s = out.scene;
  s.time = r.number(r.at(j, "t"), "t");
  out.wall = r.number(r.at(j, "wall"), "wall");
  if (r.string(r.at(j, "frame"), "frame") != "world") r.fail("'frame' must be 'world'");
  const json& seq = r.at(j, "seq");
  if (!seq.is_number_unsigned()) r.fail("'seq' must be a non-negative integer");
  out.seq = seq.get<std::uint64_t>();
  s.phase = r.string(r.at(j, "phase"), "phase");
  s.param_revision = static_cast<int>(r.number(r.at(j, "param_rev"), "param_rev"));
  s.base_pose = r.pose(r.at(j, "base"), "base");
  const json& q = r.at(j, "q");
  if (!q.is_array()) r.fail("'q' must be an array");
  s.joint_positions.resize(static_cast<Eigen::Index>(q.size()));
  for (std::size_t i = 0; i < q.size(); ++i) s.joint_positions[static_cast<Eigen::Index>(i)] = r.number(q[i], "q");
  const Eigen::Vector2d hands = r.array<2>(r.at(j, "hands"), "hands");
  s.hand_closure = {hands[0], hands[1]};
  const json& obj = r.at(j, "object");
  if (!obj.is_null()) {
    s.object.known = true;
    s.object.pose = r.pose(obj, "object");
    s.object.holder = r.string(r.at(obj, "holder"), "object.holder");
  }
  const json& otp = r.at(j, "otp");
  s.otp.static_otp = r.opt_vec(r.at(otp, "static"), "otp.static");
  s.otp.dynamic_otp = r.opt_vec(r.at(otp, "dynamic"), "otp.dynamic");
  s.otp.integrated_otp = r.opt_vec(r.at(otp, "integrated"), "otp.integrated");
  s.otp.stage = static_cast<OtpStage>(r.name_index(r.at(otp, "stage"), "otp.stage", kOtpStageNames));
  if (const json& end = r.at(otp, "end"); !end.is_null()) s.otp.predicted_end = r.number(end, "otp.end");
  const json& hand = r.at(j, "hand");
  s.hand.state = static_cast<TrackState>(r.name_index(r.at(hand, "state"), "hand.state", kTrackStateNames));
  s.hand.position = r.opt_vec(r.at(hand, "p"), "hand.p").value_or(Vec3::Zero());
  s.hand.velocity = r.opt_vec(r.at(hand, "v"), "hand.v").value_or(Vec3::Zero());
  s.hand.confidence = r.number(r.at(hand, "conf"), "hand.conf");
  s.hand.init_position = r.opt_vec(r.at(hand, "init"), "hand.init");
  s.hand.latency = r.number(r.at(hand, "latency"), "hand.latency");
  const json& w = r.at(j, "wrench");
  for (int k = 0; k < 2; ++k) {
    const std::string side(kSideNames[k]);
    const json& e = r.at(w, side.c_str());
    SceneWrench& sw = s.wrenches[static_cast<std::size_t>(k)];
    sw.side = static_cast<Side>(k);
    sw.valid = r.boolean(r.at(e, "valid"), "wrench." + side + ".valid");
    if (!sw.valid) continue;
    sw.origin = r.array<3>(r.at(e, "o"), "wrench." + side + ".o");
    sw.force = r.array<3>(r.at(e, "f"), "wrench." + side + ".f");
    sw.torque = r.array<3>(r.at(e, "tau"), "wrench." + side + ".tau");
  }
  const json& gaze = r.at(j, "gaze");
  s.robot_gaze_origin = r.opt_vec(r.at(gaze, "origin"), "gaze.origin");
  s.robot_gaze_target = r.opt_vec(r.at(gaze, "target"), "gaze.target");
  s.person.face = r.opt_vec(r.at(j, "face"), "face");
  s.reach_goal = r.opt_vec(r.at(j, "reach_goal"), "reach_goal");
  const json& ready = r.at(j, "ready");
  out.ready.release = r.boolean(r.at(ready, "release"), "ready.release");
  out.ready.grasp = r.boolean(r.at(ready, "grasp"), "ready.grasp");
  return out;
}

// ---- the binary cloud ---------------------------------------------------------------------------

namespace {

constexpr std::size_t kCloudFixedHeader = 57;  // up to the frame name (docs: cloud)

void put_u8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
void put_u16(std::string& b, std::uint16_t v) {
  put_u8(b, static_cast<std::uint8_t>(v & 0xff));
  put_u8(b, static_cast<std::uint8_t>(v >> 8));
}
void put_u32(std::string& b, std::uint32_t v) {
  put_u16(b, static_cast<std::uint16_t>(v & 0xffff));
  put_u16(b, static_cast<std::uint16_t>(v >> 16));
}
void put_u64(std::string& b, std::uint64_t v) {
  put_u32(b, static_cast<std::uint32_t>(v & 0xffffffffu));
  put_u32(b, static_cast<std::uint32_t>(v >> 32));
}
void put_f32(std::string& b, float v) { put_u32(b, std::bit_cast<std::uint32_t>(v)); }
void put_f64(std::string& b, double v) { put_u64(b, std::bit_cast<std::uint64_t>(v)); }

std::uint16_t get_u16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}
std::uint32_t get_u32(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint32_t>(get_u16(b, at)) | (static_cast<std::uint32_t>(get_u16(b, at + 2)) << 16);
}
std::uint64_t get_u64(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint64_t>(get_u32(b, at)) | (static_cast<std::uint64_t>(get_u32(b, at + 4)) << 32);
}

}  // namespace

std::vector<Eigen::Vector3f> decimate_cloud(const PointCloud& cloud, const Iso3& base_pose, const CloudOptions& opt) {
  HS_ASSERT(opt.voxel > 0 && opt.max_points > 0, "cloud options: voxel and max_points must be positive");
  const Eigen::Isometry3f to_world = (base_pose * cloud.camera_pose).cast<float>();
  const float inv = static_cast<float>(1.0 / opt.voxel);
  std::unordered_set<std::uint64_t> occupied;
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3f& p : cloud.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3f w = to_world * p;
    // 21 bits per axis: +-1M voxels, far beyond any depth camera's range
    std::uint64_t key = 0;
    for (int k = 0; k < 3; ++k) {
      const auto cell = static_cast<std::int64_t>(std::floor(w[k] * inv)) + (1 << 20);
      key = (key << 21) | (static_cast<std::uint64_t>(std::clamp<std::int64_t>(cell, 0, (1 << 21) - 1)));
    }
    if (occupied.insert(key).second) out.push_back(w);
  }
  if (static_cast<int>(out.size()) > opt.max_points) {
    const std::size_t stride = (out.size() + static_cast<std::size_t>(opt.max_points) - 1) / static_cast<std::size_t>(opt.max_points);
    std::vector<Eigen::Vector3f> kept;
    for (std::size_t i = 0; i < out.size(); i += stride) kept.push_back(out[i]);
    out.swap(kept);
  }
  return out;
}

std::vector<std::string> encode_cloud(const std::vector<Eigen::Vector3f>& points, Seconds t, double wall,
                                      std::uint32_t seq, const CloudOptions& opt) {
  HS_ASSERT(opt.chunk_points > 0 && opt.chunk_points <= 65535 && opt.scale > 0, "cloud options out of range");
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(0), hi = Eigen::Vector3f::Constant(0);
  if (!points.empty()) {
    lo = hi = points.front();
    for (const auto& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Eigen::Vector3f origin = 0.5f * (lo + hi);
  const double inv = 1.0 / opt.scale;
  std::vector<std::array<std::int16_t, 3>> quantised;
  quantised.reserve(points.size());
  for (const auto& p : points) {
    std::array<std::int16_t, 3> q{};
    bool fits = true;
    for (int k = 0; k < 3; ++k) {
      const double v = std::round((p[k] - origin[k]) * inv);
      if (std::abs(v) > 32767) fits = false;
      else q[static_cast<std::size_t>(k)] = static_cast<std::int16_t>(v);
    }
    if (fits) quantised.push_back(q);
  }
  const std::size_t per = static_cast<std::size_t>(opt.chunk_points);
  const std::size_t count = std::max<std::size_t>(1, (quantised.size() + per - 1) / per);
  HS_ASSERT(count <= 65535, "cloud: too many chunks");
  const std::string frame = "world";
  std::vector<std::string> chunks;
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t begin = c * per, end = std::min(quantised.size(), begin + per);
    std::string b;
    b.reserve(kCloudFixedHeader + frame.size() + 6 * (end - begin));
    b += "HSC1";
    put_u8(b, 1);
    put_u8(b, 0);
    put_u16(b, static_cast<std::uint16_t>(kCloudFixedHeader + frame.size()));
    put_u32(b, seq);
    put_u16(b, static_cast<std::uint16_t>(c));
    put_u16(b, static_cast<std::uint16_t>(count));
    put_u32(b, static_cast<std::uint32_t>(quantised.size()));
    put_u16(b, static_cast<std::uint16_t>(end - begin));
    put_u16(b, 0);
    put_f64(b, t);
    put_f64(b, wall);
    put_f32(b, static_cast<float>(opt.scale));
    for (int k = 0; k < 3; ++k) put_f32(b, origin[k]);
    put_u8(b, static_cast<std::uint8_t>(frame.size()));
    b += frame;
    for (std::size_t i = begin; i < end; ++i)
      for (std::int16_t v : quantised[i]) put_u16(b, static_cast<std::uint16_t>(v));
    chunks.push_back(std::move(b));
  }
  return chunks;
}

CloudChunk decode_cloud_chunk(std::span<const std::uint8_t> b, const std::string& topic) {
  auto fail = [&](const std::string& what) { throw InputError({topic}, "cloud chunk: " + what); };
  if (b.size() < kCloudFixedHeader) fail("shorter than its header (" + std::to_string(b.size()) + " bytes)");
  if (b[0] != 'H' || b[1] != 'S' || b[2] != 'C' || b[3] != '1') fail("bad magic (expected 'HSC1')");
  if (b[4] != 1) fail("unsupported version " + std::to_string(b[4]));
  CloudChunk c;
  const std::size_t header = get_u16(b, 6);
  const std::size_t name_len = b[56];
  if (header != kCloudFixedHeader + name_len || header > b.size()) fail("header length does not match the frame name");
  c.seq = get_u32(b, 8);
  c.index = get_u16(b, 12);
  c.count = get_u16(b, 14);
  c.total_points = get_u32(b, 16);
  const std::size_t n = get_u16(b, 20);
  if (c.count == 0 || c.index >= c.count) fail("chunk index out of range");
  if (n > c.total_points) fail("more points in the chunk than in the cloud");
  if (b.size() != header + 6 * n) fail("size " + std::to_string(b.size()) + " does not match " + std::to_string(n) + " points");
  c.t = std::bit_cast<double>(get_u64(b, 24));
  c.wall = std::bit_cast<double>(get_u64(b, 32));
  c.scale = std::bit_cast<float>(get_u32(b, 40));
  for (int k = 0; k < 3; ++k) c.origin[k] = std::bit_cast<float>(get_u32(b, 44 + 4 * static_cast<std::size_t>(k)));
  if (!std::isfinite(c.t) || !std::isfinite(c.scale) || c.scale <= 0 || !c.origin.allFinite())
    fail("non-finite time, scale or origin");
  c.frame.assign(reinterpret_cast<const char*>(b.data()) + kCloudFixedHeader, name_len);
  c.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p;
    for (std::size_t k = 0; k < 3; ++k)
      p[static_cast<int>(k)] = c.origin[static_cast<int>(k)] +
                               static_cast<float>(c.scale) * static_cast<std::int16_t>(get_u16(b, header + 6 * i + 2 * k));
    c.points.push_back(p);
  }
  return c;
}

// ---- clients -> studio --------------------------------------------------------------------------

bool RateLimiter::allow(double now) {
  if (last_ >= 0 && now > last_) tokens_ = std::min(burst_, tokens_ + (now - last_) * rate_);
  if (last_ < 0 || now > last_) last_ = now;
  if (tokens_ < 1) return false;
  tokens_ -= 1;
  return true;
}

IncomingValidator::IncomingValidator(std::string root, const ParamRegistry& registry, IncomingLimits limits)
    : root_(std::move(root)),
      registry_(registry),
      limits_(limits),
      params_rate_(limits.params_rate, limits.params_burst),
      command_rate_(limits.command_rate, limits.command_burst) {}

Incoming IncomingValidator::decode(const std::string& topic, std::string_view payload, bool retained, double now) {
  auto reject = [&](std::string problem, bool rate = false) -> Incoming { return Rejection{topic, std::move(problem), rate}; };
  const std::string prefix = root_ + "/";
  if (topic.compare(0, prefix.size(), prefix) != 0) return reject("not a topic of this studio (" + root_ + ")");
  const std::string leaf = topic.substr(prefix.size());
  auto too_big = [&](std::size_t limit) {
    return "message of " + std::to_string(payload.size()) + " bytes exceeds the limit of " + std::to_string(limit);
  };
  if (leaf == "params/set" || leaf == "command") {
    const bool params = leaf == "params/set";
    if (retained) return reject("retained message (" + leaf + " must not be retained)");
    const std::size_t limit = params ? limits_.params_bytes : limits_.command_bytes;
    if (payload.size() > limit) return reject(too_big(limit));
    if (!(params ? params_rate_ : command_rate_).allow(now)) return reject("rate limit exceeded", true);
    try {
      return params ? decode_params(topic, payload) : decode_command(topic, payload);
    } catch (const InputError& e) {
      return reject(e.diagnostics().front().message);
    }
  }
  const std::string headset_prefix = "headset/", pose_suffix = "/pose";
  if (leaf.size() > headset_prefix.size() + pose_suffix.size() && leaf.starts_with(headset_prefix) &&
      leaf.ends_with(pose_suffix)) {
    const std::string id = leaf.substr(headset_prefix.size(), leaf.size() - headset_prefix.size() - pose_suffix.size());
    if (!TopicTree::valid_level(id)) return reject("invalid headset id '" + id + "'");
    if (retained) return reject("retained message (headset poses must not be retained)");
    if (payload.size() > limits_.pose_bytes) return reject(too_big(limits_.pose_bytes));
    auto it = pose_rate_.find(id);
    if (it == pose_rate_.end()) {
      if (static_cast<int>(pose_rate_.size()) >= limits_.max_headsets)
        return reject("too many headsets (limit " + std::to_string(limits_.max_headsets) + ")");
      it = pose_rate_.emplace(id, RateLimiter(limits_.pose_rate, limits_.pose_burst)).first;
    }
    if (!it->second.allow(now)) return reject("rate limit exceeded", true);
    try {
      return decode_pose(topic, id, payload, now);
    } catch (const InputError& e) {
      return reject(e.diagnostics().front().message);
    }
  }
  return reject("the studio accepts nothing on this topic");
}

namespace {

/// The header of an operator's request: its time `t` (required) and optional `id` (at most 64
/// characters, echoed in the acknowledgement).
std::string request_id(const Reader& r, const json& j) {
  r.number(r.at(j, "t"), "t");
  const auto id = j.find("id");
  if (id == j.end()) return {};
  std::string s = r.string(*id, "id");
  if (s.size() > 64) r.fail("'id' longer than 64 characters");
  return s;
}

}  // namespace

Incoming IncomingValidator::decode_params(const std::string& topic, std::string_view payload) {
  const json j = parse_object(payload, topic);
  const Reader r{topic};
  ParamEdit edit;
  edit.id = request_id(r, j);
  const json& set = r.at(j, "set");
  if (!set.is_object() || set.empty()) r.fail("'set' must be a non-empty object of name: value");
  if (static_cast<int>(set.size()) > limits_.params_entries)
    r.fail("'set' holds " + std::to_string(set.size()) + " entries (limit " + std::to_string(limits_.params_entries) + ")");
  for (const auto& [name, value] : set.items()) {
    const ParamSpec* spec = registry_.find(name);
    if (!spec) r.fail(registry_.unknown_message(name));
    if (!spec->live) r.fail("parameter '" + name + "' is not live-tunable");
    const std::string expected = "'" + name + "' must be " + spec->expected_form();
    ParamValue v;
    switch (spec->type) {
      case ParamType::kBool:
        if (!value.is_boolean()) r.fail(expected);
        v = value.get<bool>();
        break;
      case ParamType::kInt:
        if (value.is_number_integer()) v = value.get<std::int64_t>();
        else if (value.is_number_float() && std::isfinite(value.get<double>()) &&
                 value.get<double>() == std::floor(value.get<double>()) && std::abs(value.get<double>()) < 9e15)
          v = static_cast<std::int64_t>(value.get<double>());
        else r.fail(expected);
        break;
      case ParamType::kDouble:
        if (!value.is_number() || !std::isfinite(value.get<double>())) r.fail(expected);
        v = value.get<double>();
        break;
      case ParamType::kVec3:
        v = Vec3(r.array<3>(value, name));
        break;
      case ParamType::kString:
      case ParamType::kChoice:
        if (!value.is_string()) r.fail(expected);
        v = value.get<std::string>();
        break;
      case ParamType::kStringList: {
        if (!value.is_array()) r.fail(expected);
        std::vector<std::string> list;
        for (const auto& e : value) list.push_back(r.string(e, name));
        v = std::move(list);
        break;
      }
    }
    if (auto err = spec->check(v)) r.fail("'" + name + "': " + *err);
    edit.values.emplace_back(name, std::move(v));
  }
  return edit;
}

Incoming IncomingValidator::decode_command(const std::string& topic, std::string_view payload) {
  const json j = parse_object(payload, topic);
  const Reader r{topic};
  OperatorCommand c;
  c.id = request_id(r, j);
  c.kind = static_cast<CommandKind>(r.name_index(r.at(j, "cmd"), "cmd", kCommandNames));
  return c;
}

Incoming IncomingValidator::decode_pose(const std::string& topic, const std::string& headset, std::string_view payload,
                                        double now) {
  const json j = parse_object(payload, topic);
  const Reader r{topic};
  HeadsetPose out;
  out.headset = headset;
  out.received_wall = now;
  out.headset_time = r.number(r.at(j, "t"), "t");
  const std::string frame = r.string(r.at(j, "frame"), "frame");
  if (frame != "world" && frame != "headset") r.fail("'frame' must be 'world' or 'headset', not '" + frame + "'");
  const Vec3 p = r.array<3>(r.at(j, "p"), "p");
  if (p.norm() > limits_.max_position)
    r.fail("'p' is " + std::to_string(p.norm()) + " m away (limit " + std::to_string(limits_.max_position) + " m)");
  const Eigen::Vector4d q = r.array<4>(r.at(j, "q"), "q");
  if (std::abs(q.norm() - 1.0) > 0.02) r.fail("'q' must be a unit quaternion [x, y, z, w] (norm " + std::to_string(q.norm()) + ")");
  Iso3 pose = Iso3::Identity();
  pose.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  pose.translation() = p;
  std::optional<Vec3> gaze;
  if (const auto g = j.find("gaze"); g != j.end() && !g->is_null()) {
    const Vec3 d = r.array<3>(*g, "gaze");
    if (std::abs(d.norm() - 1.0) > 0.1) r.fail("'gaze' must be a unit vector (norm " + std::to_string(d.norm()) + ")");
    gaze = d.normalized();
  }
  if (frame == "headset") {
    if (anchor_.source == Anchor::Source::kUnset) r.fail("frame 'headset' needs an anchor and none is set");
    const Iso3 headset_to_world = anchor_.world_in_headset.inverse();
    pose = headset_to_world * pose;
    if (gaze) gaze = headset_to_world.linear() * *gaze;
  }
  out.pose = pose;
  out.gaze = gaze;
  return out;
}

std::optional<FaceDetection> participant_face(const HeadsetPose& pose, const Scene& scene, double max_distance,
                                              Seconds stamp) {
  if (!scene.person.floor_position) return std::nullopt;
  const Iso3 in_base = scene.base_pose.inverse() * pose.pose;
  const Eigen::Vector2d floor = in_base.translation().head<2>();
  if ((floor - *scene.person.floor_position).norm() > max_distance) return std::nullopt;
  FaceDetection f;
  f.stamp = f.arrival = stamp;
  f.position = in_base.translation();
  const Vec3 gaze = pose.gaze ? Vec3(scene.base_pose.linear().transpose() * *pose.gaze) : Vec3(-in_base.linear().col(2));
  f.gaze = gaze.norm() > 1e-9 ? Vec3(gaze.normalized()) : Vec3::UnitX();
  f.confidence = 1.0f;
  return f;
}

}  // namespace hs::mr
