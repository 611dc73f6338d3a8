// The subcommands of `handover-studio`. main.cpp parses the command line (CLI11 lives only there)
// and calls these; each returns an exit status: 0 done, 1 the run failed its own checks, 2 bad input.
#pragma once

#include "hs/io/recording.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/params.hpp"
#include "hs/params/registry.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hs::app {

enum ExitCode : int { kOk = 0, kFailed = 1, kBadInput = 2, kNoDisplay = 3 };

/// What every subcommand shares: where the assets are and the effective parameters.
struct Context {
  std::filesystem::path asset_root;  ///< folder holding assets/ and config/
  std::optional<std::filesystem::path> params_file;
  ParamRegistry registry;
  Params params;

  /// A path from the parameters or the command line: absolute, or relative to the asset root.
  std::filesystem::path resolve(const std::filesystem::path& p) const;
  /// Loads `params_file` (if any) over the defaults; throws InputError.
  void load_params();
};

// params
int params_list(const Context& ctx, bool markdown);
int params_show(const Context& ctx, bool yaml, bool changed_only);
int params_check(const Context& ctx, const std::filesystem::path& file);
int params_save(const Context& ctx, const std::filesystem::path& file);

// model
struct ModelArgs {
  std::optional<std::filesystem::path> urdf;  ///< default: model.urdf
};
int model_info(const Context& ctx, const ModelArgs& args);
int model_fk(const Context& ctx, const ModelArgs& args, const std::string& chain, const std::string& q_list,
             bool degrees);

// sim: the world alone, headless
struct SimArgs {
  std::filesystem::path scenario = "config/scenarios/task01_random_give.yaml";
  std::optional<double> duration;
  std::optional<std::uint64_t> seed;
  std::filesystem::path depth_png;  ///< write the last depth frame here (false colour)
  std::filesystem::path record;     ///< also record the run to this bag
};
int sim(const Context& ctx, const SimArgs& args);

// snapshot: one frame rendered off-screen
struct SnapshotArgs {
  std::filesystem::path scenario = "config/scenarios/task01_random_give.yaml";
  double time = 3.0;
  std::string camera = "operator";
  std::string size = "1280x720";
  std::filesystem::path out = "snapshot.png";
  std::optional<std::uint64_t> seed;
  std::filesystem::path recording;  ///< replay this recording instead of running the scenario
};
int snapshot(const Context& ctx, const SnapshotArgs& args);
/// "WxH" with 16..8192 pixels per side.
std::optional<std::pair<int, int>> parse_size(const std::string& text);

// gui: the studio window (GLFW + ImGui); kNoDisplay when there is no display
struct GuiArgs {
  std::filesystem::path scenario = "config/scenarios/task01_random_give.yaml";
  std::optional<std::uint64_t> seed;
  int width = 1600, height = 900;
  bool vsync = true;
  long frames = 0;                     ///< > 0: run this many frames, then report and exit (smoke test)
  std::filesystem::path screenshot;    ///< with frames: save the last frame here, fail when blank
  std::vector<std::pair<std::string, std::string>> set;  ///< with frames: parameter edits half way
  /// Streams to headsets and tools as `serve` does when a broker is given (stream.hpp).
  std::string mqtt_url;
  std::filesystem::path mqtt_config = "config/mqtt/client.yaml";
  std::string site = "lab", robot_id = "floka";
  std::optional<int> http_port;
  std::filesystem::path recording;  ///< replay this recording (transport: play, pause, step, seek, speed, loop)
  std::filesystem::path record;     ///< record the session from the start to this bag
  bool robot = false;               ///< run on the live robot (ROS 1)
};
int gui(const Context& ctx, const GuiArgs& args);

// predict: the OTP predictor offline on motion-capture CSV
struct PredictArgs {
  std::filesystem::path hands, out = "otp.csv";
  std::string robot_pose = "0,0,0,0";
  std::string method;  ///< empty: prediction.otp.method
};
extern const char* kPredictFormat;
int predict(const Context& ctx, const PredictArgs& args);

// bag: ROS 1 recordings
struct BagInfoArgs {
  std::filesystem::path file;
  bool json = false;  ///< the summary as JSON on stdout instead of the table
};
int bag_info(const Context& ctx, const BagInfoArgs& args);

// record, rerun, annotate: recordings (cmd_record.cpp, docs/recording.md)
struct RecordArgs {
  std::filesystem::path scenario = "config/scenarios/task01_random_give.yaml";
  std::optional<double> duration;
  std::optional<std::uint64_t> seed;
  std::filesystem::path out = "recording.bag";
  std::string compression = "lz4";  ///< lz4 | bz2 | none
  bool robot = false;               ///< record the live robot (ROS 1) instead, until --duration or Ctrl-C
};
int record(const Context& ctx, const RecordArgs& args);
struct RerunArgs {
  std::filesystem::path file;
  std::filesystem::path with;  ///< parameter YAML laid over the recorded parameters (empty: none)
  std::filesystem::path out = "out/rerun";
};
int rerun(const Context& ctx, const RerunArgs& args);
struct AnnotateArgs {
  std::filesystem::path file;
  std::filesystem::path out = "annotation.csv";
};
int annotate_recording(const Context& ctx, const AnnotateArgs& args);
/// Opens a recording for the stack of `model` (warnings logged); throws InputError.
std::shared_ptr<const Recording> open_recording(const Context& ctx, const RobotModel& model, const std::filesystem::path& file);
BagCompression parse_compression(const std::string& name);
/// The live robot over ROS 1 (ROS_MASTER_URI); throws InputError naming `option` when this build has
/// no ROS 1 support or no master answers.
std::shared_ptr<Source> make_robot_source(const RobotModel& model, const Params& params, const std::string& option);

