// handover-studio: one executable, subcommands. This file holds the command line (CLI11) and
// nothing else; the work is in the cmd_*.cpp files.
#include "commands.hpp"
#include "eval_common.hpp"

#include "harness.hpp"
#include "hs/common/error.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>

namespace {

constexpr const char* kAbout =
    "handover-studio: run, watch, tune and share human-robot object handovers (Floka: Meka M1 + Floka head)";

// The options every evaluation command shares (DESIGN.md).
void add_eval_options(CLI::App* cmd, hs::app::EvalArgs& e, std::string& out) {
  cmd->add_option("--tasks", e.tasks, "all | 3 | 1,4,6 | 2-5")->capture_default_str();
  cmd->add_option("--persona", e.persona, "naive | semi | expert | mix | all (each of the three)")->capture_default_str();
  cmd->add_option("--trials", e.trials, "seeds per task and persona")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", e.seed, "first seed")->capture_default_str();
  cmd->add_option("--out", out, "output folder (summary.json, CSV, PNG)")->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hs::app;
  spdlog::set_pattern("%^%l%$: %v");
  spdlog::set_level(spdlog::level::info);

  CLI::App cli{kAbout, "handover-studio"};
  cli.require_subcommand(0, 1);
  cli.fallthrough();
  Context ctx;
  ctx.asset_root = HS_DEFAULT_ASSET_ROOT;
  std::string params_file;
  bool verbose = false;
  cli.add_option("--assets", ctx.asset_root, "folder holding assets/ and config/")->check(CLI::ExistingDirectory);
  cli.add_option("--params", params_file, "YAML parameter file applied over the defaults");
  cli.add_flag("-v,--verbose", verbose, "debug logging");

  // params
  auto* params = cli.add_subcommand("params", "parameter registry: list, show, check, save");
  params->require_subcommand(1);
  bool markdown = false, yaml = false, changed = false;
  auto* p_list = params->add_subcommand("list", "every parameter: name, type, unit, range, live, default, meaning");
  p_list->add_flag("--markdown", markdown, "as a Markdown table");
  auto* p_show = params->add_subcommand("show", "effective values (defaults + --params FILE)");
  p_show->add_flag("--yaml", yaml, "as YAML with comments");
  p_show->add_flag("--changed", changed, "only values that differ from the defaults");
  std::string check_file, save_file;
  auto* p_check = params->add_subcommand("check", "validate a parameter file (exit 2 on problems)");
  p_check->add_option("FILE", check_file, "YAML parameter file")->required();
  auto* p_save = params->add_subcommand("save", "write the effective parameters as a commented YAML file");
  p_save->add_option("FILE", save_file, "output file")->required();

  // model
  auto* model = cli.add_subcommand("model", "robot model: info, forward kinematics");
  model->require_subcommand(1);
  ModelArgs margs;
  std::string urdf;
  auto* m_info = model->add_subcommand("info", "links, joints, chains, limits, self-collision pairs");
  m_info->add_option("URDF", urdf, "URDF file (default: model.urdf)");
  auto* m_fk = model->add_subcommand("fk", "pose of a chain's tip for joint values");
  m_fk->add_option("URDF", urdf, "URDF file (default: model.urdf)");
  std::string chain = "right_arm", q_list;
  bool degrees = false;
  m_fk->add_option("--chain", chain, "right_arm | left_arm | head | ROOT:TIP")->capture_default_str();
  m_fk->add_option("--q", q_list, "comma-separated joint values (rad; default all zero)");
  m_fk->add_flag("--deg", degrees, "joint values in degrees");

  // sim
  auto* sim_cmd = cli.add_subcommand("sim", "run the simulated world headless and print a summary");
  SimArgs sargs;
  std::string scenario_file = sargs.scenario.string();
  double duration = 0;
  std::uint64_t seed = 0;
  sim_cmd->add_option("--scenario", scenario_file, "scenario YAML (config/scenarios/)")->capture_default_str();
  auto* o_duration = sim_cmd->add_option("--duration", duration, "simulated seconds (default: the scenario's)")
                         ->check(CLI::Range(0.01, 86400.0));
  auto* o_seed = sim_cmd->add_option("--seed", seed, "random seed (default: the scenario's)");
  std::string depth_png;
  sim_cmd->add_option("--depth-png", depth_png, "write the last depth camera frame as a false-colour PNG");
  std::string sim_record;
  sim_cmd->add_option("--record", sim_record, "also record the run to this ROS 1 bag (docs/recording.md)");

  // snapshot
  auto* snap_cmd = cli.add_subcommand("snapshot", "render one frame off-screen (no display needed) to a PNG");
  SnapshotArgs snap;
  std::string snap_scenario = snap.scenario.string(), snap_out = snap.out.string();
  std::uint64_t snap_seed = 0;
  snap_cmd->add_option("--scenario", snap_scenario, "scenario YAML")->capture_default_str();
  snap_cmd->add_option("--time", snap.time, "session time of the frame [s] (simulated, or into the recording)")->capture_default_str();
  snap_cmd->add_option("--camera", snap.camera, "operator | participant | top | side | robot-eye")->capture_default_str();
  snap_cmd->add_option("--size", snap.size, "WIDTHxHEIGHT")->capture_default_str();
  snap_cmd->add_option("--out", snap_out, "output PNG")->capture_default_str();
  auto* o_snap_seed = snap_cmd->add_option("--seed", snap_seed, "random seed (default: the scenario's)");
  std::string snap_recording;
  snap_cmd->add_option("--recording", snap_recording, "replay this recording (a ROS 1 bag) up to --time instead of the scenario");

  // gui
  auto* gui_cmd = cli.add_subcommand("gui", "the studio window on the simulator (the default without a subcommand)");
  GuiArgs gargs;
  std::string gui_scenario = gargs.scenario.string(), gui_shot;
  std::uint64_t gui_seed = 0;
  std::vector<std::string> gui_set;
  gui_cmd->add_option("--scenario", gui_scenario, "scenario YAML")->capture_default_str();
  auto* o_gui_seed = gui_cmd->add_option("--seed", gui_seed, "random seed (default: the scenario's)");
  gui_cmd->add_option("--width", gargs.width, "window width")->check(CLI::Range(320, 8192));
  gui_cmd->add_option("--height", gargs.height, "window height")->check(CLI::Range(240, 8192));
  gui_cmd->add_option("--frames", gargs.frames, "run this many frames, print frame times and exit (smoke test)")
      ->check(CLI::Range(1L, 1000000L));
  gui_cmd->add_option("--screenshot", gui_shot, "with --frames: save the last frame, fail when it is blank");
  gui_cmd->add_option("--set", gui_set, "with --frames: NAME=VALUE parameter edit made through the panel half way");
  gui_cmd->add_flag("!--no-vsync", gargs.vsync, "do not wait for the display's refresh");
  std::string gui_mqtt_config = gargs.mqtt_config.string();
  int gui_http_port = 0;
  gui_cmd->add_option("--mqtt", gargs.mqtt_url, "also stream to this broker as serve does: mqtt://HOST:PORT (mqtts:// for TLS)");
  gui_cmd->add_option("--mqtt-config", gui_mqtt_config, "with --mqtt: connection settings (user, password, TLS, HTTP)")
      ->capture_default_str();
  gui_cmd->add_option("--site", gargs.site, "with --mqtt: site name (a topic level)")->capture_default_str();
  gui_cmd->add_option("--robot-id", gargs.robot_id, "with --mqtt: robot name (a topic level)")->capture_default_str();
  auto* o_gui_http = gui_cmd->add_option("--http-port", gui_http_port, "with --mqtt: HTTP asset port (0: any free port)")
                         ->check(CLI::Range(0, 65535));
  std::string gui_recording, gui_record;
  gui_cmd->add_option("--recording", gui_recording, "replay this recording (play, pause, step, seek, speed, loop)");
  gui_cmd->add_option("--record", gui_record, "record the session from the start to this ROS 1 bag");
  gui_cmd->add_flag("--robot", gargs.robot, "run on the live robot over ROS 1 (ROS_MASTER_URI)");

  // predict
  auto* pred_cmd = cli.add_subcommand("predict", "run the OTP predictor offline on a CSV of hand positions");
  PredictArgs pargs;
  std::string pred_hands, pred_out = "otp.csv";
  pred_cmd->add_option("--hands", pred_hands, "input CSV (format below)")->required();
  pred_cmd->add_option("--robot-pose", pargs.robot_pose, "x,y,z,yaw of the receiver")->required();
  pred_cmd->add_option("--out", pred_out, "output CSV")->capture_default_str();
  pred_cmd->add_option("--method", pargs.method, "integrated | current_hand | constant_velocity");
  pred_cmd->footer(kPredictFormat);

  // bag
  auto* bag_cmd = cli.add_subcommand("bag", "ROS 1 bags (recordings): info");
  bag_cmd->require_subcommand(1);
  auto* bag_info_cmd = bag_cmd->add_subcommand("info", "topics, message types, counts, rates and duration of a bag");
  BagInfoArgs bag_args;
  std::string bag_file;
  bag_info_cmd->add_option("FILE", bag_file, "the bag")->required();
  bag_info_cmd->add_flag("--json", bag_args.json, "the summary as JSON");

  // record
  auto* rec_cmd = cli.add_subcommand("record", "run a scenario on the simulator and record it to a ROS 1 bag (docs/recording.md)");
  RecordArgs rec_args;
  std::string rec_scenario = rec_args.scenario.string(), rec_out = rec_args.out.string();
  double rec_duration = 0;
  std::uint64_t rec_seed = 0;
  rec_cmd->add_option("--scenario", rec_scenario, "scenario YAML")->capture_default_str();
  auto* o_rec_duration = rec_cmd->add_option("--duration", rec_duration, "simulated seconds (default: the scenario's)")
                             ->check(CLI::Range(0.01, 86400.0));
  auto* o_rec_seed = rec_cmd->add_option("--seed", rec_seed, "random seed (default: the scenario's)");
  rec_cmd->add_option("--out", rec_out, "the bag written")->capture_default_str();
  rec_cmd->add_flag("--robot", rec_args.robot, "record the live robot over ROS 1 (ROS_MASTER_URI) until --duration or Ctrl-C");
  rec_cmd->add_option("--compression", rec_args.compression, "chunk compression: lz4 | bz2 | none")
      ->check(CLI::IsMember({"lz4", "bz2", "none"}))
      ->capture_default_str();

  // rerun
  auto* rerun_cmd = cli.add_subcommand("rerun", "replay a recording's sensor data into the stack with other parameters and "
                                                "report per handover where the decisions differ (docs/recording.md)");
  RerunArgs rerun_args;
  std::string rerun_file, rerun_with, rerun_out = rerun_args.out.string();
  rerun_cmd->add_option("FILE", rerun_file, "the recording (ROS 1 bag)")->required();
  rerun_cmd->add_option("--with", rerun_with, "parameter YAML laid over the recorded parameters (none: the recorded ones, "
                                              "which must reproduce the recorded decisions)");
  rerun_cmd->add_option("--out", rerun_out, "output folder (summary.json, report.md, CSV, phases.png)")->capture_default_str();

  // annotate
  auto* ann_cmd = cli.add_subcommand("annotate", "per handover of a recording: phase start times, reaction and transfer "
                                                 "times, trigger modality, as CSV (the thesis's measures)");
  AnnotateArgs ann_args;
  std::string ann_file, ann_out = ann_args.out.string();
  ann_cmd->add_option("FILE", ann_file, "the recording (ROS 1 bag)")->required();
  ann_cmd->add_option("--out", ann_out, "the CSV written")->capture_default_str();

  // eval-tracking
  auto* evt = cli.add_subcommand("eval-tracking", "score the hand tracker on the simulator (tasks x personas x seeds x hard cases)");
  EvalArgs evt_args;
  std::string evt_out = "out/eval-tracking", evt_conditions = "all";
  add_eval_options(evt, evt_args, evt_out);
  evt->add_option("--conditions", evt_conditions, "all | normal,hand_near_body,folded_arms,left_hand")->capture_default_str();

  // eval-otp
  auto* evo = cli.add_subcommand("eval-otp", "score the OTP prediction and its baselines on the simulator (tracker input, thesis protocol)");
  EvalArgs evo_args;
  std::string evo_out = "out/eval-otp";
  add_eval_options(evo, evo_args, evo_out);
  EvalOtpOptions evo_options;
  std::string evo_robot = "stack";
  evo->add_option("--robot", evo_robot, "stack (the behaviour reaches for the integrated OTP) | scripted (an arm held out: the predictor alone)")
      ->check(CLI::IsMember({"stack", "scripted"}))
      ->capture_default_str();
  evo->add_option("--threads", evo_options.threads, "worker threads (0: every core)")->capture_default_str();

  // eval-transfer
  auto* evx = cli.add_subcommand("eval-transfer", "score the transfer triggers on the simulator (false / missed / late, latency, visual share)");
  EvalArgs evx_args;
  std::string evx_out = "out/eval-transfer";
  bool evx_sweep = false;
  add_eval_options(evx, evx_args, evx_out);
  evx->add_flag("--sweep", evx_sweep, "also run every trial with the force threshold x 0.5 .. 3 (trade-off curve)");
  bool evx_trace = false;
  evx->add_flag("--trace", evx_trace,
                "write each trial's signals at 100 Hz to traces/trial_N.csv (force signal, threshold, arm term, "
                "filtered forces, visual distance, holder, the person's force)");

  // evaluate
  auto* evl = cli.add_subcommand("evaluate", "score the whole handover behaviour on the simulator like the thesis's final "
                                             "study (outcomes, trigger modality, phase durations; Figs 10.4-10.8)");
  EvalArgs evl_args;
  std::string evl_out = "out/evaluate";
  int evl_threads = 0;
  add_eval_options(evl, evl_args, evl_out);
  evl->add_option("--threads", evl_threads, "worker threads (0: every core)")->capture_default_str();
  std::string evl_record;
  evl->add_option("--record", evl_record, "also record every trial to a ROS 1 bag in this folder (large: ~20 MB/s simulated)");

  // reach-map
  auto* rmap = cli.add_subcommand("reach-map", "reachability of one arm (BT + AT from the zero pose to every grid target, thesis 7.3.1)");
  ReachMapArgs rmap_args;
  std::string rmap_out = rmap_args.out.string();
  rmap->add_option("--arm", rmap_args.arm, "right | left")->capture_default_str();
  rmap->add_option("--out", rmap_out, "output folder")->capture_default_str();
  rmap->add_option("--step", rmap_args.step, "grid spacing [m] (the thesis: 0.05, 4851 targets)")->capture_default_str();
  rmap->add_option("--threads", rmap_args.threads, "worker threads (0: every core)")->capture_default_str();
  rmap->add_flag("--carrying", rmap_args.carrying, "with the object in the hand");
  rmap->add_flag("--no-3d", rmap_args.no_3d, "skip the off-screen 3D view");

  // serve
  auto* serve_cmd = cli.add_subcommand("serve", "stream the simulator headless over MQTT to mixed-reality clients (docs/mr_protocol.md)");
  ServeArgs serve_args;
  std::string serve_scenario = serve_args.scenario.string(), serve_config = serve_args.mqtt_config.string();
  double serve_duration = 0;
  std::uint64_t serve_seed = 0;
  int serve_http_port = 0;
  serve_cmd->add_option("--mqtt", serve_args.mqtt_url, "broker: mqtt://HOST:PORT (mqtts:// for TLS)")->required();
  serve_cmd->add_option("--scenario", serve_scenario, "scenario YAML")->capture_default_str();
  serve_cmd->add_option("--site", serve_args.site, "site name (a topic level)")->capture_default_str();
  serve_cmd->add_option("--robot-id", serve_args.robot_id, "robot name (a topic level)")->capture_default_str();
  auto* o_serve_duration = serve_cmd->add_option("--duration", serve_duration, "stop after this many wall seconds")
                               ->check(CLI::Range(0.1, 1e7));
  auto* o_serve_seed = serve_cmd->add_option("--seed", serve_seed, "first random seed (default: the scenario's)");
  serve_cmd->add_option("--mqtt-config", serve_config, "connection settings: user, password file/variable, TLS, HTTP")
      ->capture_default_str();
  std::string serve_recording;
  serve_cmd->add_option("--recording", serve_recording, "stream this recording (a ROS 1 bag, replayed into the stack, looped) "
                                                        "instead of the simulator");
  serve_cmd->add_flag("--robot", serve_args.robot, "stream the live robot over ROS 1 (ROS_MASTER_URI) instead of the simulator");
  std::string serve_anchor;
  serve_cmd->add_option("--anchor", serve_anchor, "a stored anchor (anchor detect / set) published retained");
  auto* o_serve_http = serve_cmd->add_option("--http-port", serve_http_port, "HTTP asset port (0: any free port)")
                           ->check(CLI::Range(0, 65535));

  // bench
  auto* bench = cli.add_subcommand("bench", "benchmarks against their references (Google Benchmark flags pass through)");
  bench->allow_extras();
  bench->prefix_command();
  bench->fallthrough(false);

  // anchor
  auto* anc = cli.add_subcommand("anchor", "the robot's world frame in a headset's world frame: measure it from a marker, "
                                           "re-check it, show it, set it by hand (docs/mr_protocol.md, Anchoring)");
  anc->require_subcommand(1);
  AnchorArgs anc_args;
  std::string anc_image, anc_camera = anc_args.camera.string(), anc_marker = anc_args.marker.string(),
              anc_anchor = anc_args.anchor.string(), anc_out = anc_args.out.string();
  auto add_view = [&](CLI::App* c) {
    c->add_option("--image", anc_image, "headset camera image (PNG, JPEG)")->required();
    c->add_option("--camera", anc_camera, "camera intrinsics YAML")->capture_default_str();
    c->add_option("--marker", anc_marker, "marker YAML: dictionary, id, size, link, pose in the link")->capture_default_str();
    c->add_option("--camera-pose", anc_args.camera_pose, "the camera in the headset frame when the image was taken: "
                                                         "x,y,z,qx,qy,qz,qw")->capture_default_str();
    c->add_option("--q", anc_args.q, "the robot's joint values (order of `model info`; default: zero)");
    c->add_option("--base", anc_args.base, "base_link in the robot's world: x,y,z,yaw")->capture_default_str();
  };
  auto* anc_detect = anc->add_subcommand("detect", "measure the anchor from one image of the marker and store it");
  add_view(anc_detect);
  anc_detect->add_option("--out", anc_out, "anchor YAML written")->capture_default_str();
  auto* anc_check = anc->add_subcommand("check", "the error of a stored anchor against a new image (exit 1 beyond the tolerance)");
  add_view(anc_check);
  anc_check->add_option("--anchor", anc_anchor, "stored anchor YAML")->capture_default_str();
  anc_check->add_option("--tolerance", anc_args.tolerance, "position tolerance at the marker [m]")->capture_default_str();
  anc_check->add_option("--tolerance-deg", anc_args.tolerance_deg, "angle tolerance [deg]")->capture_default_str();
  auto* anc_show = anc->add_subcommand("show", "print a stored anchor and the retained message serve publishes");
  anc_show->add_option("--anchor", anc_anchor, "stored anchor YAML")->capture_default_str();
  auto* anc_set = anc->add_subcommand("set", "store an anchor entered by hand");
  anc_set->add_option("--position", anc_args.position, "the robot's world origin in the headset frame: x,y,z [m]")->required();
  anc_set->add_option("--rpy", anc_args.rpy, "its orientation: roll,pitch,yaw [rad]")->capture_default_str();
  anc_set->add_option("--out", anc_out, "anchor YAML written")->capture_default_str();

  // bench-mqtt
  auto* bmq = cli.add_subcommand("bench-mqtt", "MQTT latency Scene -> decoded subscriber (p50/p99) and bytes/s per client, "
                                               "1 and 10 subscribers, native MQTT and WebSockets, against raw Paho and "
                                               "mosquitto_pub/sub of the same sizes, on a private broker");
  BenchMqttArgs bmq_args;
  std::string bmq_out = bmq_args.out.string(), bmq_scenario = bmq_args.scenario.string(),
              bmq_config = bmq_args.mqtt_config.string();
  std::uint64_t bmq_seed = 0;
  bmq->add_option("--seconds", bmq_args.seconds, "streamed seconds per case (10 cases)")->check(CLI::Range(0.5, 3600.0))
      ->capture_default_str();
  bmq->add_option("--subscribers", bmq_args.subscribers, "subscriber counts")->capture_default_str();
  bmq->add_option("--out", bmq_out, "output folder (summary.json, latency.png)")->capture_default_str();
  bmq->add_option("--scenario", bmq_scenario, "scenario YAML whose Scenes are streamed")->capture_default_str();
  auto* o_bmq_seed = bmq->add_option("--seed", bmq_seed, "random seed (default: the scenario's)");
  bmq->add_option("--mqtt-config", bmq_config, "the studio's connection settings (rates, cloud options)")
      ->capture_default_str();
  bmq->add_option("--mosquitto", bmq_args.mosquitto, "the broker executable")->capture_default_str();
  bmq->add_flag("--no-mosquitto-clients", bmq_args.no_mosquitto_clients, "skip the mosquitto_pub/sub reference");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cli.exit(e);  // --help
    std::fprintf(stderr, "error: %s\n", e.what());
    std::fprintf(stderr, "usage: handover-studio [--assets DIR] [--params FILE] SUBCOMMAND ... (see --help)\n");
    return kBadInput;
  }
  if (verbose) spdlog::set_level(spdlog::level::debug);

