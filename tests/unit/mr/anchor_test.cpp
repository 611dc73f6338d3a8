// Anchoring from a marker: synthetic headset camera images of an ArUco marker on the Floka model
// (the marker drawn by OpenCV and warped into a known pinhole projection) give back the anchor they
// were rendered with; bad input names its file; a re-check against a moved robot reports the move.
#include "../model/model_fixture.hpp"

#include "hs/common/error.hpp"
#include "hs/common/math.hpp"
#include "hs/mr/anchor.hpp"

#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <fstream>

namespace hs::mr {
namespace {

class AnchorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/hs_anchor_test_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    marker_.dictionary = "DICT_4X4_50";
    marker_.id = 7;
    marker_.size = 0.12;
    marker_.link = "torso_upper";
    marker_.position = {0.2, 0.0, 0.1};
    marker_.rpy = {kPi / 2, 0, kPi / 2};  // facing the robot's +x
    q_ = test::floka().zero_state();
    // the robot's world in the headset frame (y up, like WebXR): some arbitrary placement
    truth_ = make_pose({0.8, -1.1, -2.4}, {-kPi / 2, 0.1, 0.3});
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  Iso3 marker_world(const Iso3& base = Iso3::Identity()) const {
    return marker_in_world(test::floka(), q_, base, marker_);
  }

  /// A camera 0.7 m in front of the marker, looking at it from the side and above (no frontal
  /// view: the pose of a square is ambiguous there), in the headset frame (OpenCV axes).
  Iso3 camera_in_headset(const Iso3& marker_headset) const {
    const Vec3 target = marker_headset.translation();
    const Vec3 normal = marker_headset.linear().col(2);
    const Vec3 up = marker_headset.linear().col(1);
    const Vec3 eye = target + 0.7 * (normal + 0.35 * marker_headset.linear().col(0) + 0.3 * up).normalized();
    const Vec3 z = (target - eye).normalized();
    const Vec3 x = z.cross(up).normalized();  // image x to the right, y down
    const Vec3 y = z.cross(x);
    Iso3 cam = Iso3::Identity();
    cam.linear().col(0) = x;
    cam.linear().col(1) = y;
    cam.linear().col(2) = z;
    cam.translation() = eye;
    return cam;
  }

  /// Renders the marker (with a white quiet zone) seen by `camera` at `marker_in_camera` into a PNG.
  std::filesystem::path render(const Iso3& marker_in_camera, const std::string& name, int id = -1) const {
    const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
    const int side = 600, margin = 150, canvas = side + 2 * margin;
    cv::Mat marker_img;
    cv::aruco::drawMarker(dict, id < 0 ? marker_.id : id, side, marker_img, 1);
    cv::Mat board(canvas, canvas, CV_8UC1, cv::Scalar(255));
    marker_img.copyTo(board(cv::Rect(margin, margin, side, side)));
    // the board's outer corners in the marker frame and in the image
    const double half = 0.5 * marker_.size * canvas / side;
    const std::vector<Vec3> plane = {{-half, half, 0}, {half, half, 0}, {half, -half, 0}, {-half, -half, 0}};
    const std::vector<cv::Point2f> src = {{-0.5f, -0.5f}, {canvas - 0.5f, -0.5f}, {canvas - 0.5f, canvas - 0.5f},
                                          {-0.5f, canvas - 0.5f}};
    std::vector<cv::Point2f> dst;
    for (const Vec3& p : plane) {
      const Vec3 c = marker_in_camera * p;
      dst.emplace_back(static_cast<float>(camera_.fx * c.x() / c.z() + camera_.cx),
                       static_cast<float>(camera_.fy * c.y() / c.z() + camera_.cy));
    }
    cv::Mat image;
    cv::warpPerspective(board, image, cv::getPerspectiveTransform(src, dst), cv::Size(camera_.width, camera_.height),
                        cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(90));
    const auto file = dir_ / name;
    EXPECT_TRUE(cv::imwrite(file.string(), image));
    return file;
  }

