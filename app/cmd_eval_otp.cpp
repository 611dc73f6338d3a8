// eval-otp: the OTP predictor and its two baselines on the simulator, fed by the hand tracker (not
// the ground truth), scored with the thesis protocol (§8.4): per reach, whether the prediction
// stays inside a coarse box (0.2 x 0.35 x 0.35 m) around the actual final hand position over the
// whole motion, whether it is inside a fine box (0.1 m cube) after 75 % of it, and the error at
// 25 / 50 / 75 % of the reach.
//
// The boxes are centred on the true final hand centre (what the tracker estimates) at the end of
// the reach and aligned with the robot-human axis: 0.2 m along it (distance), 0.35 m across
// (offset), 0.35 m vertically (height). At a share of the reach the prediction scored is the newest
// one made from frames captured by then (what the robot would be acting on).
#include "commands.hpp"
#include "eval_common.hpp"
#include "progress.hpp"
#include "session.hpp"

#include "hs/sim/world.hpp"
#include "hs/stack/prediction_stage.hpp"
#include "hs/viz/plot.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>

namespace hs::app {

namespace {

constexpr int kMethods = 3;
constexpr OtpMethod kMethodOrder[kMethods] = {OtpMethod::kIntegrated, OtpMethod::kCurrentHand,
                                              OtpMethod::kConstantVelocity};
constexpr const char* kMethodLabel[kMethods] = {"integrated OTP", "current hand", "constant velocity"};
constexpr const char* kMethodPrefix[kMethods] = {"", "current_", "constvel_"};
const Vec3 kCoarseHalf(0.10, 0.175, 0.175), kFineHalf(0.05, 0.05, 0.05);  // distance, offset, height
// The tracker at the reach start further than this from the person's hand: it was initialised on
// something else (a shoulder, the other hand), and the reach is left out like the thesis's runs whose
// tracking initialisation failed. eval-tracking scores the tracker itself.
constexpr double kInitTolerance = 0.15;  // [m]
constexpr double kShares[] = {0.25, 0.5, 0.75};
constexpr int kCurveBins = 21;  // normalised time 0, 0.05, .., 1

struct Step {
  Seconds t = 0;
  double tau = 0;  ///< share of the true reach
  std::array<std::optional<Vec3>, kMethods> otp;
  OtpStage stage = OtpStage::kNone;
  std::optional<Vec3> static_otp, dynamic_otp;
  Vec3 hand = Vec3::Zero();  ///< tracked
  std::optional<Seconds> onset, t_end;  ///< the integrated predictor's reach start and end
  std::optional<Vec3> truth;            ///< the person's true hand centre at the capture
  Vec3 robot_hand = Vec3::Zero();       ///< the robot's handover frame nearer the person's hand, this tick
};

struct ReachRecord {
  Trial trial;
  bool person_gives = false;    ///< the person held the object at the start (else the robot)
  bool reached = false;         ///< the person reached at all
  std::string excluded;         ///< why the reach is not scored ("" when it is)
  bool gaps = false;            ///< tracked from the start, but the hand was lost in some quarter of the reach
  Seconds t0 = 0, tf = 0;       ///< true start and end of the reach
  Vec3 final_otp = Vec3::Zero();
  double stop_distance = 0;           ///< the person's chosen interpersonal distance (simulated truth)
  Vec3 planned_otp = Vec3::Zero();    ///< where the person meant the palm to end, as it stood at the end
  TransferStyle style = TransferStyle::kHold;
  ReceiverFrame receiver;
  std::optional<Seconds> onset, predicted_end;  ///< detected by the integrated predictor
  std::vector<Step> steps;
  std::array<bool, kMethods> coarse{}, fine{};
  std::array<std::array<double, 3>, kMethods> error{};  ///< at kShares
  std::array<std::array<double, kCurveBins>, kMethods> curve{};
};

// Box test in the receiver frame (distance, offset, height).
bool inside(const ReceiverFrame& r, const Vec3& p, const Vec3& centre, const Vec3& half) {
  const Vec3 d = p - centre;
  return std::abs(d.dot(r.forward())) <= half.x() && std::abs(d.dot(r.left())) <= half.y() && std::abs(d.z()) <= half.z();
}

// The newest prediction made from frames captured by time t (nullopt if none).
std::optional<Vec3> at_time(const std::vector<Step>& steps, int m, Seconds t) {
  std::optional<Vec3> out;
  for (const Step& s : steps) {
    if (s.t > t + 1e-9) break;
    if (s.otp[static_cast<std::size_t>(m)]) out = s.otp[static_cast<std::size_t>(m)];
  }
  return out;
}

ReachRecord run_trial(const RobotModel& model, const Params& params, const Trial& trial, const EvalOtpOptions& opt,
                      const std::filesystem::path& bt_directory) {
  ReachRecord rec;
  rec.trial = trial;
  // the robot: the whole stack (its behaviour reaches for the integrated OTP), or the scripted arm
  // with a perception stage of its own
  std::optional<Session> session;
  std::optional<SimWorld> own_world;
  std::optional<PerceptionStage> own_perception;
  if (opt.robot == EvalOtpRobot::kStack) {
    session.emplace(model, params, trial.scenario, trial.seed, bt_directory);
  } else {
    own_world.emplace(model, params, trial.scenario, trial.seed);
    own_perception.emplace(model, params);
  }
  const SimWorld& world = session ? session->world() : *own_world;
  const PerceptionStage& perception = session ? session->perception() : *own_perception;
  rec.person_gives = world.object().holder == ObjectHolder::kHuman;
  // the predictors scored; with the stack the integrated one is the stack's own (what the robot acts on)
  std::vector<std::unique_ptr<PredictionStage>> predictors(kMethods);
  for (int m = session ? 1 : 0; m < kMethods; ++m)
    predictors[static_cast<std::size_t>(m)] =
        std::make_unique<PredictionStage>(model, params, kMethodOrder[static_cast<std::size_t>(m)]);
  const auto history = [&](int m) -> const std::vector<OtpPrediction>& {
    return m == 0 && session ? session->prediction().history() : predictors[static_cast<std::size_t>(m)]->history();
  };
  std::array<std::size_t, kMethods> seen{};
  bool commanded = false;
  const double end = std::min(trial.scenario.duration, 14.0);
  while (world.now() < end) {
    SensorBatch scripted_batch;
    const SensorBatch* b = nullptr;
    if (session) {
      b = &session->tick();
    } else {
      scripted_batch = own_world->advance(own_world->now() + 0.01);
      b = &scripted_batch;
      std::optional<Iso3> carried;
      const auto holder = own_world->object().holder;
      if (holder == ObjectHolder::kRobot || holder == ObjectHolder::kBoth) carried = own_world->object().pose;
      own_perception->consume(*b, own_world->now(), carried);
      if (!commanded && own_world->human().truth().reach_start >= 0) {
        Commands c;
        c.trajectories.push_back(present_arm());
        own_world->send(c);
        commanded = true;
      }
    }
    for (int m = session ? 1 : 0; m < kMethods; ++m) predictors[static_cast<std::size_t>(m)]->consume(*b, perception);
    const HumanTruth& truth = world.human().truth();
    const Vec3 person_hand = world.human().body().palm[static_cast<std::size_t>(world.human().hand())];
    const Vec3 right = world.handover_pose(Side::kRight).translation();
    const Vec3 left = world.handover_pose(Side::kLeft).translation();
    const Vec3 robot_hand = (right - person_hand).norm() <= (left - person_hand).norm() ? right : left;
    // the predictions made this tick, one step per tracked frame (all three saw the same frames)
    const auto& h0 = history(0);
    if (h0.size() < seen[0]) seen = {};  // a new handover began
    for (std::size_t i = seen[0]; i < h0.size(); ++i) {
      Step s;
      s.t = h0[i].t;
      s.stage = h0[i].stage;
      s.static_otp = h0[i].static_otp;
      s.dynamic_otp = h0[i].dynamic_otp;
      for (int m = 0; m < kMethods; ++m) {
        const auto& h = history(m);
        if (i < h.size()) s.otp[static_cast<std::size_t>(m)] = h[i].best();
      }
      s.hand = h0[i].hand;
      s.onset = h0[i].onset_time;
      s.t_end = h0[i].t_end;
      s.robot_hand = robot_hand;
      rec.steps.push_back(s);
      if (h0[i].onset_time && !rec.onset) rec.onset = h0[i].onset_time;
      if (h0[i].t_end) rec.predicted_end = h0[i].t_end;
    }
    for (int m = 0; m < kMethods; ++m) seen[static_cast<std::size_t>(m)] = history(m).size();
    if (truth.reach_end >= 0 && world.now() > truth.reach_end + 0.3) break;
    if (truth.phase == HumanPhase::kDone) break;
  }
  rec.receiver = session ? session->prediction().receiver() : predictors[0]->receiver();
  const HumanTruth& truth = world.human().truth();
  rec.stop_distance = truth.stop_distance;
  rec.planned_otp = truth.planned_otp;
  rec.style = truth.style;
  if (truth.reach_start < 0 || truth.reach_end < 0) {
    rec.excluded = "no complete reach";
    return rec;
  }
  rec.reached = true;
  rec.t0 = truth.reach_start;
  rec.tf = truth.reach_end;
  // the actual final OTP: the true hand centre at the frame nearest the end of the reach
  const int hand = static_cast<int>(world.human().hand());
  double best = 1e9;
  for (const FrameTruth& f : world.frame_truth())
    if (std::abs(f.stamp - rec.tf) < best) {
      best = std::abs(f.stamp - rec.tf);
      rec.final_otp = f.hand_centre[static_cast<std::size_t>(hand)];
    }
  for (Step& s : rec.steps) s.tau = (s.t - rec.t0) / (rec.tf - rec.t0);
  // the true hand at each tracked frame's capture (frame truths are in capture order)
  const auto& frames = world.frame_truth();
  for (Step& s : rec.steps) {
    const auto it = std::lower_bound(frames.begin(), frames.end(), s.t - 1e-6,
                                     [](const FrameTruth& f, Seconds t) { return f.stamp < t; });
    if (it != frames.end() && std::abs(it->stamp - s.t) < 1e-3) s.truth = it->hand_centre[static_cast<std::size_t>(hand)];
  }
  // scored when the tracker followed the hand through every quarter of the reach
  std::array<int, 4> quarter{};
  for (const Step& s : rec.steps)
    if (s.tau >= 0 && s.tau <= 1) ++quarter[static_cast<std::size_t>(std::min(3, static_cast<int>(s.tau * 4)))];
  std::string gap;
  for (int q = 0; q < 4; ++q)
    if (quarter[static_cast<std::size_t>(q)] == 0 && gap.empty())
      gap = "hand not tracked in quarter " + std::to_string(q + 1) + " of the reach";
  // tracking initialised on the hand: the newest frame at the reach start (or the first after it)
  const Step* first = nullptr;
  for (const Step& s : rec.steps)
    if (s.tau <= 0 || !first) first = &s;
    else break;
  if (!first || (first->truth && (first->hand - *first->truth).norm() > kInitTolerance)) {
    rec.excluded = "tracking initialisation failed (the tracker was not on the hand at the reach start)";
    return rec;
  }
  // a reach the tracker lost for a while is left out of the main figures, and scored in the
  // with-gaps ones as the robot lives it: the prediction held while the hand is not seen (the
  // thesis left out only the recordings whose tracking initialisation failed)
  if (!gap.empty()) {
    rec.excluded = gap;
    rec.gaps = true;
  }

  for (int m = 0; m < kMethods; ++m) {
    const auto mi = static_cast<std::size_t>(m);
    bool coarse = true, fine = true;
    // the whole motion: from the reach start (the prediction in force then) to its end
    const auto at_start = at_time(rec.steps, m, rec.t0);
    if (!at_start && !rec.steps.empty() && rec.steps.front().tau > 0.05) coarse = false;
    if (at_start && !inside(rec.receiver, *at_start, rec.final_otp, kCoarseHalf)) coarse = false;
    bool any75 = false;
    for (const Step& s : rec.steps) {
      if (s.tau < 0 || s.tau > 1) continue;
      if (!s.otp[mi]) {
        coarse = false;
        continue;
      }
      if (!inside(rec.receiver, *s.otp[mi], rec.final_otp, kCoarseHalf)) coarse = false;
      if (s.tau >= 0.75) {
        any75 = true;
        if (!inside(rec.receiver, *s.otp[mi], rec.final_otp, kFineHalf)) fine = false;
      }
    }
    rec.coarse[mi] = coarse;
    rec.fine[mi] = fine && any75;
    for (int k = 0; k < 3; ++k) {
      const auto p = at_time(rec.steps, m, rec.t0 + kShares[k] * (rec.tf - rec.t0));
      rec.error[mi][static_cast<std::size_t>(k)] = p ? (*p - rec.final_otp).norm() : std::nan("");
    }
    for (int k = 0; k < kCurveBins; ++k) {
      const auto p = at_time(rec.steps, m, rec.t0 + (k / (kCurveBins - 1.0)) * (rec.tf - rec.t0));
      rec.curve[mi][static_cast<std::size_t>(k)] = p ? (*p - rec.final_otp).norm() : std::nan("");
    }
  }
  return rec;
}

std::vector<double> finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v)
    if (std::isfinite(x)) out.push_back(x);
  return out;
}

