#include "model_fixture.hpp"

#include "hs/common/error.hpp"
#include "hs/model/kdl_reference.hpp"

#include <gtest/gtest.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <random>

namespace hs {
namespace {

using test::floka;

// The right arm's geometry, written out from HANDOVER.md §4 for hand computation.
const Vec3 kShoulder(0.0, -0.18465, 0.2337);
const Vec3 kJ2FromJ1(0.0, -0.03175, -0.27857);
const Vec3 kJ3FromJ2(0.00502, 0.0, 0.0);
const Vec3 kWristFromJ3(0.0, 0.0, -0.27747);
const Vec3 kHandoverFromMount(-0.04, 0.02, -0.13);
const Mat3 kHandoverRot = rpy_to_matrix(-kPi / 2, kPi / 2, 0.0);

Mat3 rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 rot_x(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }

KinematicChain right_arm() { return floka().chain("torso_upper", "handover_frame_right"); }
KinematicChain left_arm() { return floka().chain("torso_upper", "handover_frame_left"); }

VecX arm_q(double j0, double j1, double j2, double j3, double j4, double j5, double j6) {
  VecX q(7);
  q << j0, j1, j2, j3, j4, j5, j6;
  return q;
}

void expect_pose(const Iso3& got, const Vec3& p, const Mat3& r) {
  EXPECT_LT((got.translation() - p).norm(), 1e-9) << got.translation().transpose() << " vs " << p.transpose();
  EXPECT_LT((got.linear() - r).norm(), 1e-9);
}

TEST(KinematicChain, RightArmChainHasSevenJoints) {
  const KinematicChain c = right_arm();
  ASSERT_EQ(c.dof(), 7);
  EXPECT_EQ(c.variable_names().front(), "right_arm_j0");
  EXPECT_EQ(c.variable_names().back(), "right_arm_j6");
  EXPECT_NEAR(c.upper()[3], deg_to_rad(132.8), 1e-9);
}

TEST(KinematicChain, ForwardKinematicsMatchesHandComputedPoses) {
  const KinematicChain c = right_arm();
  // zero pose: the arm hangs straight down
  const Vec3 below_shoulder = kJ2FromJ1 + kJ3FromJ2 + kWristFromJ3 + kHandoverFromMount;
  expect_pose(c.fk(arm_q(0, 0, 0, 0, 0, 0, 0)), kShoulder + below_shoulder, kHandoverRot);
  // shoulder flexion 90 deg (axis -y): the arm points forward
  expect_pose(c.fk(arm_q(kPi / 2, 0, 0, 0, 0, 0, 0)), kShoulder + rot_y(-kPi / 2) * below_shoulder,
              rot_y(-kPi / 2) * kHandoverRot);
  // abduction 90 deg (axis -x): the arm points to the robot's right
  expect_pose(c.fk(arm_q(0, kPi / 2, 0, 0, 0, 0, 0)), kShoulder + rot_x(-kPi / 2) * below_shoulder,
              rot_x(-kPi / 2) * kHandoverRot);
  // elbow 90 deg: forearm forward, upper arm down
  const Vec3 elbow = kShoulder + kJ2FromJ1 + kJ3FromJ2;
  expect_pose(c.fk(arm_q(0, 0, 0, kPi / 2, 0, 0, 0)), elbow + rot_y(-kPi / 2) * (kWristFromJ3 + kHandoverFromMount),
              rot_y(-kPi / 2) * kHandoverRot);
  // elbow 90 deg and forearm rotation 90 deg (axis -z): the handover frame is level with the torso
  const Mat3 rz = Eigen::AngleAxisd(-kPi / 2, Vec3::UnitZ()).toRotationMatrix();
  expect_pose(c.fk(arm_q(0, 0, 0, kPi / 2, kPi / 2, 0, 0)),
              elbow + rot_y(-kPi / 2) * (kWristFromJ3 + rz * kHandoverFromMount), rot_y(-kPi / 2) * rz * kHandoverRot);
}

TEST(KinematicChain, MatchesKdlOnRandomConfigurations) {
  const KinematicChain c = right_arm();
  const KDL::Chain kdl = kdl_chain(floka(), c.root(), c.tip());
  KDL::ChainFkSolverPos_recursive fk(kdl);
  KDL::ChainJntToJacSolver jac_solver(kdl);
  std::mt19937 rng(1);
  for (int k = 0; k < 200; ++k) {
    VecX q(7);
    for (int i = 0; i < 7; ++i) q[i] = std::uniform_real_distribution<double>(c.lower()[i], c.upper()[i])(rng);
    KDL::Frame f;
    fk.JntToCart(to_kdl(q), f);
    KDL::Jacobian jk(7);
    jac_solver.JntToJac(to_kdl(q), jk);
    Iso3 tip;
    Mat6X jac;
    c.fk_jacobian(q, tip, jac);
    EXPECT_TRUE(tip.isApprox(from_kdl(f), 1e-12));
    EXPECT_TRUE(c.fk(q).isApprox(tip, 1e-12));
    EXPECT_LT((jac - jk.data).norm(), 1e-12);
  }
}

TEST(KinematicChain, JacobianMatchesFiniteDifferences) {
  for (const KinematicChain& c : {right_arm(), left_arm(), floka().chain("base_link", "handover_frame_right")}) {
    std::mt19937 rng(2);
    for (int k = 0; k < 50; ++k) {
      VecX q(c.dof());
      for (int i = 0; i < c.dof(); ++i) q[i] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
      Iso3 tip;
      Mat6X jac;
      c.fk_jacobian(q, tip, jac);
      const double h = 1e-6;
      for (int i = 0; i < c.dof(); ++i) {
        VecX qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const Iso3 tp = c.fk(qp), tm = c.fk(qm);
        const Vec3 dv = (tp.translation() - tm.translation()) / (2 * h);
        const Eigen::AngleAxisd dr(tp.linear() * tm.linear().transpose());
        const Vec3 dw = dr.axis() * dr.angle() / (2 * h);
        EXPECT_LT((dv - jac.block<3, 1>(0, i)).norm(), 1e-6) << c.tip() << " joint " << i;
        EXPECT_LT((dw - jac.block<3, 1>(3, i)).norm(), 1e-6) << c.tip() << " joint " << i;
      }
    }
  }
}

TEST(KinematicChain, MimicJointsContributeToTheirMastersColumn) {
  // base -> torso_upper crosses the lift, torso yaw, torso_j1 and its mimic torso_j2
  const KinematicChain c = floka().chain("base_link", "torso_upper");
  ASSERT_EQ(c.dof(), 3);
  VecX q(3);
  q << 0.3, 0.2, 0.25;
  const Iso3 tip = c.fk(q);
  EXPECT_NEAR(std::acos(tip.linear()(2, 2)), 0.5, 1e-12);  // j1 + j2 pitch
  Iso3 t;
  Mat6X jac;
  c.fk_jacobian(q, t, jac);
  EXPECT_NEAR(jac(4, 2), 2.0 * std::cos(0.2), 1e-12);  // pitch rate about the yawed y axis, twice
  EXPECT_NEAR(jac(3, 2), -2.0 * std::sin(0.2), 1e-12);
}

TEST(KinematicChain, ExtractInsertAndLimits) {
  const RobotModel& m = floka();
  const KinematicChain c = right_arm();
  VecX robot = m.zero_state();
  VecX q = arm_q(0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7);
  c.insert(q, robot);
  EXPECT_EQ(robot[*m.variable_index("right_arm_j3")], 0.4);
  EXPECT_EQ(c.extract(robot), q);
  EXPECT_TRUE(c.within_limits(q));
  q[5] = 2.0;  // wrist beyond 58.83 deg
  EXPECT_FALSE(c.within_limits(q));
}

TEST(ChainMirror, FlokaArmsAreMirrorImagesWithEqualJointValues) {
  const KinematicChain r = right_arm(), l = left_arm();
  const ChainMirror mirror(r, l);
  EXPECT_EQ(mirror.signs(), VecX::Ones(7));
  std::mt19937 rng(3);
  for (int k = 0; k < 100; ++k) {
    VecX q(7);
    for (int i = 0; i < 7; ++i) q[i] = std::uniform_real_distribution<double>(r.lower()[i], r.upper()[i])(rng);
    const Iso3 mirrored = mirror_pose(r.fk(q));
    const Iso3 left = l.fk(mirror.map(q));
    EXPECT_LT((mirrored.translation() - left.translation()).norm(), 1e-12);
    EXPECT_LT((mirrored.linear() - left.linear()).norm(), 1e-12);
  }
  EXPECT_EQ(l.lower(), r.lower());
  EXPECT_EQ(l.upper(), r.upper());
}

TEST(ChainMirror, FlippedAxisGivesANegativeSign) {
  std::string xml = test::read_text(test::floka_urdf());
  const std::string j1 = "<joint name=\"left_arm_j1\" type=\"revolute\">";
  const auto at = xml.find(j1);
  ASSERT_NE(at, std::string::npos);
  const auto axis = xml.find("<axis xyz=\"1 0 0\"/>", at);
  xml.replace(axis, std::string("<axis xyz=\"1 0 0\"/>").size(), "<axis xyz=\"-1 0 0\"/>");
  const RobotModel m = RobotModel::load_string(xml, "flipped.urdf", test::floka_urdf().parent_path());
  const KinematicChain r = m.chain("torso_upper", "handover_frame_right");
  const KinematicChain l = m.chain("torso_upper", "handover_frame_left");
  const ChainMirror mirror(r, l);
  EXPECT_EQ(mirror.signs()[1], -1.0);
  const VecX q = arm_q(0.5, 0.4, -0.3, 0.9, 0.2, 0.1, -0.2);
  EXPECT_LT((mirror_pose(r.fk(q)).translation() - l.fk(mirror.map(q)).translation()).norm(), 1e-12);
}

TEST(ChainMirror, RejectsChainsThatAreNotMirrorImages) {
  const std::string xml = test::replace_once(test::read_text(test::floka_urdf()), "<origin xyz=\"0 0.18465 0.2337\"",
                                             "<origin xyz=\"0 0.20 0.2337\"");
  const RobotModel m = RobotModel::load_string(xml, "skewed.urdf", test::floka_urdf().parent_path());
  EXPECT_THROW(ChainMirror(m.chain("torso_upper", "handover_frame_right"), m.chain("torso_upper", "handover_frame_left")),
               InputError);
  EXPECT_THROW(ChainMirror(right_arm(), floka().chain("torso_upper", "eyes_tilt_link")), InputError);
}

}  // namespace
}  // namespace hs
