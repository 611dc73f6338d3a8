// The retreat planner: ready check, escape from a colliding start (recorded adaption path, then a
// nearest-free-state search), the straight joint-space line or OMPL's RRTConnect to the ready pose,
// and the timing of the result. OMPL stays inside this file (core/CMakeLists.txt links it privately).
//
// Every motion check, OMPL's included, goes through ArmValidity's one discretisation, so the path
// the planner returns passes the same check the caller (and the tests) apply.
#include "hs/motion/retreat.hpp"

#include "hs/motion/arm_validity.hpp"

#include "hs/common/error.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>

namespace hs {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// OMPL's process-wide seed (its RNGs take their seeds from a generator seeded with it). Every RNG
// the retreat's planner uses is also given a local seed, so one plan does not depend on the plans
// before it; the global seed only covers RNGs OMPL makes that we do not know of.
constexpr std::uint_fast32_t kOmplProcessSeed = 7231;
// Local seed of attempt k's sampler, planner and simplifier: kPlannerSeed + k.
constexpr std::uint_fast32_t kPlannerSeed = 1009;
// Seed of the escape's direction sampler (a fresh generator per plan).
constexpr std::uint32_t kEscapeSeed = 4111;
// Random escape directions tried at each radius, besides the joint axes and the direction to ready.
constexpr int kEscapeDirections = 64;
// Shortest segment of the trajectory (the JTC needs time to blend even for a tiny move).
constexpr double kMinSegmentDuration = 0.05;  // [s]
// Two path states closer than this (every joint) are the same state.
constexpr double kSameState = 1e-9;  // [rad]

void init_ompl_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(kOmplProcessSeed);
  });
}

double max_abs_diff(const VecX& a, const VecX& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

bool all_finite(const VecX& q) {
  return q.allFinite();
}

std::string pair_names(const std::vector<LinkPair>& pairs) {
  std::string out;
  for (const auto& [a, b] : pairs) out += (out.empty() ? "" : ", ") + a + ":" + b;
  return out;
}

VecX to_vec(const ob::State* s, int dof) {
  const double* values = s->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const VecX>(values, dof);
}

// OMPL's motion checks with our discretisation (the default DiscreteMotionValidator steps in the
// Euclidean norm, which would sample different states than the final check).
class ChainMotionValidator : public ob::MotionValidator {
 public:
  ChainMotionValidator(ob::SpaceInformation* si, const ArmValidity& validity, int dof, double resolution)
      : ob::MotionValidator(si), validity_(validity), dof_(dof), resolution_(resolution) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = validity_.segment(to_vec(s1, dof_), to_vec(s2, dof_), resolution_);
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    double fraction = 0;
    const bool ok = validity_.segment(to_vec(s1, dof_), to_vec(s2, dof_), resolution_, &fraction);
    if (!ok) {
      if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, fraction, last_valid.first);
      last_valid.second = fraction;
    }
    ++(ok ? valid_ : invalid_);
    return ok;
  }

 private:
  const ArmValidity& validity_;
  int dof_;
  double resolution_;
};

// OMPL's sampler, planner and simplifier with a local seed: their RNGs are protected members.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRrtConnect : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, const ob::GoalPtr& goal, std::uint_fast32_t seed)
      : og::PathSimplifier(si, goal) {
    rng_.setLocalSeed(seed);
  }
};

