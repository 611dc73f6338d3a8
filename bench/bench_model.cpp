// Robot model: FK and Jacobian of the arm chain against KDL's solvers, self-collision queries
// against FCL's dynamic AABB tree broadphase, on the Floka model.
#include "harness.hpp"

#include "hs/model/chain.hpp"
#include "hs/model/collision.hpp"
#include "hs/model/kdl_reference.hpp"
#include "hs/params/params.hpp"

#include <benchmark/benchmark.h>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <random>

namespace hs::bench {
namespace {

struct Fixture {
  Params params;
  RobotModel model = RobotModel::load_file(asset_root() / params.model.urdf);
  KinematicChain arm = model.chain(params.model.frames.torso_upper, params.model.frames.handover_right);
  std::vector<VecX> arm_q;    // random arm configurations within limits
  std::vector<VecX> robot_q;  // the same, as whole-robot joint vectors

  Fixture() {
    std::mt19937 rng(7);
    for (int k = 0; k < 1024; ++k) {
      VecX q(arm.dof());
      for (int i = 0; i < arm.dof(); ++i)
        q[i] = std::uniform_real_distribution<double>(arm.lower()[i], arm.upper()[i])(rng);
      arm_q.push_back(q);
      VecX full = model.zero_state();
      arm.insert(q, full);
      robot_q.push_back(full);
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_fk_hs(benchmark::State& state) {
  auto& f = fixture();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.arm.fk(f.arm_q[k++ & 1023]));
  }
}
BENCHMARK(BM_fk_hs)->Name("fk/right_arm/hs");

void BM_fk_kdl(benchmark::State& state) {
  auto& f = fixture();
  const KDL::Chain chain = kdl_chain(f.model, f.arm.root(), f.arm.tip());
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::vector<KDL::JntArray> qs;
  for (const auto& q : f.arm_q) qs.push_back(to_kdl(q));
  KDL::Frame out;
  std::size_t k = 0;
  for (auto _ : state) {
    fk.JntToCart(qs[k++ & 1023], out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_fk_kdl)->Name("fk/right_arm/kdl_ref");

void BM_fk_jac_hs(benchmark::State& state) {
  auto& f = fixture();
  Iso3 tip;
  Mat6X jac(6, f.arm.dof());
  std::size_t k = 0;
  for (auto _ : state) {
    f.arm.fk_jacobian(f.arm_q[k++ & 1023], tip, jac);
    benchmark::DoNotOptimize(jac.data());
  }
}
BENCHMARK(BM_fk_jac_hs)->Name("fk_jacobian/right_arm/hs");

void BM_fk_jac_kdl(benchmark::State& state) {
  auto& f = fixture();
  const KDL::Chain chain = kdl_chain(f.model, f.arm.root(), f.arm.tip());
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);
  std::vector<KDL::JntArray> qs;
  for (const auto& q : f.arm_q) qs.push_back(to_kdl(q));
  KDL::Frame out;
  KDL::Jacobian jac(chain.getNrOfJoints());
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& q = qs[k++ & 1023];
    fk.JntToCart(q, out);
    jac_solver.JntToJac(q, jac);
    benchmark::DoNotOptimize(jac.data.data());
  }
}
BENCHMARK(BM_fk_jac_kdl)->Name("fk_jacobian/right_arm/kdl_ref");

void BM_collision_hs(benchmark::State& state) {
  auto& f = fixture();
  SelfCollisionChecker checker(f.model, f.params.model.collision);
  std::size_t k = 0, hits = 0;
  for (auto _ : state) hits += checker.in_collision(f.robot_q[k++ & 1023]);
  state.counters["collision_share"] = static_cast<double>(hits) / static_cast<double>(k);
}
BENCHMARK(BM_collision_hs)->Name("self_collision/random_arm_pose/hs");

// The usual FCL way: every collision element in a dynamic AABB tree, updated per query, with a
// callback that skips adjacent links and stops at the first contact.
void BM_collision_fcl(benchmark::State& state) {
  auto& f = fixture();
  const double pad = f.params.model.collision.padding;
  struct Element {
    int link;
    Iso3 origin;
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  std::vector<Element> elements;
  for (std::size_t l = 0; l < f.model.links().size(); ++l) {
    for (const Shape& s : f.model.links()[l].collisions) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      if (s.type == ShapeType::kBox) g = std::make_shared<fcl::Boxd>(s.size + Vec3::Constant(2 * pad));
      else if (s.type == ShapeType::kCylinder) g = std::make_shared<fcl::Cylinderd>(s.size.x() + pad, s.size.y() + 2 * pad);
      else if (s.type == ShapeType::kSphere) g = std::make_shared<fcl::Sphered>(s.size.x() + pad);
      else continue;
      elements.push_back({static_cast<int>(l), s.origin, std::make_unique<fcl::CollisionObjectd>(g)});
    }
  }
  fcl::DynamicAABBTreeCollisionManagerd manager;
  for (auto& e : elements) {
    e.object->setUserData(&e);
    manager.registerObject(e.object.get());
  }
  manager.setup();
  struct Data {
    const RobotModel* model;
    bool hit = false;
  } data{&f.model};
  std::vector<Iso3> poses;
  std::size_t k = 0, hits = 0;
  for (auto _ : state) {
    f.model.link_poses(f.robot_q[k++ & 1023], poses);
    for (auto& e : elements) {
      const Iso3 w = poses[static_cast<std::size_t>(e.link)] * e.origin;
      e.object->setTransform(w.linear(), w.translation());
      e.object->computeAABB();
    }
    manager.update();
    data.hit = false;
    manager.collide(&data, [](fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* user) {
      auto* d = static_cast<Data*>(user);
      const auto* ea = static_cast<const Element*>(a->getUserData());
      const auto* eb = static_cast<const Element*>(b->getUserData());
      if (d->model->adjacent(ea->link, eb->link)) return false;
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      if (fcl::collide(a, b, req, res) > 0) d->hit = true;
      return d->hit;  // true stops the traversal
    });
    hits += data.hit;
  }
  state.counters["collision_share"] = static_cast<double>(hits) / static_cast<double>(k);
}
BENCHMARK(BM_collision_fcl)->Name("self_collision/random_arm_pose/fcl_broadphase_ref");

void BM_min_distance_hs(benchmark::State& state) {
  auto& f = fixture();
  SelfCollisionChecker checker(f.model, f.params.model.collision);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker.min_distance(f.robot_q[k++ & 1023]));
}
BENCHMARK(BM_min_distance_hs)->Name("self_distance/random_arm_pose/hs");

void BM_link_poses(benchmark::State& state) {
  auto& f = fixture();
  std::vector<Iso3> poses;
  std::size_t k = 0;
  for (auto _ : state) {
    f.model.link_poses(f.robot_q[k++ & 1023], poses);
    benchmark::DoNotOptimize(poses.data());
  }
}
BENCHMARK(BM_link_poses)->Name("link_poses/whole_robot/hs");

}  // namespace
}  // namespace hs::bench
