#include "hs/perception/keypoint_detector.hpp"

#include "hs/common/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

namespace hs {
namespace {

namespace fs = std::filesystem;

// ---- Helpers -------------------------------------------------------------------------------------------------------

fs::path pose_data(const char* name) {
  return fs::path(HS_TEST_DATA) / "pose" / name;
}

// tiny_pose_net.prototxt: heatmap channel k is the 8 x 8 average of net input channel k mod 3 (B, G, R).
constexpr int kStride = 8;
constexpr int kNetSize = 64;

enum class Colour { kRed = 0, kGreen = 1, kBlue = 2 };  // byte offset in an RGB pixel

ColorImage black_image(int width, int height) {
  ColorImage image;
  image.stamp = 12.5;
  image.frame = "chest_camera_color_optical";
  image.width = width;
  image.height = height;
  image.rgb.assign(static_cast<std::size_t>(width) * height * 3, 0);
  return image;
}

// A filled disc of one colour channel around pixel (u, v).
void paint_disc(ColorImage& image, int u, int v, int radius, Colour colour, std::uint8_t value = 255) {
  for (int y = std::max(0, v - radius); y <= std::min(image.height - 1, v + radius); ++y) {
    for (int x = std::max(0, u - radius); x <= std::min(image.width - 1, u + radius); ++x) {
      if ((x - u) * (x - u) + (y - v) * (y - v) > radius * radius) continue;
      image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3 + static_cast<std::size_t>(colour)] = value;
    }
  }
}

// A pinhole camera looking at a fronto-parallel plane.
struct Pinhole {
  double focal = 60.0;  // [px]
  double cx = 0, cy = 0;
  Vec3 back_project(double u, double v, double depth) const {
    return {(u - cx) / focal * depth, (v - cy) / focal * depth, depth};
  }
};

Pinhole camera_for(int width, int height) {
  return Pinhole{60.0, 0.5 * (width - 1), 0.5 * (height - 1)};
}

PointCloud plane_cloud(int width, int height, double depth) {
  const Pinhole cam = camera_for(width, height);
  PointCloud cloud;
  cloud.frame = "chest_camera_depth_optical";
  cloud.width = width;
  cloud.height = height;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) cloud.points.push_back(cam.back_project(u, v, depth).cast<float>());
  return cloud;
}

void punch_hole(PointCloud& cloud, int u, int v, int radius) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = std::max(0, v - radius); y <= std::min(cloud.height - 1, v + radius); ++y)
    for (int x = std::max(0, u - radius); x <= std::min(cloud.width - 1, u + radius); ++x)
      cloud.points[static_cast<std::size_t>(y) * cloud.width + x] = {nan, nan, nan};
}

OpenCvPoseConfig tiny_config() {
  OpenCvPoseConfig config;
  config.model = pose_data("tiny_pose_net.prototxt");
  config.input_width = kNetSize;
  config.input_height = kNetSize;
  return config;
}

