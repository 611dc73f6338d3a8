// The self-filter (HANDOVER.md §5.4): tells which points lie inside the robot's own links (the
// collision shapes of a configurable list: hands, fingers, forearms) at the current joint state,
// or inside the object the robot carries, so the tracker is never attracted by them.
#pragma once

#include "hs/model/robot_model.hpp"
#include "hs/params/perception.hpp"

#include <optional>
#include <vector>

namespace hs {

class SelfFilter {
 public:
  /// Throws InputError when a configured link is not in the model.
  SelfFilter(const RobotModel& model, const SelfFilterParams& params);

  /// The links' poses in the robot base frame (all links of the model, as RobotModel::link_poses).
  void update(const std::vector<Iso3>& link_poses);
  /// The carried object (centre pose, z along its axis) or nothing.
  void set_object(const std::optional<Iso3>& pose, double radius, double length);
  void set_params(const SelfFilterParams& params);

  /// True when `p` (robot base frame) is inside a filtered shape.
  bool inside(const Eigen::Vector3f& p) const;
  /// True when any filtered shape reaches into the sphere (centre, radius): a cheap pre-test.
  bool touches(const Eigen::Vector3f& centre, float radius) const;
  std::size_t shape_count() const { return shapes_.size(); }

 private:
  struct Part {
    int link = -1;
    Shape shape;  // in the link frame
  };
  struct Placed {
    enum class Kind { kBox, kCylinder, kSphere } kind = Kind::kSphere;
    Eigen::Matrix3f rot_t = Eigen::Matrix3f::Identity();  // world -> shape axes
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    Eigen::Vector3f half = Eigen::Vector3f::Zero();  // box: half sizes; cylinder: (r, r, L/2); sphere: (r, -, -)
    float bound = 0.0f;                              // bounding sphere radius incl. margin
  };
  static Placed place(const Shape& shape, const Iso3& pose, float margin);
  bool inside(const Placed& s, const Eigen::Vector3f& p) const;

  SelfFilterParams params_;
  std::vector<Part> parts_;
  std::vector<Placed> shapes_;
  std::optional<Placed> object_;
};

}  // namespace hs
