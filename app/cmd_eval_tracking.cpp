// eval-tracking: the hand tracker on the simulator across tasks x personas x seeds x hard cases,
// scored against the simulator's ground truth.
//
// The robot in these trials is scripted (until the behaviour exists it cannot react): when the
// person starts to reach, Floka holds its right arm out in front of it (3 s), so its hand, fingers
// and (in the take tasks) the object come into the camera's view and near the person's hand —
// the situations that make the self-filter and the recovery necessary.
#include "commands.hpp"
#include "eval_common.hpp"
#include "progress.hpp"

#include "hs/perception/hand_tracker.hpp"
#include "hs/sim/world.hpp"
#include "hs/stack/perception_stage.hpp"
#include "hs/stack/scene_builder.hpp"
#include "hs/viz/plot.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace hs::app {

namespace {

struct FrameRecord {
  int trial = 0;
  Seconds t = 0, since_start = 0;
  TrackState state = TrackState::kOff;
  double error = std::nan("");  // [m], while tracking
  int hand_pixels = 0;
  bool false_lock = false;
  double latency = 0;
  double distance = 0;  // camera to true hand [m]
  Vec3 offset = Vec3::Zero();  // track minus truth [m], base frame
};

struct TrialRecord {
  Trial trial;
  Side hand = Side::kRight;
  Side tracked = Side::kRight;
  Seconds start = -1;
  std::vector<double> reacquire;  // [s]
  int false_locks = 0;            // episodes
  long frames = 0, tracked_frames = 0, lost_visible = 0, visible = 0;
};

const char* kConditions[] = {"normal", "hand_near_body", "folded_arms", "left_hand"};

Scenario apply_condition(Scenario s, const std::string& c) {
  if (c == "hand_near_body") s.posture = Posture::kHandNearBody;
  else if (c == "folded_arms") s.posture = Posture::kFoldedArms;
  else if (c == "left_hand") s.handedness = Handedness::kLeft;
  return s;
}

TrialRecord run_trial(const RobotModel& model, const Params& params, const Trial& trial, int index,
                      std::vector<FrameRecord>& frames) {
  TrialRecord rec;
  rec.trial = trial;
  SimWorld world(model, params, trial.scenario, trial.seed);
  SceneBuilder builder(model, params);
  HandTracker tracker(model, params);
  rec.hand = world.human().hand();
  bool commanded = false, started = false, was_lost = false;
  Seconds lost_since = 0;
  bool in_false_lock = false;
  const double end = std::min(trial.scenario.duration, 14.0);
  std::size_t truth_seen = 0;
  while (world.now() < end) {
    const SensorBatch b = world.advance(world.now() + 0.01);
    const Seconds now = world.now();
    builder.consume(b);
    // the carried object, as the robot knows it (it holds it in its hand)
    std::optional<Iso3> carried;
    const auto holder = world.object().holder;
    if (holder == ObjectHolder::kRobot || holder == ObjectHolder::kBoth) carried = world.object().pose;
    std::vector<Iso3> links;
    model.link_poses(builder.joint_positions(), links);
    tracker.set_robot(links, carried);
    for (const auto& p : b.people) {
      tracker.set_person(Vec3(p.position.x(), p.position.y(), 1.2));
      // the perception stage's trigger (the robot's torso stands at x 0.44 m in the scripted world)
      const double d = (p.position - Eigen::Vector2d(0.44, 0.0)).norm();
      if (!started && tracking_should_start(params.perception, d, p.velocity.norm(), now)) {
        tracker.start(now);
        started = true;
        rec.start = now;
      }
    }
    for (const auto& s : b.skeletons) tracker.add_keypoints(s, builder.camera_pose());
    if (!commanded && world.human().truth().reach_start >= 0) {
      Commands c;
      c.trajectories.push_back(present_arm());
      world.send(c);
      commanded = true;
    }
    for (const auto& cloud : b.clouds) {
      tracker.add_cloud(cloud, now);
      if (!started) continue;
      // the truth at this frame's capture
      const auto& truths = world.frame_truth();
      const FrameTruth* truth = nullptr;
      for (std::size_t k = truth_seen; k < truths.size(); ++k)
        if (std::abs(truths[k].stamp - cloud->stamp) < 1e-6) {
          truth = &truths[k];
          truth_seen = k;
          break;
        }
      if (!truth) continue;
      const auto& r = tracker.result();
      const int h = static_cast<int>(rec.hand);
      FrameRecord f;
      f.trial = index;
      f.t = cloud->stamp;
      f.since_start = cloud->stamp - rec.start;
      f.state = r.state;
      f.hand_pixels = truth->hand_pixels[static_cast<std::size_t>(h)];
      f.latency = r.latency;
      f.distance = (truth->hand_centre[static_cast<std::size_t>(h)] - cloud->camera_pose.translation()).norm();
      ++rec.frames;
      const bool visible = f.hand_pixels >= 30;
      rec.visible += visible;
      if (r.state == TrackState::kTracking && r.stamp == cloud->stamp) {
        ++rec.tracked_frames;
        rec.tracked = r.hand;
        f.error = (r.position - truth->hand_centre[static_cast<std::size_t>(h)]).norm();
        f.offset = r.position - truth->hand_centre[static_cast<std::size_t>(h)];
        // a false lock: far from the person's hand, on the robot or the object
        bool on_robot = false;
        if (f.error > 0.10) {
          for (const auto& prim : world.scene_primitives())
            if ((prim.label == SurfaceLabel::kRobot || prim.label == SurfaceLabel::kObject) &&
                prim.signed_distance(r.position.cast<float>()) < 0.05f)
              on_robot = true;
        }
        f.false_lock = on_robot;
        if (on_robot && !in_false_lock) ++rec.false_locks;
        in_false_lock = on_robot;
        if (was_lost) {
          rec.reacquire.push_back(cloud->stamp - lost_since);
          was_lost = false;
        }
      } else {
        in_false_lock = false;
        if ((r.state == TrackState::kLost || r.state == TrackState::kRecovering) && !was_lost) {
          was_lost = true;
          lost_since = cloud->stamp;
        }
        if (visible && r.state != TrackState::kInitializing && r.state != TrackState::kOff) ++rec.lost_visible;
      }
      frames.push_back(f);
    }
    if (world.human().truth().phase == HumanPhase::kDone) break;
  }
  return rec;
}

}  // namespace

