#include "hs/sim/sim_robot.hpp"

#include "hs/common/error.hpp"
#include "hs/model/chain.hpp"
#include "hs/model/trajectory_check.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

SimRobot::SimRobot(const RobotModel& model, const Params& params, const VecX& initial_q)
    : model_(model), params_(params.sim.robot), q_(initial_q), qd_(VecX::Zero(initial_q.size())), q_des_(initial_q) {
  HS_ASSERT(initial_q.size() == model.num_variables(), "initial state of the wrong size");
  const FrameNames& f = params.model.frames;
  groups_ = controller_groups(model, f);
  for (Side side : {Side::kRight, Side::kLeft}) {
    std::vector<int> vars;
    hs::hand_variable(model, f, side, &vars);
    if (vars.size() != 1)
      throw InputError({model.source()}, "expected one open/close joint in the hand below " +
                                             handover_frame(f, side));
    hand_var_[static_cast<int>(side)] = vars.front();
    hand_max_[static_cast<int>(side)] = model.variable_limits(vars.front()).upper;
  }
  group_of_.assign(static_cast<std::size_t>(model.num_variables()), "");
  for (const auto& [name, vars] : groups_) {
    VecX start(static_cast<Eigen::Index>(vars.size()));
    for (std::size_t i = 0; i < vars.size(); ++i) {
      start[static_cast<Eigen::Index>(i)] = q_[vars[i]];
      group_of_[static_cast<std::size_t>(vars[i])] = name;
    }
    jtc_.emplace(name, JointTrajectoryController(start));
  }
  lower_.resize(q_.size());
  upper_.resize(q_.size());
  vmax_.resize(q_.size());
  for (int i = 0; i < model.num_variables(); ++i) {
    const auto& l = model.variable_limits(i);
    lower_[i] = l.lower;
    upper_[i] = l.upper;
    vmax_[i] = l.velocity > 0 ? l.velocity : 1.0;
  }
  stiffness_ = params_.stiffness;
}

std::optional<std::string> SimRobot::command(Seconds now, const JointTrajectory& t) {
  if (estop_) return t.controller + ": emergency stop active";
  std::vector<int> slot;
  if (auto why = check_trajectory(model_, groups_, t, &slot)) return why;
  // full-size points for the controller: joints the trajectory leaves out keep their positions
  const auto& vars = groups_.at(t.controller);
  const JtcSample current = jtc_.at(t.controller).sample(now);
  std::vector<TrajectoryPoint> full;
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const auto& p = t.points[k];
    TrajectoryPoint fp;
    fp.time_from_start = p.time_from_start;
    fp.positions = k == 0 ? current.position : full.back().positions;
    const bool with_velocity = p.velocities.size() != 0;
    if (with_velocity) fp.velocities = VecX::Zero(static_cast<Eigen::Index>(vars.size()));
    for (std::size_t i = 0; i < t.joints.size(); ++i) {
      fp.positions[slot[i]] = p.positions[static_cast<Eigen::Index>(i)];
      if (with_velocity) fp.velocities[slot[i]] = p.velocities[static_cast<Eigen::Index>(i)];
    }
    full.push_back(std::move(fp));
  }
  jtc_.at(t.controller).replace(now, full);
  return std::nullopt;
}

void SimRobot::command(Seconds, const HandCommand& h) {
  if (estop_) return;  // the grasp stays as it is
  Hand& hand = hands_[static_cast<int>(h.side)];
  const double max = hand_max_[static_cast<int>(h.side)];
  hand.stiffness = std::clamp(h.stiffness, 0.0, 1.0);
  const double time = hand.stiffness >= 0.999 ? params_.hand_close_time : params_.hand_close_time_soft;
  hand.speed = max / time;
  switch (h.action) {
    case HandCommand::Action::kOpen: hand.target = 0.0; break;
    case HandCommand::Action::kClose: hand.target = max; break;
    case HandCommand::Action::kStop: hand.target = q_[hand_var_[static_cast<int>(h.side)]]; break;
  }
}

void SimRobot::set_arm_stiffness(double stiffness) { stiffness_ = std::clamp(stiffness, 0.0, 1.0); }