// One RRTConnect attempt from `from` to `to`; the simplified path (from first, to last) or nothing.
std::optional<std::vector<VecX>> plan_with_ompl(const KinematicChain& chain, const ArmValidity& validity,
                                                const VecX& from, const VecX& to, const RetreatParams& params,
                                                std::uint_fast32_t seed) {
  const int dof = chain.dof();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned int>(dof));
  ob::RealVectorBounds bounds(static_cast<unsigned int>(dof));
  for (int i = 0; i < dof; ++i) {
    bounds.setLow(static_cast<unsigned int>(i), chain.lower()[i]);
    bounds.setHigh(static_cast<unsigned int>(i), chain.upper()[i]);
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) -> ob::StateSamplerPtr { return std::make_shared<SeededSampler>(s, seed); });

  og::SimpleSetup setup(space);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  setup.setStateValidityChecker([&validity, dof](const ob::State* s) { return validity.state(to_vec(s, dof)); });
  // `resolution` radians as a fraction of the space's extent (used where OMPL interpolates itself)
  si->setStateValidityCheckingResolution(std::min(1.0, params.resolution / space->getMaximumExtent()));
  si->setMotionValidator(std::make_shared<ChainMotionValidator>(si.get(), validity, dof, params.resolution));
  setup.setPlanner(std::make_shared<SeededRrtConnect>(si, seed));

  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < dof; ++i) {
    start[static_cast<unsigned int>(i)] = from[i];
    goal[static_cast<unsigned int>(i)] = to[i];
  }
  setup.setStartAndGoalStates(start, goal);
  setup.setup();
  setup.getPathSimplifier() = std::make_shared<SeededSimplifier>(si, setup.getGoal(), seed);

  if (setup.solve(params.planning_time) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
  setup.simplifySolution();  // to the end (no time limit), so the result depends on the seed only

  const og::PathGeometric& solution = setup.getSolutionPath();
  std::vector<VecX> path;
  for (std::size_t k = 0; k < solution.getStateCount(); ++k) {
    VecX q = to_vec(solution.getState(static_cast<unsigned int>(k)), dof);
    if (path.empty() || max_abs_diff(q, path.back()) > kSameState) path.push_back(std::move(q));
  }
  // exact ends: the planner's first and last states are copies of ours, but make sure
  if (path.empty() || max_abs_diff(path.front(), from) > kSameState) path.insert(path.begin(), from);
  path.front() = from;
  if (max_abs_diff(path.back(), to) > kSameState) path.push_back(to);
  path.back() = to;
  if (path.size() < 2) path.push_back(to);
  return path;
}

// Leaves a colliding start back along the recorded adaption path: the newest recorded states first,
// until the first valid one, all within `escape_radius` (every joint) of the start. Returns the
// states after the start (the walked-through colliding ones, then the valid one) or nothing.
std::optional<std::vector<VecX>> escape_along_path(const KinematicChain& chain, const ArmValidity& validity,
                                                   const VecX& start, std::span<const VecX> recorded,
                                                   double escape_radius) {
  std::vector<VecX> out;
  for (auto it = recorded.rbegin(); it != recorded.rend(); ++it) {
    const VecX& q = *it;
    HS_ASSERT(q.size() == chain.dof() && all_finite(q), "adaption path state of the wrong size or not finite");
    // beyond the radius or the limits: the recorded path cannot be followed further
    if (max_abs_diff(q, start) > escape_radius || !chain.within_limits(q)) return std::nullopt;
    const VecX& previous = out.empty() ? start : out.back();
    if (max_abs_diff(q, previous) > kSameState) out.push_back(q);
    if (validity.state(q)) {
      if (out.empty()) out.push_back(q);  // q equals the start within kSameState: still the valid one
      return out;
    }
  }
  return std::nullopt;
}

