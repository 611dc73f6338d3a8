#include "hs/model/collision.hpp"

#include "hs/common/error.hpp"
#include "hs/model/chain.hpp"

#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <set>

namespace hs {

namespace {

std::shared_ptr<fcl::CollisionGeometryd> make_geometry(const Shape& s, double padding) {
  switch (s.type) {
    case ShapeType::kBox:
      return std::make_shared<fcl::Boxd>(s.size.x() + 2 * padding, s.size.y() + 2 * padding, s.size.z() + 2 * padding);
    case ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x() + padding, s.size.y() + 2 * padding);
    case ShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(s.size.x() + padding);
    case ShapeType::kMesh: {
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> points;
      std::vector<fcl::Triangle> tris;
      for (const auto& v : s.mesh->vertices) points.emplace_back(v.cast<double>());
      for (std::size_t i = 0; i + 2 < s.mesh->indices.size(); i += 3)
        tris.emplace_back(s.mesh->indices[i], s.mesh->indices[i + 1], s.mesh->indices[i + 2]);
      bvh->beginModel();
      bvh->addSubModel(points, tris);
      bvh->endModel();
      return bvh;
    }
  }
  return nullptr;
}

}  // namespace

struct SelfCollisionChecker::Impl {
  struct Element {
    int owner = -1;  ///< link index, or -1 for the attached object
    Iso3 origin = Iso3::Identity();  ///< in the owner's frame
    double radius = 0.0;             ///< bounding sphere incl. padding, around origin
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  struct Pair {
    std::size_t a, b;  ///< element indices
  };

  const RobotModel* model = nullptr;
  CollisionParams params;
  std::vector<Element> elements;
  std::vector<Pair> robot_pairs;   ///< element pairs between checked link pairs
  std::vector<Pair> object_pairs;  ///< element pairs with the attached object
  std::size_t checked_link_pairs = 0;
  std::vector<LinkPair> disabled_zero;
  std::optional<AttachedObject> attached;
  std::size_t first_object_element = 0;

  // scratch
  mutable std::vector<Iso3> link_poses;
  mutable std::vector<Iso3> world;
  mutable std::vector<char> placed;

  std::string owner_name(const Element& e) const {
    return e.owner < 0 ? attached->name : model->links()[static_cast<std::size_t>(e.owner)].name;
  }

  void update(const VecX& q) const {
    model->link_poses(q, link_poses);
    world.resize(elements.size());
    placed.assign(elements.size(), 0);
    for (std::size_t i = 0; i < elements.size(); ++i) {
      const Element& e = elements[i];
      const int link = e.owner >= 0 ? e.owner : attached->link;
      world[i] = link_poses[static_cast<std::size_t>(link)] * e.origin;
    }
  }

  bool spheres_apart(const Pair& p) const {
    const double r = elements[p.a].radius + elements[p.b].radius;
    return (world[p.a].translation() - world[p.b].translation()).squaredNorm() > r * r;
  }

  fcl::CollisionObjectd& placed_object(std::size_t i) const {
    if (!placed[i]) {
      elements[i].object->setTransform(world[i].linear(), world[i].translation());
      elements[i].object->computeAABB();
      placed[i] = 1;
    }
    return *elements[i].object;
  }

  bool collide(const Pair& p) const {
    if (spheres_apart(p)) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    return fcl::collide(&placed_object(p.a), &placed_object(p.b), request, result) > 0;
  }

  template <class F>
  void for_each_pair(F&& f) const {
    for (const auto& p : robot_pairs)
      if (!f(p)) return;
    for (const auto& p : object_pairs)
      if (!f(p)) return;
  }
};

SelfCollisionChecker::SelfCollisionChecker(const RobotModel& model, const CollisionParams& params)
    : impl_(std::make_unique<Impl>()) {
  impl_->model = &model;
  impl_->params = params;
  const auto& links = model.links();
  std::vector<std::vector<std::size_t>> per_link(links.size());
  for (std::size_t l = 0; l < links.size(); ++l) {
    for (const Shape& s : links[l].collisions) {
      Impl::Element e;
      e.owner = static_cast<int>(l);
      e.origin = s.origin;
      e.radius = s.bounding_radius() + params.padding;
      e.object = std::make_unique<fcl::CollisionObjectd>(make_geometry(s, params.padding));
      per_link[l].push_back(impl_->elements.size());
      impl_->elements.push_back(std::move(e));
    }
  }
  impl_->first_object_element = impl_->elements.size();

  std::set<std::pair<int, int>> allowed;
  for (const auto& entry : params.allowed_pairs) {
    const auto colon = entry.find(':');
    if (colon == std::string::npos)
      throw InputError({"model.collision.allowed_pairs"}, "expected \"linkA:linkB\", got '" + entry + "'");
    const int a = model.require_link(entry.substr(0, colon));
    const int b = model.require_link(entry.substr(colon + 1));
    allowed.emplace(std::min(a, b), std::max(a, b));
  }

  // every link below an internal subtree's root (the root too) gets that subtree's number
  std::vector<int> subtree_of(links.size(), -1);
  for (std::size_t k = 0; k < params.internal_subtrees.size(); ++k) {
    std::vector<int> stack{model.require_link(params.internal_subtrees[k])};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      subtree_of[static_cast<std::size_t>(l)] = static_cast<int>(k);
      for (int j : links[static_cast<std::size_t>(l)].child_joints)
        stack.push_back(model.joints()[static_cast<std::size_t>(j)].child_link);
    }
  }

