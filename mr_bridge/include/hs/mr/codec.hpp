// Encoders and decoders of the mixed-reality protocol (docs/mr_protocol.md, version 1): the Scene
// to the studio -> client messages (JSON, binary cloud chunks), and the validation of everything a
// client sends (parameter edits, operator commands, headset poses). Pure functions over plain
// values: no MQTT, no threads, testable in memory.
#pragma once

#include "hs/common/scene.hpp"
#include "hs/params/registry.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hs::mr {

/// Every message a browser client needs must stay below this, topic included (BUILD_NOTES:
/// Mosquitto's WebSocket listener delivers messages of >= 4096 bytes in 100 ms steps).
inline constexpr std::size_t kMaxClientMessage = 4000;

/// Unix time now [s].
double wall_now();

// ---- studio -> clients --------------------------------------------------------------------------

/// What `description` announces: the URDF and assets behind the studio's HTTP server.
struct AssetRef {
  std::string path;  ///< relative to the assets base ("meshes/base.stl")
  std::string url;
  std::string version;  ///< "fnv1a64:<16 hex>"
  std::size_t bytes = 0;
};
struct RobotDescription {
  std::string robot;
  AssetRef urdf;
  std::string assets_base;      ///< URL ending in '/'
  std::string manifest_url;     ///< JSON array of AssetRefs
  std::string manifest_version;
  std::size_t asset_count = 0;
  std::vector<std::string> joints;  ///< variable names, the order of state.q
};

/// Pose of the robot's world frame in a headset's world frame (docs: anchor).
struct Anchor {
  enum class Source { kUnset, kManual, kMarker } source = Source::kUnset;
  Iso3 world_in_headset = Iso3::Identity();
  std::optional<double> residual;  ///< RMS [m] of a marker measurement
  Seconds t = 0;
};
inline constexpr std::string_view kAnchorSourceNames[] = {"unset", "manual", "marker"};

/// "fnv1a64:<16 hex digits>" of `bytes`.
std::string content_version(std::string_view bytes);

std::string encode_status(bool online, Seconds t, double wall, const std::string& source, bool lost = false);
std::string encode_description(const RobotDescription& d, double wall);
std::string encode_anchor(const Anchor& a, double wall);
/// The retained parameter state: revision, live values that differ from the defaults, table URL.
std::string encode_params(const ParamRegistry& registry, const Params& params, int revision, Seconds t, double wall,
                          const std::string& table_url);
/// The whole live-tunable table (served over HTTP): name, type, unit, range, doc, value, default.
std::string encode_params_table(const ParamRegistry& registry, const Params& params, int revision);
std::string encode_state(const Scene& scene, std::uint64_t seq, double wall);
std::string encode_overlay(const Scene& scene, double wall);

/// The readiness a participant sees (docs: state.ready).
struct Readiness {
  bool release = false, grasp = false;
};
Readiness readiness(const Scene& scene);

/// Decoding of `state` (clients and tests): the Scene fields the message carries. Throws
/// InputError naming `topic` on anything malformed.
struct DecodedState {
  Scene scene;
  std::uint64_t seq = 0;
  double wall = 0;
  Readiness ready;
};
DecodedState decode_state(std::string_view payload, const std::string& topic = "state");

// ---- the binary cloud ---------------------------------------------------------------------------

struct CloudOptions {
  double voxel = 0.02;       ///< decimation grid [m]
  int max_points = 4000;     ///< after decimation (then every k-th point)
  int chunk_points = 600;    ///< per message (600 x 6 bytes + header < 4000 bytes)
  double scale = 0.001;      ///< quantisation step [m]

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.voxel, {.name = "voxel", .unit = "m", .min = 0.002, .max = 1, .doc = "decimation voxel size"});
    v(s.max_points, {.name = "max_points", .unit = "1", .min = 1, .max = 60000, .doc = "points per cloud at most"});
    v(s.chunk_points, {.name = "chunk_points", .unit = "1", .min = 16, .max = 640,
                       .doc = "points per message (640 keeps a chunk below 4000 bytes)"});
    v(s.scale, {.name = "scale", .unit = "m", .min = 1e-4, .max = 0.01, .doc = "quantisation step"});
  }
};

/// One decoded chunk: its header and its points in `frame`.
struct CloudChunk {
  std::uint32_t seq = 0;
  int index = 0, count = 0;
  std::uint32_t total_points = 0;
  Seconds t = 0;
  double wall = 0;
  double scale = 0;
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  std::string frame;
  std::vector<Eigen::Vector3f> points;
};

/// The decimated points of `cloud` in the world frame (base_pose * camera_pose * p), the exact
/// values the chunks then quantise.
std::vector<Eigen::Vector3f> decimate_cloud(const PointCloud& cloud, const Iso3& base_pose, const CloudOptions& opt);
/// The chunks of one cloud (each a complete binary message).
std::vector<std::string> encode_cloud(const std::vector<Eigen::Vector3f>& world_points, Seconds t, double wall,
                                      std::uint32_t seq, const CloudOptions& opt);
/// Throws InputError naming `topic` when the bytes are not a well-formed chunk.
CloudChunk decode_cloud_chunk(std::span<const std::uint8_t> bytes, const std::string& topic = "cloud");

// ---- clients -> studio --------------------------------------------------------------------------

