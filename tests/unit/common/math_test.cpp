#include "hs/common/math.hpp"

#include <gtest/gtest.h>

namespace hs {
namespace {

TEST(Math, RpyRoundTrip) {
  for (double r : {-2.0, -0.3, 0.0, 0.7, 2.5})
    for (double p : {-1.2, 0.0, 0.4, 1.5})
      for (double y : {-3.0, 0.0, 1.1}) {
        const Vec3 rpy = matrix_to_rpy(rpy_to_matrix(r, p, y));
        EXPECT_TRUE(rpy_to_matrix(rpy.x(), rpy.y(), rpy.z()).isApprox(rpy_to_matrix(r, p, y), 1e-12));
      }
}

TEST(Math, RpyFollowsUrdfConvention) {
  // URDF: fixed-axis roll about x, then pitch about y, then yaw about z
  const Mat3 r = rpy_to_matrix(0.0, 0.0, kPi / 2);
  EXPECT_TRUE((r * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  const Mat3 p = rpy_to_matrix(0.0, kPi / 2, 0.0);
  EXPECT_TRUE((p * Vec3::UnitX()).isApprox(-Vec3::UnitZ(), 1e-12));
}

TEST(Math, MirrorPoseIsProperAndInvolutive) {
  const Iso3 pose = make_pose(Vec3(0.3, -0.2, 0.5), Vec3(0.4, -0.7, 1.2));
  const Iso3 m = mirror_pose(pose);
  EXPECT_NEAR(m.linear().determinant(), 1.0, 1e-12);
  EXPECT_NEAR(m.translation().y(), 0.2, 1e-12);
  EXPECT_TRUE(mirror_pose(m).isApprox(pose, 1e-12));
}

TEST(Math, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.25), 0.25, 1e-12);
}

}  // namespace
}  // namespace hs
