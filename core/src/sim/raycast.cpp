#include "hs/sim/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hs {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
using V3 = Eigen::Vector3f;

// Nearest positive root of a t^2 + 2 b t + c = 0.
inline float nearest_root(float a, float b, float c) {
  const float disc = b * b - a * c;
  if (disc < 0.0f || a <= 0.0f) return kInf;
  const float s = std::sqrt(disc);
  float t = (-b - s) / a;
  if (t > 1e-6f) return t;
  t = (-b + s) / a;
  return t > 1e-6f ? t : kInf;
}

inline float ray_sphere(const V3& o, const V3& d, const V3& c, float r) {
  const V3 oc = o - c;
  return nearest_root(d.dot(d), oc.dot(d), oc.dot(oc) - r * r);
}

// Infinite cylinder around a + s (b - a), then clipped to the segment; caps not included.
inline float ray_tube(const V3& o, const V3& d, const V3& a, const V3& b, float r, float& s_hit) {
  const V3 axis = b - a;
  const float len2 = axis.dot(axis);
  const V3 oa = o - a;
  const float dd = d.dot(axis), od = oa.dot(axis);
  const float qa = len2 * d.dot(d) - dd * dd;
  const float qb = len2 * oa.dot(d) - od * dd;
  const float qc = len2 * oa.dot(oa) - od * od - r * r * len2;
  const float disc = qb * qb - qa * qc;
  if (disc < 0.0f || qa <= 1e-12f) return kInf;
  const float sq = std::sqrt(disc);
  for (float t : {(-qb - sq) / qa, (-qb + sq) / qa}) {
    if (t <= 1e-6f) continue;
    const float s = (od + t * dd) / len2;
    if (s >= 0.0f && s <= 1.0f) {
      s_hit = s;
      return t;
    }
    return kInf;  // the nearer wall hit lies outside the segment; caps decide
  }
  return kInf;
}

inline float ray_disk(const V3& o, const V3& d, const V3& c, const V3& n, float r) {
  const float dn = d.dot(n);
  if (std::abs(dn) < 1e-12f) return kInf;
  const float t = (c - o).dot(n) / dn;
  if (t <= 1e-6f) return kInf;
  return (o + t * d - c).squaredNorm() <= r * r ? t : kInf;
}

}  // namespace

RayPrimitive RayPrimitive::sphere(const Vec3& c, double r, SurfaceLabel l) {
  RayPrimitive p;
  p.type = Type::kSphere;
  p.a = c.cast<float>();
  p.radius = static_cast<float>(r);
  p.label = l;
  return p;
}

RayPrimitive RayPrimitive::capsule(const Vec3& a, const Vec3& b, double r, SurfaceLabel l) {
  RayPrimitive p;
  p.type = Type::kCapsule;
  p.a = a.cast<float>();
  p.b = b.cast<float>();
  if ((p.b - p.a).squaredNorm() < 1e-12f) p.b = p.a + V3(0, 0, 1e-4f);
  p.radius = static_cast<float>(r);
  p.label = l;
  return p;
}

RayPrimitive RayPrimitive::cylinder(const Vec3& a, const Vec3& b, double r, SurfaceLabel l) {
  RayPrimitive p = capsule(a, b, r, l);
  p.type = Type::kCylinder;
  return p;
}

RayPrimitive RayPrimitive::box(const Iso3& pose, const Vec3& half, SurfaceLabel l) {
  RayPrimitive p;
  p.type = Type::kBox;
  p.a = pose.translation().cast<float>();
  p.axes = pose.linear().cast<float>();
  p.half = half.cast<float>();
  p.label = l;
  return p;
}

RayPrimitive RayPrimitive::ellipsoid(const Iso3& pose, const Vec3& radii, SurfaceLabel l) {
  RayPrimitive p = box(pose, radii, l);
  p.type = Type::kEllipsoid;
  return p;
}

RayPrimitive RayPrimitive::transformed(const Eigen::Isometry3f& t) const {
  RayPrimitive p = *this;
  p.a = t * a;
  p.b = t * b;
  p.axes = t.linear() * axes;
  return p;
}