// evaluations (eval_common.hpp has their shared arguments)
struct EvalArgs;
int eval_tracking(const Context& ctx, const EvalArgs& args, const std::string& conditions);
/// The robot of eval-otp: the whole stack (the behaviour reaches for the integrated OTP; default)
/// or the scripted arm held out in front when the person starts to reach (the predictor alone).
enum class EvalOtpRobot { kStack, kScripted };
struct EvalOtpOptions {
  EvalOtpRobot robot = EvalOtpRobot::kStack;
  int threads = 0;  ///< worker threads (0: every core)
};
int eval_otp(const Context& ctx, const EvalArgs& args, const EvalOtpOptions& options);
/// `sweep`: repeat every trial with the force threshold scaled (the trade-off curve).
/// `trace`: also write every trial's signals (at the configured threshold) to out/traces/.
int eval_transfer(const Context& ctx, const EvalArgs& args, bool sweep, bool trace);
/// The whole behaviour like the thesis's final study (Figs 10.4-10.8): outcomes, trigger modality,
/// phase durations per task; `threads` workers (0: every core).
/// `record_dir`: also record each trial to a bag there (empty: no recordings).
int evaluate(const Context& ctx, const EvalArgs& args, int threads, const std::filesystem::path& record_dir = {});

// reach-map: the §7 reachability analysis of one arm
struct ReachMapArgs {
  std::string arm = "right";
  std::filesystem::path out = "out/reach-map";
  double step = 0.05;     ///< grid spacing [m]
  int threads = 0;        ///< 0: every core
  bool carrying = false;  ///< with the object in the hand (checked for collisions too)
  bool no_3d = false;     ///< skip the off-screen 3D view
};
int reach_map(const Context& ctx, const ReachMapArgs& args);

/// A comma-separated list of numbers given to `option` ("0.4,0,0,0"); throws InputError naming the
/// option and the item that is not a number, `expected` says what was wanted.
std::vector<double> parse_number_list(const std::string& text, const std::string& option, const std::string& expected);

/// The robot model of the parameters (warnings logged).
RobotModel load_robot(const Context& ctx);

// serve: the simulator streamed headless over MQTT (docs/mr_protocol.md)
struct ServeArgs {
  std::string mqtt_url;  ///< mqtt://HOST:PORT (mqtts:// for TLS)
  std::filesystem::path scenario = "config/scenarios/task01_random_give.yaml";
  std::string site = "lab", robot_id = "floka";
  std::optional<double> duration;  ///< wall seconds; none: until SIGINT / SIGTERM
  std::optional<std::uint64_t> seed;
  std::filesystem::path mqtt_config = "config/mqtt/client.yaml";
  std::optional<int> http_port;  ///< overrides http.port of the config (0: any free port)
  std::filesystem::path anchor_file;  ///< a stored anchor to publish (overrides anchor.file of the config)
  std::filesystem::path recording;    ///< stream this recording (looped) instead of the simulator
  bool robot = false;                 ///< stream the live robot (ROS 1) instead of the simulator
};
int serve(const Context& ctx, const ServeArgs& args);

// anchor: the robot's world frame in a headset's world frame, from a marker or by hand
struct AnchorArgs {
  std::string action;                  ///< detect | check | show | set
  std::filesystem::path image;         ///< detect, check: the headset camera image
  std::filesystem::path camera = "config/mqtt/headset_camera.yaml";  ///< intrinsics
  std::filesystem::path marker = "config/mqtt/anchor_marker.yaml";   ///< dictionary, id, size, link, offset
  std::string camera_pose = "0,0,0,0,0,0,1";  ///< the camera in the headset frame: x,y,z,qx,qy,qz,qw
  std::string q;                       ///< joint values (model order); empty: the zero state
  std::string base = "0,0,0,0";        ///< base_link in the robot's world: x,y,z,yaw
  std::filesystem::path anchor = "anchor.yaml";  ///< check, show: the stored anchor
  std::filesystem::path out = "anchor.yaml";     ///< detect, set: where it is stored
  std::string position = "0,0,0", rpy = "0,0,0";  ///< set: the world in the headset frame
  double tolerance = 0.01;             ///< check [m]
  double tolerance_deg = 1.0;          ///< check [deg]
};
int anchor(const Context& ctx, const AnchorArgs& args);

// bench-mqtt: Scene -> subscriber latency and bytes per client over MQTT and WebSockets, against raw
// Paho and mosquitto_pub/sub references of the same message sizes, on a private broker
struct BenchMqttArgs {
  double seconds = 4;                 ///< streamed per case (10 cases by default)
  std::string subscribers = "1,10";   ///< subscriber counts
  std::filesystem::path out = "out/bench-mqtt";
  std::filesystem::path scenario = "config/scenarios/task01_random_give.yaml";
  std::optional<std::uint64_t> seed;
  std::filesystem::path mqtt_config = "config/mqtt/client.yaml";  ///< rates and cloud settings
  std::string mosquitto = "/usr/sbin/mosquitto";
  bool no_mosquitto_clients = false;  ///< skip the mosquitto_pub/sub reference
};
int bench_mqtt(const Context& ctx, const BenchMqttArgs& args);

// bench: Google Benchmark over the registered cases, with a ratio table against the references
int bench(const Context& ctx, const std::vector<std::string>& benchmark_args);

}  // namespace hs::app
