#include "hs/perception/self_filter.hpp"

#include "hs/common/error.hpp"

namespace hs {

SelfFilter::SelfFilter(const RobotModel& model, const SelfFilterParams& params) : params_(params) {
  for (const auto& name : params.links) {
    const auto link = model.link_index(name);
    if (!link) throw InputError({"perception.self_filter.links"}, "robot model has no link '" + name + "'");
    for (const Shape& s : model.links()[static_cast<std::size_t>(*link)].collisions) parts_.push_back({*link, s});
  }
}

void SelfFilter::set_params(const SelfFilterParams& params) {
  // the link list is fixed at construction; margins and the object switch are live
  params_.margin = params.margin;
  params_.filter_object = params.filter_object;
  params_.object_margin = params.object_margin;
}

SelfFilter::Placed SelfFilter::place(const Shape& s, const Iso3& pose, float margin) {
  Placed p;
  p.rot_t = pose.linear().transpose().cast<float>();
  p.centre = pose.translation().cast<float>();
  switch (s.type) {
    case ShapeType::kBox:
      p.kind = Placed::Kind::kBox;
      p.half = (0.5 * s.size).cast<float>() + Eigen::Vector3f::Constant(margin);
      break;
    case ShapeType::kCylinder:
      p.kind = Placed::Kind::kCylinder;
      p.half = Eigen::Vector3f(static_cast<float>(s.size.x()) + margin, static_cast<float>(s.size.x()) + margin,
                               static_cast<float>(0.5 * s.size.y()) + margin);
      break;
    case ShapeType::kSphere:
      p.kind = Placed::Kind::kSphere;
      p.half = Eigen::Vector3f::Constant(static_cast<float>(s.size.x()) + margin);
      break;
    case ShapeType::kMesh: {
      // the mesh's bounding box
      p.kind = Placed::Kind::kBox;
      const Eigen::AlignedBox3f b = s.mesh ? s.mesh->bounds : Eigen::AlignedBox3f(Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero());
      p.centre = (pose * b.center().cast<double>()).cast<float>();
      p.half = 0.5f * b.sizes() + Eigen::Vector3f::Constant(margin);
      break;
    }
  }
  p.bound = p.kind == Placed::Kind::kSphere ? p.half.x() : p.half.norm();
  return p;
}

void SelfFilter::update(const std::vector<Iso3>& link_poses) {
  shapes_.clear();
  const float m = static_cast<float>(params_.margin);
  for (const Part& part : parts_) {
    const Iso3 pose = link_poses[static_cast<std::size_t>(part.link)] * part.shape.origin;
    shapes_.push_back(place(part.shape, pose, m));
  }
}

void SelfFilter::set_object(const std::optional<Iso3>& pose, double radius, double length) {
  if (!pose || !params_.filter_object) {
    object_.reset();
    return;
  }
  Shape s;
  s.type = ShapeType::kCylinder;
  s.size = Vec3(radius, length, 0);
  object_ = place(s, *pose, static_cast<float>(params_.object_margin));
}

bool SelfFilter::inside(const Placed& s, const Eigen::Vector3f& p) const {
  const Eigen::Vector3f d = p - s.centre;
  if (d.squaredNorm() > s.bound * s.bound) return false;
  switch (s.kind) {
    case Placed::Kind::kSphere: return true;  // within the bound = within the sphere
    case Placed::Kind::kBox: {
      const Eigen::Vector3f l = (s.rot_t * d).cwiseAbs();
      return l.x() <= s.half.x() && l.y() <= s.half.y() && l.z() <= s.half.z();
    }
    case Placed::Kind::kCylinder: {
      const Eigen::Vector3f l = s.rot_t * d;
      return std::abs(l.z()) <= s.half.z() && l.x() * l.x() + l.y() * l.y() <= s.half.x() * s.half.x();
    }
  }
  return false;
}

bool SelfFilter::inside(const Eigen::Vector3f& p) const {
  for (const Placed& s : shapes_)
    if (inside(s, p)) return true;
  return object_ && inside(*object_, p);
}

bool SelfFilter::touches(const Eigen::Vector3f& centre, float radius) const {
  const auto near = [&](const Placed& s) {
    const float r = s.bound + radius;
    return (s.centre - centre).squaredNorm() <= r * r;
  };
  for (const Placed& s : shapes_)
    if (near(s)) return true;
  return object_ && near(*object_);
}

}  // namespace hs