int eval_tracking(const Context& ctx, const EvalArgs& args, const std::string& conditions_spec) {
  std::vector<std::string> conditions;
  if (conditions_spec == "all") {
    conditions.assign(std::begin(kConditions), std::end(kConditions));
  } else {
    std::stringstream ss(conditions_spec);
    for (std::string c; std::getline(ss, c, ',');) {
      if (std::find(std::begin(kConditions), std::end(kConditions), c) == std::end(kConditions))
        throw InputError({"--conditions"}, "unknown condition '" + c +
                                               "' (expected all or a list of normal, hand_near_body, folded_arms, left_hand)");
      conditions.push_back(c);
    }
  }
  std::vector<Trial> trials;
  for (const Trial& base : trial_matrix(ctx, args))
    for (const auto& c : conditions) {
      Trial t = base;
      t.condition = c;
      t.scenario = apply_condition(t.scenario, c);
      trials.push_back(t);
    }
  prepare_out(args.out);
  const RobotModel model = load_robot(ctx);

  std::vector<FrameRecord> frames;
  std::vector<TrialRecord> records;
  Progress progress("eval-tracking", static_cast<double>(trials.size()));
  for (std::size_t i = 0; i < trials.size(); ++i) {
    records.push_back(run_trial(model, ctx.params, trials[i], static_cast<int>(i), frames));
    progress.update(static_cast<double>(i + 1), trials[i].scenario.name + " " + trials[i].condition);
  }
  progress.finish();

  // ---- figures ---------------------------------------------------------------------------------
  std::vector<double> errors, latencies, reacquire;
  long false_locks = 0, visible = 0, lost_visible = 0, wrong_hand = 0;
  std::map<std::string, std::vector<double>> errors_by_condition;
  std::map<int, std::pair<long, long>> lost_by_task;  // visible, lost while visible
  for (const auto& r : records) {
    false_locks += r.false_locks;
    visible += r.visible;
    lost_visible += r.lost_visible;
    wrong_hand += r.tracked_frames > 0 && r.tracked != r.hand;
    reacquire.insert(reacquire.end(), r.reacquire.begin(), r.reacquire.end());
    auto& lt = lost_by_task[r.trial.scenario.task];
    lt.first += r.visible;
    lt.second += r.lost_visible;
  }
  for (const auto& f : frames) {
    if (!std::isfinite(f.error)) continue;
    errors.push_back(f.error);
    latencies.push_back(f.latency);
    errors_by_condition[records[static_cast<std::size_t>(f.trial)].trial.condition].push_back(f.error);
  }
  const double lost_fraction = visible ? static_cast<double>(lost_visible) / static_cast<double>(visible) : 0.0;

  nlohmann::json summary = {
      {"trials", trials.size()},
      {"frames", frames.size()},
      {"tracked_frames", errors.size()},
      {"median_error_m", errors.empty() ? 0.0 : median(errors)},
      {"p95_error_m", errors.empty() ? 0.0 : percentile(errors, 95)},
      {"lost_fraction", lost_fraction},
      {"false_lock_count", false_locks},
      {"reacquire_median_s", reacquire.empty() ? 0.0 : median(reacquire)},
      {"reacquire_count", reacquire.size()},
      {"wrong_hand_trials", wrong_hand},
      {"latency_median_s", latencies.empty() ? 0.0 : median(latencies)},
      {"backend", std::string(kTrackerBackendNames[static_cast<int>(ctx.params.perception.tracker.backend)])},
  };
  nlohmann::json by_condition = nlohmann::json::object();
  for (const auto& [c, e] : errors_by_condition)
    by_condition[c] = {{"frames", e.size()}, {"median_error_m", median(e)}, {"p95_error_m", percentile(e, 95)}};
  write_json(args.out / "summary.json", summary);
  write_json(args.out / "conditions.json", by_condition);
  {
    std::ofstream f(args.out / "frames.csv");
    f << "trial,task,persona,condition,seed,t,since_start,state,error_m,hand_pixels,false_lock,latency_s,distance_m,"
         "dx,dy,dz\n";
    for (const auto& r : frames) {
      const Trial& t = records[static_cast<std::size_t>(r.trial)].trial;
      f << r.trial << ',' << t.scenario.task << ',' << kPersonaChoiceNames[static_cast<int>(t.scenario.persona)] << ','
        << t.condition << ',' << t.seed << ',' << r.t << ',' << r.since_start << ','
        << kTrackStateNames[static_cast<int>(r.state)] << ',' << (std::isfinite(r.error) ? std::to_string(r.error) : "")
        << ',' << r.hand_pixels << ',' << r.false_lock << ',' << r.latency << ',' << r.distance << ',' << r.offset.x()
        << ',' << r.offset.y() << ',' << r.offset.z() << '\n';
    }
  }
  {
    std::ofstream f(args.out / "trials.csv");
    f << "trial,task,name,persona,condition,seed,hand,frames,tracked_frames,visible_frames,lost_while_visible,"
         "false_locks,reacquisitions\n";
    for (std::size_t i = 0; i < records.size(); ++i) {
      const auto& r = records[i];
      f << i << ',' << r.trial.scenario.task << ',' << r.trial.scenario.name << ','
        << kPersonaChoiceNames[static_cast<int>(r.trial.scenario.persona)] << ',' << r.trial.condition << ','
        << r.trial.seed << ',' << to_string(r.hand) << ',' << r.frames << ',' << r.tracked_frames << ',' << r.visible
        << ',' << r.lost_visible << ',' << r.false_locks << ',' << r.reacquire.size() << '\n';
    }
  }

  viz::Figure fig(1400, 1000, 2, 2);
  fig.title("Hand tracking on the simulator: " + std::to_string(trials.size()) + " trials, " +
            std::to_string(errors.size()) + " tracked frames");
  {
    auto& ax = fig.at(0, 0).title("Position error (CDF)").xlabel("error [m]").ylabel("share of tracked frames");
    for (const auto& [c, e] : errors_by_condition) {
      std::vector<double> x = e, y;
      std::sort(x.begin(), x.end());
      for (std::size_t i = 0; i < x.size(); ++i) y.push_back(static_cast<double>(i + 1) / static_cast<double>(x.size()));
      ax.line(x, y, c);
    }
    ax.xlim(0.0, 0.15).ylim(0.0, 1.0);
  }
  {
    auto& ax = fig.at(0, 1).title("Error over the trial").xlabel("time since tracking started [s]").ylabel("error [m]");
    std::vector<double> x, y;
    for (const auto& f : frames)
      if (std::isfinite(f.error)) {
        x.push_back(f.since_start);
        y.push_back(f.error);
      }
    ax.scatter(x, y, "tracked frames", -1, 1.5).ylim(0.0, 0.2);
  }
  {
    std::vector<std::string> cats;
    std::vector<double> med, p95;
    for (const auto& [c, e] : errors_by_condition) {
      cats.push_back(c);
      med.push_back(median(e));
      p95.push_back(percentile(e, 95));
    }
    fig.at(1, 0).title("Error per condition").ylabel("error [m]").bars(cats, {med, p95}, {"median", "95th percentile"});
  }
  {
    std::vector<std::string> cats;
    std::vector<double> lost;
    for (const auto& [task, v] : lost_by_task) {
      cats.push_back("task " + std::to_string(task));
      lost.push_back(v.first ? static_cast<double>(v.second) / static_cast<double>(v.first) : 0.0);
    }
    fig.at(1, 1).title("Lost while the hand is visible").ylabel("share of frames").bars(cats, {lost}, {"lost fraction"});
  }
  fig.save(args.out / "tracking.png");

  std::printf("eval-tracking: %zu trials, %zu frames (%zu tracked)\n", trials.size(), frames.size(), errors.size());
  std::printf("  error median %.3f m, p95 %.3f m; lost while visible %.1f %%; false locks %ld; reacquire median %.2f s "
              "(%zu times); wrong hand in %ld trials; latency median %.3f s\n",
              summary["median_error_m"].get<double>(), summary["p95_error_m"].get<double>(), 100 * lost_fraction,
              false_locks, summary["reacquire_median_s"].get<double>(), reacquire.size(), wrong_hand,
              summary["latency_median_s"].get<double>());
  for (const auto& [c, e] : errors_by_condition)
    std::printf("  %-15s %6zu frames  median %.3f m  p95 %.3f m\n", c.c_str(), e.size(), median(e), percentile(e, 95));
  std::printf("  wrote %s/{summary.json,conditions.json,frames.csv,trials.csv,tracking.png}\n", args.out.string().c_str());
  return kOk;
}

}  // namespace hs::app
