// Shared pieces of the tracking step on organised clouds: crop by projecting the crop sphere into the
// image, normals and the angle-based boundary test from pixel-window neighbours, and the mean shift
// of eq 8.1 (also used by the PCL stepper).
#pragma once

#include "hs/common/sensors.hpp"
#include "hs/params/perception.hpp"
#include "hs/perception/self_filter.hpp"

#include <optional>
#include <vector>

namespace hs::perception {

using V3f = Eigen::Vector3f;

/// Points of a cloud in the robot base frame, with their pixel.
struct CropPoint {
  V3f p;      ///< base frame
  int u, v;   ///< pixel
};

/// Points within `radius` of `centre` (base frame), minus those the self-filter removes. Uses the
/// camera intrinsics to visit only the pixels the sphere can cover.
void crop_organized(const PointCloud& cloud, const V3f& centre, float radius, const SelfFilter& filter,
                    std::vector<CropPoint>& out, int& filtered);

/// Boundary flags of `points` (angle criterion on the tangent-plane projections of their
/// pixel-window neighbours within `neighbour_radius`; neighbours are only points of the set).
void boundary_organized(const PointCloud& cloud, const std::vector<CropPoint>& points, const HandTrackerParams& params,
                        std::vector<char>& boundary);

/// The angular-gap test for one point with normal n and its neighbours (all base frame).
bool is_boundary(const V3f& p, const V3f& normal, const V3f* neighbours, int count, float max_gap);

/// Mean shift (eq 8.1) over `points` flagged in `use`, from `seed`; returns the position and the
/// number of points within `radius` of it.
V3f mean_shift(const std::vector<V3f>& points, const std::vector<char>& use, const V3f& seed, float radius,
               int iterations, int& support);

/// The hand centre from the mean-shift result `x`: with a `body` point, the centroid of the limb's
/// last `tip_length` pointing away from it (points within `radius` of x); otherwise the centroid of
/// all points within `radius` (radius <= 0: x itself).
V3f refine_centre(const std::vector<V3f>& points, const V3f& x, float radius, const std::optional<Vec3>& body,
                  float tip_length);

}  // namespace hs::perception
