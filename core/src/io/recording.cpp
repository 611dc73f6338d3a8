#include "hs/io/recording.hpp"

#include "hs/common/error.hpp"
#include "io/bag_open.hpp"
#include "io/ros_messages.hpp"

#include <rosbag/view.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

namespace hs {

namespace {

using nlohmann::json;
namespace rm = rosmsg;

// One nanosecond: rosbag's time queries are inclusive, ticks are (begin, end].
ros::Duration one_ns() {
  ros::Duration d;
  d.fromNSec(1);
  return d;
}

}  // namespace

std::vector<RecordedDecision> DecisionLog::add(const Scene& s) {
  std::vector<RecordedDecision> fresh;
  for (const ScenePhaseEvent& e : s.phase_history) {
    if (e.cause == "simulator") continue;
    std::string key = std::to_string(ns_from_seconds(e.t)) + '|' + e.from + '|' + e.to + '|' + e.cause;
    if (!seen_.insert(std::move(key)).second) continue;
    fresh.push_back({e.t, e.from, e.to, e.cause});
    all_.push_back(fresh.back());
  }
  return fresh;
}

// ================================================================================================
// Writing
// ================================================================================================

struct RecordingWriter::Impl {
  SafeBag bag;
  RosTopics topics;
  FrameNames frames;
  RecordingHeader header;
  rm::TimeBase tb;
  bool open = false;
  DecisionLog decisions;
  std::optional<Vec3> last_static, last_dynamic, last_integrated, last_hand, last_gaze;
  std::string last_holder;

  std::int64_t tick_ns = -1;
  std::int64_t sequence = 0;

  // The messages of one tick get bag times a nanosecond apart, in the order they are written,
  // ending at most kTickSpread before the tick: inside (previous tick, tick], so a replay gathers
  // them into the same tick, and in write order, so it reads them — and rosbag decompresses the
  // chunks — in sequence (with equal times rosbag interleaves topics, and a tick whose messages
  // straddle two chunks then decompressed both again and again: half the read time).
  static constexpr std::int64_t kTickSpread = 100'000;  // [ns], far more messages than a tick has
  ros::Time bag_time(Seconds t) {
    const std::int64_t ns = ns_from_seconds(std::max(t, 0.0));
    if (ns != tick_ns) {
      tick_ns = ns;
      sequence = 0;
    }
    const std::int64_t at = std::max<std::int64_t>(ns - kTickSpread + std::min(sequence++, kTickSpread), 0);
    ros::Duration d;
    d.fromNSec(at);
    return tb.origin + d;
  }

