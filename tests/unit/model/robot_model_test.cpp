#include "model_fixture.hpp"

#include "hs/common/error.hpp"

#include <gtest/gtest.h>

namespace hs {
namespace {

using test::floka;

TEST(RobotModel, FlokaHasTheMekaStructure) {
  const RobotModel& m = floka();
  EXPECT_EQ(m.name(), "floka");
  // lift, torso yaw + pitch (j2 mimics j1), 2 x (7 arm + 1 hand), neck pan/tilt, eyes tilt + 2 pan,
  // lids, 2 brows
  EXPECT_EQ(m.num_variables(), 1 + 2 + 2 * 8 + 2 + 3 + 1 + 2);
  for (const char* j : {"zlift_joint", "torso_j0", "torso_j1", "right_arm_j0", "right_arm_j6", "left_arm_j3",
                        "right_hand_close", "left_hand_close", "neck_pan", "neck_tilt", "eyes_tilt", "left_eye_pan",
                        "right_eye_pan", "lids"})
    EXPECT_TRUE(m.variable_index(j).has_value()) << j;
  EXPECT_FALSE(m.variable_index("torso_j2").has_value()) << "coupled joint must mimic torso_j1";
  for (const char* l : {"base_link", "torso_upper", "handmount_right", "handover_frame_left", "ft_sensor_right",
                        "camera_hands_optical_frame", "camera_faces_link", "head_link", "left_lid"})
    EXPECT_TRUE(m.link_index(l).has_value()) << l;

  const auto& j0 = m.variable_limits(*m.variable_index("right_arm_j0"));
  EXPECT_NEAR(j0.lower, deg_to_rad(-80), 1e-8);
  EXPECT_NEAR(j0.upper, deg_to_rad(200), 1e-8);
  EXPECT_NEAR(j0.velocity, deg_to_rad(30), 1e-8);
  EXPECT_NEAR(j0.effort, 40, 1e-12);
  const auto& j4 = m.variable_limits(*m.variable_index("right_arm_j4"));
  EXPECT_NEAR(j4.velocity, deg_to_rad(150), 1e-8);
  const auto& t1 = m.variable_limits(*m.variable_index("torso_j1"));
  EXPECT_NEAR(t1.lower, deg_to_rad(-11.79), 1e-8);
  EXPECT_NEAR(t1.upper, deg_to_rad(53.29), 1e-8);
}

TEST(RobotModel, EveryLinkHasVisualsFromMeshesThatLoaded) {
  std::size_t meshes = 0;
  for (const auto& l : floka().links()) {
    for (const auto& s : l.visuals) {
      EXPECT_FALSE(s.stand_in) << l.name;
      if (s.type == ShapeType::kMesh) {
        ++meshes;
        ASSERT_TRUE(s.mesh) << l.name;
        EXPECT_GT(s.mesh->indices.size(), 0u);
        EXPECT_EQ(s.mesh->normals.size(), s.mesh->vertices.size());
      }
    }
  }
  EXPECT_GT(meshes, 40u);
}

TEST(RobotModel, HandCameraSitsAt132mLookingDown18Degrees) {
  const RobotModel& m = floka();
  VecX q = m.zero_state();
  q[*m.variable_index("zlift_joint")] = 0.3;
  const Iso3 cam = m.relative_pose(q, m.require_link("camera_hands_link"));
  EXPECT_NEAR(cam.translation().z(), 1.32, 1e-4);
  const Vec3 forward = cam.linear() * Vec3::UnitX();
  EXPECT_NEAR(std::asin(-forward.z()), deg_to_rad(18), 1e-9);
  // optical frame: z along the line of sight
  const Iso3 optical = m.relative_pose(q, m.require_link("camera_hands_optical_frame"));
  EXPECT_TRUE((optical.linear() * Vec3::UnitZ()).isApprox(forward, 1e-9));
}

TEST(RobotModel, MimicJointsFollowTheirMaster) {
  const RobotModel& m = floka();
  VecX q = m.zero_state();
  q[*m.variable_index("torso_j1")] = 0.4;
  q[*m.variable_index("right_hand_close")] = 1.0;
  EXPECT_DOUBLE_EQ(m.joint_value(q, *m.joint_index("torso_j2")), 0.4);
  EXPECT_DOUBLE_EQ(m.joint_value(q, *m.joint_index("right_index_j2")), 0.9);
  EXPECT_DOUBLE_EQ(m.joint_value(q, *m.joint_index("right_thumb_j1")), 0.8);
  // the torso pitches by the sum of both joints
  const Iso3 upper = m.relative_pose(q, m.require_link("torso_upper"));
  EXPECT_NEAR(std::atan2(upper.linear()(0, 2), upper.linear()(2, 2)), 0.8, 1e-12);
}

TEST(RobotModel, LinkPosesAgreeWithChains) {
  const RobotModel& m = floka();
  const KinematicChain arm = m.chain("torso_upper", "handover_frame_right");
  VecX q = m.zero_state();
  for (int i = 0; i < m.num_variables(); ++i) q[i] = 0.2 * std::sin(3.1 * i);
  q = m.clamp(q);
  const Iso3 via_tree = m.relative_pose(q, m.require_link("handover_frame_right"), m.require_link("torso_upper"));
  EXPECT_TRUE(via_tree.isApprox(arm.fk(arm.extract(q)), 1e-12));
}

TEST(RobotModel, MissingMeshLoadsWithWarningAndStandIn) {
  const std::string xml = test::replace_once(test::read_text(test::floka_urdf()), "meshes/head.stl", "meshes/gone.stl");
  std::vector<std::string> warnings;
  const RobotModel m =
      RobotModel::load_string(xml, "edited.urdf", test::floka_urdf().parent_path(), &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("link head_link"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("gone.stl"), std::string::npos) << warnings[0];
  const Link& head = m.links()[static_cast<std::size_t>(m.require_link("head_link"))];
  EXPECT_TRUE(head.visuals.front().stand_in);
  EXPECT_EQ(head.visuals.front().type, ShapeType::kSphere);
}

TEST(RobotModel, BrokenXmlNamesTheLine) {
  const std::string xml = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n";
  try {
    RobotModel::load_string(xml, "broken.urdf", ".");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().at(0).where.source, "broken.urdf");
    EXPECT_GE(e.diagnostics().at(0).where.line, 3);
    EXPECT_NE(std::string(e.what()).find("XML"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, SemanticErrorsNameTheJointAndItsLine) {
  const std::string xml =
      "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n"
      "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n    <child link=\"nowhere\"/>\n"
      "    <limit lower=\"0\" upper=\"1\" velocity=\"1\" effort=\"1\"/>\n  </joint>\n</robot>\n";
  try {
    RobotModel::load_string(xml, "bad.urdf", ".");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken URDF"), std::string::npos) << e.what();
    EXPECT_EQ(e.diagnostics().at(0).where.line, 5) << e.what();
  }
  EXPECT_THROW(RobotModel::load_string("<notarobot/>", "x.urdf", "."), InputError);
  EXPECT_THROW(RobotModel::load_file("/nonexistent/robot.urdf"), InputError);
}

TEST(RobotModel, LoadsOtherUrdfsToo) {
  // a plain two-link arm with a continuous joint and a package:// mesh that does not exist
  const std::string xml =
      "<robot name=\"arm\"><link name=\"base\"/>"
      "<link name=\"l1\"><visual><geometry><mesh filename=\"package://nothere/m.dae\"/></geometry></visual>"
      "<collision><geometry><box size=\"0.1 0.1 0.5\"/></geometry></collision></link>"
      "<link name=\"tip\"/>"
      "<joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"l1\"/><axis xyz=\"0 0 2\"/></joint>"
      "<joint name=\"j2\" type=\"fixed\"><parent link=\"l1\"/><child link=\"tip\"/><origin xyz=\"0.5 0 0\"/></joint>"
      "</robot>";
  std::vector<std::string> warnings;
  const RobotModel m = RobotModel::load_string(xml, "arm.urdf", ".", &warnings);
  EXPECT_EQ(m.num_variables(), 1);
  EXPECT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(std::isinf(m.variable_limits(0).upper));
  const KinematicChain c = m.chain("base", "tip");
  VecX q(1);
  q << kPi / 2;
  EXPECT_TRUE(c.fk(q).translation().isApprox(Vec3(0, 0.5, 0), 1e-12));  // axis normalised
  EXPECT_THROW(m.chain("tip", "base"), InputError);
  EXPECT_THROW(m.chain("base", "nolink"), InputError);
}

TEST(RobotModel, AdjacencySkipsGeometryFreeLinksAndFixedJoints) {
  const RobotModel& m = floka();
  const auto idx = [&](const char* n) { return m.require_link(n); };
  EXPECT_TRUE(m.adjacent(idx("right_upper_arm"), idx("right_forearm")));    // through the elbow link
  EXPECT_TRUE(m.adjacent(idx("right_forearm"), idx("handmount_right")));    // through the wrist links
  EXPECT_TRUE(m.adjacent(idx("torso_upper"), idx("right_shoulder")));
  EXPECT_FALSE(m.adjacent(idx("torso_upper"), idx("right_upper_arm")));
  EXPECT_FALSE(m.adjacent(idx("right_forearm"), idx("left_forearm")));
  EXPECT_FALSE(m.adjacent(idx("right_index_proximal"), idx("right_middle_proximal")));
}

}  // namespace
}  // namespace hs
