// Reaching: one damped-least-squares step (Jacobian + eq 7.5 on the 6-D task) against KDL's
// velocity IK solvers ChainIkSolverVel_wdls and ChainIkSolverVel_pinv, which compute the same from
// the joints and a Cartesian twist; the whole adaption cycle with its self-collision check; the
// start of a reach with the BT fitted to the goal against the BT as made (the thesis: selection,
// validation and the path's collision check only); and one whole simulated reach (BT + AT) of the
// reach map.
#include "harness.hpp"

#include "hs/model/kdl_reference.hpp"
#include "hs/motion/adaption.hpp"
#include "hs/stack/reach_trial.hpp"

#include <benchmark/benchmark.h>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainiksolvervel_wdls.hpp>

#include <memory>
#include <random>

namespace hs::bench {
namespace {

struct Fixture {
  Params params;
  RobotModel model = RobotModel::load_file(asset_root() / params.model.urdf);
  KinematicChain arm = model.chain(params.model.frames.torso_upper, params.model.frames.handover_right);
  std::vector<VecX> arm_q;  // random arm configurations in front of the robot
  std::vector<Vec6> error;  // random goal errors (position m, rotation rad)

  Fixture() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 1024; ++k) {
      VecX q(arm.dof());
      for (int i = 0; i < arm.dof(); ++i) q[i] = 0.5 * (arm.lower()[i] + arm.upper()[i]) + 0.3 * u(rng);
      arm_q.push_back(q.cwiseMax(arm.lower()).cwiseMin(arm.upper()));
      Vec6 e;
      e << 0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng), 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng);
      error.push_back(e);
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_dls_hs(benchmark::State& state) {
  auto& f = fixture();
  Iso3 tip;
  Mat6X jac(6, f.arm.dof());
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & 1023;
    f.arm.fk_jacobian(f.arm_q[i], tip, jac);
    benchmark::DoNotOptimize(dls_step(jac, f.error[i], 0.1, 1.0));
  }
}
BENCHMARK(BM_dls_hs)->Name("dls_step/right_arm/hs");

KDL::Twist twist(const Vec6& e) { return KDL::Twist(KDL::Vector(e[0], e[1], e[2]), KDL::Vector(e[3], e[4], e[5])); }

// KDL's velocity IK on the same joints and errors (as twists); `make` builds the solver.
template <class Make>
void kdl_velocity_ik(benchmark::State& state, Make&& make) {
  auto& f = fixture();
  const KDL::Chain chain = kdl_chain(f.model, f.arm.root(), f.arm.tip());
  auto solver = make(chain);
  std::vector<KDL::JntArray> qs;
  std::vector<KDL::Twist> ts;
  for (std::size_t i = 0; i < f.arm_q.size(); ++i) {
    qs.push_back(to_kdl(f.arm_q[i]));
    ts.push_back(twist(f.error[i]));
  }
  KDL::JntArray out(chain.getNrOfJoints());
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & 1023;
    solver->CartToJnt(qs[i], ts[i], out);
    benchmark::DoNotOptimize(out);
  }
}

void BM_dls_kdl_wdls(benchmark::State& state) {
  kdl_velocity_ik(state, [](const KDL::Chain& c) {
    auto s = std::make_unique<KDL::ChainIkSolverVel_wdls>(c);
    s->setLambda(0.1);
    s->setEps(1e9);  // damp always, like eq 7.5 (KDL damps only below eps by default)
    return s;
  });
}
BENCHMARK(BM_dls_kdl_wdls)->Name("dls_step/right_arm/kdl_wdls_ref");

void BM_dls_kdl_pinv(benchmark::State& state) {
  kdl_velocity_ik(state, [](const KDL::Chain& c) { return std::make_unique<KDL::ChainIkSolverVel_pinv>(c); });
}
BENCHMARK(BM_dls_kdl_pinv)->Name("dls_step/right_arm/kdl_pinv_ref");

// The whole adaption cycle the robot runs at 100 Hz: FK + Jacobian, orientation goal, eq 7.5,
// the speed clamp and the self-collision check of the command.
void BM_at_cycle(benchmark::State& state) {
  auto& f = fixture();
  SelfCollisionChecker checker(f.model, f.params.model.collision);
  Adaption at(f.arm, "right_arm", checker);
  const Iso3 end = f.arm.fk(f.arm_q[0]);
  at.start(end.translation() + Vec3(0.1, 0.05, 0.05), f.arm_q[0], end);
  std::vector<VecX> robot;
  for (const VecX& q : f.arm_q) {
    VecX r = f.model.zero_state();
    f.arm.insert(q, r);
    robot.push_back(r);
  }
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(at.step(robot[k++ & 1023], f.params.motion.at));
}
BENCHMARK(BM_at_cycle)->Name("at_cycle/right_arm/hs");

// The start of a reach for a goal 8 cm off the BT's end: goal validation, selection, (the fit: the
// speed-limit box, the bounded IK, the fitted path's collision check,) the BT's collision check.
void reach_start(benchmark::State& state, bool fit) {
  auto& f = fixture();
  static const BtDatabase db(f.model, f.params, asset_root() / f.params.motion.bt.directory);
  SelfCollisionChecker checker(f.model, f.params.model.collision);
  MotionParams p = f.params.motion;
  p.bt.fit_to_goal = fit;
  const Vec3 goal = db.all().front().p_final() + Vec3(0.05, -0.04, 0.05);
  Reach reach(db, Side::kRight, checker);
  for (auto _ : state) benchmark::DoNotOptimize(reach.start(0.0, goal, f.model.zero_state(), p));
}
void BM_reach_start_fitted(benchmark::State& state) { reach_start(state, true); }
void BM_reach_start_as_made(benchmark::State& state) { reach_start(state, false); }
BENCHMARK(BM_reach_start_fitted)->Name("reach_start/right_arm/hs_fitted")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_reach_start_as_made)->Name("reach_start/right_arm/as_made_ref")->Unit(benchmark::kMillisecond);

// One target of the reach map: goal validation, BT and AT in the simulated robot at 1 kHz.
void BM_reach_trial(benchmark::State& state) {
  auto& f = fixture();
  static const BtDatabase db(f.model, f.params, asset_root() / f.params.motion.bt.directory);
  SelfCollisionChecker checker(f.model, f.params.model.collision);
  const Vec3 goal = db.all().front().p_final() + Vec3(0.06, -0.05, 0.05);
  for (auto _ : state)
    benchmark::DoNotOptimize(run_reach_trial(f.model, f.params, db, checker, Side::kRight, goal, f.model.zero_state()));
}
BENCHMARK(BM_reach_trial)->Name("reach_trial/right_arm/hs")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hs::bench
