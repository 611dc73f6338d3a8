// Self-collision checking with FCL on the URDF collision geometry. Link pairs that are adjacent
// (see RobotModel::adjacent), listed as allowed, or (optionally) already touching at the zero pose
// are never checked; every other pair is, after a bounding-sphere pre-test. An attached object (the
// carried bottle) can be added to a link, with the links it may touch (the fingers holding it).
//
// Not thread-safe: a checker keeps per-query scratch state. Use one per thread.
#pragma once

#include "hs/common/types.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/model.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace hs {

struct AttachedObject {
  std::string name = "object";
  int link = -1;                        ///< link it moves with
  Iso3 pose_in_link = Iso3::Identity();  ///< shape origin in that link's frame
  Shape shape;                           ///< box, cylinder (along z), sphere or mesh
  std::vector<int> allowed_links;        ///< links it may touch (besides `link`)
};

using LinkPair = std::pair<std::string, std::string>;

class SelfCollisionChecker {
 public:
  SelfCollisionChecker(const RobotModel& model, const CollisionParams& params);
  SelfCollisionChecker(SelfCollisionChecker&&) noexcept;
  SelfCollisionChecker& operator=(SelfCollisionChecker&&) noexcept;
  ~SelfCollisionChecker();

  void attach(const AttachedObject& object);
  void detach();
  bool has_attached() const;

  /// True as soon as one checked pair collides.
  bool in_collision(const VecX& q) const;
  /// Every colliding checked pair (for reports).
  std::vector<LinkPair> colliding_pairs(const VecX& q) const;
  /// Smallest distance between checked pairs (0 when colliding); the closest pair in `closest`.
  double min_distance(const VecX& q, LinkPair* closest = nullptr) const;

  std::size_t num_checked_pairs() const;
  /// Pairs left out because they already touch at the zero pose.
  const std::vector<LinkPair>& disabled_at_zero() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// An object shape for `attach`: a cylinder of the object's size along the frame's z axis.
Shape cylinder_shape(double radius, double length);

/// The handed-over object as the robot carries it: a cylinder centred on that side's handover
/// frame (axis along its z), allowed to touch every link of the hand it sits in.
AttachedObject held_object(const RobotModel& model, const FrameNames& frames, const ObjectParams& object, Side side);

}  // namespace hs