  template <class M>
  void write(RecordingStats& stats, const std::string& topic, Seconds t, const M& msg) {
    bag->write(topic, bag_time(t), msg);
    ++stats.messages;
  }
};

RecordingWriter::RecordingWriter(const std::filesystem::path& file, const RosTopics& topics, const FrameNames& frames,
                                 RecordingHeader header, BagCompression compression)
    : impl_(std::make_unique<Impl>()), file_(file) {
  Impl& d = *impl_;
  d.topics = topics;
  d.frames = frames;
  if (header.origin_ns == 0) {
    // session time zero at a whole second of the wall clock: the bag reads as recorded today
    const auto wall = std::chrono::system_clock::now().time_since_epoch();
    header.origin_ns = std::chrono::duration_cast<std::chrono::seconds>(wall).count() * 1'000'000'000LL;
  }
  d.header = header;
  d.tb.origin.fromNSec(static_cast<std::uint64_t>(header.origin_ns));
  try {
    d.bag.open(file.string(), rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    throw InputError({file.string()}, std::string("cannot write the recording: ") + e.what());
  }
  d.bag->setCompression(compression == BagCompression::kLz4   ? rosbag::compression::LZ4
                       : compression == BagCompression::kBz2 ? rosbag::compression::BZ2
                                                             : rosbag::compression::Uncompressed);
  d.open = true;
  rm::msg::StringMsg session;
  session.data = rm::ros_str(json{{"format", header.format},         {"source", header.source},
                      {"scenario", header.scenario},     {"seed", header.seed},
                      {"joint_names", header.joint_names}, {"tick_period", header.tick_period},
                      {"origin_ns", header.origin_ns}}
                     .dump());
  d.write(stats_, topics.session, 0.0, session);
}

RecordingWriter::~RecordingWriter() {
  try {
    close();
  } catch (...) {  // a destructor does not throw; close() explicitly to see the error
  }
}

void RecordingWriter::close() {
  if (!impl_->open) return;
  impl_->open = false;
  impl_->bag.close();
  std::error_code ec;
  stats_.bytes = std::filesystem::file_size(file_, ec);
}

void RecordingWriter::write_params(Seconds t, int revision, const std::string& yaml) {
  rm::msg::StringMsg m;
  m.data = rm::ros_str(json{{"t", t}, {"revision", revision}, {"yaml", yaml}}.dump());
  impl_->write(stats_, impl_->topics.params, t, m);
}

void RecordingWriter::write_tick(const TickRecord& tick) {
  Impl& d = *impl_;
  const RosTopics& tp = d.topics;
  const Seconds t = tick.time;
  const SensorBatch& b = tick.batch;
  for (const auto& s : b.joints) d.write(stats_, tp.joint_states, t, rm::to_msg(s, d.header.joint_names, d.tb));
  for (const auto& w : b.wrenches) {
    const bool right = w.side == Side::kRight;
    d.write(stats_, right ? tp.wrench_right : tp.wrench_left, t,
            rm::to_msg(w, right ? d.frames.ft_right : d.frames.ft_left, d.tb));
  }
  for (const auto& c : b.clouds) {
    rm::msg::TFMessage tf;
    tf.transforms.push_back(rm::camera_transform(*c, d.frames.base, d.tb));
    d.write(stats_, tp.tf, t, tf);
    d.write(stats_, tp.camera_pose, t, rm::exact_pose_to_msg(c->camera_pose, c->stamp, c->frame, d.tb));
    d.write(stats_, tp.depth_info, t, rm::camera_info(*c, d.tb));
    d.write(stats_, tp.depth_points, t, rm::to_msg(*c, d.tb));
    ++stats_.clouds;
  }
  // detections in the order the stack got them; their arrival times ride along in a column
  for (const auto& s : b.skeletons) d.write(stats_, tp.skeletons, t, rm::to_msg(s, d.tb));
  if (!b.faces.empty()) d.write(stats_, tp.faces, t, rm::to_msg(b.faces, b.faces.front().stamp, d.frames.base, d.tb));
  if (!b.people.empty()) d.write(stats_, tp.people, t, rm::to_msg(b.people, b.people.front().stamp, d.frames.base, d.tb));
  if (tick.carried) d.write(stats_, tp.carried_object, t, rm::to_msg(*tick.carried, t, d.frames.base, d.tb));
  if (tick.op.start || tick.op.emergency_stop || tick.op.release)
    d.write(stats_, tp.operator_input, t, rm::to_msg(tick.op, t, d.tb));
  const Commands& c = tick.commands;
  for (const auto& traj : c.trajectories)
    d.write(stats_, rm::controller_topic(tp.trajectory_command, traj.controller), t, rm::to_msg(traj));
  for (const auto& h : c.hands) d.write(stats_, tp.hand_command, t, rm::to_msg(h));
  if (c.arm_stiffness) {
    rm::msg::Float64 m;
    m.data = *c.arm_stiffness;
    d.write(stats_, tp.arm_stiffness, t, m);
  }
  if (c.emergency_stop || c.release_stop) {
    rm::msg::Bool m;
    m.data = c.emergency_stop;
    d.write(stats_, tp.emergency_stop, t, m);
  }
}

void RecordingWriter::write_outputs(const Scene& s) {
  Impl& d = *impl_;
  const RosTopics& tp = d.topics;
  for (const RecordedDecision& e : d.decisions.add(s)) {
    rm::msg::StringMsg m;
    m.data = rm::ros_str(json{{"t", e.t}, {"from", e.from}, {"to", e.to}, {"cause", e.cause}}.dump());
    d.write(stats_, tp.phase, s.time, m);
  }
  const auto changed = [](std::optional<Vec3>& last, const std::optional<Vec3>& now) {
    if (!now || (last && *last == *now)) return false;
    last = now;
    return true;
  };
  const std::string& base = d.frames.base;
  if (changed(d.last_static, s.otp.static_otp)) d.write(stats_, tp.otp_static, s.time, rm::to_msg(*s.otp.static_otp, s.time, base, d.tb));
  if (changed(d.last_dynamic, s.otp.dynamic_otp)) d.write(stats_, tp.otp_dynamic, s.time, rm::to_msg(*s.otp.dynamic_otp, s.time, base, d.tb));
  if (changed(d.last_integrated, s.otp.integrated_otp))
    d.write(stats_, tp.otp_integrated, s.time, rm::to_msg(*s.otp.integrated_otp, s.time, base, d.tb));
  std::optional<Vec3> hand;
  if (s.hand.state == TrackState::kTracking || s.hand.state == TrackState::kRecovering) hand = s.hand.position;
  if (changed(d.last_hand, hand)) d.write(stats_, tp.hand_track, s.time, rm::to_msg(*hand, s.time, base, d.tb));
  if (changed(d.last_gaze, s.robot_gaze_target)) d.write(stats_, tp.gaze_target, s.time, rm::to_msg(*s.robot_gaze_target, s.time, base, d.tb));
}

void RecordingWriter::write_sim_truth(Seconds t, const SceneObject& object,
                                      const std::vector<std::pair<Seconds, std::string>>& new_events) {
  Impl& d = *impl_;
  const auto event = [&](Seconds at, const std::string& what) {
    rm::msg::StringMsg m;
    m.data = rm::ros_str(json{{"t", at}, {"what", what}}.dump());
    d.write(stats_, d.topics.sim_events, t, m);
  };
  for (const auto& [at, what] : new_events) event(at, what);
  if (!object.known) return;
  if (object.holder != d.last_holder) {
    d.last_holder = object.holder;
    event(t, "object holder: " + object.holder);
  }
  d.write(stats_, d.topics.sim_object, t, rm::to_msg(object.pose, t, d.frames.base, d.tb));
}

// ================================================================================================
// Reading
// ================================================================================================

namespace {

enum class Kind {
  kJoints, kWrenchRight, kWrenchLeft, kCloud, kCameraInfo, kTf, kCameraPose, kSkeletons, kFaces, kPeople, kCarried,
  kOperator, kTrajectory, kHand, kArmStiffness, kEstop,
  kSession, kPhase, kParams, kSimObject, kSimEvents, kOutput
};

struct TopicInfo {
  Kind kind;
  std::string controller;  // kTrajectory
};

template <class M>
std::string type_name() {
  return ros::message_traits::DataType<M>::value();
}

}  // namespace

struct Recording::Impl {
  std::filesystem::path file;
  RosTopics topics;
  std::vector<std::string> joint_names;
  mutable SafeBag bag;
  RecordingHeader header;
  bool studio = false;
  rm::TimeBase tb;
  Seconds start = 0, end = 0;
  std::vector<std::string> warnings;
  std::vector<ParamRevision> params;
  std::vector<RecordedDecision> decisions;
  std::vector<std::pair<Seconds, std::string>> sim_events;
  std::vector<std::pair<Seconds, std::string>> holders;
  std::map<std::string, TopicInfo> known;  // topics read by `read`, with the right type
  std::vector<std::string> input_topics;

  void classify();
  void read_meta();
};

void Recording::Impl::classify() {
  const RosTopics& t = topics;
  struct Expect {
    std::string topic;
    Kind kind;
    std::string type;
  };
  const std::vector<Expect> expected = {
      {t.joint_states, Kind::kJoints, type_name<rm::msg::JointState>()},
      {t.wrench_right, Kind::kWrenchRight, type_name<rm::msg::WrenchStamped>()},
      {t.wrench_left, Kind::kWrenchLeft, type_name<rm::msg::WrenchStamped>()},
      {t.depth_points, Kind::kCloud, type_name<rm::msg::PointCloud2>()},
      {t.depth_info, Kind::kCameraInfo, type_name<rm::msg::CameraInfo>()},
      {t.tf, Kind::kTf, type_name<rm::msg::TFMessage>()},
      {t.camera_pose, Kind::kCameraPose, type_name<rm::msg::PointCloud2>()},
      {t.skeletons, Kind::kSkeletons, type_name<rm::msg::PointCloud2>()},
      {t.faces, Kind::kFaces, type_name<rm::msg::PointCloud2>()},
      {t.people, Kind::kPeople, type_name<rm::msg::PointCloud2>()},
      {t.carried_object, Kind::kCarried, type_name<rm::msg::PoseStamped>()},
      {t.operator_input, Kind::kOperator, type_name<rm::msg::Joy>()},
      {t.hand_command, Kind::kHand, type_name<rm::msg::StringMsg>()},
      {t.arm_stiffness, Kind::kArmStiffness, type_name<rm::msg::Float64>()},
      {t.emergency_stop, Kind::kEstop, type_name<rm::msg::Bool>()},
      {t.session, Kind::kSession, type_name<rm::msg::StringMsg>()},
      {t.phase, Kind::kPhase, type_name<rm::msg::StringMsg>()},
      {t.params, Kind::kParams, type_name<rm::msg::StringMsg>()},
      {t.sim_object, Kind::kSimObject, type_name<rm::msg::PoseStamped>()},
      {t.sim_events, Kind::kSimEvents, type_name<rm::msg::StringMsg>()},
      {t.otp_static, Kind::kOutput, type_name<rm::msg::PointStamped>()},
      {t.otp_dynamic, Kind::kOutput, type_name<rm::msg::PointStamped>()},
      {t.otp_integrated, Kind::kOutput, type_name<rm::msg::PointStamped>()},
      {t.hand_track, Kind::kOutput, type_name<rm::msg::PointStamped>()},
      {t.gaze_target, Kind::kOutput, type_name<rm::msg::PointStamped>()},
  };
  // the trajectory command topics: the pattern with any controller name in its slot
  const std::string& pattern = t.trajectory_command;
  const auto slot = pattern.find("{controller}");
  const std::string prefix = slot == std::string::npos ? pattern : pattern.substr(0, slot);
  const std::string suffix = slot == std::string::npos ? "" : pattern.substr(slot + 12);

  rosbag::View all(*bag);
  std::set<std::string> seen, unused;
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    if (!seen.insert(c->topic + "\n" + c->datatype).second) continue;
    const auto e = std::find_if(expected.begin(), expected.end(), [&](const Expect& x) { return x.topic == c->topic; });
    if (e != expected.end()) {
      if (c->datatype != e->type) {
        warnings.push_back(c->topic + ": messages of type " + c->datatype + ", expected " + e->type + ": ignored");
        continue;
      }
      known[c->topic] = {e->kind, {}};
      continue;
    }
    if (slot != std::string::npos && c->topic.size() > prefix.size() + suffix.size() &&
        c->topic.compare(0, prefix.size(), prefix) == 0 &&
        c->topic.compare(c->topic.size() - suffix.size(), suffix.size(), suffix) == 0) {
      if (c->datatype != type_name<rm::msg::JointTrajectory>()) {
        warnings.push_back(c->topic + ": messages of type " + c->datatype + ", expected trajectory_msgs/JointTrajectory: ignored");
        continue;
      }
      known[c->topic] = {Kind::kTrajectory, c->topic.substr(prefix.size(), c->topic.size() - prefix.size() - suffix.size())};
      continue;
    }
    unused.insert(c->topic);
  }
  if (!unused.empty()) {
    std::string list;
    for (const auto& u : unused) list += (list.empty() ? "" : ", ") + u;
    warnings.push_back(std::to_string(unused.size()) + " topic(s) the stack does not use: " + list);
  }
  if (!known.count(t.joint_states))
    throw InputError({file.string()}, "no joint states on " + t.joint_states + " (type sensor_msgs/JointState): nothing to replay");
  for (const auto& [topic, what] : std::vector<std::pair<std::string, std::string>>{
           {t.depth_points, "depth clouds"}, {t.wrench_right, "right wrist wrenches"}, {t.people, "person tracks"}})
    if (!known.count(topic)) warnings.push_back("no " + what + " on " + topic);
  for (const auto& [topic, info] : known)
    if (info.kind != Kind::kSession && info.kind != Kind::kPhase && info.kind != Kind::kParams &&
        info.kind != Kind::kSimEvents && info.kind != Kind::kOutput)
      input_topics.push_back(topic);
}

void Recording::Impl::read_meta() {
  rosbag::View all(*bag);
  const ros::Time begin = all.getBeginTime(), last = all.getEndTime();
  // the session header first: it fixes the time origin
  if (known.count(topics.session)) {
    rosbag::View v(*bag, rosbag::TopicQuery(topics.session));
    for (const rosbag::MessageInstance& m : v) {
      const auto msg = m.instantiate<rm::msg::StringMsg>();
      const auto j = msg ? json::parse(rm::str(msg->data), nullptr, false) : json();
      if (!j.is_object() || !j.contains("origin_ns")) {
        warnings.push_back(topics.session + ": not a handover-studio session header: ignored");
        break;
      }
      header.format = j.value("format", "");
      header.source = j.value("source", "");
      header.scenario = j.value("scenario", "");
      header.seed = j.value("seed", std::uint64_t{0});
      header.joint_names = j.value("joint_names", std::vector<std::string>{});
      header.tick_period = j.value("tick_period", 0.01);
      header.origin_ns = j.value("origin_ns", std::int64_t{0});
      studio = true;
      break;
    }
  }
  if (!studio) {
    // a bag from another tool: time zero at the whole second before its first message
    header.source = "bag";
    header.origin_ns = static_cast<std::int64_t>(begin.sec) * 1'000'000'000LL;
    rosbag::View v(*bag, rosbag::TopicQuery(topics.joint_states));
    for (const rosbag::MessageInstance& m : v) {
      if (const auto js = m.instantiate<rm::msg::JointState>())
        for (const auto& n : js->name) header.joint_names.push_back(rm::str(n));
      break;
    }
  }
  tb.origin.fromNSec(static_cast<std::uint64_t>(header.origin_ns));
  start = tb.from_ros(begin);
  end = tb.from_ros(last);
  if (studio && header.tick_period > 0) {
    // the writer stamps a tick's messages just before the tick: the recording ends at its last tick
    const std::int64_t tick = ns_from_seconds(header.tick_period);
    end = seconds_from_ns((ns_from_seconds(end) + tick - 1) / tick * tick);
  }
  std::vector<std::string> missing;
  for (const auto& n : joint_names)
    if (std::find(header.joint_names.begin(), header.joint_names.end(), n) == header.joint_names.end()) missing.push_back(n);
  if (!missing.empty())
    warnings.push_back("the joint states lack " + std::to_string(missing.size()) + " of the model's joints (first: " +
                       missing.front() + "): they stay unknown");

  std::vector<std::string> meta;
  for (const auto& [topic, info] : known)
    if (info.kind == Kind::kPhase || info.kind == Kind::kParams || info.kind == Kind::kSimEvents)
      meta.push_back(topic);
  if (meta.empty()) return;
  rosbag::View v(*bag, rosbag::TopicQuery(meta));
  for (const rosbag::MessageInstance& m : v) {
    const Kind kind = known.at(m.getTopic()).kind;
    const Seconds t = tb.from_ros(m.getTime());
    const auto s = m.instantiate<rm::msg::StringMsg>();
    const auto j = s ? json::parse(rm::str(s->data), nullptr, false) : json();
    if (!j.is_object()) {
      warnings.push_back(m.getTopic() + " at " + std::to_string(t) + " s: not a JSON object: skipped");
      continue;
    }
    if (kind == Kind::kPhase) {
      decisions.push_back({j.value("t", t), j.value("from", ""), j.value("to", ""), j.value("cause", "")});
    } else if (kind == Kind::kParams) {
      params.push_back({j.value("t", t), j.value("revision", 0), j.value("yaml", "")});
    } else {
      const std::string what = j.value("what", "");
      sim_events.emplace_back(j.value("t", t), what);
      static constexpr std::string_view kHolder = "object holder: ";
      if (what.rfind(kHolder, 0) == 0) holders.emplace_back(t, what.substr(kHolder.size()));
    }
  }
  // the simulator's own events are not a decision of the stack
  std::erase_if(sim_events, [](const auto& e) { return e.second.rfind("object holder: ", 0) == 0; });
}

Recording::Recording(const std::filesystem::path& file, const RosTopics& topics, std::vector<std::string> joint_names)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.file = file;
  d.topics = topics;
  d.joint_names = std::move(joint_names);
  open_bag_for_reading(d.bag, file);
  try {
    d.classify();
    d.read_meta();
  } catch (...) {
    rethrow_as_bag_error(file.string());
  }
}