// Box counts and shares and the median error at 50 % of a group of reaches, per method.
nlohmann::json box_tally(const std::vector<const ReachRecord*>& reaches) {
  nlohmann::json d;
  const double n = static_cast<double>(reaches.size());
  d["reaches"] = reaches.size();
  for (int m = 0; m < kMethods; ++m) {
    const auto mi = static_cast<std::size_t>(m);
    int coarse = 0, fine = 0;
    std::vector<double> e50;
    for (const ReachRecord* r : reaches) {
      coarse += r->coarse[mi];
      fine += r->fine[mi];
      e50.push_back(r->error[mi][1]);
    }
    const std::string pre = kMethodPrefix[m];
    d[pre + "coarse_box_count"] = coarse;
    d[pre + "fine_box_count_at_75"] = fine;
    d[pre + "coarse_box_fraction"] = n > 0 ? coarse / n : 0.0;
    d[pre + "fine_box_fraction_at_75"] = n > 0 ? fine / n : 0.0;
    const auto e = finite(e50);
    d[pre + "error_m_at_50"] = e.empty() ? std::nan("") : median(e);
  }
  return d;
}

}  // namespace

int eval_otp(const Context& ctx, const EvalArgs& args, const EvalOtpOptions& options) {
  const std::vector<Trial> trials = trial_matrix(ctx, args);
  prepare_out(args.out);
  const RobotModel model = load_robot(ctx);
  const auto bt_directory = ctx.resolve(ctx.params.motion.bt.directory);

  std::vector<ReachRecord> records(trials.size());
  run_parallel(trials.size(), options.threads, "eval-otp", [&]() {
    return [&](std::size_t k) { records[k] = run_trial(model, ctx.params, trials[k], options, bt_directory); };
  });

  // ---- figures -------------------------------------------------------------------------------
  std::vector<const ReachRecord*> scored;
  std::map<std::string, int> excluded;
  for (const auto& r : records) {
    if (r.excluded.empty()) scored.push_back(&r);
    else ++excluded[r.excluded];
  }
  const double n = static_cast<double>(scored.size());
  nlohmann::json summary = {{"trials", records.size()}, {"reaches", scored.size()}};
  std::array<std::array<std::vector<double>, 3>, kMethods> errors;
  std::array<int, kMethods> coarse{}, fine{};
  for (const ReachRecord* r : scored)
    for (int m = 0; m < kMethods; ++m) {
      const auto mi = static_cast<std::size_t>(m);
      coarse[mi] += r->coarse[mi];
      fine[mi] += r->fine[mi];
      for (int k = 0; k < 3; ++k) errors[mi][static_cast<std::size_t>(k)].push_back(r->error[mi][static_cast<std::size_t>(k)]);
    }
  const char* share_names[] = {"25", "50", "75"};
  for (int m = 0; m < kMethods; ++m) {
    const auto mi = static_cast<std::size_t>(m);
    const std::string pre = kMethodPrefix[m];
    summary[pre + "coarse_box_fraction"] = n > 0 ? coarse[mi] / n : 0.0;
    summary[pre + "fine_box_fraction_at_75"] = n > 0 ? fine[mi] / n : 0.0;
    summary[pre + "coarse_box_count"] = coarse[mi];
    summary[pre + "fine_box_count_at_75"] = fine[mi];
    for (int k = 0; k < 3; ++k) {
      const auto e = finite(errors[mi][static_cast<std::size_t>(k)]);
      summary[pre + "error_m_at_" + share_names[k]] = e.empty() ? std::nan("") : median(e);
      summary[pre + "error_m_p90_at_" + share_names[k]] = e.empty() ? std::nan("") : percentile(e, 90);
    }
  }
  {
    std::vector<double> onset_err, end_err;
    for (const ReachRecord* r : scored) {
      if (r->onset) onset_err.push_back(*r->onset - r->t0);
      if (r->predicted_end) end_err.push_back(*r->predicted_end - r->tf);
    }
    summary["onset_delay_median_s"] = onset_err.empty() ? std::nan("") : median(onset_err);
    summary["onset_detected_fraction"] = n > 0 ? static_cast<double>(onset_err.size()) / n : 0.0;
    summary["end_time_error_median_s"] = end_err.empty() ? std::nan("") : median(end_err);
  }
  summary["excluded"] = excluded;
  summary["robot"] = options.robot == EvalOtpRobot::kStack ? "stack" : "scripted";
  // the person gives (the robot receives: the person's reach is theirs alone) and the person takes
  // (they reach for the object in the robot's hand, which follows the integrated OTP with the stack)
  // own_point: the persons who hand over where they chose to (the thesis's recordings: people
  // reaching to a robot that stood still), not in motion into the robot's coming hand (tasks 7 and
  // 8, and a persona's early share), whose OTP is where the hands happen to meet (in_motion)
  std::vector<const ReachRecord*> gives, takes, own_point, in_motion, with_gaps;
  for (const ReachRecord* r : scored) {
    (r->person_gives ? gives : takes).push_back(r);
    (r->style != TransferStyle::kEarly ? own_point : in_motion).push_back(r);
  }
  // every reach whose tracking began on the hand, with the ones the tracker lost for a while
  for (const auto& r : records)
    if (r.excluded.empty() || r.gaps) with_gaps.push_back(&r);
  summary["person_gives"] = box_tally(gives);
  summary["person_takes"] = box_tally(takes);
  summary["own_point"] = box_tally(own_point);
  summary["in_motion"] = box_tally(in_motion);
  summary["with_gaps"] = box_tally(with_gaps);
  summary["thesis"] = {{"reaches", 19}, {"coarse_box_fraction", 17.0 / 19}, {"fine_box_fraction_at_75", 11.0 / 19}};
  write_json(args.out / "summary.json", summary);

  {
    std::ofstream f(args.out / "reaches.csv");
    f << "trial,task,name,persona,seed,scored,excluded,t0,tf,final_x,final_y,final_z,onset,predicted_end";
    for (int m = 0; m < kMethods; ++m)
      f << ',' << kMethodPrefix[m] << "coarse," << kMethodPrefix[m] << "fine75," << kMethodPrefix[m] << "err25,"
        << kMethodPrefix[m] << "err50," << kMethodPrefix[m] << "err75";
    f << ",person_gives,style,stop_distance,planned_x,planned_y,planned_z\n";
    for (std::size_t i = 0; i < records.size(); ++i) {
      const auto& r = records[i];
      f << i << ',' << r.trial.scenario.task << ',' << r.trial.scenario.name << ','
        << kPersonaChoiceNames[static_cast<int>(r.trial.scenario.persona)] << ',' << r.trial.seed << ','
        << r.excluded.empty() << ",\"" << r.excluded << "\"," << r.t0 << ',' << r.tf << ',' << r.final_otp.x() << ','
        << r.final_otp.y() << ',' << r.final_otp.z() << ',' << (r.onset ? std::to_string(*r.onset) : "") << ','
        << (r.predicted_end ? std::to_string(*r.predicted_end) : "");
      for (int m = 0; m < kMethods; ++m) {
        const auto mi = static_cast<std::size_t>(m);
        f << ',' << r.coarse[mi] << ',' << r.fine[mi];
        for (int k = 0; k < 3; ++k) f << ',' << r.error[mi][static_cast<std::size_t>(k)];
      }
      f << ',' << r.person_gives << ',' << kTransferStyleNames[static_cast<int>(r.style)] << ',' << r.stop_distance
        << ',' << r.planned_otp.x() << ',' << r.planned_otp.y() << ',' << r.planned_otp.z() << '\n';
    }
  }

  {
    std::ofstream f(args.out / "steps.csv");
    f << "trial,t,tau,onset,t_end,stage,true_x,true_y,true_z,hand_x,hand_y,hand_z,static_x,static_y,static_z,dynamic_x,dynamic_y,dynamic_z,robot_x,robot_y,robot_z";
    for (int m = 0; m < kMethods; ++m) f << ',' << kMethodPrefix[m] << "otp_x," << kMethodPrefix[m] << "otp_y," << kMethodPrefix[m] << "otp_z";
    f << '\n';
    const auto put = [&](const std::optional<Vec3>& p) {
      if (p) f << ',' << p->x() << ',' << p->y() << ',' << p->z();
      else f << ",,,";
    };
    for (std::size_t i = 0; i < records.size(); ++i)
      for (const Step& st : records[i].steps) {
        f << i << ',' << st.t << ',' << st.tau << ',' << (st.onset ? std::to_string(*st.onset) : "") << ','
          << (st.t_end ? std::to_string(*st.t_end) : "") << ',' << kOtpStageNames[static_cast<int>(st.stage)];
        put(st.truth);
        put(st.hand);
        put(st.static_otp);
        put(st.dynamic_otp);
        put(st.robot_hand);
        for (int m = 0; m < kMethods; ++m) put(st.otp[static_cast<std::size_t>(m)]);
        f << '\n';
      }
  }

  // ---- plot (like thesis Fig 8.4: the prediction converging over the reach) -------------------
  viz::Figure fig(1500, 1050, 2, 2);
  fig.title("OTP prediction on the simulator (tracker input): " + std::to_string(scored.size()) + " reaches");
  std::vector<double> taus;
  for (int k = 0; k < kCurveBins; ++k) taus.push_back(k / (kCurveBins - 1.0));
  {
    auto& ax = fig.at(0, 0).title("Error to the final hand position").xlabel("normalised time of the reach").ylabel("error [m]");
    for (int m = 0; m < kMethods; ++m) {
      std::vector<double> med, lo, hi;
      for (int k = 0; k < kCurveBins; ++k) {
        std::vector<double> v;
        for (const ReachRecord* r : scored) v.push_back(r->curve[static_cast<std::size_t>(m)][static_cast<std::size_t>(k)]);
        v = finite(v);
        med.push_back(v.empty() ? std::nan("") : median(v));
        lo.push_back(v.empty() ? std::nan("") : percentile(v, 25));
        hi.push_back(v.empty() ? std::nan("") : percentile(v, 75));
      }
      ax.fill_between(taus, lo, hi, {}, m, 0.18);
      ax.line(taus, med, std::string(kMethodLabel[m]) + " (median, quartiles)", m);
    }
    ax.hline(0.05, "fine box half size", viz::Rgba{100, 100, 100, 255}).xlim(0, 1).ylim(0, 0.6);
  }
  {
    auto& ax = fig.at(0, 1).title("Inside the box around the final hand position").xlabel("normalised time of the reach").ylabel("share of reaches");
    for (int m = 0; m < kMethods; ++m) {
      std::vector<double> in_coarse, in_fine;
      for (int k = 0; k < kCurveBins; ++k) {
        const Seconds u = taus[static_cast<std::size_t>(k)];
        double c = 0, f = 0;
        for (const ReachRecord* r : scored) {
          const auto p = at_time(r->steps, m, r->t0 + u * (r->tf - r->t0));
          c += p && inside(r->receiver, *p, r->final_otp, kCoarseHalf);
          f += p && inside(r->receiver, *p, r->final_otp, kFineHalf);
        }
        in_coarse.push_back(n > 0 ? c / n : 0);
        in_fine.push_back(n > 0 ? f / n : 0);
      }
      ax.line(taus, in_coarse, std::string(kMethodLabel[m]) + ": coarse box", m);
      ax.line(taus, in_fine, std::string(kMethodLabel[m]) + ": fine box", m, 2.0, true);
    }
    ax.xlim(0, 1).ylim(0, 1.05);
  }
  {
    std::vector<std::vector<double>> vals(kMethods);
    for (int m = 0; m < kMethods; ++m)
      for (int k = 0; k < 3; ++k) {
        const auto e = finite(errors[static_cast<std::size_t>(m)][static_cast<std::size_t>(k)]);
        vals[static_cast<std::size_t>(m)].push_back(e.empty() ? std::nan("") : median(e));
      }
    fig.at(1, 0).title("Median error at a share of the reach").ylabel("error [m]")
        .bars({"25 %", "50 %", "75 %"}, vals, {kMethodLabel[0], kMethodLabel[1], kMethodLabel[2]});
  }
  {
    // one reach, seen from the side (distance from the robot, height): the hand, the three OTPs
    const ReachRecord* ex = nullptr;
    for (const ReachRecord* r : scored)
      if (!ex || std::abs(r->error[0][1] - (summary["error_m_at_50"].get<double>())) < std::abs(ex->error[0][1] - summary["error_m_at_50"].get<double>()))
        ex = r;
    auto& ax = fig.at(1, 1).xlabel("distance from the robot [m]").ylabel("height [m]");
    if (ex) {
      ax.title("One reach (task " + std::to_string(ex->trial.scenario.task) + ", median error at 50 %), side view");
      const auto dist = [&](const Vec3& p) { return (p - ex->receiver.origin).dot(ex->receiver.forward()); };
      std::vector<double> hx, hz, sx, sz, dx, dz, ix, iz;
      for (const Step& s : ex->steps) {
        if (s.tau < -0.2 || s.tau > 1.1) continue;
        hx.push_back(dist(s.hand));
        hz.push_back(s.hand.z());
        if (s.static_otp) {
          sx.push_back(dist(*s.static_otp));
          sz.push_back(s.static_otp->z());
        }
        if (s.dynamic_otp && s.stage != OtpStage::kLocked) {
          dx.push_back(dist(*s.dynamic_otp));
          dz.push_back(s.dynamic_otp->z());
        }
        if (s.otp[0]) {
          ix.push_back(dist(*s.otp[0]));
          iz.push_back(s.otp[0]->z());
        }
      }
      ax.line(hx, hz, "tracked hand", viz::to_rgba(viz::colours::kHandCurrent));
      ax.scatter(dx, dz, "dynamic OTP", viz::to_rgba(viz::colours::kOtpDynamic), 3.0);
      ax.line(ix, iz, "integrated OTP", viz::to_rgba(viz::colours::kOtpIntegrated));
      if (!sx.empty()) ax.scatter({sx.back()}, {sz.back()}, "static OTP", viz::to_rgba(viz::colours::kOtpStatic), 7.0);
      ax.scatter({dist(ex->final_otp)}, {ex->final_otp.z()}, "final hand position", viz::Rgba{0, 0, 0, 255}, 6.0);
    }
  }
  fig.save(args.out / "otp.png");

  std::printf("eval-otp: %zu trials, %zu reaches scored", records.size(), scored.size());
  for (const auto& [why, count] : excluded) std::printf("; %d excluded (%s)", count, why.c_str());
  std::printf("\n  %-18s %8s %10s %9s %9s %9s\n", "method", "coarse", "fine@75%", "err@25%", "err@50%", "err@75%");
  for (int m = 0; m < kMethods; ++m) {
    const std::string pre = kMethodPrefix[m];
    std::printf("  %-18s %3d/%-4zu %5d/%-4zu %8.3fm %8.3fm %8.3fm\n", kMethodLabel[m], coarse[static_cast<std::size_t>(m)],
                scored.size(), fine[static_cast<std::size_t>(m)], scored.size(), summary[pre + "error_m_at_25"].get<double>(),
                summary[pre + "error_m_at_50"].get<double>(), summary[pre + "error_m_at_75"].get<double>());
  }
  for (const char* key : {"person_gives", "person_takes", "own_point", "in_motion"}) {
    const auto& d = summary[key];
    std::printf("  %-13s %3d reaches: coarse %d / %d / %d, fine@75%% %d / %d / %d (integrated / current / constvel)\n", key,
                d["reaches"].get<int>(), d["coarse_box_count"].get<int>(), d["current_coarse_box_count"].get<int>(),
                d["constvel_coarse_box_count"].get<int>(), d["fine_box_count_at_75"].get<int>(),
                d["current_fine_box_count_at_75"].get<int>(), d["constvel_fine_box_count_at_75"].get<int>());
  }
  {
    const auto& d = summary["with_gaps"];
    std::printf("  with the reaches the tracker lost for a while, %d: coarse %d / %d / %d, fine@75%% %d / %d / %d\n",
                d["reaches"].get<int>(), d["coarse_box_count"].get<int>(), d["current_coarse_box_count"].get<int>(),
                d["constvel_coarse_box_count"].get<int>(), d["fine_box_count_at_75"].get<int>(),
                d["current_fine_box_count_at_75"].get<int>(), d["constvel_fine_box_count_at_75"].get<int>());
  }
  std::printf("  thesis: coarse 17/19 (%.0f %%), fine after 75 %% 11/19 (%.0f %%)\n", 100.0 * 17 / 19, 100.0 * 11 / 19);
  std::printf("  onset detected in %.0f %% of the reaches, median %.3f s after the true start; end time error median %.3f s\n",
              100 * summary["onset_detected_fraction"].get<double>(), summary["onset_delay_median_s"].get<double>(),
              summary["end_time_error_median_s"].get<double>());
  std::printf("  wrote %s/{summary.json,reaches.csv,steps.csv,otp.png}\n", args.out.string().c_str());
  return kOk;
}

}  // namespace hs::app