// The nearest valid state in the per-joint max norm: radii growing by `resolution` up to
// `escape_radius`; at each radius the direction to `toward`, the joint axes (both signs) and
// kEscapeDirections seeded random directions, scaled to that radius and clamped to the limits. At
// the first radius with valid candidates the closest one wins (max norm, then Euclidean).
std::optional<VecX> escape_by_search(const KinematicChain& chain, const ArmValidity& validity, const VecX& start,
                                     const VecX& toward, double escape_radius, double resolution) {
  if (escape_radius <= 0) return std::nullopt;
  const int dof = chain.dof();
  std::vector<VecX> directions;  // max norm 1
  if (const double d = max_abs_diff(toward, start); d > kSameState) directions.push_back((toward - start) / d);
  for (int i = 0; i < dof; ++i)
    for (const double sign : {1.0, -1.0}) directions.push_back(sign * VecX::Unit(dof, i));
  std::mt19937 rng(kEscapeSeed);
  std::normal_distribution<double> normal;
  for (int k = 0; k < kEscapeDirections; ++k) {
    VecX d(dof);
    for (int i = 0; i < dof; ++i) d[i] = normal(rng);
    if (const double m = d.cwiseAbs().maxCoeff(); m > 0) directions.push_back(d / m);
  }

  const int radii = std::max(1, static_cast<int>(std::ceil(escape_radius / resolution - 1e-12)));
  for (int r = 1; r <= radii; ++r) {
    const double radius = escape_radius * r / radii;
    std::optional<VecX> best;
    double best_max = 0, best_l2 = 0;
    for (const VecX& d : directions) {
      const VecX q = (start + radius * d).cwiseMax(chain.lower()).cwiseMin(chain.upper());
      const double dm = max_abs_diff(q, start), dl = (q - start).norm();
      if (dm <= kSameState) continue;
      if (best && (dm > best_max || (dm == best_max && dl >= best_l2))) continue;
      if (!validity.state(q)) continue;
      best = q;
      best_max = dm;
      best_l2 = dl;
    }
    if (best) return best;
  }
  return std::nullopt;
}

// `path` timed segment by segment, at rest at every waypoint (zero velocities sent, so the arm
// stays on the checked straight segments); a rest-to-rest cubic peaks at 1.5 times its mean speed,
// so each segment lasts 1.5 * its largest joint change / min(speed, URDF limit).
JointTrajectory time_path(const KinematicChain& chain, const std::string& controller, const std::vector<VecX>& path,
                          double speed) {
  JointTrajectory t;
  t.controller = controller;
  t.joints = chain.variable_names();
  VecX limit(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double urdf = chain.max_velocity()[i];
    limit[i] = urdf > 0 ? std::min(speed, urdf) : speed;  // 0: the URDF gives no limit
  }
  double at = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double duration =
        std::max(kMinSegmentDuration, 1.5 * (path[k] - path[k - 1]).cwiseAbs().cwiseQuotient(limit).maxCoeff());
    at += duration;
    TrajectoryPoint p;
    p.positions = path[k];
    p.velocities = VecX::Zero(chain.dof());
    p.time_from_start = at;
    t.points.push_back(std::move(p));
  }
  return t;
}

}  // namespace

std::string_view to_string(RetreatPlan::Status status) {
  switch (status) {
    case RetreatPlan::Status::kAtReady:
      return "at_ready";
    case RetreatPlan::Status::kPlanned:
      return "planned";
    case RetreatPlan::Status::kSafeStop:
      return "safe_stop";
  }
  return "unknown";
}

RetreatPlanner::RetreatPlanner(const KinematicChain& chain, std::string controller, SelfCollisionChecker& checker)
    : chain_(chain), controller_(std::move(controller)), checker_(checker) {}

bool RetreatPlanner::valid(const VecX& robot_q, const VecX& chain_q) const {
  HS_ASSERT(chain_q.size() == chain_.dof(), "chain joint vector of the wrong size");
  return ArmValidity(chain_, checker_, robot_q).state(chain_q);
}