Recording::~Recording() = default;
Recording::Recording(Recording&&) noexcept = default;
Recording& Recording::operator=(Recording&&) noexcept = default;

const std::filesystem::path& Recording::file() const { return impl_->file; }
const RecordingHeader& Recording::header() const { return impl_->header; }
bool Recording::written_by_studio() const { return impl_->studio; }
const std::vector<std::string>& Recording::warnings() const { return impl_->warnings; }
Seconds Recording::start() const { return impl_->start; }
Seconds Recording::end() const { return impl_->end; }
const std::vector<ParamRevision>& Recording::params() const { return impl_->params; }
const std::vector<RecordedDecision>& Recording::decisions() const { return impl_->decisions; }
const std::vector<std::pair<Seconds, std::string>>& Recording::sim_events() const { return impl_->sim_events; }

const std::vector<std::pair<Seconds, std::string>>& Recording::sim_holders() const { return impl_->holders; }

std::string Recording::sim_holder(Seconds t) const {
  const auto& h = impl_->holders;
  const auto it = std::upper_bound(h.begin(), h.end(), t, [](Seconds x, const auto& p) { return x < p.first; });
  return it == h.begin() ? std::string() : std::prev(it)->second;
}

// The messages of one tick, gathered (absorb) and then made into the stack's values (finish): the
// clouds need the camera pose and intrinsics of their capture, which come on other topics.
class Recording::TickBuilder {
 public:
  /// `last_joint_stamp`: the stamp of the joint state read before this tick (updated), to spot
  /// messages out of order across ticks; null: within the tick only.
  TickBuilder(const Impl& d, Seconds begin, Seconds end, std::vector<std::string>* problems,
              std::optional<Seconds>* last_joint_stamp = nullptr)
      : d_(d), end_(end), problems_(problems), last_joint_(last_joint_stamp ? last_joint_stamp : &own_last_joint_) {
    out_.time = end;
    out_.batch.begin = begin;
    out_.batch.end = end;
  }

