// evaluate: the whole handover behaviour on the simulator, like the thesis's final study (HANDOVER.md
// §11, thesis 10.1.2): every task x persona x seed runs one session until its handover is over
// (evaluate.hpp), and the trials add up to the study's figures — outcomes per task (Fig 10.4), the
// trigger modality per task (Fig 10.6), the median phase durations per task (Fig 10.7) and their
// histograms (Fig 10.8) — next to the thesis's numbers, in summary.json, trials.csv, report.md and
// PNG plots. A measurement: it exits 0 whatever the outcomes.
#include "commands.hpp"
#include "eval_common.hpp"
#include "evaluate.hpp"

#include "hs/common/error.hpp"
#include "hs/viz/plot.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

namespace hs::app {

namespace {

// The thesis's final study (HANDOVER.md §11): 16 naive participants.
constexpr int kThesisExchanges = 138, kThesisSuccess = 135, kThesisDrops = 1, kThesisStuck = 2, kThesisMissed = 1;
constexpr double kThesisReachMedian = 1.8, kThesisTransferMedian = 3.59, kThesisVisualShare = 0.51;
constexpr double kThesisRetreatMin = 1.0, kThesisRetreatMax = 4.0;  // [s] "all retreats took 1 s to 4 s"

// One colour per outcome in every figure (success, drop, stuck, missed) and per trigger modality.
const std::vector<viz::Rgba> kOutcomeColours = {{44, 160, 44}, {214, 39, 40}, {255, 127, 14}, {127, 127, 127}};
const std::vector<viz::Rgba> kTriggerColours = {{31, 119, 180}, {214, 39, 40}, {148, 103, 189}, {127, 127, 127}};
constexpr std::array<TransitionCause, 4> kTriggerCauses = {TransitionCause::kVisual, TransitionCause::kForce,
                                                           TransitionCause::kBoth, TransitionCause::kOperator};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double med(const std::vector<double>& v) {
  return v.empty() ? kNaN : median(v);
}

/// Counts and durations over a set of trials.
struct Tally {
  int trials = 0, in_motion = 0, regrasps = 0, triggered = 0, reach_by_palm = 0;
  int final_triggered = 0, final_visual = 0;  ///< the trigger that led to the exchange
  std::array<int, kTrialOutcomeCount> outcomes{};
  std::array<int, 4> causes{};                   ///< kTriggerCauses
  std::vector<double> reach, transfer, retreat;  ///< successful trials only

  void add(const EvaluationRecord& r) {
    ++trials;
    ++outcomes[static_cast<std::size_t>(r.outcome)];
    in_motion += r.in_motion;
    regrasps += r.regrasps;
    if (r.trigger) {
      ++triggered;
      for (std::size_t c = 0; c < kTriggerCauses.size(); ++c) causes[c] += *r.trigger == kTriggerCauses[c];
    }
    if (r.final_trigger) {
      ++final_triggered;
      final_visual += *r.final_trigger == TransitionCause::kVisual || *r.final_trigger == TransitionCause::kBoth;
    }
    if (r.outcome != TrialOutcome::kSuccess) return;
    reach_by_palm += r.reach_end_by_palm;
    const auto keep = [](std::vector<double>& v, double x) {
      if (std::isfinite(x)) v.push_back(x);
    };
    keep(reach, r.reach_s());
    keep(transfer, r.transfer_s());
    keep(retreat, r.retreat_s());
  }
  int count(TrialOutcome o) const { return outcomes[static_cast<std::size_t>(o)]; }
  int visual() const { return causes[0] + causes[2]; }  // visual and both-at-once
  double visual_share() const { return triggered > 0 ? static_cast<double>(visual()) / triggered : kNaN; }
  double success_rate() const {
    return trials > 0 ? static_cast<double>(count(TrialOutcome::kSuccess)) / trials : kNaN;
  }

