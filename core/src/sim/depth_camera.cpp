#include "hs/sim/depth_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hs {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::size_t kGaussTable = 1 << 16;
}  // namespace

DepthCamera::DepthCamera(const SimCameraParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  fx_ = 0.5 * params.width / std::tan(0.5 * params.fov_h);
  fy_ = 0.5 * params.height / std::tan(0.5 * params.fov_v);
  cx_ = 0.5 * (params.width - 1);
  cy_ = 0.5 * (params.height - 1);
  rays_.resize(static_cast<std::size_t>(params.width) * params.height);
  for (int v = 0; v < params.height; ++v)
    for (int u = 0; u < params.width; ++u)
      rays_[static_cast<std::size_t>(v) * params.width + u] =
          Eigen::Vector3f(static_cast<float>((u - cx_) / fx_), static_cast<float>((v - cy_) / fy_), 1.0f);
  Rng table_rng(0x5eed);
  gauss_.resize(kGaussTable);
  for (auto& g : gauss_) g = static_cast<float>(table_rng.normal());
}

bool DepthCamera::project(const Vec3& p, Eigen::Vector2d& pixel) const {
  if (p.z() <= 1e-6) return false;
  pixel = Eigen::Vector2d(fx_ * p.x() / p.z() + cx_, fy_ * p.y() / p.z() + cy_);
  return true;
}

bool DepthCamera::image_rect(const RayPrimitive& prim, int& u0, int& u1, int& v0, int& v1, float& nearest) const {
  // project the enclosing box, clipped to the plane z = near, onto the image
  Eigen::Vector3f c, half;
  Eigen::Matrix3f axes;
  prim.box_bounds(c, axes, half);
  const float near = static_cast<float>(params_.min_range), far = static_cast<float>(params_.max_range);
  Eigen::Vector3f corner[8];
  for (int k = 0; k < 8; ++k) {
    corner[k] = c + axes.col(0) * ((k & 1) ? half.x() : -half.x()) + axes.col(1) * ((k & 2) ? half.y() : -half.y()) +
                axes.col(2) * ((k & 4) ? half.z() : -half.z());
  }
  float zmin = corner[0].z(), zmax = corner[0].z();
  for (const auto& p : corner) {
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  if (zmax < near || zmin > far) return false;
  nearest = std::max(zmin, near);
  float xl = std::numeric_limits<float>::infinity(), xh = -xl, yl = xl, yh = -xl;
  const auto add = [&](const Eigen::Vector3f& p) {
    xl = std::min(xl, p.x() / p.z());
    xh = std::max(xh, p.x() / p.z());
    yl = std::min(yl, p.y() / p.z());
    yh = std::max(yh, p.y() / p.z());
  };
  for (const auto& p : corner)
    if (p.z() >= near) add(p);
  static constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                        {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& e : kEdges) {
    const Eigen::Vector3f& p = corner[e[0]];
    const Eigen::Vector3f& q = corner[e[1]];
    if ((p.z() < near) != (q.z() < near)) add(p + (q - p) * ((near - p.z()) / (q.z() - p.z())));
  }
  u0 = std::max(0, static_cast<int>(std::floor(cx_ + fx_ * xl)));
  u1 = std::min(params_.width - 1, static_cast<int>(std::ceil(cx_ + fx_ * xh)));
  v0 = std::max(0, static_cast<int>(std::floor(cy_ + fy_ * yl)));
  v1 = std::min(params_.height - 1, static_cast<int>(std::ceil(cy_ + fy_ * yh)));
  return u0 <= u1 && v0 <= v1;
}

PointCloud DepthCamera::render(Seconds stamp, const std::string& frame, const Iso3& camera_pose,
                               const std::vector<RayPrimitive>& primitives, double noise_scale,
                               DepthFrameTruth* truth) {
  const int w = params_.width, h = params_.height;
  const std::size_t n = rays_.size();
  depth_.assign(n, kInf);
  labels_.assign(n, SurfaceLabel::kNone);
  const Eigen::Isometry3f to_cam = camera_pose.inverse().cast<float>();
  const Eigen::Vector3f origin = Eigen::Vector3f::Zero();

  // floor z = 0 in the base frame: n . p = d in the camera frame
  {
    const Eigen::Vector3f up = to_cam.linear() * Eigen::Vector3f::UnitZ();
    const float d = up.dot(to_cam.translation());  // n.p for the base origin, which lies on the floor
    for (std::size_t i = 0; i < n; ++i) {
      const float dn = up.dot(rays_[i]);
      if (dn < -1e-6f) {
        const float t = d / dn;
        if (t > 0.0f) {
          depth_[i] = t;
          labels_[i] = SurfaceLabel::kFloor;
        }
      }
    }
  }

  const float near = static_cast<float>(params_.min_range), far = static_cast<float>(params_.max_range);
  for (const RayPrimitive& world_prim : primitives) {
    const RayPrimitive prim = world_prim.transformed(to_cam);
    if (prim.signed_distance(origin) <= 0.0f) continue;  // the camera sits inside it (its own housing)
    int u0, u1, v0, v1;
    float nearest = 0.0f;
    if (!image_rect(prim, u0, u1, v0, v1, nearest)) continue;
    for (int v = v0; v <= v1; ++v) {
      const std::size_t row = static_cast<std::size_t>(v) * w;
      for (int u = u0; u <= u1; ++u) {
        const std::size_t i = row + static_cast<std::size_t>(u);
        if (nearest >= depth_[i]) continue;  // cannot be in front of what is already there
        const float t = prim.intersect(origin, rays_[i]);
        if (t < depth_[i] && t >= near) {
          depth_[i] = t;
          labels_[i] = prim.label;
        }
      }
    }
  }

  if (truth) {
    truth->labels = labels_;
    truth->true_depth = depth_;
  }

  // noise, drop-outs, range
  PointCloud cloud;
  cloud.stamp = stamp;
  cloud.frame = frame;
  cloud.width = w;
  cloud.height = h;
  cloud.camera_pose = camera_pose;
  cloud.fx = fx_;
  cloud.fy = fy_;
  cloud.cx = cx_;
  cloud.cy = cy_;
  cloud.points.assign(n, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const float k = static_cast<float>(params_.noise_k * noise_scale);
  const float jump = static_cast<float>(params_.edge_jump);
  // one 64-bit draw per pixel: bits 0-23 random drop-out, 24-39 noise, 40-63 edge drop-out
  const auto p_drop = static_cast<std::uint64_t>(params_.dropout * 16777216.0);
  const auto p_edge = static_cast<std::uint64_t>(params_.edge_dropout * 16777216.0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + static_cast<std::size_t>(u);
      const float z = depth_[i];
      if (!(z >= near && z <= far)) continue;
      const std::uint64_t bits = rng_.next();
      if ((bits & 0xffffffu) < p_drop) continue;
      bool edge = false;
      if (u > 0) edge |= !(std::abs(depth_[i - 1] - z) <= jump);
      if (u + 1 < w) edge |= !(std::abs(depth_[i + 1] - z) <= jump);
      if (v > 0) edge |= !(std::abs(depth_[i - static_cast<std::size_t>(w)] - z) <= jump);
      if (v + 1 < h) edge |= !(std::abs(depth_[i + static_cast<std::size_t>(w)] - z) <= jump);
      if (edge && (bits >> 40) < p_edge) continue;
      const float noisy = z + k * z * z * gauss_[(bits >> 24) & (kGaussTable - 1)];
      if (noisy <= 0.0f) continue;
      cloud.points[i] = rays_[i] * noisy;
    }
  }
  return cloud;
}

}  // namespace hs