  void absorb(const rosbag::MessageInstance& m) {
    const Impl& d = d_;
    TickRecord& out = out_;
    const auto problem = [&](const rosbag::MessageInstance& msg, const std::string& what) {
      if (problems_)
        problems_->push_back(msg.getTopic() + " at " + std::to_string(d.tb.from_ros(msg.getTime())) + " s: " + what + ": skipped");
    };
    const TopicInfo& info = d.known.at(m.getTopic());
    const Seconds arrival = d.tb.from_ros(m.getTime());
    try {
      switch (info.kind) {
        case Kind::kJoints: {
          const auto js = m.instantiate<rm::msg::JointState>();
          JointStateSample s = rm::from_msg(*js, d.joint_names, d.tb);
          // out of order (a recorder that wrote what it got late): kept, in the order received, and said
          if (*last_joint_ && s.stamp < **last_joint_)
            problem(m, "stamp " + std::to_string(**last_joint_ - s.stamp) + " s older than the previous joint state's (kept, in order received)");
          *last_joint_ = s.stamp;
          out.batch.joints.push_back(std::move(s));
          break;
        }
        case Kind::kWrenchRight:
        case Kind::kWrenchLeft:
          out.batch.wrenches.push_back(rm::from_msg(*m.instantiate<rm::msg::WrenchStamped>(),
                                                    info.kind == Kind::kWrenchRight ? Side::kRight : Side::kLeft, d.tb));
          break;
        case Kind::kCloud: clouds.push_back(m.instantiate<rm::msg::PointCloud2>()); break;
        case Kind::kCameraPose: {
          const auto p = m.instantiate<rm::msg::PointCloud2>();
          exact_poses.emplace_back(p->header, rm::exact_pose_from_msg(*p));
          break;
        }
        case Kind::kCameraInfo: infos.push_back(m.instantiate<rm::msg::CameraInfo>()); break;
        case Kind::kTf: {
          const auto tf = m.instantiate<rm::msg::TFMessage>();  // held: the loop reads into it
          transforms.insert(transforms.end(), tf->transforms.begin(), tf->transforms.end());
          break;
        }
        case Kind::kSkeletons:
          out.batch.skeletons.push_back(rm::skeleton_from_msg(*m.instantiate<rm::msg::PointCloud2>(), arrival, d.tb));
          break;
        case Kind::kFaces:
          for (auto& f : rm::faces_from_msg(*m.instantiate<rm::msg::PointCloud2>(), arrival, d.tb))
            out.batch.faces.push_back(f);
          break;
        case Kind::kPeople:
          for (auto& p : rm::people_from_msg(*m.instantiate<rm::msg::PointCloud2>(), d.tb)) out.batch.people.push_back(p);
          break;
        case Kind::kCarried: out.carried = rm::from_msg(m.instantiate<rm::msg::PoseStamped>()->pose); break;
        case Kind::kOperator: {
          const OperatorInput op = rm::operator_from_msg(*m.instantiate<rm::msg::Joy>());
          out.op.start |= op.start;
          out.op.emergency_stop |= op.emergency_stop;
          out.op.release |= op.release;
          break;
        }
        case Kind::kTrajectory:
          out.commands.trajectories.push_back(rm::from_msg(*m.instantiate<rm::msg::JointTrajectory>(), info.controller));
          break;
        case Kind::kHand: out.commands.hands.push_back(rm::hand_command_from_msg(*m.instantiate<rm::msg::StringMsg>())); break;
        case Kind::kArmStiffness: out.commands.arm_stiffness = m.instantiate<rm::msg::Float64>()->data; break;
        case Kind::kEstop:
          (m.instantiate<rm::msg::Bool>()->data ? out.commands.emergency_stop : out.commands.release_stop) = true;
          break;
        default: break;
      }
    } catch (const rm::BadMessage& e) {
      problem(m, e.what());
    } catch (const ros::Exception& e) {
      problem(m, std::string("does not deserialise: ") + e.what());
    }
  }

