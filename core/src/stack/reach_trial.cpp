#include "hs/stack/reach_trial.hpp"

#include "hs/sim/sim_robot.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

namespace {

// Re-checks a trajectory the reach sent: every target in collision or outside the limits.
void audit(const JointTrajectory& t, const KinematicChain& chain, const SelfCollisionChecker& checker,
           const VecX& robot_q, ReachTrial& out) {
  VecX q = robot_q;
  for (const auto& p : t.points) {
    chain.insert(p.positions, q);
    if (checker.in_collision(q)) ++out.colliding_commands;
    const double excess =
        std::max((p.positions - chain.upper()).maxCoeff(), (chain.lower() - p.positions).maxCoeff());
    out.limit_excess = std::max(out.limit_excess, excess);
  }
}

}  // namespace

ReachTrial run_reach_trial(const RobotModel& model, const Params& params, const BtDatabase& database,
                           const SelfCollisionChecker& checker, Side arm, const Vec3& goal, const VecX& start_q,
                           const ReachTrialOptions& options) {
  ReachTrial out;
  const MotionParams& mp = params.motion;
  const KinematicChain& chain = database.chain(arm);
  SimRobot robot(model, params, start_q);
  Reach reach(database, arm, checker);
  const double dt = 1.0 / params.sim.robot.rate;
  const double at_period = 1.0 / mp.at.rate;
  const std::optional<double> free_hands[2];
  const VecX at_clamp = adaption_speed_limit(chain, mp.at);
  const VecX& vmax = chain.max_velocity();

  Seconds t = 0;
  auto send = [&](const JointTrajectory& traj) {
    audit(traj, chain, checker, robot.q(), out);
    ++out.commands;
    robot.command(t, traj);
  };
  if (auto bt = reach.start(t, goal, start_q, mp)) send(*bt);
  if (const BaseTrajectory* b = reach.base_trajectory()) out.bt = b->name;
  out.blend_time = reach.blend_time();
  // the BT's own motion blends out within one command duration after its end
  const Seconds bt_end = reach.base_trajectory() ? reach.base_trajectory()->duration() : 0.0;

  VecX previous_desired = chain.extract(robot.desired());
  VecX previous_target;
  Seconds next_at = 0;
  const Seconds end = mp.at.timeout + 1.0;  // the reach times out itself; this only bounds the loop
  while (reach.active() && reach.status() != ReachStatus::kReached && t < end) {
    if (t + 1e-9 >= next_at) {
      if (auto cmd = reach.step(t, robot.q(), mp)) {
        // the AT's own commanded speed: consecutive targets one cycle apart
        const VecX& target = cmd->points.back().positions;
        if (previous_target.size() > 0)
          out.at_speed_ratio = std::max(
              out.at_speed_ratio, ((target - previous_target).cwiseAbs() / at_period).cwiseQuotient(at_clamp).maxCoeff());
        if (reach.status() != ReachStatus::kBaseTrajectory) previous_target = target;
        send(*cmd);
      }
      next_at += at_period;
      if (!reach.active() || reach.status() == ReachStatus::kReached) break;
    }
    t += dt;
    robot.step(t, dt, free_hands);
    const VecX desired = chain.extract(robot.desired());
    const VecX speed = (desired - previous_desired).cwiseAbs() / dt;
    previous_desired = desired;
    out.urdf_speed_ratio = std::max(out.urdf_speed_ratio, speed.cwiseQuotient(vmax).maxCoeff());
    if (reach.status() == ReachStatus::kBaseTrajectory)
      out.bt_speed_ratio = std::max(out.bt_speed_ratio, speed.cwiseQuotient(vmax).maxCoeff());
    else if (t >= bt_end + mp.at.command_duration)
      out.jtc_at_speed_ratio = std::max(out.jtc_at_speed_ratio, speed.cwiseQuotient(at_clamp).maxCoeff());
  }
  out.outcome = reach.status();
  out.reason = reach.reason();
  out.time = t;
  out.final_q = robot.q();
  out.final_position = chain.fk(chain.extract(robot.q())).translation();
  out.final_error = (goal - out.final_position).norm();
  out.starved = robot.starved(arm_controller(arm));
  if (options.record) {
    out.bt_trace = reach.bt_trace();
    out.at_trace = reach.at_trace();
    out.at_path = reach.at_path();
  }
  return out;
}

}  // namespace hs
