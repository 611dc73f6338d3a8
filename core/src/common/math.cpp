#include "hs/common/math.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

Mat3 rpy_to_matrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 matrix_to_rpy(const Mat3& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  if (std::abs(std::cos(pitch)) > 1e-9) {
    return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
  }
  return {std::atan2(-r(1, 2), r(1, 1)), pitch, 0.0};
}

Iso3 make_pose(const Vec3& xyz, const Vec3& rpy) {
  Iso3 pose = Iso3::Identity();
  pose.linear() = rpy_to_matrix(rpy.x(), rpy.y(), rpy.z());
  pose.translation() = xyz;
  return pose;
}

Iso3 mirror_pose(const Iso3& pose) {
  const Mat3 m = mirror_y();
  Iso3 out = Iso3::Identity();
  out.linear() = m * pose.linear() * m;
  out.translation() = m * pose.translation();
  return out;
}

double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace hs