  TickRecord finish() {
    const Impl& d = d_;
    TickRecord& out = out_;
    std::vector<std::string>* problems = problems_;
    const Seconds end = end_;
    // the two wrists come from two topics: in time order, right before left at the same stamp (as
    // the sensors deliver them, and as the live robot's batch holds them)
    std::stable_sort(out.batch.wrenches.begin(), out.batch.wrenches.end(), [](const WrenchSample& a, const WrenchSample& b) {
      return a.stamp != b.stamp ? a.stamp < b.stamp : a.side < b.side;
    });
    // each cloud with its camera pose and intrinsics: those of the same capture time
    for (const auto& c : clouds) {
      if (!c) continue;
      // a studio recording's exact pose of this capture; else the latest /tf transform to the frame
      const Iso3* exact = nullptr;
      for (const auto& [h, p] : exact_poses)
        if (h.frame_id == c->header.frame_id && h.stamp == c->header.stamp) exact = &p;
      const rm::msg::TransformStamped* pose = nullptr;
      for (const auto& tf : transforms)
        if (tf.child_frame_id == c->header.frame_id && (!pose || tf.header.stamp <= c->header.stamp)) pose = &tf;
      const rm::msg::CameraInfo* intrinsics = nullptr;
      for (const auto& i : infos)
        if (i && i->header.frame_id == c->header.frame_id && (!intrinsics || i->header.stamp <= c->header.stamp)) intrinsics = i.get();
      if (!pose && !exact) {
        if (problems)
          problems->push_back(d.topics.depth_points + " at " + std::to_string(end) + " s: no camera pose for frame '" +
                              rm::str(c->header.frame_id) + "' on " + d.topics.tf + " in the same tick: skipped");
        continue;
      }
      try {
        const Iso3 camera = exact ? *exact : rm::from_msg(pose->transform);
        out.batch.clouds.push_back(std::make_shared<const PointCloud>(rm::from_msg(*c, camera, intrinsics, d.tb)));
      } catch (const rm::BadMessage& e) {
        if (problems) problems->push_back(d.topics.depth_points + " at " + std::to_string(end) + " s: " + e.what() + ": skipped");
      }
    }
    out.commands.stamp = end;
    return std::move(out_);
  }

