// Small geometric vocabulary shared by every module: Eigen types, poses, angle helpers.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <numbers>

namespace hs {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Iso3 = Eigen::Isometry3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

inline constexpr double kPi = std::numbers::pi;

constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

/// The minimum-jerk share of the way at normalised time u, s(u) = 10u^3 - 15u^4 + 6u^5, and its
/// rate ds/du = 30u^2 (1 - u)^2; u is clamped to [0, 1].
constexpr double min_jerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}
constexpr double min_jerk_rate(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return 30.0 * u * u * (1.0 - u) * (1.0 - u);
}

/// URDF / ROS convention: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Mat3 rpy_to_matrix(double roll, double pitch, double yaw);
/// Inverse of rpy_to_matrix; at pitch = ±pi/2 all rotation about z goes into roll.
Vec3 matrix_to_rpy(const Mat3& r);

/// A pose from a translation and URDF roll-pitch-yaw.
Iso3 make_pose(const Vec3& xyz, const Vec3& rpy = Vec3::Zero());

/// Reflection in the x-z plane of a frame (y -> -y): how left and right arms relate.
inline Mat3 mirror_y() { return Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal(); }
/// The mirror image of a pose: p -> M p, R -> M R M (a proper rotation again).
Iso3 mirror_pose(const Iso3& pose);

/// Angle wrapped to (-pi, pi].
double wrap_angle(double a);

}  // namespace hs