/// An operator's parameter edit, validated against the registry (live, type, range).
struct ParamEdit {
  std::string id;
  std::vector<std::pair<std::string, ParamValue>> values;
};
/// An operator's button (the stack's OperatorInput; docs: command).
enum class CommandKind { kStart, kEmergencyStop, kRelease };
inline constexpr std::string_view kCommandNames[] = {"start", "emergency_stop", "release"};
struct OperatorCommand {
  std::string id;
  CommandKind kind = CommandKind::kStart;
};
/// A headset pose, converted to the world frame.
struct HeadsetPose {
  std::string headset;
  Seconds headset_time = 0;  ///< the headset's clock
  double received_wall = 0;  ///< Unix time of arrival
  Iso3 pose = Iso3::Identity();  ///< in world
  std::optional<Vec3> gaze;      ///< unit, world
};
/// The participant's face from a headset pose: when the headset is within `max_distance` (floor
/// plane) of the person the robot tracks (Scene::person.floor_position), the face detection it makes
/// — the wearer's eyes in the robot base frame, looking along the reported gaze (else the headset's
/// forward axis, -z in its GL convention), stamped `stamp` (the session's time). Nothing for an
/// experimenter's headset elsewhere in the room, or while nobody is tracked.
std::optional<FaceDetection> participant_face(const HeadsetPose& pose, const Scene& scene, double max_distance,
                                              Seconds stamp);

/// Why a message was refused: the topic and the problem (one log line).
struct Rejection {
  std::string topic, problem;
  bool rate_limited = false;
  std::string str() const { return "mqtt: rejected " + topic + ": " + problem; }
};
using Incoming = std::variant<ParamEdit, OperatorCommand, HeadsetPose, Rejection>;

/// A token bucket: `rate` messages per second, bursts of `burst`.
class RateLimiter {
 public:
  RateLimiter(double rate = 1, double burst = 1) : rate_(rate), burst_(burst), tokens_(burst) {}
  /// True (and one token spent) when a message at wall time `now` [s] is within the rate.
  bool allow(double now);

 private:
  double rate_, burst_, tokens_;
  double last_ = -1;
};

/// The limits the validator enforces (docs: clients -> studio).
struct IncomingLimits {
  std::size_t params_bytes = 2048, command_bytes = 512, pose_bytes = 1024;
  int params_entries = 32;
  double params_rate = 5, params_burst = 5;
  double command_rate = 5, command_burst = 5;
  double pose_rate = 60, pose_burst = 30;
  double max_position = 50;  ///< |p| of a headset [m]
  int max_headsets = 32;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.params_bytes, {.name = "params_bytes", .unit = "B", .min = 64, .max = 65536, .doc = "params/set size limit"});
    v(s.command_bytes, {.name = "command_bytes", .unit = "B", .min = 64, .max = 65536, .doc = "command size limit"});
    v(s.pose_bytes, {.name = "pose_bytes", .unit = "B", .min = 64, .max = 65536, .doc = "headset pose size limit"});
    v(s.params_entries, {.name = "params_entries", .unit = "1", .min = 1, .max = 1000, .doc = "entries per params/set"});
    v(s.params_rate, {.name = "params_rate", .unit = "Hz", .min = 0.01, .max = 1000, .doc = "params/set messages per second"});
    v(s.params_burst, {.name = "params_burst", .unit = "1", .min = 1, .max = 1000, .doc = "params/set burst"});
    v(s.command_rate, {.name = "command_rate", .unit = "Hz", .min = 0.01, .max = 1000, .doc = "commands per second"});
    v(s.command_burst, {.name = "command_burst", .unit = "1", .min = 1, .max = 1000, .doc = "command burst"});
    v(s.pose_rate, {.name = "pose_rate", .unit = "Hz", .min = 0.01, .max = 1000, .doc = "poses per second per headset"});
    v(s.pose_burst, {.name = "pose_burst", .unit = "1", .min = 1, .max = 1000, .doc = "pose burst per headset"});
    v(s.max_position, {.name = "max_position", .unit = "m", .min = 0.1, .max = 1000, .doc = "headset distance limit"});
    v(s.max_headsets, {.name = "max_headsets", .unit = "1", .min = 1, .max = 1000, .doc = "headsets accepted at most"});
  }
};

/// Validates every incoming message of one topic root. Not thread-safe: one caller at a time.
class IncomingValidator {
 public:
  IncomingValidator(std::string root, const ParamRegistry& registry, IncomingLimits limits = {});

  /// The studio's anchor: headset poses in frame "headset" need one that is set.
  void set_anchor(const Anchor& anchor) { anchor_ = anchor; }

  /// Decodes one message that arrived on `topic` at wall time `now`.
  Incoming decode(const std::string& topic, std::string_view payload, bool retained, double now);

 private:
  Incoming decode_params(const std::string& topic, std::string_view payload);
  Incoming decode_command(const std::string& topic, std::string_view payload);
  Incoming decode_pose(const std::string& topic, const std::string& headset, std::string_view payload, double now);

  std::string root_;
  const ParamRegistry& registry_;
  IncomingLimits limits_;
  Anchor anchor_;
  RateLimiter params_rate_, command_rate_;
  std::map<std::string, RateLimiter, std::less<>> pose_rate_;
};

}  // namespace hs::mr
