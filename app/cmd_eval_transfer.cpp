// eval-transfer: the transfer detection on the simulator (HANDOVER.md §8, thesis 10.2), with the
// whole interim stack of a session (tracking, OTP prediction, reach, triggers, transfer logic) so
// the simulated person reacts to what the robot does. Per trial:
//   robot gives (the person takes): contact = the person grips the object in the robot's hand; a
//     trigger before it is a false trigger (the robot opens: a drop);
//   robot receives (the person gives): contact = the offered object arrives in the robot's grasp
//     region; a trigger before it is a false trigger (the hand closes on nothing: a regrasp);
//   missed = contact but no trigger by the end, late = a trigger more than kLate after contact,
//   latency = trigger - contact. The visual share counts visual and both-at-once triggers.
// A threshold sweep repeats every trial with the force threshold scaled, for the trade-off curve.
#include "commands.hpp"
#include "eval_common.hpp"
#include "hs/model/chain.hpp"
#include "progress.hpp"
#include "session.hpp"

#include "hs/viz/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

namespace hs::app {

namespace {

constexpr Seconds kLate = 2.0;
constexpr double kSweep[] = {0.5, 0.75, 1.0, 1.5, 2.0, 3.0};  // force threshold factors

struct Record {
  Trial trial;
  double factor = 1.0;
  bool giving = false;                   ///< the robot carries the object at the start
  std::optional<Seconds> contact;        ///< see above
  std::optional<TransferTrigger> trigger;  ///< the first
  bool false_trigger = false, missed = false, late = false, dropped = false;
  int regrasps = 0;
  std::optional<Vec3> hand_in_frame;  ///< tracked hand at contact, in the handover frame (offset calibration)
  /// object minus tracked hand in the approach frame (x towards the robot's torso, z up), every
  /// tick the robot's hand is within 0.1 m of the object: the visual trigger's hand offset
  std::vector<Vec3> object_from_hand;
  Side arm = Side::kRight;
  std::string outcome;  ///< "transferred", "dropped", "missed", "no contact", ...
  double latency() const { return trigger && contact ? trigger->t - *contact : std::nan(""); }
};

Record run_trial(const RobotModel& model, const Params& base, const Trial& trial, double factor,
                 const std::filesystem::path& bt_directory, const std::filesystem::path& trace_file) {
  Record r;
  r.trial = trial;
  r.factor = factor;
  Params params = base;
  params.transfer.force.threshold *= factor;
  Session session(model, params, trial.scenario, trial.seed, bt_directory);
  const SimWorld& world = session.world();
  r.giving = world.object().holder == ObjectHolder::kRobot;
  const int hf_link[2] = {model.require_link(handover_frame(params.model.frames, Side::kRight)),
                          model.require_link(handover_frame(params.model.frames, Side::kLeft))};
  const int torso_link = model.require_link(params.model.frames.torso_upper);
  const double end = std::min(trial.scenario.duration, 25.0);
  Seconds done_at = -1;
  std::ofstream trace;
  if (!trace_file.empty()) {
    trace.open(trace_file);
    if (!trace) throw std::runtime_error("eval-transfer: cannot write " + trace_file.string());
    trace << "t,force_signal,force_threshold,arm_term,fx_filtered,fy_filtered,visual_distance,holder,"
             "person_force_x,person_force_y,person_force_z,transfer_state\n";
  }
  while (session.now() < end) {
    session.tick();
    const Seconds now = session.now();
    if (trace) {
      const ForceTrigger& f = session.transfer().force();
      const Vec3 person = world.human().force_on_object();
      const auto d = session.transfer().visual().distance();
      trace << now << ',' << f.signal() << ',' << f.threshold(r.giving) << ',' << f.arm_term() << ','
            << f.filtered_force().x() << ',' << f.filtered_force().y() << ',' << (d ? std::to_string(*d) : "") << ','
            << kObjectHolderNames[static_cast<int>(world.object().holder)] << ',' << person.x() << ',' << person.y()
            << ',' << person.z() << ',' << kTransferStateNames[static_cast<int>(session.transfer().logic().state())]
            << '\n';
    }
    const auto& triggers = session.transfer().logic().triggers();
    if (!r.trigger && !triggers.empty()) r.trigger = triggers.front();
    if (!r.contact) {
      const int hf = hf_link[static_cast<int>(session.motion().arm())];
      const Iso3 frame = model.relative_pose(session.perception().scene_builder().joint_positions(), hf);
      if (r.giving) {
        if (world.human().truth().contact_time >= 0) r.contact = world.human().truth().contact_time;
      } else if ((world.object().pose.translation() - frame.translation()).norm() < params.sim.robot.grasp_radius) {
        r.contact = now;
      }
      const auto& track = session.perception().tracker().result();
      if (r.contact && track.state == TrackState::kTracking) r.hand_in_frame = frame.inverse() * track.position;
    }
    {
      const int hf = hf_link[static_cast<int>(session.motion().arm())];
      const Iso3 frame = model.relative_pose(session.perception().scene_builder().joint_positions(), hf);
      const auto& track = session.perception().tracker().result();
      const Vec3 object = world.object().pose.translation();
      if (track.state == TrackState::kTracking && now - track.stamp < 0.1 && (object - frame.translation()).norm() < 0.1) {
        // in the approach frame (x: from the hand horizontally towards the robot's torso, z: up)
        Vec3 x = model.relative_pose(session.perception().scene_builder().joint_positions(), torso_link).translation() -
                 track.position;
        x.z() = 0.0;
        x.normalize();
        const Vec3 d = object - track.position;
        r.object_from_hand.emplace_back(d.dot(x), d.dot(Vec3::UnitZ().cross(x)), d.z());
      }
      r.arm = session.motion().arm();
    }
    if (world.object().holder == ObjectHolder::kFalling || world.object().holder == ObjectHolder::kFloor)
      r.dropped = true;
    const auto st = session.transfer().logic().state();
    if (done_at < 0 && (st == TransferState::kReleased || st == TransferState::kVerified)) done_at = now;
    if (done_at >= 0 && now > done_at + 1.0) break;
    if (world.human().truth().phase == HumanPhase::kDone && now > 1.0 + world.human().truth().reach_start) break;
  }
  r.regrasps = session.transfer().logic().regrasps();
  if (r.trigger && (!r.contact || r.trigger->t < *r.contact - 1e-9)) r.false_trigger = true;
  if (r.contact && !r.trigger) r.missed = true;
  if (r.contact && r.trigger && !r.false_trigger && r.trigger->t - *r.contact > kLate) r.late = true;
  if (r.dropped) r.outcome = "dropped";
  else if (r.false_trigger) r.outcome = "false trigger";
  else if (r.missed) r.outcome = "missed";
  else if (!r.contact) r.outcome = "no contact";
  else if (r.late) r.outcome = "late";
  else r.outcome = "transferred";
  return r;
}

bool visual_cause(const Record& r) {
  return r.trigger && (r.trigger->cause == TransferCause::kVisual || r.trigger->cause == TransferCause::kBoth);
}

}  // namespace

int eval_transfer(const Context& ctx, const EvalArgs& args, bool sweep, bool trace) {
  const std::vector<Trial> trials = trial_matrix(ctx, args);
  prepare_out(args.out);
  if (trace) std::filesystem::create_directories(args.out / "traces");
  const RobotModel model = load_robot(ctx);
  const auto bt_directory = ctx.resolve(ctx.params.motion.bt.directory);

  std::vector<double> factors{1.0};
  if (sweep)
    for (double f : kSweep)
      if (f != 1.0) factors.push_back(f);
  std::vector<std::pair<std::size_t, double>> jobs;
  for (double f : factors)
    for (std::size_t i = 0; i < trials.size(); ++i) jobs.emplace_back(i, f);
  std::vector<Record> records(jobs.size());
  run_parallel(jobs.size(), 0, "eval-transfer", [&]() {
    return [&](std::size_t k) {
      const bool traced = trace && jobs[k].second == 1.0;
      const auto file = traced ? args.out / "traces" / ("trial_" + std::to_string(jobs[k].first) + ".csv")
                               : std::filesystem::path{};
      records[k] = run_trial(model, ctx.params, trials[jobs[k].first], jobs[k].second, bt_directory, file);
    };
  });

  // ---- figures at the configured threshold -----------------------------------------------------
  const auto figures = [&](double factor) {
    nlohmann::json j;
    int n = 0, false_triggers = 0, missed = 0, late = 0, drops = 0, contacts = 0, triggered = 0, visual = 0;
    std::vector<double> latency;
    for (const Record& r : records) {
      if (r.factor != factor) continue;
      ++n;
      false_triggers += r.false_trigger;
      missed += r.missed;
      late += r.late;
      drops += r.dropped;
      contacts += r.contact.has_value();
      if (r.trigger) {
        ++triggered;
        visual += visual_cause(r);
      }
      if (!r.false_trigger && std::isfinite(r.latency())) latency.push_back(r.latency());
    }
    j["trials"] = n;
    j["contacts"] = contacts;
    j["triggered"] = triggered;
    j["false_trigger_count"] = false_triggers;
    j["missed_count"] = missed;
    j["late_count"] = late;
    j["drop_count"] = drops;
    j["median_latency_s"] = latency.empty() ? std::nan("") : median(latency);
    j["p90_latency_s"] = latency.empty() ? std::nan("") : percentile(latency, 90);
    j["visual_share"] = triggered > 0 ? static_cast<double>(visual) / triggered : 0.0;
    // the detection latency distribution per trigger cause
    nlohmann::json by_cause;
    for (int c = 0; c < 4; ++c) {
      std::vector<double> l;
      for (const Record& r : records)
        if (r.factor == factor && r.trigger && static_cast<int>(r.trigger->cause) == c && !r.false_trigger &&
            std::isfinite(r.latency()))
          l.push_back(r.latency());
      if (l.empty()) continue;
      by_cause[std::string(kTransferCauseNames[c])] = {{"count", l.size()},
                                                       {"min_s", *std::min_element(l.begin(), l.end())},
                                                       {"median_s", median(l)},
                                                       {"p90_s", percentile(l, 90)},
                                                       {"max_s", *std::max_element(l.begin(), l.end())}};
    }
    j["latency_by_cause"] = by_cause;
    // where the tracked hand is at contact, in the handover frame: minus this is the visual
    // trigger's hand offset that would bring it onto the frame
    std::vector<double> hx, hy, hz;
    for (const Record& r : records)
      if (r.factor == factor && r.hand_in_frame) {
        hx.push_back(r.hand_in_frame->x());
        hy.push_back(r.hand_in_frame->y());
        hz.push_back(r.hand_in_frame->z());
      }
    if (!hx.empty()) j["hand_in_handover_frame_at_contact_median_m"] = {median(hx), median(hy), median(hz)};
    j["hand_in_handover_frame_samples"] = hx.size();
    // the hand offset per arm and role: the median of object - tracked hand in the approach frame
    nlohmann::json offsets;
    for (Side arm : {Side::kRight, Side::kLeft})
      for (bool giving : {true, false}) {
        std::vector<double> ox, oy, oz;
        for (const Record& r : records)
          if (r.factor == factor && r.arm == arm && r.giving == giving)
            for (const Vec3& v : r.object_from_hand) {
              ox.push_back(v.x());
              oy.push_back(v.y());
              oz.push_back(v.z());
            }
        if (ox.empty()) continue;
        offsets[std::string(to_string(arm)) + (giving ? "_gives" : "_receives")] = {
            {"median_m", {median(ox), median(oy), median(oz)}}, {"samples", ox.size()}};
      }
    j["object_from_hand_in_approach_frame"] = offsets;
    return std::pair{j, latency};
  };
  auto [summary, latency] = figures(1.0);
  {
    // per task, and the thesis's "visual" tasks (3 and 4)
    std::map<int, std::array<int, 6>> per_task;  // trials, false, missed, late, triggered, visual
    int vt_triggered = 0, vt_visual = 0;
    for (const Record& r : records) {
      if (r.factor != 1.0) continue;
      auto& t = per_task[r.trial.scenario.task];
      t[0] += 1;
      t[1] += r.false_trigger;
      t[2] += r.missed;
      t[3] += r.late;
      t[4] += r.trigger.has_value();
      t[5] += visual_cause(r);
      if (r.trial.scenario.task == 3 || r.trial.scenario.task == 4) {
        vt_triggered += r.trigger.has_value();
        vt_visual += visual_cause(r);
      }
    }
    nlohmann::json tasks;
    for (const auto& [task, t] : per_task)
      tasks[std::to_string(task)] = {{"trials", t[0]}, {"false_triggers", t[1]}, {"missed", t[2]},
                                     {"late", t[3]}, {"triggered", t[4]}, {"visual", t[5]}};
    summary["per_task"] = tasks;
    summary["visual_tasks_visual"] = vt_visual;
    summary["visual_tasks_triggered"] = vt_triggered;
    summary["thesis"] = {{"visual_share", 0.51}, {"visual_tasks_visual", 20}, {"visual_tasks_triggered", 27}};
    summary["force_threshold"] = ctx.params.transfer.force.threshold;
  }
  if (sweep) {
    nlohmann::json s = nlohmann::json::array();
    for (double f : factors) {
      auto [j, l] = figures(f);
      j["threshold"] = ctx.params.transfer.force.threshold * f;
      s.push_back(j);
    }
    summary["sweep"] = s;
  }
  write_json(args.out / "summary.json", summary);
  {
    std::ofstream f(args.out / "transfers.csv");
    f << "trial,task,name,persona,seed,threshold_factor,robot_gives,contact,trigger_t,cause,latency,outcome,"
         "false_trigger,missed,late,dropped,regrasps\n";
    for (std::size_t k = 0; k < records.size(); ++k) {
      const Record& r = records[k];
      f << jobs[k].first << ',' << r.trial.scenario.task << ',' << r.trial.scenario.name << ','
        << kPersonaChoiceNames[static_cast<int>(r.trial.scenario.persona)] << ',' << r.trial.seed << ',' << r.factor
        << ',' << r.giving << ',' << (r.contact ? std::to_string(*r.contact) : "") << ','
        << (r.trigger ? std::to_string(r.trigger->t) : "") << ','
        << (r.trigger ? kTransferCauseNames[static_cast<int>(r.trigger->cause)] : "") << ','
        << (std::isfinite(r.latency()) ? std::to_string(r.latency()) : "") << ',' << r.outcome << ','
        << r.false_trigger << ',' << r.missed << ',' << r.late << ',' << r.dropped << ',' << r.regrasps << '\n';
    }
  }

  // ---- plots ---------------------------------------------------------------------------------
  {
    viz::Figure fig(1500, 600, 1, sweep ? 2 : 1);
    fig.title("Transfer detection on the simulator: " + std::to_string(summary["trials"].get<int>()) + " trials");
    auto& ax = fig.at(0, 0).title("Latency from contact (force: grip; visual: arrival)").xlabel("latency [s]").ylabel("trials");
    std::vector<double> force_l, visual_l;
    for (const Record& r : records)
      if (r.factor == 1.0 && !r.false_trigger && std::isfinite(r.latency()))
        (visual_cause(r) ? visual_l : force_l).push_back(r.latency());
    if (!force_l.empty()) ax.histogram(force_l, 20, "force", 0);
    if (!visual_l.empty()) ax.histogram(visual_l, 20, "visual / both", 1);
    if (sweep) {
      auto& sw = fig.at(0, 1).title("Force threshold sweep: false triggers vs latency").xlabel("median latency [s]").ylabel("false triggers");
      std::vector<std::pair<double, nlohmann::json>> points;  // by threshold
      for (const auto& j : summary["sweep"]) points.emplace_back(j["threshold"].get<double>(), j);
      std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      std::vector<double> x, y;
      for (const auto& [threshold, j] : points) {
        const auto& m = j["median_latency_s"];
        x.push_back(m.is_number() ? m.get<double>() : std::nan(""));
        y.push_back(j["false_trigger_count"].get<double>());
        if (std::isfinite(x.back())) {
          char label[32];
          std::snprintf(label, sizeof label, "%.3g", threshold);
          sw.text(x.back(), y.back(), label);
        }
      }
      sw.line(x, y, "force threshold [N/sample], low to high", 0).scatter(x, y, {}, 0, 5.0);
    }
    fig.save(args.out / "transfer.png");
  }

  std::printf("eval-transfer: %d trials, %d contacts, %d false triggers, %d missed, %d late, %d drops, "
              "median latency %.3f s, visual share %.2f (thesis 0.51)\n",
              summary["trials"].get<int>(), summary["contacts"].get<int>(), summary["false_trigger_count"].get<int>(),
              summary["missed_count"].get<int>(), summary["late_count"].get<int>(), summary["drop_count"].get<int>(),
              summary["median_latency_s"].get<double>(), summary["visual_share"].get<double>());
  std::printf("  wrote %s/{summary.json, transfers.csv, transfer.png}\n", args.out.string().c_str());
  return kOk;
}

}  // namespace hs::app
