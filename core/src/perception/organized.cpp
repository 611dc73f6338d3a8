#include "organized.hpp"

#include "hs/perception/hand_tracker.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace hs::perception {

void crop_organized(const PointCloud& cloud, const V3f& centre, float radius, const SelfFilter& filter,
                    std::vector<CropPoint>& out, int& filtered) {
  out.clear();
  filtered = 0;
  if (cloud.width <= 0 || cloud.height <= 0 ||
      cloud.points.size() != static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height))
    return;
  const Eigen::Isometry3f to_base = cloud.camera_pose.cast<float>();
  const Eigen::Isometry3f to_cam = to_base.inverse();
  const V3f c = to_cam * centre;
  int u0 = 0, u1 = cloud.width - 1, v0 = 0, v1 = cloud.height - 1;
  if (cloud.fx > 0 && c.z() - radius > 0.02f) {
    const float zn = c.z() - radius, zf = c.z() + radius;
    const float fx = static_cast<float>(cloud.fx), fy = static_cast<float>(cloud.fy), cx = static_cast<float>(cloud.cx),
                cy = static_cast<float>(cloud.cy);
    const float xl = c.x() - radius, xh = c.x() + radius, yl = c.y() - radius, yh = c.y() + radius;
    u0 = std::max(u0, static_cast<int>(std::floor(cx + fx * std::min(xl / zn, xl / zf))));
    u1 = std::min(u1, static_cast<int>(std::ceil(cx + fx * std::max(xh / zn, xh / zf))));
    v0 = std::max(v0, static_cast<int>(std::floor(cy + fy * std::min(yl / zn, yl / zf))));
    v1 = std::min(v1, static_cast<int>(std::ceil(cy + fy * std::max(yh / zn, yh / zf))));
  } else if (c.z() + radius <= 0.0f) {
    return;  // entirely behind the camera
  }
  const bool check_filter = filter.touches(centre, radius);
  const float r2 = radius * radius;
  for (int v = v0; v <= v1; ++v) {
    const Eigen::Vector3f* row = cloud.points.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(cloud.width);
    for (int u = u0; u <= u1; ++u) {
      const Eigen::Vector3f& pc = row[u];
      if (!std::isfinite(pc.z())) continue;
      const V3f p = to_base * pc;
      if ((p - centre).squaredNorm() > r2) continue;
      if (check_filter && filter.inside(p)) {
        ++filtered;
        continue;
      }
      out.push_back({p, u, v});
    }
  }
}

bool is_boundary(const V3f& p, const V3f& normal, const V3f* neighbours, int count, float max_gap) {
  if (count < 3) return true;
  // an orthonormal basis of the tangent plane
  const V3f helper = std::abs(normal.x()) < 0.9f ? V3f::UnitX() : V3f::UnitY();
  const V3f a = normal.cross(helper).normalized();
  const V3f b = normal.cross(a);
  float angles[64];
  int n = 0;
  for (int i = 0; i < count && n < 64; ++i) {
    const V3f d = neighbours[i] - p;
    angles[n++] = std::atan2(d.dot(b), d.dot(a));
  }
  std::sort(angles, angles + n);
  float gap = angles[0] + 2.0f * static_cast<float>(kPi) - angles[n - 1];
  for (int i = 1; i < n; ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
  return gap > max_gap;
}

void boundary_organized(const PointCloud& cloud, const std::vector<CropPoint>& points, const HandTrackerParams& params,
                        std::vector<char>& boundary) {
  boundary.assign(points.size(), 0);
  if (points.empty()) return;
  // a local grid over the crop's pixel rectangle: index into `points`
  int u0 = points.front().u, u1 = u0, v0 = points.front().v, v1 = v0;
  for (const auto& cp : points) {
    u0 = std::min(u0, cp.u);
    u1 = std::max(u1, cp.u);
    v0 = std::min(v0, cp.v);
    v1 = std::max(v1, cp.v);
  }
  const int gw = u1 - u0 + 1, gh = v1 - v0 + 1;
  std::vector<int> grid(static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh), -1);
  for (std::size_t i = 0; i < points.size(); ++i)
    grid[static_cast<std::size_t>(points[i].v - v0) * gw + static_cast<std::size_t>(points[i].u - u0)] = static_cast<int>(i);
  const float nr = static_cast<float>(params.neighbour_radius);
  const float nr2 = nr * nr;
  const float max_gap = static_cast<float>(params.boundary_angle);
  const Eigen::Isometry3f to_cam = cloud.camera_pose.cast<float>().inverse();
  V3f neigh[24];
  for (std::size_t i = 0; i < points.size(); ++i) {
    const CropPoint& cp = points[i];
    // pixel step so that the window spans about the neighbourhood radius at this depth
    const float z = std::max(0.05f, (to_cam * cp.p).z());
    const int step = cloud.fx > 0 ? std::clamp(static_cast<int>(std::lround(0.5f * nr * static_cast<float>(cloud.fx) / z)), 1, 4) : 1;
    int count = 0;
    V3f mean = cp.p;
    for (int dv = -2; dv <= 2; ++dv)
      for (int du = -2; du <= 2; ++du) {
        if (du == 0 && dv == 0) continue;
        const int u = cp.u + du * step, v = cp.v + dv * step;
        if (u < u0 || u > u1 || v < v0 || v > v1) continue;
        const int j = grid[static_cast<std::size_t>(v - v0) * gw + static_cast<std::size_t>(u - u0)];
        if (j < 0) continue;
        const V3f& q = points[static_cast<std::size_t>(j)].p;
        if ((q - cp.p).squaredNorm() > nr2) continue;
        neigh[count++] = q;
        mean += q;
      }
    // where a limb leaves the image its end is the image border, not a boundary of the limb
    const int margin = 2 * step;
    if (cp.u < margin || cp.v < margin || cp.u >= cloud.width - margin || cp.v >= cloud.height - margin) continue;
    if (count < 3) {
      boundary[i] = 1;
      continue;
    }
    // normal: smallest principal direction of the neighbourhood
    mean /= static_cast<float>(count + 1);
    Eigen::Matrix3f cov = (cp.p - mean) * (cp.p - mean).transpose();
    for (int k = 0; k < count; ++k) cov += (neigh[k] - mean) * (neigh[k] - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig;
    eig.computeDirect(cov);
    const V3f normal = eig.eigenvectors().col(0);
    boundary[i] = is_boundary(cp.p, normal, neigh, count, max_gap) ? 1 : 0;
  }
}

V3f mean_shift(const std::vector<V3f>& points, const std::vector<char>& use, const V3f& seed, float radius,
               int iterations, int& support) {
  V3f x = seed;
  const float r2 = radius * radius;
  support = 0;
  for (int it = 0; it < iterations; ++it) {
    V3f sum = V3f::Zero();
    int n = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!use[i] || (points[i] - x).squaredNorm() > r2) continue;
      sum += points[i];
      ++n;
    }
    support = n;
    if (n == 0) break;
    const V3f next = sum / static_cast<float>(n);
    const float moved = (next - x).norm();
    x = next;
    if (moved < 5e-4f) break;
  }
  return x;
}