 private:
  const Impl& d_;
  Seconds end_;
  std::vector<std::string>* problems_;
  std::optional<Seconds> own_last_joint_;
  std::optional<Seconds>* last_joint_;
  TickRecord out_;
  std::vector<boost::shared_ptr<rm::msg::PointCloud2>> clouds;
  std::vector<rm::msg::TransformStamped> transforms;
  std::vector<std::pair<rm::msg::Header, Iso3>> exact_poses;
  std::vector<boost::shared_ptr<rm::msg::CameraInfo>> infos;
};

TickRecord Recording::read(Seconds begin, Seconds end, std::vector<std::string>* problems) const {
  const Impl& d = *impl_;
  TickBuilder tick(d, begin, end, problems);
  if (end <= begin) return tick.finish();
  try {
    rosbag::View v(*d.bag, rosbag::TopicQuery(d.input_topics), d.tb.to_ros(begin) + one_ns(), d.tb.to_ros(end));
    for (const rosbag::MessageInstance& m : v) tick.absorb(m);
  } catch (...) {
    rethrow_as_bag_error(d.file.string());
  }
  return tick.finish();
}

// One View from a time to the end of the bag, read tick by tick: no index query per tick.
struct Recording::Cursor::State {
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  std::optional<Seconds> last_joint_stamp;
};