  try {
    if (!params_file.empty()) ctx.params_file = params_file;
    ctx.load_params();
    if (!urdf.empty()) margs.urdf = urdf;

    if (*p_list) return params_list(ctx, markdown);
    if (*p_show) return params_show(ctx, yaml, changed);
    if (*p_check) return params_check(ctx, check_file);
    if (*p_save) return params_save(ctx, save_file);
    if (*m_info) return model_info(ctx, margs);
    if (*m_fk) return model_fk(ctx, margs, chain, q_list, degrees);
    if (*sim_cmd) {
      sargs.scenario = scenario_file;
      if (*o_duration) sargs.duration = duration;
      if (*o_seed) sargs.seed = seed;
      sargs.depth_png = depth_png;
      sargs.record = sim_record;
      return sim(ctx, sargs);
    }
    if (*snap_cmd) {
      snap.scenario = snap_scenario;
      snap.out = snap_out;
      if (*o_snap_seed) snap.seed = snap_seed;
      snap.recording = snap_recording;
      return snapshot(ctx, snap);
    }
    if (*gui_cmd || cli.get_subcommands().empty()) {
      gargs.scenario = gui_scenario;
      gargs.screenshot = gui_shot;
      gargs.recording = gui_recording;
      gargs.record = gui_record;
      gargs.mqtt_config = gui_mqtt_config;
      if (*o_gui_http) gargs.http_port = gui_http_port;
      if (*o_gui_seed) gargs.seed = gui_seed;
      for (const auto& kv : gui_set) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos) {
          std::fprintf(stderr, "error: --set: expected NAME=VALUE, got '%s'\n", kv.c_str());
          return kBadInput;
        }
        gargs.set.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
      }
      const int rc = gui(ctx, gargs);
      if (rc != kNoDisplay) return rc;
      if (gargs.frames > 0) return kFailed;  // a smoke test needs its display
      // the default command without a display: the headless equivalent
      std::fprintf(stderr, "no display: running the simulator headless instead (see `handover-studio --help`)\n");
      SimArgs headless;
      headless.scenario = gargs.scenario;
      return sim(ctx, headless);
    }
    if (*pred_cmd) {
      pargs.hands = pred_hands;
      pargs.out = pred_out;
      return predict(ctx, pargs);
    }
    if (*bag_info_cmd) {
      bag_args.file = bag_file;
      return bag_info(ctx, bag_args);
    }
    if (*rec_cmd) {
      rec_args.scenario = rec_scenario;
      rec_args.out = rec_out;
      if (*o_rec_duration) rec_args.duration = rec_duration;
      if (*o_rec_seed) rec_args.seed = rec_seed;
      return record(ctx, rec_args);
    }
    if (*rerun_cmd) {
      rerun_args.file = rerun_file;
      rerun_args.with = rerun_with;
      rerun_args.out = rerun_out;
      return rerun(ctx, rerun_args);
    }
    if (*ann_cmd) {
      ann_args.file = ann_file;
      ann_args.out = ann_out;
      return annotate_recording(ctx, ann_args);
    }
    if (*evt) {
      evt_args.out = evt_out;
      return eval_tracking(ctx, evt_args, evt_conditions);
    }
    if (*evo) {
      evo_args.out = evo_out;
      evo_options.robot = evo_robot == "scripted" ? EvalOtpRobot::kScripted : EvalOtpRobot::kStack;
      return eval_otp(ctx, evo_args, evo_options);
    }
    if (*evx) {
      evx_args.out = evx_out;
      return eval_transfer(ctx, evx_args, evx_sweep, evx_trace);
    }
    if (*evl) {
      evl_args.out = evl_out;
      return evaluate(ctx, evl_args, evl_threads, evl_record);
    }
    if (*rmap) {
      rmap_args.out = rmap_out;
      return reach_map(ctx, rmap_args);
    }
    if (*serve_cmd) {
      serve_args.scenario = serve_scenario;
      serve_args.mqtt_config = serve_config;
      if (*o_serve_duration) serve_args.duration = serve_duration;
      if (*o_serve_seed) serve_args.seed = serve_seed;
      if (*o_serve_http) serve_args.http_port = serve_http_port;
      serve_args.anchor_file = serve_anchor;
      serve_args.recording = serve_recording;
      return serve(ctx, serve_args);
    }
    if (*anc) {
      for (auto* sub : {anc_detect, anc_check, anc_show, anc_set})
        if (*sub) anc_args.action = sub->get_name();
      anc_args.image = anc_image;
      anc_args.camera = anc_camera;
      anc_args.marker = anc_marker;
      anc_args.anchor = anc_anchor;
      anc_args.out = anc_out;
      return anchor(ctx, anc_args);
    }
    if (*bmq) {
      bmq_args.out = bmq_out;
      bmq_args.scenario = bmq_scenario;
      bmq_args.mqtt_config = bmq_config;
      if (*o_bmq_seed) bmq_args.seed = bmq_seed;
      return bench_mqtt(ctx, bmq_args);
    }
    if (*bench) return hs::bench::run(ctx.asset_root, bench->remaining());
  } catch (const hs::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kFailed;
  }
  return kBadInput;
}