  /// Within a millimetre at the marker and a fraction of a degree; the world origin, 1.3 m from
  /// the marker, moves by that angle times the lever.
  void expect_close(const Iso3& anchor) const {
    const Vec3 at_marker = anchor * marker_world().translation(), true_marker = truth_ * marker_world().translation();
    const double angle = Eigen::AngleAxisd(anchor.linear().transpose() * truth_.linear()).angle();
    EXPECT_LT((at_marker - true_marker).norm(), 0.001);
    EXPECT_LT(angle, 0.3 * kPi / 180);
    const double lever = marker_world().translation().norm();
    EXPECT_LT((anchor.translation() - truth_.translation()).norm(), 0.001 + angle * lever);
    std::printf("anchor error: %.3f mm at the marker, %.4f deg, %.3f mm at the world origin (%.2f m away)\n",
                1000 * (at_marker - true_marker).norm(), angle * 180 / kPi,
                1000 * (anchor.translation() - truth_.translation()).norm(), lever);
  }

  std::filesystem::path dir_;
  CameraIntrinsics camera_;
  MarkerSpec marker_;
  VecX q_;
  Iso3 truth_;
};

double angle_between(const Iso3& a, const Iso3& b) { return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle(); }

TEST_F(AnchorTest, RecoversTheAnchorASyntheticViewWasRenderedWith) {
  const Iso3 marker_headset = truth_ * marker_world();
  const Iso3 cam = camera_in_headset(marker_headset);
  const auto image = render(cam.inverse() * marker_headset, "view.png");

  const MarkerAnchor got = anchor_from_marker(image, camera_, cam, marker_, marker_world());
  EXPECT_EQ(got.anchor.source, Anchor::Source::kMarker);
  expect_close(got.anchor.world_in_headset);
  EXPECT_LT(got.view.reprojection_px, 0.5);
  ASSERT_TRUE(got.anchor.residual.has_value());
  EXPECT_LT(*got.anchor.residual, 0.001);
  EXPECT_NEAR(got.view.distance, 0.7, 0.01);

  // stored and read back: the same anchor
  const auto file = dir_ / "anchor.yaml";
  StoredAnchor stored = to_stored(got.anchor);
  stored.image = image.string();
  save_anchor_file(file, stored);
  const Anchor back = to_anchor(load_anchor_file(file));
  EXPECT_EQ(back.source, Anchor::Source::kMarker);
  EXPECT_LT((back.world_in_headset.translation() - got.anchor.world_in_headset.translation()).norm(), 1e-9);
  EXPECT_LT(angle_between(back.world_in_headset, got.anchor.world_in_headset), 1e-9);
  ASSERT_TRUE(back.residual.has_value());
  EXPECT_NEAR(*back.residual, *got.anchor.residual, 1e-12);
}

TEST_F(AnchorTest, AGlCameraPoseGivesTheSameAnchor) {
  const Iso3 marker_headset = truth_ * marker_world();
  const Iso3 cam = camera_in_headset(marker_headset);
  const auto image = render(cam.inverse() * marker_headset, "view.png");
  Iso3 gl = cam;  // the same camera as a GL headset reports it: y up, looking along -z
  gl.linear().col(1) = -cam.linear().col(1);
  gl.linear().col(2) = -cam.linear().col(2);
  CameraIntrinsics camera = camera_;
  camera.pose_convention = PoseConvention::kGl;
  const MarkerAnchor got = anchor_from_marker(image, camera, gl, marker_, marker_world());
  expect_close(got.anchor.world_in_headset);
}

TEST_F(AnchorTest, ARecheckAgreesWithTheSameSetupAndReportsAMovedRobot) {
  const Iso3 cam = camera_in_headset(truth_ * marker_world());
  const auto first = render(cam.inverse() * truth_ * marker_world(), "first.png");
  const Anchor anchor = anchor_from_marker(first, camera_, cam, marker_, marker_world()).anchor;

  // a new view from elsewhere, the robot where it was: the anchor holds
  const Iso3 cam2 = cam * make_pose({0.15, -0.05, 0.1}, {0.05, -0.2, 0.1});
  const auto same = render(cam2.inverse() * truth_ * marker_world(), "same.png");
  const AnchorCheck ok = check_anchor(anchor, same, camera_, cam2, marker_, marker_world());
  EXPECT_LT(ok.position_error, 0.003);
  EXPECT_LT(ok.angle_error, 0.5 * kPi / 180);
  EXPECT_LT(ok.reprojection_px, 2.0);

  // the robot was pushed 6 cm along its x and turned 3 degrees: the check says so
  const Iso3 moved = make_pose({0.06, 0.0, 0.0}, {0, 0, 3 * kPi / 180});
  const auto after = render(cam2.inverse() * truth_ * marker_world(moved), "moved.png");
  const AnchorCheck bad = check_anchor(anchor, after, camera_, cam2, marker_, marker_world());
  const double expected = (marker_world(moved).translation() - marker_world().translation()).norm();
  EXPECT_NEAR(bad.position_error, expected, 0.004);
  EXPECT_NEAR(bad.angle_error, 3 * kPi / 180, 0.5 * kPi / 180);
  EXPECT_GT(bad.reprojection_px, 20.0);
}

/// The message of the InputError `f` throws (empty when it does not throw).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST_F(AnchorTest, BadInputNamesTheFile) {
  const Iso3 marker_headset = truth_ * marker_world();
  const Iso3 cam = camera_in_headset(marker_headset);

