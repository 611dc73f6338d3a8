// GL tests (grouped apart, STYLE.md habit 9): the renderer off-screen against golden images, with
// tolerances. They skip cleanly where OSMesa cannot make a context. Regenerate the images after an
// intended change of the visual language with HS_UPDATE_GOLDEN=1.
#include "hs/params/params.hpp"
#include "hs/viz/gl_context.hpp"
#include "hs/viz/renderer.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace hs::viz {
namespace {

const RobotModel& floka() {
  static const RobotModel model = RobotModel::load_file(std::filesystem::path(HS_SOURCE_DIR) / Params{}.model.urdf);
  return model;
}

// A fixed scene that shows every element of the visual language.
Scene fixed_scene() {
  const RobotModel& m = floka();
  Scene s;
  s.time = 4.25;
  s.source = "golden";
  s.phase = "adapt";
  VecX q = m.zero_state();
  q[*m.variable_index("zlift_joint")] = 0.3;
  const char* arm[] = {"right_arm_j0", "right_arm_j1", "right_arm_j2", "right_arm_j3", "right_arm_j4"};
  const double values[] = {0.9, 0.0, 0.0, 0.65, 1.5708};
  for (int i = 0; i < 5; ++i) q[*m.variable_index(arm[i])] = values[i];
  q[*m.variable_index("neck_pan")] = 0.2;
  s.joint_positions = q;
  m.link_poses(q, s.link_poses);
  const Iso3 hf = s.link_poses[static_cast<std::size_t>(m.require_link("handover_frame_right"))];
  s.object.known = true;
  s.object.pose = hf;
  s.object.holder = "robot";
  s.hand.state = TrackState::kTracking;
  s.hand.init_position = Vec3(1.3, 0.15, 0.85);
  s.hand.position = Vec3(1.1, 0.1, 0.98);
  for (int i = 0; i <= 10; ++i) s.hand.history.push_back(Vec3(1.3 - 0.02 * i, 0.15 - 0.005 * i, 0.85 + 0.013 * i));
  s.otp.static_otp = Vec3(0.95, 0.05, 1.0);
  s.otp.dynamic_otp = Vec3(1.02, 0.08, 1.02);
  s.otp.integrated_otp = Vec3(0.99, 0.07, 1.01);
  for (int i = 0; i < 5; ++i) s.otp.dynamic_history.push_back(Vec3(1.1 - 0.02 * i, 0.1, 1.05 - 0.01 * i));
  s.wrenches[0] = {Side::kRight, hf.translation() + Vec3(0, 0, 0.1), Vec3(40.0, 0, -80.0) * 0.1, Vec3(0, 0.2, 0), true};
  for (int i = 0; i <= 8; ++i) s.bt_trace.push_back(hf.translation() + Vec3(-0.05 * i, 0.0, -0.04 * i));
  s.robot_gaze_origin = Vec3(0.55, 0.0, 1.5);
  s.robot_gaze_target = *s.otp.integrated_otp;
  s.person.present = true;
  const Eigen::Vector4f skin(0.86f, 0.7f, 0.58f, 1), cloth(0.32f, 0.45f, 0.62f, 1);
  s.person.body.push_back({SceneShape::Type::kCapsule, Vec3(1.7, 0.0, 0.9), Vec3(1.7, 0.0, 1.35), 0.17, Mat3::Identity(), Vec3::Zero(), cloth});
  s.person.body.push_back({SceneShape::Type::kSphere, Vec3(1.7, 0.0, 1.62), Vec3::Zero(), 0.11, Mat3::Identity(), Vec3::Zero(), skin});
  s.person.body.push_back({SceneShape::Type::kCapsule, Vec3(1.65, 0.2, 1.38), Vec3(1.1, 0.1, 0.98), 0.045, Mat3::Identity(), Vec3::Zero(), cloth});
  s.person.face = Vec3(1.6, 0.0, 1.64);
  s.person.gaze = Vec3(-1, 0, -0.4).normalized();
  auto cloud = std::make_shared<PointCloud>();
  cloud->camera_pose = make_pose(Vec3(0.6, 0, 1.32), Vec3(-kPi / 2, 0, -kPi / 2));
  for (int v = 0; v < 40; ++v)
    for (int u = 0; u < 60; ++u) cloud->points.emplace_back(-0.6f + 0.02f * u, -0.3f + 0.015f * v, 1.1f);
  s.cloud = cloud;
  s.labels.push_back({Vec3(0.6, -0.5, 1.8), "label", Eigen::Vector4f(1, 1, 0, 1)});
  auto reach = std::make_shared<std::vector<SceneReachPoint>>();
  for (int i = 0; i < 12; ++i)
    reach->push_back({static_cast<SceneReachPoint::Outcome>(i % 4), Vec3(0.7 + 0.05 * (i % 4), -0.5, 0.8 + 0.05 * (i / 4)), 0.5 * i});
  s.reach_map = reach;
  return s;
}

struct Difference {
  double mean = 0;         // mean absolute difference per channel
  double bad_share = 0;    // share of pixels differing by more than 40 in some channel
};

Difference compare(const Image& a, const Image& b) {
  Difference d;
  const std::size_t n = a.rgba.size() / 4;
  double sum = 0;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int diff = std::abs(int(a.rgba[4 * i + c]) - int(b.rgba[4 * i + c]));
      sum += diff;
      worst = std::max(worst, diff);
    }
    bad += worst > 40;
  }
  d.mean = sum / (3.0 * static_cast<double>(n));
  d.bad_share = static_cast<double>(bad) / static_cast<double>(n);
  return d;
}