Recording::Cursor::Cursor(const Recording& recording, Seconds from) : recording_(&recording), now_(from), state_(std::make_unique<State>()) {
  const Impl& d = *recording.impl_;
  try {
    state_->view = std::make_unique<rosbag::View>(*d.bag, rosbag::TopicQuery(d.input_topics), d.tb.to_ros(from) + one_ns(),
                                                  ros::TIME_MAX);
    state_->it = state_->view->begin();
  } catch (...) {
    rethrow_as_bag_error(d.file.string());
  }
}

Recording::Cursor::~Cursor() = default;
Recording::Cursor::Cursor(Cursor&&) noexcept = default;
Recording::Cursor& Recording::Cursor::operator=(Cursor&&) noexcept = default;

TickRecord Recording::Cursor::next(Seconds end, std::vector<std::string>* problems) {
  const Impl& d = *recording_->impl_;
  TickBuilder tick(d, now_, end, problems, &state_->last_joint_stamp);
  try {
    const ros::Time until = d.tb.to_ros(end);
    for (; state_->it != state_->view->end() && state_->it->getTime() <= until; ++state_->it) tick.absorb(*state_->it);
  } catch (...) {
    rethrow_as_bag_error(d.file.string());
  }
  now_ = std::max(now_, end);
  return tick.finish();
}

// ================================================================================================
// Replay
// ================================================================================================

std::optional<SceneObject> ReplaySource::sim_object() const {
  if (!sim_pose_) return std::nullopt;
  SceneObject o;
  o.known = true;
  o.pose = *sim_pose_;
  o.holder = recording_->sim_holder(now_);
  return o;
}

ReplaySource::ReplaySource(std::shared_ptr<const Recording> recording, Seconds from)
    : recording_(std::move(recording)), cursor_(*recording_, from), now_(from) {}

SensorBatch ReplaySource::advance(Seconds until) {
  // on the nanosecond grid, as the recorded session's clock was: the same tick times, bit for bit
  const Seconds end = seconds_from_ns(ns_from_seconds(until));
  last_ = cursor_.next(end, &problems_);
  now_ = end;
  if (last_.sim_object) sim_pose_ = last_.sim_object;
  return last_.batch;
}

}  // namespace hs
