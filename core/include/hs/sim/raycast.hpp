// Ray casting against the primitives the simulated world is made of (the person's body, the robot's
// collision shapes, the object, the floor), for the depth camera. Rays start at the camera origin;
// a ray is (u, v, 1) in the camera's optical frame, so the hit parameter is the depth z.
#pragma once

#include "hs/common/math.hpp"

#include <cstdint>
#include <vector>

namespace hs {

/// What a depth pixel shows (ground truth for tests and evaluation).
enum class SurfaceLabel : std::uint8_t {
  kNone, kFloor, kHumanBody, kHumanArm, kHumanHandRight, kHumanHandLeft, kRobot, kObject
};
inline constexpr std::string_view kSurfaceLabelNames[] = {"none",  "floor", "human_body", "human_arm",
                                                          "human_hand_right", "human_hand_left", "robot", "object"};

struct RayPrimitive {
  enum class Type : std::uint8_t { kSphere, kCapsule, kCylinder, kBox, kEllipsoid };
  Type type = Type::kSphere;
  SurfaceLabel label = SurfaceLabel::kNone;
  Eigen::Vector3f a = Eigen::Vector3f::Zero();  ///< sphere/box/ellipsoid centre; capsule/cylinder end
  Eigen::Vector3f b = Eigen::Vector3f::Zero();  ///< capsule/cylinder other end
  float radius = 0.0f;                          ///< sphere, capsule, cylinder
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();  ///< box/ellipsoid: columns = local axes
  Eigen::Vector3f half = Eigen::Vector3f::Zero();      ///< box half sizes, ellipsoid radii

  static RayPrimitive sphere(const Vec3& c, double r, SurfaceLabel l);
  static RayPrimitive capsule(const Vec3& a, const Vec3& b, double r, SurfaceLabel l);
  static RayPrimitive cylinder(const Vec3& a, const Vec3& b, double r, SurfaceLabel l);
  static RayPrimitive box(const Iso3& pose, const Vec3& half, SurfaceLabel l);
  static RayPrimitive ellipsoid(const Iso3& pose, const Vec3& radii, SurfaceLabel l);

  /// The same primitive in another frame (p' = T p).
  RayPrimitive transformed(const Eigen::Isometry3f& t) const;
  /// Centre and radius of a sphere that encloses it.
  void bounds(Eigen::Vector3f& centre, float& r) const;
  /// An oriented box that encloses it: centre, axes (columns) and half sizes.
  void box_bounds(Eigen::Vector3f& centre, Eigen::Matrix3f& axes, Eigen::Vector3f& half) const;
  /// Smallest t > 0 with origin + t * dir on the surface, or +inf.
  float intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir) const;
  /// Distance from a point to the surface (negative inside): for tests of the camera.
  float signed_distance(const Eigen::Vector3f& p) const;
};

}  // namespace hs