class GlRenderer : public ::testing::TestWithParam<CameraPreset> {
 protected:
  void SetUp() override {
    try {
      ctx_ = std::make_unique<OffscreenContext>(kW, kH);
    } catch (const std::exception& e) {
      GTEST_SKIP() << "no off-screen GL: " << e.what();
    }
    renderer_ = std::make_unique<Renderer>(floka(), Params{}.model.frames, ctx_->proc_address());
  }
  static constexpr int kW = 320, kH = 200;
  std::unique_ptr<OffscreenContext> ctx_;
  std::unique_ptr<Renderer> renderer_;
};

TEST_P(GlRenderer, MatchesTheGoldenImage) {
  const Scene scene = fixed_scene();
  const CameraView view = preset_view(GetParam(), scene, Orbit{}, renderer_->robot_eye(scene));
  const Image img = renderer_->render_image(scene, view, kW, kH, RenderOptions{});
  const std::string name = std::string(kCameraPresetNames[static_cast<int>(GetParam())]);
  const auto golden = std::filesystem::path(HS_SOURCE_DIR) / "tests/golden" / ("scene_" + name + ".png");
  if (std::getenv("HS_UPDATE_GOLDEN")) {
    write_png(golden, img);
    GTEST_SKIP() << "wrote " << golden;
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " missing: run with HS_UPDATE_GOLDEN=1";
  const Image expected = read_png(golden);
  ASSERT_EQ(expected.width, img.width);
  ASSERT_EQ(expected.height, img.height);
  const Difference d = compare(img, expected);
  if (d.mean >= 2.0 || d.bad_share >= 0.01) write_png(std::filesystem::temp_directory_path() / ("failed_" + name + ".png"), img);
  EXPECT_LT(d.mean, 2.0) << name;
  EXPECT_LT(d.bad_share, 0.01) << name;
}

INSTANTIATE_TEST_SUITE_P(Presets, GlRenderer,
                         ::testing::Values(CameraPreset::kOperator, CameraPreset::kTop, CameraPreset::kSide,
                                           CameraPreset::kParticipant, CameraPreset::kRobotEye),
                         [](const auto& param_info) {
                           std::string n(kCameraPresetNames[static_cast<int>(param_info.param)]);
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST_F(GlRenderer, DrawsWhatTheSceneHoldsAndNothingElse) {
  Scene empty;
  const Image blank = renderer_->render_image(empty, Orbit{}.view(), kW, kH, RenderOptions{.show_grid = false, .show_labels = false});
  // an empty scene without grid: background and the world axes only
  std::size_t non_background = 0;
  for (std::size_t i = 0; i < blank.rgba.size(); i += 4)
    non_background += std::abs(int(blank.rgba[i]) - 31) > 6;
  EXPECT_LT(non_background, static_cast<std::size_t>(kW * kH / 50));
  const Scene full = fixed_scene();
  const Image with = renderer_->render_image(full, Orbit{}.view(), kW, kH, RenderOptions{});
  EXPECT_GT(compare(with, blank).bad_share, 0.05);
  EXPECT_EQ(renderer_->stats().points, 2400);
}

}  // namespace
}  // namespace hs::viz