// The InputError message of `make_opencv_pose_detector(config)`, or "" when it loads.
std::string load_error(const OpenCvPoseConfig& config) {
  try {
    make_opencv_pose_detector(config);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

#define HS_REQUIRE_OPENCV_BACKEND() \
  if (!opencv_pose_backend_available()) GTEST_SKIP() << "this build has no OpenCV DNN backend"

std::array<HeatmapPeak, kNumCoco18Parts> no_peaks() {
  return {};
}

void set_peak(std::array<HeatmapPeak, kNumCoco18Parts>& peaks, Coco18Part part, float u, float v, float value) {
  peaks[static_cast<std::size_t>(part)] = HeatmapPeak{{u, v}, value};
}

// ---- Shared steps: COCO-18 mapping and derived points --------------------------------------------------------------

TEST(SkeletonFromCoco18, MapsPartsAndDropsThoseBelowThreshold) {
  auto peaks = no_peaks();
  set_peak(peaks, Coco18Part::kNose, 10, 11, 0.9f);
  set_peak(peaks, Coco18Part::kLeftShoulder, 20, 21, 0.5f);
  set_peak(peaks, Coco18Part::kRightHip, 30, 31, 0.05f);  // below the threshold
  set_peak(peaks, Coco18Part::kLeftKnee, 40, 41, 0.9f);   // no hs keypoint
  const SkeletonDetection s = skeleton_from_coco18(peaks, 0.1f);
  EXPECT_FLOAT_EQ(s[Keypoint::kNose].confidence, 0.9f);
  EXPECT_EQ(s[Keypoint::kNose].pixel, Eigen::Vector2f(10, 11));
  EXPECT_FLOAT_EQ(s[Keypoint::kLeftShoulder].confidence, 0.5f);
  EXPECT_EQ(s[Keypoint::kLeftShoulder].pixel, Eigen::Vector2f(20, 21));
  EXPECT_EQ(s[Keypoint::kRightHip].confidence, 0.0f);
  int detected = 0;
  for (const auto& p : s.points) detected += p.confidence > 0 ? 1 : 0;
  EXPECT_EQ(detected, 2);
  for (const auto& p : s.points) EXPECT_EQ(p.position, Vec3::Zero());
}

TEST(SkeletonFromCoco18, HandExtendsTheForearmByAThird) {
  auto peaks = no_peaks();
  set_peak(peaks, Coco18Part::kRightElbow, 100, 200, 0.8f);
  set_peak(peaks, Coco18Part::kRightWrist, 130, 160, 0.6f);
  set_peak(peaks, Coco18Part::kLeftWrist, 50, 50, 0.9f);  // no left elbow: no left hand
  const SkeletonDetection s = skeleton_from_coco18(peaks, 0.1f);
  EXPECT_NEAR(s[Keypoint::kRightHand].pixel.x(), 140.0f, 1e-4f);
  EXPECT_NEAR(s[Keypoint::kRightHand].pixel.y(), 146.6667f, 1e-3f);
  EXPECT_FLOAT_EQ(s[Keypoint::kRightHand].confidence, 0.6f);
  EXPECT_EQ(s[Keypoint::kLeftHand].confidence, 0.0f);
}

TEST(SkeletonFromCoco18, TorsoIsTheMidpointOfNeckAndHipCentre) {
  auto peaks = no_peaks();
  set_peak(peaks, Coco18Part::kNeck, 100, 100, 0.9f);
  EXPECT_EQ(skeleton_from_coco18(peaks, 0.1f)[Keypoint::kTorso].confidence, 0.0f) << "neck alone is no torso";

  set_peak(peaks, Coco18Part::kRightHip, 80, 200, 0.7f);
  SkeletonDetection s = skeleton_from_coco18(peaks, 0.1f);
  EXPECT_EQ(s[Keypoint::kTorso].pixel, Eigen::Vector2f(90, 150));
  EXPECT_FLOAT_EQ(s[Keypoint::kTorso].confidence, 0.7f);

  set_peak(peaks, Coco18Part::kLeftHip, 120, 210, 0.8f);
  s = skeleton_from_coco18(peaks, 0.1f);
  EXPECT_EQ(s[Keypoint::kTorso].pixel, Eigen::Vector2f(100, 152.5f));
  EXPECT_FLOAT_EQ(s[Keypoint::kTorso].confidence, 0.7f);

  set_peak(peaks, Coco18Part::kNeck, 100, 100, 0.01f);  // neck lost
  EXPECT_EQ(skeleton_from_coco18(peaks, 0.1f)[Keypoint::kTorso].confidence, 0.0f);
}

TEST(SkeletonFromCoco18, NanPeaksCountAsMissing) {
  auto peaks = no_peaks();
  set_peak(peaks, Coco18Part::kNose, 1, 2, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(skeleton_from_coco18(peaks, 0.0f)[Keypoint::kNose].confidence, 0.0f);
}

// ---- Shared steps: the 3D lift -------------------------------------------------------------------------------------

TEST(MedianPointNear, OnAPlaneIsThePointAtThePixel) {
  const PointCloud cloud = plane_cloud(40, 30, 1.5);
  const Pinhole cam = camera_for(40, 30);
  const auto p = median_point_near(cloud, {12.3f, 17.6f}, 2);
  ASSERT_TRUE(p.has_value());
  EXPECT_TRUE(p->isApprox(cam.back_project(12, 18, 1.5), 1e-6)) << p->transpose();
}

TEST(MedianPointNear, IgnoresOutliersAndInvalidPoints) {
  PointCloud cloud = plane_cloud(40, 30, 1.5);
  const Pinhole cam = camera_for(40, 30);
  punch_hole(cloud, 20, 15, 0);                                               // the centre itself
  cloud.points[static_cast<std::size_t>(14) * 40 + 21] = {0.0f, 0.0f, 9.0f};  // a far outlier
  cloud.points[static_cast<std::size_t>(16) * 40 + 19] = {0.0f, 0.0f, 0.0f};  // z = 0: no return
  const auto p = median_point_near(cloud, {20, 15}, 1);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->z(), 1.5, 1e-6);
  EXPECT_LT((*p - cam.back_project(20, 15, 1.5)).norm(), 1.5 / 60.0);
}

TEST(MedianPointNear, NothingWithoutValidPointsOrOffTheCloud) {
  PointCloud cloud = plane_cloud(40, 30, 1.5);
  punch_hole(cloud, 10, 10, 2);
  EXPECT_FALSE(median_point_near(cloud, {10, 10}, 2).has_value());
  EXPECT_TRUE(median_point_near(cloud, {10, 10}, 3).has_value()) << "the ring outside the hole";
  EXPECT_FALSE(median_point_near(cloud, {-10, 5}, 2).has_value());
  EXPECT_FALSE(median_point_near(cloud, {5, 1e9f}, 2).has_value());
  EXPECT_FALSE(median_point_near(cloud, {std::numeric_limits<float>::quiet_NaN(), 5}, 2).has_value());
  EXPECT_TRUE(median_point_near(cloud, {-1.4f, 0}, 2).has_value()) << "the window reaches into the cloud";
}

TEST(LiftKeypoints, WithoutDepthKeepsPixelAndConfidence) {
  auto peaks = no_peaks();
  set_peak(peaks, Coco18Part::kNose, 10, 11, 0.9f);
  SkeletonDetection s = skeleton_from_coco18(peaks, 0.1f);
  s.frame = "colour";
  lift_keypoints(s, nullptr, 2);
  EXPECT_EQ(s.frame, "colour");
  EXPECT_FLOAT_EQ(s[Keypoint::kNose].confidence, 0.9f);
  EXPECT_EQ(s[Keypoint::kNose].pixel, Eigen::Vector2f(10, 11));
  EXPECT_EQ(s[Keypoint::kNose].position, Vec3::Zero());
  EXPECT_FALSE(has_depth(s[Keypoint::kNose]));

  const PointCloud cloud = plane_cloud(40, 30, 1.5);
  lift_keypoints(s, &cloud, 2);
  EXPECT_EQ(s.frame, cloud.frame);
  EXPECT_TRUE(has_depth(s[Keypoint::kNose]));
  EXPECT_FALSE(has_depth(s[Keypoint::kNeck])) << "undetected keypoints stay without a position";
}

// ---- The OpenCV backend on the weightless fixture net --------------------------------------------------------------

TEST(OpenCvPoseDetector, LoadsTheWeightlessFixtureNet) {
  HS_REQUIRE_OPENCV_BACKEND();
  const auto detector = make_opencv_pose_detector(tiny_config());
  ASSERT_NE(detector, nullptr);
  EXPECT_NE(detector->name().find("tiny_pose_net.prototxt"), std::string::npos) << detector->name();
}

TEST(OpenCvPoseDetector, ARedBlobLightsShouldersAndHipsThere) {
  HS_REQUIRE_OPENCV_BACKEND();
  const auto detector = make_opencv_pose_detector(tiny_config());
  ColorImage image = black_image(kNetSize, kNetSize);
  paint_disc(image, 21, 37, 5, Colour::kRed);
  const auto s = detector->detect(image, nullptr);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->stamp, image.stamp);
  EXPECT_EQ(s->frame, image.frame);
  for (const Keypoint k :
       {Keypoint::kRightShoulder, Keypoint::kLeftShoulder, Keypoint::kRightHip, Keypoint::kLeftHip}) {
    const auto& p = (*s)[k];
    SCOPED_TRACE(kKeypointNames[static_cast<int>(k)]);
    EXPECT_GT(p.confidence, 0.1f);
    EXPECT_NEAR(p.pixel.x(), 21.0f, kStride / 2.0f);
    EXPECT_NEAR(p.pixel.y(), 37.0f, kStride / 2.0f);
    EXPECT_FALSE(has_depth(p));
  }
  for (const Keypoint k :
       {Keypoint::kNose, Keypoint::kNeck, Keypoint::kRightElbow, Keypoint::kRightWrist, Keypoint::kLeftElbow,
        Keypoint::kLeftWrist, Keypoint::kRightHand, Keypoint::kLeftHand, Keypoint::kTorso}) {
    EXPECT_EQ((*s)[k].confidence, 0.0f) << kKeypointNames[static_cast<int>(k)];
  }
}

TEST(OpenCvPoseDetector, BgrInputOffReadsTheChannelsAsGiven) {
  HS_REQUIRE_OPENCV_BACKEND();
  OpenCvPoseConfig config = tiny_config();
  config.bgr_input = false;  // net channel 0 is now red: nose and elbows
  const auto detector = make_opencv_pose_detector(config);
  ColorImage image = black_image(kNetSize, kNetSize);
  paint_disc(image, 40, 20, 5, Colour::kRed);
  const auto s = detector->detect(image, nullptr);
  ASSERT_TRUE(s.has_value());
  EXPECT_GT((*s)[Keypoint::kNose].confidence, 0.1f);
  EXPECT_GT((*s)[Keypoint::kRightElbow].confidence, 0.1f);
  EXPECT_EQ((*s)[Keypoint::kRightShoulder].confidence, 0.0f);
}

// Blue = elbows (and nose), green = wrists and neck, red = shoulders and hips.
ColorImage arm_image(int width, int height, Eigen::Vector2i elbow, Eigen::Vector2i wrist, Eigen::Vector2i hips,
                     int radius) {
  ColorImage image = black_image(width, height);
  paint_disc(image, elbow.x(), elbow.y(), radius, Colour::kBlue);
  paint_disc(image, wrist.x(), wrist.y(), radius, Colour::kGreen);
  paint_disc(image, hips.x(), hips.y(), radius, Colour::kRed);
  return image;
}

TEST(OpenCvPoseDetector, LiftsKeypointsFromAnAlignedPlaneAt1p5m) {
  HS_REQUIRE_OPENCV_BACKEND();
  const auto detector = make_opencv_pose_detector(tiny_config());
  const Eigen::Vector2i elbow(14, 30), wrist(38, 30), hips(38, 52);
  const ColorImage image = arm_image(kNetSize, kNetSize, elbow, wrist, hips, 5);
  const PointCloud cloud = plane_cloud(kNetSize, kNetSize, 1.5);
  const Pinhole cam = camera_for(kNetSize, kNetSize);
  const auto s = detector->detect(image, &cloud);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->frame, cloud.frame);

  const auto& w = (*s)[Keypoint::kRightWrist];
  EXPECT_NEAR(w.pixel.x(), wrist.x(), kStride / 2.0f);
  EXPECT_NEAR(w.pixel.y(), wrist.y(), kStride / 2.0f);
  ASSERT_TRUE(has_depth(w));
  // The lift takes the cloud at the detected pixel; that lies within half a stride of the blob.
  EXPECT_TRUE(w.position.isApprox(cam.back_project(std::round(w.pixel.x()), std::round(w.pixel.y()), 1.5), 1e-5))
      << w.position.transpose();
  EXPECT_LT((w.position - cam.back_project(wrist.x(), wrist.y(), 1.5)).norm(), kStride / 2.0 * 1.5 / cam.focal * 1.5);

  // Hands: wrist + (wrist - elbow) / 3, on both sides (the fixture lights both arms alike).
  for (const Keypoint k : {Keypoint::kRightHand, Keypoint::kLeftHand}) {
    const auto& h = (*s)[k];
    SCOPED_TRACE(kKeypointNames[static_cast<int>(k)]);
    EXPECT_NEAR(h.pixel.x(), wrist.x() + (wrist.x() - elbow.x()) / 3.0f, kStride / 2.0f);
    EXPECT_NEAR(h.pixel.y(), wrist.y(), kStride / 2.0f);
    EXPECT_GT(h.confidence, 0.1f);
    ASSERT_TRUE(has_depth(h));
    EXPECT_NEAR(h.position.z(), 1.5, 1e-5);
  }
  // Torso: midway between neck (the green blob) and the hips.
  const auto& t = (*s)[Keypoint::kTorso];
  EXPECT_NEAR(t.pixel.x(), 38.0f, kStride / 2.0f);
  EXPECT_NEAR(t.pixel.y(), 41.0f, kStride / 2.0f);
  ASSERT_TRUE(has_depth(t));
  EXPECT_LT((t.position - cam.back_project(38, 41, 1.5)).norm(), kStride / 2.0 * 1.5 / cam.focal * 1.5);
}