V3f refine_centre(const std::vector<V3f>& points, const V3f& x, float radius, const std::optional<Vec3>& body,
                  float tip_length) {
  if (radius <= 0) return x;
  const float r2 = radius * radius;
  if (body && tip_length > 0) {
    // the hand is the end of the limb: the last tip_length of the points along the direction away
    // from the body
    const V3f d = (x - body->cast<float>()).normalized();
    float far = -1e9f;
    for (const V3f& q : points)
      if ((q - x).squaredNorm() <= r2) far = std::max(far, (q - x).dot(d));
    V3f sum = V3f::Zero();
    int n = 0;
    for (const V3f& q : points) {
      if ((q - x).squaredNorm() > r2 || (q - x).dot(d) < far - tip_length) continue;
      sum += q;
      ++n;
    }
    if (n > 0) return sum / static_cast<float>(n);
  }
  // the centroid of the whole visible hand surface around the boundary-found position: the mean
  // shift alone settles on the fingers, where the boundary points are densest
  V3f sum = V3f::Zero();
  int n = 0;
  for (const V3f& q : points) {
    if ((q - x).squaredNorm() > r2) continue;
    sum += q;
    ++n;
  }
  return n > 0 ? V3f(sum / static_cast<float>(n)) : x;
}

namespace {

class OrganizedStepper final : public TrackStepper {
 public:
  TrackStep step(const PointCloud& cloud, const SelfFilter& filter, const Vec3& seed, const HandTrackerParams& p,
                 const std::optional<Vec3>& body) override {
    TrackStep out;
    const V3f s = seed.cast<float>();
    crop_organized(cloud, s, static_cast<float>(p.crop_radius), filter, crop_, out.filtered_points);
    out.crop_points = static_cast<int>(crop_.size());
    if (crop_.empty()) return out;
    boundary_organized(cloud, crop_, p, boundary_);
    // second crop: only boundary points well inside the first crop
    points_.resize(crop_.size());
    use_.assign(crop_.size(), 0);
    const float inner2 = static_cast<float>(p.inner_radius * p.inner_radius);
    int inner = 0;
    for (std::size_t i = 0; i < crop_.size(); ++i) {
      points_[i] = crop_[i].p;
      const bool in = (crop_[i].p - s).squaredNorm() <= inner2;
      inner += in;
      use_[i] = in && boundary_[i];
    }
    int support = 0;
    const V3f x = mean_shift(points_, use_, s, static_cast<float>(p.mean_shift_radius), p.mean_shift_iterations, support);
    out.boundary_points = support;
    out.position =
        refine_centre(points_, x, static_cast<float>(p.centre_radius), body, static_cast<float>(p.tip_length)).cast<double>();
    out.ok = support >= p.min_points;
    out.crop_points = inner;  // what the hand-likeness share is taken of
    return out;
  }

 private:
  std::vector<CropPoint> crop_;
  std::vector<char> boundary_, use_;
  std::vector<V3f> points_;
};

}  // namespace

}  // namespace hs::perception

namespace hs {
std::unique_ptr<TrackStepper> make_organized_stepper() { return std::make_unique<perception::OrganizedStepper>(); }
}  // namespace hs
