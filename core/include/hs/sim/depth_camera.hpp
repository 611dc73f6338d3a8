// The simulated depth camera (camera 1 of HANDOVER.md §4): an organised point cloud of whatever
// primitives are in view, with stereo depth noise growing with distance squared, random drop-outs
// and drop-outs at depth edges. Each primitive is cast only against the pixels its bounding sphere
// covers, so the cost follows what is in view rather than width x height x primitives.
#pragma once

#include "hs/common/rng.hpp"
#include "hs/common/sensors.hpp"
#include "hs/params/sim.hpp"
#include "hs/sim/raycast.hpp"

#include <vector>

namespace hs {

struct DepthFrameTruth {
  std::vector<SurfaceLabel> labels;  ///< per pixel, what the ray hit (before noise and drop-outs)
  std::vector<float> true_depth;     ///< per pixel, noise-free depth (inf: nothing)
};

class DepthCamera {
 public:
  DepthCamera(const SimCameraParams& params, std::uint64_t seed);

  int width() const { return params_.width; }
  int height() const { return params_.height; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  /// Takes over the noise and drop-out settings (not the geometry).
  void set_noise(const SimCameraParams& p) {
    params_.noise_k = p.noise_k;
    params_.dropout = p.dropout;
    params_.edge_dropout = p.edge_dropout;
  }
  /// Pixel of a point in the optical frame (may lie outside the image); false behind the camera.
  bool project(const Vec3& p, Eigen::Vector2d& pixel) const;

  /// Renders the primitives (in the robot base frame) seen from `camera_pose` (optical frame in the
  /// base frame), and the floor z = 0. `noise_scale` multiplies the depth noise.
  PointCloud render(Seconds stamp, const std::string& frame, const Iso3& camera_pose,
                    const std::vector<RayPrimitive>& primitives, double noise_scale, DepthFrameTruth* truth = nullptr);

 private:
  /// Pixels the primitive (in the optical frame) can cover, and the nearest depth it can have.
  bool image_rect(const RayPrimitive& prim, int& u0, int& u1, int& v0, int& v1, float& nearest) const;

  SimCameraParams params_;
  double fx_, fy_, cx_, cy_;
  std::vector<Eigen::Vector3f> rays_;  ///< (u, v, 1) per pixel
  Rng rng_;
  std::vector<float> gauss_;  ///< table of standard normal deviates (fast, deterministic)
  std::vector<float> depth_;
  std::vector<SurfaceLabel> labels_;
};

}  // namespace hs