  nlohmann::json json() const {
    nlohmann::json j;
    j["trials"] = trials;
    j["success"] = count(TrialOutcome::kSuccess);
    j["drops"] = count(TrialOutcome::kDrop);
    j["stuck"] = count(TrialOutcome::kStuck);
    j["missed"] = count(TrialOutcome::kMissed);
    j["success_rate"] = success_rate();
    j["reach_median_s"] = med(reach);
    j["transfer_median_s"] = med(transfer);
    j["retreat_median_s"] = med(retreat);
    j["durations_from"] = reach.size();  // successful trials with a measured reach
    j["triggered"] = triggered;
    for (std::size_t c = 0; c < kTriggerCauses.size(); ++c) j[std::string(to_string(kTriggerCauses[c]))] = causes[c];
    j["visual_share"] = visual_share();
    j["visual_share_final_trigger"] = final_triggered > 0 ? static_cast<double>(final_visual) / final_triggered : kNaN;
    j["in_motion"] = in_motion;
    j["regrasps"] = regrasps;
    j["reach_ended_by_palm_distance"] = reach_by_palm;
    return j;
  }
};

nlohmann::json spread(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  return {{"min_s", *std::min_element(v.begin(), v.end())},
          {"p25_s", percentile(v, 25)},
          {"median_s", median(v)},
          {"p75_s", percentile(v, 75)},
          {"max_s", *std::max_element(v.begin(), v.end())},
          {"mean_s", mean(v)},
          {"count", v.size()}};
}

std::string fmt(double v, int decimals = 2) {
  if (!std::isfinite(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string opt(const std::optional<Seconds>& t) {
  return t ? fmt(*t, 3) : std::string();
}

/// A CSV field, quoted when it holds a comma, quote or line break.
std::string csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string task_label(int task, const std::string& name) {
  std::string label = std::to_string(task) + " " + name;
  std::replace(label.begin(), label.end(), '_', ' ');
  return label;
}

/// The command line that reproduces this run.
std::string command_line(const Context& ctx, const EvalArgs& args, int threads) {
  std::string s = "handover-studio";
  if (ctx.params_file) s += " --params " + ctx.params_file->string();
  s += " evaluate --tasks " + args.tasks + " --persona " + args.persona + " --trials " + std::to_string(args.trials) +
       " --seed " + std::to_string(args.seed) + " --out " + args.out.string() + " --threads " + std::to_string(threads);
  return s;
}

}  // namespace

int evaluate(const Context& ctx, const EvalArgs& args, int threads, const std::filesystem::path& record_dir) {
  if (threads < 0) throw InputError({"--threads"}, "expected 0 (every core) or more, got " + std::to_string(threads));
  const std::vector<Trial> trials = trial_matrix(ctx, args);
  prepare_out(args.out);
  const RobotModel model = load_robot(ctx);
  const auto bt_directory = ctx.resolve(ctx.params.motion.bt.directory);

  if (!record_dir.empty()) prepare_out(record_dir);
  // with --record: one bag per trial, named by its number, task, persona and seed
  const auto bag_of = [&](std::size_t k) -> std::filesystem::path {
    if (record_dir.empty()) return {};
    const Trial& t = trials[k];
    char name[128];
    std::snprintf(name, sizeof name, "trial%03zu_task%02d_%s_seed%llu.bag", k + 1, t.scenario.task,
                  std::string(kPersonaChoiceNames[static_cast<int>(t.scenario.persona)]).c_str(),
                  static_cast<unsigned long long>(t.seed));
    return record_dir / name;
  };
  std::vector<EvaluationRecord> records(trials.size());
  run_parallel(trials.size(), threads, "evaluate", [&]() {
    return [&](std::size_t k) {
      records[k] = run_evaluation_trial(model, ctx.params, trials[k], bt_directory, {}, bag_of(k));
    };
  });

  // ---- figures -------------------------------------------------------------------------------
  Tally all;
  std::map<int, Tally> per_task;
  std::map<int, std::string> task_names;
  std::map<std::string, Tally> per_persona;
  std::map<std::string, std::map<std::string, int>> reasons;  // outcome -> reason -> trials
  for (const EvaluationRecord& r : records) {
    all.add(r);
    per_task[r.trial.scenario.task].add(r);
    task_names[r.trial.scenario.task] = r.trial.scenario.name;
    per_persona[r.persona].add(r);
    if (r.outcome != TrialOutcome::kSuccess)
      ++reasons[std::string(kTrialOutcomeNames[static_cast<int>(r.outcome)])][reason_group(r.reason)];
  }

  nlohmann::json summary = all.json();
  summary["reach_s"] = spread(all.reach);
  summary["transfer_s"] = spread(all.transfer);
  summary["retreat_s"] = spread(all.retreat);
  nlohmann::json tasks;
  for (const auto& [task, t] : per_task) {
    nlohmann::json j = t.json();
    j["name"] = task_names[task];
    tasks[std::to_string(task)] = j;
  }
  summary["per_task"] = tasks;
  nlohmann::json personas;
  for (const auto& [p, t] : per_persona) personas[p] = t.json();
  summary["per_persona"] = personas;
  summary["failure_reasons"] = reasons;
  summary["thesis"] = {{"trials", kThesisExchanges},
                       {"success", kThesisSuccess},
                       {"drops", kThesisDrops},
                       {"stuck", kThesisStuck},
                       {"missed", kThesisMissed},
                       {"success_rate", static_cast<double>(kThesisSuccess) / kThesisExchanges},
                       {"reach_median_s", kThesisReachMedian},
                       {"transfer_median_s", kThesisTransferMedian},
                       {"retreat_range_s", {kThesisRetreatMin, kThesisRetreatMax}},
                       {"visual_share", kThesisVisualShare}};
  summary["seed"] = args.seed;
  summary["command"] = command_line(ctx, args, threads);
  write_json(args.out / "summary.json", summary);

  // ---- one row per trial ---------------------------------------------------------------------
  {
    std::ofstream f(args.out / "trials.csv");
    if (!f) throw InputError({(args.out / "trials.csv").string()}, "cannot write");
    f << "trial,task,name,persona_choice,persona,hand,style,person_force_n,seed,robot_gives,outcome,reason,"
         "reach_note,end,end_time,final_phase,final_holder,drop_time,arm,trigger,trigger_time,final_trigger,transfers,"
         "logic_triggers,in_motion,regrasps,base_reach_entry,reach_start,adapt_entry,contact_time,close_time,"
         "transfer_entry,transfer_end,retreat_end,reach_end_by,min_palm_distance_m,reach_s,transfer_s,retreat_s\n";
    for (std::size_t k = 0; k < records.size(); ++k) {
      const EvaluationRecord& r = records[k];
      const auto dur = [&](double v) { return std::isfinite(v) ? fmt(v, 3) : std::string(); };
      f << k << ',' << r.trial.scenario.task << ',' << r.trial.scenario.name << ','
        << kPersonaChoiceNames[static_cast<int>(r.trial.scenario.persona)] << ',' << r.persona << ',' << r.hand << ','
        << r.style << ',' << fmt(r.person_force, 2) << ',' << r.trial.seed << ',' << (r.robot_gives ? 1 : 0) << ','
        << kTrialOutcomeNames[static_cast<int>(r.outcome)] << ',' << csv(r.reason) << ',' << csv(r.reach_note) << ','
        << kTrialEndNames[static_cast<int>(r.end)] << ',' << fmt(r.end_time, 2) << ',' << to_string(r.final_phase)
        << ',' << r.final_holder << ',' << opt(r.drop_time) << ',' << r.arm << ','
        << (r.trigger ? std::string(to_string(*r.trigger)) : std::string()) << ',' << opt(r.trigger_time) << ','
        << (r.final_trigger ? std::string(to_string(*r.final_trigger)) : std::string()) << ',' << r.transfers << ','
        << r.logic_triggers << ',' << (r.in_motion ? 1 : 0) << ',' << r.regrasps << ',' << opt(r.base_reach_entry)
        << ',' << opt(r.reach_start) << ',' << opt(r.adapt_entry) << ',' << opt(r.contact_time) << ','
        << opt(r.close_time) << ',' << opt(r.transfer_entry) << ','
        << opt(r.transfer_end) << ',' << opt(r.retreat_end) << ','
        << (r.reach_end() ? (r.reach_end_by_palm ? "palm" : "transfer") : "") << ','
        << (std::isfinite(r.min_palm_distance) ? fmt(r.min_palm_distance, 4) : std::string()) << ',' << dur(r.reach_s())
        << ',' << dur(r.transfer_s()) << ',' << dur(r.retreat_s()) << '\n';
    }
  }

  // ---- plots ---------------------------------------------------------------------------------
  std::vector<std::string> categories;
  for (const auto& [task, t] : per_task) categories.push_back(task_label(task, task_names[task]));
  const int width = std::max(1100, 130 * static_cast<int>(categories.size()) + 300);
  {
    // Fig 10.4: outcomes per task
    std::vector<std::vector<double>> v(kTrialOutcomeCount);
    for (const auto& [task, t] : per_task)
      for (int o = 0; o < kTrialOutcomeCount; ++o)
        v[static_cast<std::size_t>(o)].push_back(t.outcomes[static_cast<std::size_t>(o)]);
    viz::Figure fig(width, 620);
    fig.title("Outcomes per task: " + std::to_string(all.count(TrialOutcome::kSuccess)) + " of " +
              std::to_string(all.trials) + " successful (thesis " + std::to_string(kThesisSuccess) + " of " +
              std::to_string(kThesisExchanges) + ")");
    fig.at(0, 0).ylabel("trials").bars(categories, v, {"success", "drop", "stuck", "missed"}, kOutcomeColours, true);
    fig.save(args.out / "outcomes.png");
  }
  {
    // Fig 10.6: what triggered the transfer, per task
    std::vector<std::vector<double>> v(kTriggerCauses.size());
    for (const auto& [task, t] : per_task)
      for (std::size_t c = 0; c < kTriggerCauses.size(); ++c) v[c].push_back(t.causes[c]);
    viz::Figure fig(width, 620);
    fig.title("Trigger of the transfer per task: visual share " + fmt(all.visual_share()) + " (thesis " +
              fmt(kThesisVisualShare) + ")");
    fig.at(0, 0).ylabel("trials").bars(categories, v, {"visual", "force", "both", "operator"}, kTriggerColours);
    fig.save(args.out / "trigger_modality.png");
  }
  {
    // Fig 10.7: median phase durations of the successful trials, per task and over all
    std::vector<std::string> cats = categories;
    cats.push_back("all");
    std::vector<std::vector<double>> v(3);
    const auto put = [&](const Tally& t) {
      v[0].push_back(med(t.reach));
      v[1].push_back(med(t.transfer));
      v[2].push_back(med(t.retreat));
    };
    for (const auto& [task, t] : per_task) put(t);
    put(all);
    viz::Figure fig(width + 130, 620);
    fig.title("Median phase durations of the successful trials (thesis: reach " + fmt(kThesisReachMedian, 1) +
              " s, transfer " + fmt(kThesisTransferMedian) + " s, retreat 1-4 s)");
    auto& ax = fig.at(0, 0).ylabel("median duration [s]").bars(cats, v, {"reach", "transfer", "retreat"});
    ax.hline(kThesisReachMedian, "thesis reach median", viz::palette(0))
        .hline(kThesisTransferMedian, "thesis transfer median", viz::palette(1));
    fig.save(args.out / "phase_durations.png");
  }
  {
    // Fig 10.8: histograms of the three durations over all successful trials
    viz::Figure fig(1650, 560, 1, 3);
    fig.title("Phase durations of the " + std::to_string(all.count(TrialOutcome::kSuccess)) + " successful trials");
    const auto hist = [&](int col, const std::string& name, const std::vector<double>& v, int colour,
                          std::optional<double> thesis) {
      auto& ax = fig.at(0, col).title(name + " (median " + fmt(med(v)) + " s)").xlabel("duration [s]").ylabel("trials");
      // from zero, in quarter seconds, so that the panels read like the thesis's
      const double hi = std::max(5.0, std::ceil(v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()) + 0.25));
      if (!v.empty())
        ax.histogram(v, std::clamp(static_cast<int>(hi / 0.25), 10, 160), name, colour, std::pair{0.0, hi});
      ax.xlim(0.0, hi);
      if (thesis) ax.vline(*thesis, "thesis median", viz::Rgba{60, 60, 60, 255});
    };
    hist(0, "reach", all.reach, 0, kThesisReachMedian);
    hist(1, "transfer", all.transfer, 1, kThesisTransferMedian);
    hist(2, "retreat", all.retreat, 2, std::nullopt);
    fig.at(0, 2)
        .vline(kThesisRetreatMin, "thesis: all within 1-4 s", viz::Rgba{60, 60, 60, 255})
        .vline(kThesisRetreatMax, {}, viz::Rgba{60, 60, 60, 255});
    fig.save(args.out / "duration_histograms.png");
  }

  // ---- report.md -----------------------------------------------------------------------------
  {
    std::ofstream f(args.out / "report.md");
    if (!f) throw InputError({(args.out / "report.md").string()}, "cannot write");
    const int s = all.count(TrialOutcome::kSuccess);
    f << "# Handover evaluation on the simulator\n\n";
    f << "```sh\n" << command_line(ctx, args, threads) << "\n```\n\n";
    f << all.trials << " trials: " << per_task.size() << " tasks, persona " << args.persona << ", " << args.trials
      << " seed(s) per task and persona counted up from " << args.seed
      << ". Definitions: docs/evaluation.md. Durations are over the successful trials only.\n\n";
    f << "| | simulator | thesis |\n|---|---|---|\n";
    f << "| exchanges | " << all.trials << " | " << kThesisExchanges << " |\n";
    f << "| success | " << s << " | " << kThesisSuccess << " |\n";
    f << "| drop | " << all.count(TrialOutcome::kDrop) << " | " << kThesisDrops << " |\n";
    f << "| stuck | " << all.count(TrialOutcome::kStuck) << " | " << kThesisStuck << " |\n";
    f << "| missed | " << all.count(TrialOutcome::kMissed) << " | " << kThesisMissed << " |\n";
    f << "| success rate | " << fmt(all.success_rate(), 3) << " | "
      << fmt(static_cast<double>(kThesisSuccess) / kThesisExchanges, 3) << " |\n";
    f << "| reach median [s] | " << fmt(med(all.reach)) << " | " << fmt(kThesisReachMedian) << " |\n";
    f << "| transfer median [s] | " << fmt(med(all.transfer)) << " | " << fmt(kThesisTransferMedian) << " |\n";
    f << "| retreat median [s] | " << fmt(med(all.retreat)) << " | (all 1–4) |\n";
    f << "| visual share (visual + both of triggered) | " << fmt(all.visual_share()) << " (" << all.visual() << " of "
      << all.triggered << ") | " << fmt(kThesisVisualShare) << " |\n";
    f << "| visual share of the triggers that led to the exchange | "
      << fmt(all.final_triggered > 0 ? static_cast<double>(all.final_visual) / all.final_triggered : kNaN) << " ("
      << all.final_visual << " of " << all.final_triggered << ") | |\n";
    f << "| in-motion transfers | " << all.in_motion << " | |\n";
    f << "| regrasps | " << all.regrasps << " | |\n\n";
    f << "The thesis's outcome counts are as HANDOVER.md §11 gives them (they add up to "
      << kThesisSuccess + kThesisDrops + kThesisStuck + kThesisMissed << ", one more than the " << kThesisExchanges
      << " exchanges). The reach ended by the 4.5 cm palm distance in " << all.reach_by_palm << " of " << s
      << " successful trials, else at the entry into transfer.\n\n";

    f << "## Per task\n\n";
    f << "| task | trials | success | drop | stuck | missed | visual | force | both | operator | in-motion | "
         "reach [s] | transfer [s] | retreat [s] |\n";
    f << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [task, t] : per_task) {
      f << "| " << task_label(task, task_names[task]) << " | " << t.trials << " | " << t.count(TrialOutcome::kSuccess)
        << " | " << t.count(TrialOutcome::kDrop) << " | " << t.count(TrialOutcome::kStuck) << " | "
        << t.count(TrialOutcome::kMissed);
      for (int c : t.causes) f << " | " << c;
      f << " | " << t.in_motion << " | " << fmt(med(t.reach)) << " | " << fmt(med(t.transfer)) << " | "
        << fmt(med(t.retreat)) << " |\n";
    }
    f << "\n## Per persona\n\n| persona | trials | success | drop | stuck | missed | visual share | reach [s] | "
         "transfer [s] | retreat [s] |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [p, t] : per_persona)
      f << "| " << p << " | " << t.trials << " | " << t.count(TrialOutcome::kSuccess) << " | "
        << t.count(TrialOutcome::kDrop) << " | " << t.count(TrialOutcome::kStuck) << " | "
        << t.count(TrialOutcome::kMissed) << " | " << fmt(t.visual_share()) << " | " << fmt(med(t.reach)) << " | "
        << fmt(med(t.transfer)) << " | " << fmt(med(t.retreat)) << " |\n";

    f << "\n## Failures\n\n";
    if (reasons.empty())
      f << "None.\n";
    else {
      f << "| outcome | reason | trials |\n|---|---|---|\n";
      for (const auto& [outcome, by_reason] : reasons)
        for (const auto& [reason, n] : by_reason) {
          std::string cell = reason;
          std::replace(cell.begin(), cell.end(), '|', '/');
          f << "| " << outcome << " | " << cell << " | " << n << " |\n";
        }
    }
    f << "\n## Figures\n\n";
    f << "Outcomes per task (thesis Fig 10.4):\n\n![outcomes](outcomes.png)\n\n";
    f << "Trigger of the transfer per task (thesis Fig 10.6):\n\n![trigger modality](trigger_modality.png)\n\n";
    f << "Median phase durations per task (thesis Fig 10.7):\n\n![phase durations](phase_durations.png)\n\n";
    f << "Phase durations over all successful trials (thesis Fig 10.8):\n\n![duration "
         "histograms](duration_histograms.png)\n";
  }

  std::printf(
      "evaluate: %d trials: %d success, %d drops, %d stuck, %d missed (success rate %.2f; thesis %d of %d), "
      "median reach %s s (thesis %.1f), transfer %s s (thesis %.2f), retreat %s s (thesis 1-4), visual share "
      "%s (thesis %.2f), %d in-motion, %d regrasps\n",
      all.trials, all.count(TrialOutcome::kSuccess), all.count(TrialOutcome::kDrop), all.count(TrialOutcome::kStuck),
      all.count(TrialOutcome::kMissed), all.success_rate(), kThesisSuccess, kThesisExchanges,
      fmt(med(all.reach)).c_str(), kThesisReachMedian, fmt(med(all.transfer)).c_str(), kThesisTransferMedian,
      fmt(med(all.retreat)).c_str(), fmt(all.visual_share()).c_str(), kThesisVisualShare, all.in_motion, all.regrasps);
  std::printf(
      "  wrote %s/{summary.json, trials.csv, report.md, outcomes.png, trigger_modality.png, "
      "phase_durations.png, duration_histograms.png}\n",
      args.out.string().c_str());
  return kOk;
}

}  // namespace hs::app