TEST(OpenCvPoseDetector, ScalesPeaksBackToALargerImage) {
  HS_REQUIRE_OPENCV_BACKEND();
  const auto detector = make_opencv_pose_detector(tiny_config());
  const int width = 160, height = 120;  // 2.5 x and 1.875 x the net input
  const ColorImage image = arm_image(width, height, {30, 60}, {100, 60}, {100, 100}, 12);
  const auto s = detector->detect(image, nullptr);
  ASSERT_TRUE(s.has_value());
  const float stride_x = kStride * 2.5f, stride_y = kStride * 1.875f;
  EXPECT_NEAR((*s)[Keypoint::kRightElbow].pixel.x(), 30.0f, stride_x / 2);
  EXPECT_NEAR((*s)[Keypoint::kRightElbow].pixel.y(), 60.0f, stride_y / 2);
  EXPECT_NEAR((*s)[Keypoint::kLeftHip].pixel.x(), 100.0f, stride_x / 2);
  EXPECT_NEAR((*s)[Keypoint::kLeftHip].pixel.y(), 100.0f, stride_y / 2);
}

TEST(OpenCvPoseDetector, KeypointsOverADepthHoleKeepTheirPixel) {
  HS_REQUIRE_OPENCV_BACKEND();
  const auto detector = make_opencv_pose_detector(tiny_config());
  const ColorImage image = arm_image(kNetSize, kNetSize, {14, 30}, {38, 30}, {38, 52}, 5);
  PointCloud cloud = plane_cloud(kNetSize, kNetSize, 1.5);
  punch_hole(cloud, 14, 30, 8);  // no depth around the elbows
  const auto s = detector->detect(image, &cloud);
  ASSERT_TRUE(s.has_value());
  const auto& e = (*s)[Keypoint::kRightElbow];
  EXPECT_GT(e.confidence, 0.1f);
  EXPECT_NEAR(e.pixel.x(), 14.0f, kStride / 2.0f);
  EXPECT_EQ(e.position, Vec3::Zero());
  EXPECT_FALSE(has_depth(e));
  EXPECT_TRUE(has_depth((*s)[Keypoint::kRightWrist]));
}

