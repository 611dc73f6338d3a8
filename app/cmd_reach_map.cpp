// reach-map: the reachability analysis of HANDOVER.md §7 (thesis 7.3.1, Figs 7.4-7.6). Targets on
// a grid in the arm's root frame (torso_upper), each reached from the zero pose by BT + AT in the
// simulated robot with its controllers, in lock-step simulated time on every core. Outcome per
// target: rejected (goal validation found no IK solution), reached (time), collision-stop (a
// command would have collided and was withheld) or timeout.
#include "commands.hpp"
#include "eval_common.hpp"
#include "progress.hpp"

#include "hs/common/error.hpp"
#include "hs/stack/reach_trial.hpp"
#include "hs/viz/gl_context.hpp"
#include "hs/viz/plot.hpp"
#include "hs/viz/renderer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

namespace hs::app {

namespace {

constexpr const char* kOutcomeNames[] = {"rejected", "reached", "collision_stop", "timeout"};

int outcome_index(ReachStatus s) {
  switch (s) {
    case ReachStatus::kReached: return 1;
    case ReachStatus::kCollisionStop: return 2;
    case ReachStatus::kTimeout: return 3;
    default: return 0;
  }
}

struct Target {
  Vec3 goal = Vec3::Zero();
  ReachTrial trial;
};

// Grid points lo, lo + step, .. <= hi (+ half a step of slack against rounding).
std::vector<double> axis(double lo, double hi, double step) {
  std::vector<double> v;
  for (int k = 0; lo + k * step <= hi + 0.5 * step; ++k) v.push_back(lo + k * step);
  return v;
}

const viz::Rgba kGrey{150, 150, 150, 255}, kGreen{40, 160, 60, 255}, kRed{220, 50, 50, 255}, kBlue{60, 100, 240, 255};

// Reached targets darker the faster (like Fig 7.4), in five time classes.
viz::Rgba time_colour(double t, double t_max) {
  const double k = std::clamp(t / t_max, 0.0, 1.0);
  const auto c = [&](double dark, double light) { return static_cast<std::uint8_t>(dark + k * (light - dark)); };
  return {c(10, 170), c(80, 230), c(20, 170), 255};
}

// Green (on target) to red (far off), like Fig 7.5.
viz::Rgba error_colour(double e, double e_max) {
  const double k = std::clamp(e / e_max, 0.0, 1.0);
  return {static_cast<std::uint8_t>(40 + 200 * k), static_cast<std::uint8_t>(190 - 150 * k), 50, 255};
}

void render_3d(const Context& ctx, const RobotModel& model, const std::vector<Target>& targets,
               const Iso3& root_in_base, const std::filesystem::path& png) {
  Scene scene;
  scene.source = "reach-map";
  scene.joint_positions = model.zero_state();
  model.link_poses(scene.joint_positions, scene.link_poses);
  auto points = std::make_shared<std::vector<SceneReachPoint>>();
  for (const Target& t : targets) {
    SceneReachPoint p;
    const int o = outcome_index(t.trial.outcome);
    p.outcome = static_cast<SceneReachPoint::Outcome>(o);
    p.target = root_in_base * t.goal;
    p.time = t.trial.time;
    points->push_back(p);
  }
  scene.reach_map = points;
  const int w = 1400, h = 1000;
  viz::OffscreenContext gl(w, h);
  viz::Renderer renderer(model, ctx.params.model.frames, gl.proc_address());
  viz::CameraView view;
  view.target = root_in_base * Vec3(0.45, -0.1, 0.3);
  view.eye = view.target + Vec3(1.2, -1.9, 0.5);  // front right, a little above: the targets in front
  viz::write_png(png, renderer.render_image(scene, view, w, h, viz::RenderOptions{}));
}

}  // namespace

int reach_map(const Context& ctx, const ReachMapArgs& args) {
  if (args.arm != "right" && args.arm != "left")
    throw InputError({"--arm"}, "'" + args.arm + "': expected right or left");
  const Side arm = args.arm == "right" ? Side::kRight : Side::kLeft;
  if (!(args.step >= 0.01 && args.step <= 0.5)) throw InputError({"--step"}, "expected 0.01..0.5 m");
  if (args.threads < 0 || args.threads > 64) throw InputError({"--threads"}, "expected 0 (all cores) .. 64");
  prepare_out(args.out);
  const RobotModel model = load_robot(ctx);
  const Params& params = ctx.params;
  const BtDatabase db(model, params, ctx.resolve(params.motion.bt.directory));

  // the §7 box for the right arm; mirrored in y for the left
  const double ys = arm == Side::kRight ? 1.0 : -1.0;
  std::vector<Target> targets;
  for (double x : axis(0.2, 0.7, args.step))
    for (double y : axis(-0.6, 0.4, args.step))
      for (double z : axis(-0.2, 0.8, args.step)) targets.push_back({Vec3(x, ys * y, z), {}});

  const int threads = args.threads > 0 ? args.threads : std::max(1u, std::thread::hardware_concurrency());
  const auto start = std::chrono::steady_clock::now();
  run_parallel(targets.size(), threads, "reach-map", [&]() {
    // one collision checker per thread (it keeps scratch state)
    auto checker = std::make_shared<SelfCollisionChecker>(model, params.model.collision);
    if (args.carrying) checker->attach(held_object(model, params.model.frames, params.object, arm));
    return [&, checker](std::size_t i) {
      ReachTrialOptions options;
      options.record = true;
      targets[i].trial = run_reach_trial(model, params, db, *checker, arm, targets[i].goal, model.zero_state(), options);
    };
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // ---- figures -------------------------------------------------------------------------------
  int counts[4] = {};
  std::vector<double> times, errors;
  int colliding = 0, starved = 0;
  double sim_time = 0, at_speed = 0, jtc_speed = 0, urdf_speed = 0, excess = 0;
  for (const Target& t : targets) {
    const int o = outcome_index(t.trial.outcome);
    ++counts[o];
    if (o == 1) times.push_back(t.trial.time);
    if (o != 0) errors.push_back(t.trial.final_error);
    colliding += t.trial.colliding_commands;
    starved += t.trial.starved;
    sim_time += t.trial.time;
    at_speed = std::max(at_speed, t.trial.at_speed_ratio);
    jtc_speed = std::max(jtc_speed, t.trial.jtc_at_speed_ratio);
    urdf_speed = std::max(urdf_speed, t.trial.urdf_speed_ratio);
    excess = std::max(excess, t.trial.limit_excess);
  }
  nlohmann::json summary = {{"targets", targets.size()},
                            {"rejected", counts[0]},
                            {"reached", counts[1]},
                            {"collision_stop", counts[2]},
                            {"timeout", counts[3]},
                            {"wall_s", wall},
                            {"simulated_s", sim_time},
                            {"threads", threads},
                            {"arm", args.arm},
                            {"carrying", args.carrying},
                            {"grid_step_m", args.step},
                            {"reach_time_median_s", times.empty() ? std::nan("") : median(times)},
                            {"reach_time_p90_s", times.empty() ? std::nan("") : percentile(times, 90)},
                            {"final_error_median_m", errors.empty() ? std::nan("") : median(errors)},
                            {"colliding_commands_sent", colliding},
                            {"controller_starved", starved},
                            {"max_at_speed_ratio", at_speed},
                            {"max_jtc_at_speed_ratio", jtc_speed},
                            {"max_urdf_speed_ratio", urdf_speed},
                            {"max_limit_excess_rad", excess}};
  write_json(args.out / "summary.json", summary);
  {
    std::ofstream f(args.out / "reach_map.csv");
    f << "index,x,y,z,outcome,bt,time,final_error,final_x,final_y,final_z,commands,reason\n";
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const Target& t = targets[i];
      f << i << ',' << t.goal.x() << ',' << t.goal.y() << ',' << t.goal.z() << ','
        << kOutcomeNames[outcome_index(t.trial.outcome)] << ',' << t.trial.bt << ',' << t.trial.time << ','
        << t.trial.final_error << ',' << t.trial.final_position.x() << ',' << t.trial.final_position.y() << ','
        << t.trial.final_position.z() << ',' << t.trial.commands << ",\"" << t.trial.reason << "\"\n";
    }
  }

  // Fig 7.4: outcome per target, reached ones darker the faster; top (x-y) and side (x-z) views
  // of the targets, the side view split at the shoulder height band for readability
  const double t_max = params.motion.at.timeout;
  {
    viz::Figure fig(1600, 760, 1, 2);
    fig.title("Reach map, " + args.arm + " arm: " + std::to_string(counts[1]) + " reached, " +
              std::to_string(counts[2]) + " collision stops, " + std::to_string(counts[3]) + " timeouts, " +
              std::to_string(counts[0]) + " rejected of " + std::to_string(targets.size()));
    auto& top = fig.at(0, 0).title("Top view (torso_upper x-y), all heights").xlabel("x [m]").ylabel("y [m]");
    auto& side = fig.at(0, 1).title("Side view (x-z), all lateral positions").xlabel("x [m]").ylabel("z [m]");
    for (int o : {0, 3, 2}) {
      std::vector<double> x, y, z;
      for (const Target& t : targets)
        if (outcome_index(t.trial.outcome) == o) {
          x.push_back(t.goal.x());
          y.push_back(t.goal.y());
          z.push_back(t.goal.z());
        }
      const viz::Rgba c = o == 0 ? kGrey : o == 2 ? kRed : kBlue;
      top.scatter(x, y, kOutcomeNames[o], c, 3.0);
      side.scatter(x, z, kOutcomeNames[o], c, 3.0);
    }
    for (int bin = 4; bin >= 0; --bin) {  // reached, by time class; fastest drawn last (on top)
      std::vector<double> x, y, z;
      const double lo = bin * t_max / 5, hi = (bin + 1) * t_max / 5;
      for (const Target& t : targets)
        if (outcome_index(t.trial.outcome) == 1 && t.trial.time >= lo && t.trial.time < hi) {
          x.push_back(t.goal.x());
          y.push_back(t.goal.y());
          z.push_back(t.goal.z());
        }
      char label[64];
      std::snprintf(label, sizeof label, "reached in %.1f-%.1f s", lo, hi);
      top.scatter(x, y, label, time_colour(lo + 0.5 * (hi - lo), t_max), 4.0);
      side.scatter(x, z, label, time_colour(lo + 0.5 * (hi - lo), t_max), 4.0);
    }
    fig.save(args.out / "reach_map.png");
  }
  // Fig 7.5: where the handover frame ended, coloured by its final distance to the target
  {
    viz::Figure fig(1600, 760, 1, 2);
    fig.title("Final handover-frame positions, green on target .. red >= 0.3 m off");
    auto& top = fig.at(0, 0).title("Top view (x-y)").xlabel("x [m]").ylabel("y [m]");
    auto& side = fig.at(0, 1).title("Side view (x-z)").xlabel("x [m]").ylabel("z [m]");
    const double edges[] = {0.0, 0.045, 0.1, 0.2, 0.3, 1e9};
    for (int bin = 0; bin < 5; ++bin) {
      std::vector<double> x, y, z;
      for (const Target& t : targets)
        if (outcome_index(t.trial.outcome) != 0 && t.trial.final_error >= edges[bin] && t.trial.final_error < edges[bin + 1]) {
          x.push_back(t.trial.final_position.x());
          y.push_back(t.trial.final_position.y());
          z.push_back(t.trial.final_position.z());
        }
      char label[64];
      if (bin < 4) std::snprintf(label, sizeof label, "%.3f-%.3f m", edges[bin], edges[bin + 1]);
      else std::snprintf(label, sizeof label, ">= %.1f m", edges[bin]);
      top.scatter(x, y, label, error_colour(edges[bin], 0.3), 3.0);
      side.scatter(x, z, label, error_colour(edges[bin], 0.3), 3.0);
    }
    fig.save(args.out / "final_error.png");
  }
  // Fig 7.6: the paths of the handover frame, BT then AT, for the targets of one height slice
  {
    viz::Figure fig(1600, 760, 1, 2);
    const double z_slice = 0.2;
    fig.title("Handover-frame paths: BT (grey) then AT (coloured by outcome), targets at z = 0.2 m");
    auto& top = fig.at(0, 0).title("Top view (x-y)").xlabel("x [m]").ylabel("y [m]");
    auto& side = fig.at(0, 1).title("Side view (x-z)").xlabel("x [m]").ylabel("z [m]");
    int drawn = 0;
    for (const Target& t : targets) {
      const int o = outcome_index(t.trial.outcome);
      if (o == 0 || std::abs(t.goal.z() - z_slice) > 1e-6) continue;
      if (static_cast<int>(std::lround(t.goal.y() / args.step)) % 2 != 0) continue;  // every other lateral row
      std::vector<double> bx, by, bz, ax, ay, az;
      for (const Vec3& p : t.trial.bt_trace) bx.push_back(p.x()), by.push_back(p.y()), bz.push_back(p.z());
      for (const Vec3& p : t.trial.at_trace) ax.push_back(p.x()), ay.push_back(p.y()), az.push_back(p.z());
      const viz::Rgba c = o == 1 ? kGreen : o == 2 ? kRed : kBlue;
      top.line(bx, by, {}, kGrey, 1.0);
      side.line(bx, bz, {}, kGrey, 1.0);
      top.line(ax, ay, {}, c, 1.5);
      side.line(ax, az, {}, c, 1.5);
      ++drawn;
    }
    std::vector<double> gx, gy, gz;
    for (const Target& t : targets)
      if (outcome_index(t.trial.outcome) != 0 && std::abs(t.goal.z() - z_slice) < 1e-6 &&
          static_cast<int>(std::lround(t.goal.y() / args.step)) % 2 == 0)
        gx.push_back(t.goal.x()), gy.push_back(t.goal.y()), gz.push_back(t.goal.z());
    top.scatter(gx, gy, "targets (" + std::to_string(drawn) + ")", viz::Rgba{0, 0, 0, 255}, 3.0);
    side.scatter(gx, gz, "targets", viz::Rgba{0, 0, 0, 255}, 3.0);
    fig.save(args.out / "at_paths.png");
  }
  // the 3D view of the studio's reach-map overlay, robot in its zero pose
  if (!args.no_3d) {
    try {
      const Iso3 root = model.relative_pose(model.zero_state(), model.require_link(params.model.frames.torso_upper));
      render_3d(ctx, model, targets, root, args.out / "reach_map_3d.png");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: no 3D view (%s)\n", e.what());
    }
  }

  std::printf("reach-map %s arm: %zu targets in %.1f s wall (%.0f s simulated, %d threads)\n", args.arm.c_str(),
              targets.size(), wall, sim_time, threads);
  std::printf("  rejected %d, reached %d (median %.2f s), collision stop %d, timeout %d\n", counts[0], counts[1],
              times.empty() ? 0.0 : median(times), counts[2], counts[3]);
  std::printf("  wrote %s/{summary.json, reach_map.csv, reach_map.png, final_error.png, at_paths.png%s}\n",
              args.out.string().c_str(), args.no_3d ? "" : ", reach_map_3d.png");
  if (colliding > 0 || excess > 1e-9) {
    std::fprintf(stderr, "error: %d colliding commands were sent, limit excess %g rad\n", colliding, excess);
    return kFailed;
  }
  return kOk;
}

}  // namespace hs::app