  // another marker in the image
  const auto other = render(cam.inverse() * marker_headset, "other.png", 3);
  std::string e = error_of([&] { anchor_from_marker(other, camera_, cam, marker_, marker_world()); });
  EXPECT_NE(e.find(other.string()), std::string::npos) << e;
  EXPECT_NE(e.find("marker 7 of DICT_4X4_50 not found"), std::string::npos) << e;
  EXPECT_NE(e.find("it shows 3"), std::string::npos) << e;

  // no marker at all
  const auto blank = dir_ / "blank.png";
  cv::imwrite(blank.string(), cv::Mat(camera_.height, camera_.width, CV_8UC1, cv::Scalar(128)));
  e = error_of([&] { anchor_from_marker(blank, camera_, cam, marker_, marker_world()); });
  EXPECT_NE(e.find(blank.string()), std::string::npos) << e;
  EXPECT_NE(e.find("no marker of that dictionary"), std::string::npos) << e;

  // not an image, and no file
  const auto text = dir_ / "notes.png";
  std::ofstream(text) << "not a picture\n";
  e = error_of([&] { anchor_from_marker(text, camera_, cam, marker_, marker_world()); });
  EXPECT_NE(e.find(text.string()), std::string::npos) << e;
  EXPECT_NE(e.find("not an image"), std::string::npos) << e;
  const auto missing = dir_ / "missing.jpg";
  e = error_of([&] { anchor_from_marker(missing, camera_, cam, marker_, marker_world()); });
  EXPECT_NE(e.find(missing.string()), std::string::npos) << e;
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;

  // an image of another size than the camera's
  CameraIntrinsics small = camera_;
  small.width = 640;
  small.height = 480;
  e = error_of([&] { anchor_from_marker(other, small, cam, marker_, marker_world()); });
  EXPECT_NE(e.find("1280x720 pixels but the camera intrinsics are for 640x480"), std::string::npos) << e;

  // an unknown dictionary in a marker file, with its line
  const auto spec = dir_ / "marker.yaml";
  std::ofstream(spec) << "dictionary: DICT_9X9_1\nid: 2\n";
  e = error_of([&] { load_marker_spec(spec); });
  EXPECT_NE(e.find(spec.string()), std::string::npos) << e;
  EXPECT_NE(e.find("unknown ArUco dictionary 'DICT_9X9_1'"), std::string::npos) << e;
  std::ofstream(spec) << "dictionary: DICT_4X4_50\nid: 60\n";
  e = error_of([&] { load_marker_spec(spec); });
  EXPECT_NE(e.find("marker id 60 is not in DICT_4X4_50"), std::string::npos) << e;
  std::ofstream(spec) << "dictionary: DICT_4X4_50\nsize: fast\n";
  e = error_of([&] { load_marker_spec(spec); });
  EXPECT_NE(e.find(spec.string() + ":2"), std::string::npos) << e;
}

TEST(Anchor, AManualAnchorRoundTripsThroughItsFile) {
  char tmpl[] = "/tmp/hs_anchor_manual_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::filesystem::path file = std::filesystem::path(tmpl) / "anchor.yaml";
  Anchor a;
  a.source = Anchor::Source::kManual;
  a.world_in_headset = make_pose({1.2, 0.0, -0.4}, {0.1, -0.2, 2.5});
  save_anchor_file(file, to_stored(a));
  const Anchor back = to_anchor(load_anchor_file(file));
  EXPECT_EQ(back.source, Anchor::Source::kManual);
  EXPECT_FALSE(back.residual.has_value());
  EXPECT_TRUE(back.world_in_headset.isApprox(a.world_in_headset, 1e-12));
  std::filesystem::remove_all(tmpl);
}

}  // namespace
}  // namespace hs::mr