TEST(OpenCvPoseDetector, NothingBelowTheThreshold) {
  HS_REQUIRE_OPENCV_BACKEND();
  const auto detector = make_opencv_pose_detector(tiny_config());
  EXPECT_FALSE(detector->detect(black_image(kNetSize, kNetSize), nullptr).has_value());
  ColorImage dim = black_image(kNetSize, kNetSize);
  paint_disc(dim, 30, 30, 10, Colour::kGreen, 20);  // peak 20/255 < 0.1
  EXPECT_FALSE(detector->detect(dim, nullptr).has_value());
  EXPECT_FALSE(detector->detect(ColorImage{}, nullptr).has_value()) << "an empty image";

  OpenCvPoseConfig low = tiny_config();
  low.threshold = 0.05;
  EXPECT_TRUE(make_opencv_pose_detector(low)->detect(dim, nullptr).has_value());
}

TEST(OpenCvPoseDetector, RejectsMismatchedImagesAndClouds) {
  HS_REQUIRE_OPENCV_BACKEND();
  const auto detector = make_opencv_pose_detector(tiny_config());
  ColorImage image = black_image(kNetSize, kNetSize);
  const PointCloud small = plane_cloud(32, 32, 1.5);
  EXPECT_THROW(detector->detect(image, &small), InputError);
  image.rgb.pop_back();
  EXPECT_THROW(detector->detect(image, nullptr), InputError);
}