void SimRobot::emergency_stop(Seconds now) {
  estop_ = true;
  (void)now;
  for (int s = 0; s < 2; ++s) hands_[s].target = q_[hand_var_[s]];  // keep the grasp as it is
}

void SimRobot::release_stop() {
  if (!estop_) return;
  estop_ = false;
  // the controllers continue from where the joints were stopped
  for (auto& [name, jtc] : jtc_) {
    const auto& vars = groups_.at(name);
    VecX here(static_cast<Eigen::Index>(vars.size()));
    for (std::size_t i = 0; i < vars.size(); ++i) here[static_cast<Eigen::Index>(i)] = q_[vars[i]];
    jtc.hold(0.0, here);
  }
}

void SimRobot::step(Seconds t, double dt, const std::optional<double> hand_limit[2]) {
  // desired state per controller
  VecX acc_ff = VecX::Zero(q_.size());
  VecX vel_des = VecX::Zero(q_.size());
  for (const auto& [name, vars] : groups_) {
    const JtcSample s = jtc_.at(name).sample(t);
    for (std::size_t i = 0; i < vars.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      q_des_[vars[i]] = s.position[k];
      vel_des[vars[i]] = s.velocity[k];
      acc_ff[vars[i]] = s.acceleration[k];
    }
  }
  const double omega_arm = params_.omega_soft + stiffness_ * (params_.omega_stiff - params_.omega_soft);
  for (int i = 0; i < q_.size(); ++i) {
    const std::string& group = group_of_[static_cast<std::size_t>(i)];
    if (group.empty()) continue;  // hands below
    if (estop_) {
      // brake at the acceleration limit, then hold
      const double amax = group == "head" ? 10.0 * params_.max_acceleration : params_.max_acceleration;
      const double speed = std::max(0.0, std::abs(qd_[i]) - amax * dt);
      qd_[i] = std::copysign(speed, qd_[i]);
      q_[i] = std::clamp(q_[i] + qd_[i] * dt, lower_[i], upper_[i]);
      q_des_[i] = q_[i];
      continue;
    }
    // head servos are stiff and well damped; the series-elastic arms and torso lag and ring
    const bool head = group == "head";
    const double omega = head ? 45.0 : (group == "lift" ? 10.0 : omega_arm);
    const double zeta = head ? 0.9 : params_.damping_ratio;
    const double amax = head ? 10.0 * params_.max_acceleration : params_.max_acceleration;
    double a = acc_ff[i] + omega * omega * (q_des_[i] - q_[i]) + 2.0 * zeta * omega * (vel_des[i] - qd_[i]);
    a = std::clamp(a, -amax, amax);
    qd_[i] = std::clamp(qd_[i] + a * dt, -vmax_[i], vmax_[i]);
    q_[i] += qd_[i] * dt;
    if (q_[i] < lower_[i] || q_[i] > upper_[i]) {
      q_[i] = std::clamp(q_[i], lower_[i], upper_[i]);
      qd_[i] = 0.0;
    }
  }
  for (int s = 0; s < 2; ++s) {
    Hand& hand = hands_[s];
    const int v = hand_var_[s];
    const double before = q_[v];
    double next = before;
    if (hand.target > before) next = std::min(hand.target, before + hand.speed * dt);
    else if (hand.target < before) next = std::max(hand.target, before - hand.speed * dt);
    hand.blocked = false;
    if (hand_limit[s] && next > *hand_limit[s] && hand.target > *hand_limit[s]) {
      next = std::max(before, *hand_limit[s]);
      hand.blocked = true;
    }
    qd_[v] = (next - before) / dt;
    q_[v] = next;
    q_des_[v] = hand.target;
  }
}

VecX SimRobot::effort() const {
  VecX e = VecX::Zero(q_.size());
  for (int s = 0; s < 2; ++s) {
    // the fingers' resistance: what the closing motor pushes against
    const Hand& hand = hands_[s];
    e[hand_var_[s]] = hand.blocked ? 0.4 + 0.6 * hand.stiffness : 0.02;
  }
  return e;
}

int SimRobot::starved(const std::string& controller) const { return jtc_.at(controller).starved_count(); }

}  // namespace hs