  // candidate pairs, then (optionally) drop those that touch at the zero pose
  impl_->update(model.zero_state());
  for (std::size_t a = 0; a < links.size(); ++a) {
    for (std::size_t b = a + 1; b < links.size(); ++b) {
      if (per_link[a].empty() || per_link[b].empty()) continue;
      if (model.adjacent(static_cast<int>(a), static_cast<int>(b))) continue;
      if (allowed.count({static_cast<int>(a), static_cast<int>(b)})) continue;
      if (subtree_of[a] >= 0 && subtree_of[a] == subtree_of[b]) continue;
      std::vector<Impl::Pair> pairs;
      for (auto ea : per_link[a])
        for (auto eb : per_link[b]) pairs.push_back({ea, eb});
      if (params.allow_colliding_at_zero &&
          std::any_of(pairs.begin(), pairs.end(), [&](const Impl::Pair& p) { return impl_->collide(p); })) {
        impl_->disabled_zero.emplace_back(links[a].name, links[b].name);
        continue;
      }
      ++impl_->checked_link_pairs;
      impl_->robot_pairs.insert(impl_->robot_pairs.end(), pairs.begin(), pairs.end());
    }
  }
}

SelfCollisionChecker::SelfCollisionChecker(SelfCollisionChecker&&) noexcept = default;
SelfCollisionChecker& SelfCollisionChecker::operator=(SelfCollisionChecker&&) noexcept = default;
SelfCollisionChecker::~SelfCollisionChecker() = default;

void SelfCollisionChecker::attach(const AttachedObject& object) {
  detach();
  const auto& links = impl_->model->links();
  HS_ASSERT(object.link >= 0 && object.link < static_cast<int>(links.size()), "attach to an unknown link");
  impl_->attached = object;
  Impl::Element e;
  e.owner = -1;
  e.origin = object.pose_in_link * object.shape.origin;
  e.radius = object.shape.bounding_radius() + impl_->params.padding;
  e.object = std::make_unique<fcl::CollisionObjectd>(make_geometry(object.shape, impl_->params.padding));
  const std::size_t index = impl_->elements.size();
  impl_->elements.push_back(std::move(e));
  for (std::size_t i = 0; i < impl_->first_object_element; ++i) {
    const int owner = impl_->elements[i].owner;
    if (owner == object.link) continue;
    if (std::find(object.allowed_links.begin(), object.allowed_links.end(), owner) != object.allowed_links.end())
      continue;
    impl_->object_pairs.push_back({i, index});
  }
}

void SelfCollisionChecker::detach() {
  impl_->elements.resize(impl_->first_object_element);
  impl_->object_pairs.clear();
  impl_->attached.reset();
}

bool SelfCollisionChecker::has_attached() const { return impl_->attached.has_value(); }

bool SelfCollisionChecker::in_collision(const VecX& q) const {
  impl_->update(q);
  bool hit = false;
  impl_->for_each_pair([&](const Impl::Pair& p) {
    hit = impl_->collide(p);
    return !hit;
  });
  return hit;
}

std::vector<LinkPair> SelfCollisionChecker::colliding_pairs(const VecX& q) const {
  impl_->update(q);
  std::vector<LinkPair> out;
  impl_->for_each_pair([&](const Impl::Pair& p) {
    if (impl_->collide(p)) {
      LinkPair names{impl_->owner_name(impl_->elements[p.a]), impl_->owner_name(impl_->elements[p.b])};
      if (std::find(out.begin(), out.end(), names) == out.end()) out.push_back(names);
    }
    return true;
  });
  return out;
}

double SelfCollisionChecker::min_distance(const VecX& q, LinkPair* closest) const {
  impl_->update(q);
  double best = std::numeric_limits<double>::infinity();
  impl_->for_each_pair([&](const Impl::Pair& p) {
    // lower bound from the bounding spheres: skip pairs that cannot beat the best so far
    const double centre = (impl_->world[p.a].translation() - impl_->world[p.b].translation()).norm();
    if (centre - impl_->elements[p.a].radius - impl_->elements[p.b].radius >= best) return true;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(&impl_->placed_object(p.a), &impl_->placed_object(p.b), request, result);
    const double d = std::max(0.0, result.min_distance);
    if (d < best) {
      best = d;
      if (closest) *closest = {impl_->owner_name(impl_->elements[p.a]), impl_->owner_name(impl_->elements[p.b])};
    }
    return best > 0.0;
  });
  return best;
}

std::size_t SelfCollisionChecker::num_checked_pairs() const { return impl_->checked_link_pairs; }

const std::vector<LinkPair>& SelfCollisionChecker::disabled_at_zero() const { return impl_->disabled_zero; }

Shape cylinder_shape(double radius, double length) {
  Shape s;
  s.type = ShapeType::kCylinder;
  s.size = Vec3(radius, length, 0.0);
  return s;
}

AttachedObject held_object(const RobotModel& model, const FrameNames& frames, const ObjectParams& object, Side side) {
  AttachedObject o;
  o.link = model.require_link(handover_frame(frames, side));
  o.shape = cylinder_shape(object.radius, object.length);
  // the hand: every link below the link the handover frame is mounted on
  const auto& links = model.links();
  const auto& joints = model.joints();
  const int mount = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(o.link)].parent_joint)].parent_link;
  std::vector<int> stack{mount};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    if (l != o.link) o.allowed_links.push_back(l);
    for (int j : links[static_cast<std::size_t>(l)].child_joints) stack.push_back(joints[static_cast<std::size_t>(j)].child_link);
  }
  return o;
}

}  // namespace hs