void RayPrimitive::bounds(Eigen::Vector3f& centre, float& r) const {
  switch (type) {
    case Type::kSphere: centre = a; r = radius; return;
    case Type::kCapsule:
    case Type::kCylinder:
      centre = 0.5f * (a + b);
      r = 0.5f * (b - a).norm() + radius;
      return;
    case Type::kBox: centre = a; r = half.norm(); return;
    case Type::kEllipsoid: centre = a; r = half.maxCoeff(); return;
  }
}

void RayPrimitive::box_bounds(V3& centre, Eigen::Matrix3f& box_axes, V3& box_half) const {
  switch (type) {
    case Type::kSphere:
      centre = a;
      box_axes.setIdentity();
      box_half = V3::Constant(radius);
      return;
    case Type::kCapsule:
    case Type::kCylinder: {
      const V3 d = b - a;
      const float len = d.norm();
      const V3 z = d / len;
      const V3 helper = std::abs(z.x()) < 0.9f ? V3::UnitX() : V3::UnitY();
      const V3 x = z.cross(helper).normalized();
      box_axes.col(0) = x;
      box_axes.col(1) = z.cross(x);
      box_axes.col(2) = z;
      centre = 0.5f * (a + b);
      box_half = V3(radius, radius, 0.5f * len + (type == Type::kCapsule ? radius : 0.0f));
      return;
    }
    case Type::kBox:
    case Type::kEllipsoid:
      centre = a;
      box_axes = axes;
      box_half = half;
      return;
  }
}

float RayPrimitive::intersect(const V3& o, const V3& d) const {
  switch (type) {
    case Type::kSphere: return ray_sphere(o, d, a, radius);
    case Type::kCapsule: {
      float s = 0;
      const float t = ray_tube(o, d, a, b, radius, s);
      return std::min({t, ray_sphere(o, d, a, radius), ray_sphere(o, d, b, radius)});
    }
    case Type::kCylinder: {
      float s = 0;
      const V3 n = (b - a).normalized();
      return std::min({ray_tube(o, d, a, b, radius, s), ray_disk(o, d, a, n, radius), ray_disk(o, d, b, n, radius)});
    }
    case Type::kBox: {
      const V3 lo = axes.transpose() * (o - a);
      const V3 ld = axes.transpose() * d;
      float t0 = -kInf, t1 = kInf;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(ld[i]) < 1e-12f) {
          if (std::abs(lo[i]) > half[i]) return kInf;
          continue;
        }
        float ta = (-half[i] - lo[i]) / ld[i], tb = (half[i] - lo[i]) / ld[i];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) return kInf;
      }
      if (t0 > 1e-6f) return t0;
      return t1 > 1e-6f ? t1 : kInf;
    }
    case Type::kEllipsoid: {
      const V3 lo = (axes.transpose() * (o - a)).cwiseQuotient(half);
      const V3 ld = (axes.transpose() * d).cwiseQuotient(half);
      return nearest_root(ld.dot(ld), lo.dot(ld), lo.dot(lo) - 1.0f);
    }
  }
  return kInf;
}

float RayPrimitive::signed_distance(const V3& p) const {
  switch (type) {
    case Type::kSphere: return (p - a).norm() - radius;
    case Type::kCapsule: {
      const V3 ab = b - a;
      const float s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
      return (p - (a + s * ab)).norm() - radius;
    }
    case Type::kCylinder: {
      const V3 ab = b - a;
      const float len = ab.norm();
      const V3 n = ab / len;
      const float s = (p - a).dot(n);
      const float radial = (p - a - s * n).norm() - radius;
      const float axial = std::max(-s, s - len);
      if (radial > 0 && axial > 0) return std::hypot(radial, axial);
      return std::max(radial, axial);
    }
    case Type::kBox: {
      const V3 q = (axes.transpose() * (p - a)).cwiseAbs() - half;
      const V3 outside = q.cwiseMax(0.0f);
      return outside.norm() + std::min(q.maxCoeff(), 0.0f);
    }
    case Type::kEllipsoid: {
      // first-order distance: exact on spheres, close to the surface elsewhere
      const V3 l = axes.transpose() * (p - a);
      const float k0 = l.cwiseQuotient(half).norm();
      const float k1 = l.cwiseQuotient(half.cwiseProduct(half)).norm();
      return k1 > 0 ? k0 * (k0 - 1.0f) / k1 : -half.minCoeff();
    }
  }
  return kInf;
}

}  // namespace hs