RetreatPlan RetreatPlanner::plan(const VecX& robot_q, const VecX& ready, std::span<const VecX> adaption_path,
                                 const RetreatParams& params) const {
  const auto t0 = std::chrono::steady_clock::now();
  HS_ASSERT(all_finite(robot_q), "robot joint vector not finite");
  HS_ASSERT(ready.size() == chain_.dof() && all_finite(ready), "ready pose of the wrong size or not finite");
  HS_ASSERT(params.resolution > 0 && params.speed > 0 && params.attempts >= 1 && params.escape_radius >= 0 &&
                params.planning_time > 0,
            "retreat parameters out of range");
  for (const int v : chain_.model_variables()) HS_ASSERT(v < robot_q.size(), "robot joint vector too short");

  const ArmValidity validity(chain_, checker_, robot_q);
  const VecX start = chain_.extract(robot_q);
  RetreatPlan plan;
  plan.path = {start};
  // every way out of plan() sets the status and the reason, then finishes here
  const auto finish = [&](RetreatPlan::Status status, std::string reason) {
    plan.status = status;
    plan.reason = std::move(reason);
    if (status != RetreatPlan::Status::kPlanned) {
      plan.path = {start};
      plan.escape_states = 0;
    }
    plan.trajectory = time_path(chain_, controller_, plan.path, params.speed);
    plan.planning_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  };

  if (max_abs_diff(start, ready) <= params.ready_tolerance) return finish(RetreatPlan::Status::kAtReady, "");

  if (!validity.state(ready)) {
    const auto pairs = chain_.within_limits(ready) ? validity.colliding_pairs(ready) : std::vector<LinkPair>{};
    return finish(RetreatPlan::Status::kSafeStop, pairs.empty()
                                                      ? "the ready pose is outside the joint limits"
                                                      : "the ready pose is in collision (" + pair_names(pairs) + ")");
  }

  // escape: leave an invalid start first
  std::string note;
  if (!validity.state(start)) {
    if (auto back = escape_along_path(chain_, validity, start, adaption_path, params.escape_radius)) {
      plan.path.insert(plan.path.end(), back->begin(), back->end());
      plan.escape_states = static_cast<int>(plan.path.size()) - 1;
      note = "escaped back along the adaption path (" + std::to_string(back->size()) + " states); ";
    } else if (auto free = escape_by_search(chain_, validity, start, ready, params.escape_radius, params.resolution)) {
      std::ostringstream s;
      s << "escaped to the nearest free state (" << max_abs_diff(*free, start) << " rad away); ";
      note = s.str();
      plan.path.push_back(*free);
      plan.escape_states = 1;
    } else {
      const auto pairs = chain_.within_limits(start) ? validity.colliding_pairs(start) : std::vector<LinkPair>{};
      std::ostringstream s;
      s << "the start is " << (pairs.empty() ? "outside the joint limits" : "in collision (" + pair_names(pairs) + ")")
        << " and no free state lies within escape_radius " << params.escape_radius << " rad";
      return finish(RetreatPlan::Status::kSafeStop, s.str());
    }
  }
  const VecX free_start = plan.path.back();

  // the straight line first; the planner only when it is blocked
  if (validity.segment(free_start, ready, params.resolution)) {
    if (max_abs_diff(free_start, ready) > kSameState) plan.path.push_back(ready);
    plan.path.back() = ready;
    return finish(RetreatPlan::Status::kPlanned, note + "straight line");
  }

  init_ompl_once();
  for (int attempt = 1; attempt <= params.attempts; ++attempt) {
    const auto seed = kPlannerSeed + static_cast<std::uint_fast32_t>(attempt);
    const auto found = plan_with_ompl(chain_, validity, free_start, ready, params, seed);
    if (!found) continue;
    // the same check as OMPL's motion validator: a failure here would be a bug, but costs only a retry
    bool ok = true;
    for (std::size_t k = 1; k < found->size() && ok; ++k)
      ok = validity.segment((*found)[k - 1], (*found)[k], params.resolution);
    if (!ok) continue;
    plan.path.insert(plan.path.end(), found->begin() + 1, found->end());
    std::ostringstream s;
    s << note << "RRTConnect, attempt " << attempt << " of " << params.attempts << ", " << found->size()
      << " waypoints";
    return finish(RetreatPlan::Status::kPlanned, s.str());
  }
  std::ostringstream s;
  s << "no path to the ready pose after " << params.attempts << " planning attempts of " << params.planning_time
    << " s each";
  if (plan.escape_states > 0) s << " (after " << note.substr(0, note.size() - 2) << ")";
  return finish(RetreatPlan::Status::kSafeStop, s.str());
}

}  // namespace hs
