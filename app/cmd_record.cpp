// record, rerun, annotate: recordings (issue 11, docs/recording.md). `record` runs a session and
// writes it to a ROS 1 bag; `rerun` replays a recording's sensor data into the stack with other
// parameters and reports, per handover, where its decisions differ from the recorded ones;
// `annotate` writes the thesis's per-handover measures of a recording as CSV.
#include "commands.hpp"
#include "eval_common.hpp"
#include "progress.hpp"
#include "session.hpp"

#include "hs/common/error.hpp"
#include "hs/io/annotation.hpp"
#include "hs/params/yaml.hpp"
#include "hs/viz/plot.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#if HS_WITH_ROS
#include "hs/io/ros_robot.hpp"
#endif

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>

namespace hs::app {

std::shared_ptr<const Recording> open_recording(const Context& ctx, const RobotModel& model, const std::filesystem::path& file) {
  auto recording = std::make_shared<const Recording>(file, ctx.params.ros.topics, model.variable_names());
  for (const auto& w : recording->warnings()) spdlog::warn("{}: {}", file.string(), w);
  return recording;
}

BagCompression parse_compression(const std::string& name) {
  if (name == "lz4") return BagCompression::kLz4;
  if (name == "bz2") return BagCompression::kBz2;
  if (name == "none") return BagCompression::kNone;
  throw InputError({"--compression"}, "'" + name + "' is not lz4, bz2 or none");
}

std::shared_ptr<Source> make_robot_source(const RobotModel& model, const Params& params, const std::string& option) {
#if HS_WITH_ROS
  try {
    return std::make_shared<RosRobotSource>(model, params);
  } catch (const InputError& e) {
    throw InputError({option}, std::string("the live robot: ") + e.what());
  }
#else
  (void)model;
  (void)params;
  throw InputError({option}, "this build has no ROS 1 support (install libroscpp-dev and configure with -DHS_WITH_ROS=ON)");
#endif
}

ChosenSource choose_source(const Context& ctx, const RobotModel& model, const Scenario& scenario, std::uint64_t seed,
                           const std::filesystem::path& recording, bool robot) {
  if (!recording.empty() && robot) throw InputError({"--robot"}, "either --recording or --robot, not both");
  if (!recording.empty())
    return {RecordedSource{open_recording(ctx, model, recording), {}, {}}, "recording:" + recording.filename().string()};
  if (robot) return {ExternalSource{make_robot_source(model, ctx.params, "--robot")}, "robot"};
  return {SimulatedSource{scenario, seed}, "sim:" + scenario.name};
}

namespace {
std::atomic<bool> g_record_stop{false};
extern "C" void on_record_signal(int) { g_record_stop = true; }

// The live robot recorded at its own pace until --duration or Ctrl-C / SIGTERM.
int record_robot(const Context& ctx, const RecordArgs& args) {
  const RobotModel model = load_robot(ctx);
  Session session(model, ctx.params, ExternalSource{make_robot_source(model, ctx.params, "--robot")},
                  ctx.resolve(ctx.params.motion.bt.directory));
  session.start_recording(args.out, parse_compression(args.compression));
  std::printf("record: %s to %s (Ctrl-C stops)\n", session.source().name().c_str(), args.out.string().c_str());
  std::fflush(stdout);
  g_record_stop = false;
  std::signal(SIGINT, on_record_signal);
  std::signal(SIGTERM, on_record_signal);
  while (!g_record_stop && !session.finished() && (!args.duration || session.now() < *args.duration)) session.tick();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const RecordingStats stats = *session.stop_recording();
  std::printf("recorded %s: %.1f s, %zu messages, %zu depth clouds, %.1f MB\n", args.out.string().c_str(), session.now(),
              stats.messages, stats.clouds, stats.bytes / 1e6);
  return kOk;
}
}  // namespace

int record(const Context& ctx, const RecordArgs& args) {
  if (args.robot) return record_robot(ctx, args);
  const RobotModel model = load_robot(ctx);
  Scenario scenario = load_scenario(ctx.resolve(args.scenario));
  if (args.duration) scenario.duration = *args.duration;
  const std::uint64_t seed = args.seed ? *args.seed : static_cast<std::uint64_t>(scenario.seed);
  Session session(model, ctx.params, scenario, seed, ctx.resolve(ctx.params.motion.bt.directory));
  session.start_recording(args.out, parse_compression(args.compression));
  Progress progress("record", scenario.duration);
  const auto start = std::chrono::steady_clock::now();
  while (!session.finished()) {
    session.tick();
    progress.update(session.now());
  }
  const RecordingStats stats = *session.stop_recording();
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("recorded %s: %s (seed %llu), %.2f s simulated in %.2f s wall\n", args.out.string().c_str(),
              scenario.name.c_str(), static_cast<unsigned long long>(seed), session.now(), wall);
  std::printf("  %zu messages, %zu depth clouds, %.1f MB (%.1f MB per simulated second)\n", stats.messages, stats.clouds,
              stats.bytes / 1e6, stats.bytes / 1e6 / std::max(session.now(), 1e-9));
  std::printf("  %zu decisions; `handover-studio bag info %s` lists the topics\n",
              session.stack().behavior().transitions().size(), args.out.string().c_str());
  return kOk;
}

namespace {

nlohmann::json annotation_json(const HandoverAnnotation& h) {
  const auto opt = [](const std::optional<Seconds>& t) { return t ? nlohmann::json(*t) : nlohmann::json(); };
  return {{"index", h.index},          {"outcome", h.outcome},           {"approach_s", opt(h.approach)},
          {"reach_s", opt(h.reach)},    {"adapt_s", opt(h.adapt)},         {"transfer_s", opt(h.transfer)},
          {"retreat_s", opt(h.retreat)}, {"idle_s", opt(h.end)},           {"reaction_time_s", opt(h.reaction_time())},
          {"transfer_time_s", opt(h.transfer_time())}, {"trigger", h.trigger}, {"regrasps", h.regrasps}};
}

// Phases over time as a step line: the phase's index in kHandoverPhaseNames.
void phase_steps(const std::vector<RecordedDecision>& decisions, Seconds end, std::vector<double>& x, std::vector<double>& y) {
  const auto index = [](const std::string& name) {
    for (int i = 0; i < kHandoverPhaseCount; ++i)
      if (kHandoverPhaseNames[i] == name) return static_cast<double>(i);
    return 0.0;
  };
  x = {0.0};
  y = {0.0};
  for (const auto& d : decisions) {
    if (d.from.empty()) continue;
    x.push_back(d.t);
    y.push_back(index(d.to));
  }
  x.push_back(end);
  y.push_back(y.back());
}

}  // namespace

int rerun(const Context& ctx, const RerunArgs& args) {
  const RobotModel model = load_robot(ctx);
  const auto recording = open_recording(ctx, model, args.file);
  std::string overrides;
  if (!args.with.empty()) {
    overrides = read_text_file(args.with);
    Params check;
    apply_params_yaml(overrides, args.with.string(), ctx.registry, check);  // fail before the replay, naming the file
  }
  prepare_out(args.out);

  Session session(model, ctx.params, RecordedSource{recording, overrides, args.with.string()},
                  ctx.resolve(ctx.params.motion.bt.directory));
  Progress progress("rerun", recording->end());
  const auto start = std::chrono::steady_clock::now();
  DecisionLog log;  // the re-run's decisions, collected as the recorder collected the recorded ones
  while (!session.finished()) {
    session.tick();
    log.add(session.stack().scene(session.now(), session.source().name()));
    progress.update(session.now());
  }
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& p : session.replay()->problems()) spdlog::warn("{}: {}", args.file.string(), p);

