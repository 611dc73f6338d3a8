// Skeleton keypoints from the robot's colour camera, the input that initialises the hand tracker on the real robot
// (HANDOVER.md §5 step 1; OpenPose in the thesis, the simulator delivers SkeletonDetections itself). Owns the
// `KeypointDetector` interface, the backend-independent steps every detector shares (OpenPose COCO-18 parts onto
// hs::Keypoint, the derived hand and torso points, the 3D lift from an aligned depth cloud) and the factory of the
// optional OpenCV DNN backend, which loads a pose net from files the user supplies and never downloads anything.
// OpenCV stays behind the factory: including this header does not pull it in.
#pragma once

#include "hs/common/sensors.hpp"
#include "hs/common/types.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hs {

/// A colour image from the robot's camera, aligned with a depth cloud of the same size when one is given.
struct ColorImage {
  Seconds stamp = 0;  ///< capture time
  std::string frame;  ///< camera optical frame
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, 3 bytes per pixel in R, G, B order

  bool empty() const { return width <= 0 || height <= 0; }
};

/// Finds the skeleton of one person in a colour image.
///
/// How a result says "no depth": SkeletonDetection::Point has no flag of its own, so a keypoint whose 3D position
/// could not be taken from the depth cloud keeps its pixel and confidence and has `position` exactly zero. A real
/// depth point always lies in front of the camera (z > 0 in the optical frame), so `has_depth()` below tells the two
/// apart without ambiguity.
class KeypointDetector {
 public:
  virtual ~KeypointDetector() = default;

  /// A short human-readable name of the backend and its model, for logs and the studio.
  virtual std::string name() const = 0;

  /// Keypoints of the most prominent person, or nothing. 3D positions come from `aligned_depth` (an organised
  /// cloud of the same width and height as the image, camera optical frame): the median of the valid points in a
  /// small window around each keypoint's pixel (see `lift_keypoints`). `stamp` is the image's, `arrival` is left
  /// equal to it (the caller knows when the result became available), `frame` is the cloud's frame when a cloud is
  /// given and the image's otherwise. Throws InputError when the image's buffer does not match its size or the
  /// cloud's size differs from the image's.
  virtual std::optional<SkeletonDetection> detect(const ColorImage& image, const PointCloud* aligned_depth) = 0;
};

/// True when the keypoint was seen (confidence > 0) and its 3D position came from depth.
inline bool has_depth(const SkeletonDetection::Point& point) {
  return point.confidence > 0.0f && point.position.z() > 0.0;
}

// ---- Steps shared by every backend ---------------------------------------------------------------------------------

/// The 18 body parts of OpenPose's COCO model, in the order of its heatmap channels (channel 18 is the background).
enum class Coco18Part {
  kNose,
  kNeck,
  kRightShoulder,
  kRightElbow,
  kRightWrist,
  kLeftShoulder,
  kLeftElbow,
  kLeftWrist,
  kRightHip,
  kRightKnee,
  kRightAnkle,
  kLeftHip,
  kLeftKnee,
  kLeftAnkle,
  kRightEye,
  kLeftEye,
  kRightEar,
  kLeftEar
};
inline constexpr int kNumCoco18Parts = 18;

/// The strongest response of one part's heatmap, already in image pixels.
struct HeatmapPeak {
  Eigen::Vector2f pixel = Eigen::Vector2f::Zero();
  float value = 0.0f;  ///< the heatmap's value there (OpenPose: about 0..1)
};

/// How far the hand keypoint lies beyond the wrist, as a fraction of the elbow-to-wrist length. OpenPose's body
/// model has no hand part; the palm centre of an adult sits about a third of the forearm length past the wrist
/// joint, along the forearm.
inline constexpr float kHandBeyondWristFraction = 1.0f / 3.0f;

/// Turns COCO-18 peaks (indexed by Coco18Part) into image keypoints: parts whose peak is below `threshold` are not
/// detected (confidence 0); the others keep the peak as pixel and the peak value as confidence. The parts hs has no
/// keypoint for (knees, ankles, eyes, ears) are dropped. Derived points:
///  - right/left hand = wrist + kHandBeyondWristFraction * (wrist - elbow), when both elbow and wrist are detected;
///    confidence = the smaller of the two;
///  - torso = the midpoint of the neck and the hip centre (the mean of the detected hips), when the neck and at
///    least one hip are detected; confidence = the smallest of those used. (A plain mean of neck and both hips would
///    put the torso at two thirds of the way down and jump when one hip is lost.)
/// Positions stay zero; `lift_keypoints` fills them in.
SkeletonDetection skeleton_from_coco18(const std::array<HeatmapPeak, kNumCoco18Parts>& peaks, float threshold);

/// The component-wise median of the valid points (finite, z > 0) of `cloud` in the (2 radius + 1)^2 pixel window
/// around `pixel` (rounded to the nearest pixel; the window is clipped to the cloud), or nothing when there are none.
std::optional<Vec3> median_point_near(const PointCloud& cloud, const Eigen::Vector2f& pixel, int radius);

/// Sets the 3D position of every detected keypoint of `skeleton` from `aligned_depth` (median_point_near at its
/// pixel, also for the derived hand and torso points). Keypoints without depth there, and all of them when
/// `aligned_depth` is null, get position zero (see has_depth). Also sets `skeleton.frame` to the cloud's frame.
void lift_keypoints(SkeletonDetection& skeleton, const PointCloud* aligned_depth, int radius);

// ---- The OpenCV DNN backend ----------------------------------------------------------------------------------------

/// The pose net to load and how to read it. Paths are taken as given (relative ones from the working directory).
struct OpenCvPoseConfig {
  std::filesystem::path model;    ///< weights: .caffemodel or .onnx; or a .prototxt-only Caffe net whose layers need
                                  ///< no weights (tests), with `config` empty
  std::filesystem::path config;   ///< Caffe .prototxt that goes with a .caffemodel; empty for ONNX
  int input_width = 368;          ///< [px] the net's input size; the image is resized to it (OpenPose: 368 x 368)
  int input_height = 368;         ///< [px]
  double threshold = 0.1;         ///< [1] minimum heatmap peak for a keypoint
  std::string layout = "coco18";  ///< heatmap channel order; "coco18" (OpenPose COCO) is the only one so far
  bool bgr_input = true;          ///< the net expects B, G, R channel order (OpenPose's Caffe models do)
  int depth_window = 2;           ///< [px] half-size of the depth window of the 3D lift (2: 5 x 5 pixels)
};

/// Whether this build has the OpenCV DNN backend (OpenCV was found when hs_core was built).
bool opencv_pose_backend_available();

/// Loads the pose net of `config`. Throws hs::InputError naming the file and what is wrong: a missing, empty or
/// unreadable file, an unsupported format, a file OpenCV cannot parse, a net whose output has fewer heatmap channels
/// than the layout needs; and naming the setting for an unknown layout or a bad input size or threshold (also when
/// this build has no OpenCV backend). Never downloads anything.
std::unique_ptr<KeypointDetector> make_opencv_pose_detector(const OpenCvPoseConfig& config);

}  // namespace hs