// ---- Loading errors ------------------------------------------------------------------------------------------------

TEST(OpenCvPoseLoading, MissingModelFileIsNamed) {
  OpenCvPoseConfig config = tiny_config();
  config.model = pose_data("no_such_net.prototxt");
  const std::string error = load_error(config);
  EXPECT_NE(error.find(config.model.string()), std::string::npos) << error;
  EXPECT_NE(error.find("not found"), std::string::npos) << error;

  config.model = pose_data("no_such_net.onnx");
  EXPECT_NE(load_error(config).find("no_such_net.onnx"), std::string::npos);

  config.model.clear();
  EXPECT_NE(load_error(config).find("model"), std::string::npos);
}

TEST(OpenCvPoseLoading, GarbageFilesAreNamed) {
  HS_REQUIRE_OPENCV_BACKEND();
  for (const char* name : {"garbage.prototxt", "garbage.onnx"}) {
    OpenCvPoseConfig config = tiny_config();
    config.model = pose_data(name);
    const std::string error = load_error(config);
    SCOPED_TRACE(name);
    EXPECT_EQ(error.rfind(config.model.string() + ": ", 0), 0u) << error;
    EXPECT_NE(error.find("not a pose net OpenCV can read"), std::string::npos) << error;
  }
}

TEST(OpenCvPoseLoading, TooFewHeatmapChannelsIsNamed) {
  HS_REQUIRE_OPENCV_BACKEND();
  OpenCvPoseConfig config = tiny_config();
  config.model = pose_data("too_few_channels.prototxt");
  const std::string error = load_error(config);
  EXPECT_EQ(error.rfind(config.model.string() + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("has 3 channels"), std::string::npos) << error;
  EXPECT_NE(error.find("at least 18"), std::string::npos) << error;
}

TEST(OpenCvPoseLoading, FormatsAndFilePairsAreChecked) {
  OpenCvPoseConfig config = tiny_config();
  config.model = pose_data("tiny_pose_net.txt");
  EXPECT_NE(load_error(config).find("unsupported pose model format '.txt'"), std::string::npos);

  // A .caffemodel needs its .prototxt; the fixture's prototxt stands in for a weights file that exists.
  const fs::path weights = fs::path(testing::TempDir()) / "hs_keypoint_test_weights.caffemodel";
  { std::ofstream(weights) << "not really weights\n"; }
  config.model = weights;
  EXPECT_NE(load_error(config).find("needs its .prototxt"), std::string::npos) << load_error(config);
  config.config = pose_data("missing.prototxt");
  EXPECT_NE(load_error(config).find(config.config.string() + ": pose model config file not found"), std::string::npos)
      << load_error(config);
  if (opencv_pose_backend_available()) {
    config.config = pose_data("tiny_pose_net.prototxt");
    const std::string error = load_error(config);
    EXPECT_EQ(error.rfind(weights.string() + ": ", 0), 0u) << "the unreadable weights are blamed: " << error;
  }

  const fs::path empty = fs::path(testing::TempDir()) / "hs_keypoint_test_empty.onnx";
  { std::ofstream{empty}; }
  config.model = empty;
  config.config.clear();
  EXPECT_NE(load_error(config).find(empty.string() + ": pose model file is empty"), std::string::npos);

  config.model = pose_data("garbage.onnx");
  config.config = pose_data("tiny_pose_net.prototxt");
  EXPECT_NE(load_error(config).find("ONNX pose model takes no config"), std::string::npos);
  fs::remove(weights);
  fs::remove(empty);
}

TEST(OpenCvPoseLoading, SettingsAreChecked) {
  OpenCvPoseConfig config = tiny_config();
  config.layout = "body25";
  EXPECT_NE(load_error(config).find("unknown heatmap layout 'body25'"), std::string::npos);
  config = tiny_config();
  config.input_width = 0;
  EXPECT_NE(load_error(config).find("input size"), std::string::npos);
  config = tiny_config();
  config.threshold = -1;
  EXPECT_NE(load_error(config).find("threshold"), std::string::npos);
}

TEST(OpenCvPoseLoading, WithoutTheBackendTheFactorySaysSo) {
  if (opencv_pose_backend_available()) GTEST_SKIP() << "this build has the OpenCV DNN backend";
  const std::string error = load_error(tiny_config());
  EXPECT_NE(error.find("no OpenCV DNN backend"), std::string::npos) << error;
}

}  // namespace
}  // namespace hs