  const std::vector<RecordedDecision>& rerun_decisions = log.all();
  const auto recorded = annotate(recording->decisions());
  const auto again = annotate(rerun_decisions);
  // per recorded handover: did the robot hold the object at its reach start; when the person first held it
  std::vector<bool> robot_gives;
  std::vector<std::optional<Seconds>> first_contact;
  for (const auto& h : recorded) {
    const Seconds t = *h.reach;
    robot_gives.push_back(recording->read(t - 0.01, t).carried.has_value());
    std::optional<Seconds> contact;
    for (const auto& [at, holder] : recording->sim_holders())
      if (at >= t && (holder == "both" || holder == "human")) {
        contact = at;
        break;
      }
    first_contact.push_back(contact);
  }
  const auto comparison = compare_handovers(recorded, again, robot_gives, first_contact);

  write_annotation_csv(args.out / "recorded.csv", recorded);
  write_annotation_csv(args.out / "rerun.csv", again);
  int same = 0, premature = 0, shifted = 0;
  std::vector<double> shifts;
  nlohmann::json handovers = nlohmann::json::array();
  for (const auto& c : comparison) {
    same += c.same ? 1 : 0;
    premature += c.premature_release ? 1 : 0;
    if (c.trigger_shift) {
      shifts.push_back(*c.trigger_shift);
      shifted += std::abs(*c.trigger_shift) > 1e-9 ? 1 : 0;
    }
    handovers.push_back({{"recorded", annotation_json(c.recorded)},
                         {"rerun", c.rerun ? annotation_json(*c.rerun) : nlohmann::json()},
                         {"same", c.same},
                         {"premature_release", c.premature_release},
                         {"trigger_shift_s", c.trigger_shift ? nlohmann::json(*c.trigger_shift) : nlohmann::json()},
                         {"differences", c.differences}});
  }
  const bool identical_stream = rerun_decisions == recording->decisions();
  nlohmann::json summary = {{"recording", args.file.string()},
                            {"overrides", args.with.string()},
                            {"duration_s", recording->end()},
                            {"wall_s", wall},
                            {"handovers", comparison.size()},
                            {"same", same},
                            {"different", static_cast<int>(comparison.size()) - same},
                            {"triggers_shifted", shifted},
                            {"premature_releases", premature},
                            {"trigger_shift_median_s", shifts.empty() ? nlohmann::json() : nlohmann::json(median(shifts))},
                            {"recorded_decisions", recording->decisions().size()},
                            {"rerun_decisions", rerun_decisions.size()},
                            {"decisions_identical", identical_stream},
                            {"problems", session.replay()->problems().size()}};
  write_json(args.out / "summary.json", summary);
  write_json(args.out / "handovers.json", handovers);

  {
    std::ofstream md(args.out / "report.md");
    md << "# Re-run of " << args.file.filename().string() << "\n\n"
       << (args.with.empty() ? "With the recorded parameters." : "With " + args.with.string() + " over the recorded parameters.")
       << " " << comparison.size() << " handovers, " << same << " decided the same, " << premature
       << " premature releases.\n\n| # | recorded | re-run | trigger | transfer time (rec / re-run) | differences |\n|---|---|---|---|---|---|\n";
    for (const auto& c : comparison) {
      const auto t = [](const std::optional<Seconds>& s) { return s ? fmt::format("{:.2f}", *s) + " s" : std::string("–"); };
      md << "| " << c.recorded.index << " | " << c.recorded.outcome << " | " << (c.rerun ? c.rerun->outcome : "–") << " | "
         << c.recorded.trigger << " / " << (c.rerun ? c.rerun->trigger : "–") << " | " << t(c.recorded.transfer_time())
         << " / " << (c.rerun ? t(c.rerun->transfer_time()) : "–") << " | ";
      for (std::size_t i = 0; i < c.differences.size(); ++i) md << (i ? "; " : "") << c.differences[i];
      md << (c.same ? "same" : "") << " |\n";
    }
  }
  {
    viz::Figure fig(1400, 500);
    auto& ax = fig.at(0, 0);
    std::vector<double> x, y;
    phase_steps(recording->decisions(), recording->end(), x, y);
    ax.step(x, y, "recorded", 0);
    phase_steps(rerun_decisions, recording->end(), x, y);
    for (auto& v : y) v += 0.12;  // side by side where they agree
    ax.step(x, y, "re-run", 3);
    ax.title("phases: recorded and re-run (" + std::to_string(same) + " of " + std::to_string(comparison.size()) +
             " handovers the same)")
        .xlabel("time [s]")
        .ylabel("phase")
        .ylim(-0.3, 7.6);
    for (int i = 0; i < kHandoverPhaseCount; ++i) ax.text(0.01 * recording->end(), i + 0.3, std::string(kHandoverPhaseNames[i]));
    fig.save(args.out / "phases.png");
  }
  std::printf("rerun %s%s: %.1f s replayed in %.1f s wall (%.1fx real time)\n", args.file.string().c_str(),
              args.with.empty() ? " with the recorded parameters" : (" with " + args.with.string()).c_str(),
              recording->end(), wall, recording->end() / std::max(wall, 1e-9));
  std::printf("  %zu handovers: %d decided the same, %d differ, %d triggers shifted, %d premature releases\n",
              comparison.size(), same, static_cast<int>(comparison.size()) - same, shifted, premature);
  for (const auto& c : comparison)
    if (!c.same) {
      std::printf("  handover %d:", c.recorded.index);
      for (const auto& d : c.differences) std::printf(" %s;", d.c_str());
      std::printf("\n");
    }
  std::printf("  wrote %s/{summary.json, handovers.json, report.md, recorded.csv, rerun.csv, phases.png}\n",
              args.out.string().c_str());
  // the same parameters must reproduce the recording exactly: anything else is a failure of the replay
  if (args.with.empty() && !identical_stream) {
    std::fprintf(stderr, "rerun: the recorded parameters did not reproduce the recorded decisions (%zu recorded, %zu now)\n",
                 recording->decisions().size(), rerun_decisions.size());
    return kFailed;
  }
  return kOk;
}

int annotate_recording(const Context& ctx, const AnnotateArgs& args) {
  const RobotModel model = load_robot(ctx);
  const auto recording = open_recording(ctx, model, args.file);
  if (!recording->written_by_studio() && recording->decisions().empty())
    throw InputError({args.file.string()}, "no phase decisions on " + ctx.params.ros.topics.phase +
                                               ": `rerun` the recording first to make them");
  const auto handovers = annotate(recording->decisions());
  write_annotation_csv(args.out, handovers);
  std::printf("%s: %zu handovers\n", args.file.string().c_str(), handovers.size());
  std::printf("  %-3s %-8s %8s %8s %8s %9s %8s  %-8s %s\n", "#", "outcome", "reach", "reaction", "reach_t", "transfer_t",
              "retreat_t", "trigger", "regrasps");
  const auto f = [](const std::optional<Seconds>& s) { return s ? fmt::format("{:.2f}", *s) : std::string("-"); };
  for (const auto& h : handovers)
    std::printf("  %-3d %-8s %8s %8s %8s %9s %8s  %-8s %d\n", h.index, h.outcome.c_str(), f(h.reach).c_str(),
                f(h.reaction_time()).c_str(), f(h.reach_time()).c_str(), f(h.transfer_time()).c_str(),
                f(h.retreat_time()).c_str(), h.trigger.c_str(), h.regrasps);
  std::printf("  wrote %s\n", args.out.string().c_str());
  return kOk;
}

}  // namespace hs::app
