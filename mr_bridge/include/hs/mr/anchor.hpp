// Anchoring (docs/mr_protocol.md, Anchoring): the transform between the robot's world frame and a
// headset's world frame, measured from an ArUco marker of known pose on the robot seen in one
// headset camera image (OpenCV's aruco module, solvePnP with IPPE_SQUARE), or entered by hand;
// stored in a YAML file, re-checked against a new view, and published retained by `serve`.
//
// Frames: a marker's frame has its origin at the centre of the black square, x to the right and y
// up of the marker as printed, z out of its face. The camera's optical frame is OpenCV's (x right,
// y down, z forward); a headset that reports its camera in the GL convention (x right, y up, looking
// along -z: WebXR, three.js, Unity after its handedness change) says so in the camera file.
#pragma once

#include "hs/model/robot_model.hpp"
#include "hs/mr/codec.hpp"
#include "hs/params/schema.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

namespace hs::mr {

enum class PoseConvention { kOpenCv, kGl };
inline constexpr std::string_view kPoseConventionNames[] = {"opencv", "gl"};

/// A headset camera (pinhole with OpenCV's radial/tangential distortion).
struct CameraIntrinsics {
  int width = 1280, height = 720;  // [px] of the images
  double fx = 1000, fy = 1000;     // [px]
  double cx = 639.5, cy = 359.5;   // [px]
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  PoseConvention pose_convention = PoseConvention::kOpenCv;  // of the camera pose the headset reports

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.width, {.name = "width", .unit = "px", .min = 16, .max = 20000, .doc = "image width"});
    v(s.height, {.name = "height", .unit = "px", .min = 16, .max = 20000, .doc = "image height"});
    v(s.fx, {.name = "fx", .unit = "px", .min = 1, .max = 1e6, .doc = "focal length x"});
    v(s.fy, {.name = "fy", .unit = "px", .min = 1, .max = 1e6, .doc = "focal length y"});
    v(s.cx, {.name = "cx", .unit = "px", .min = -1e5, .max = 1e5, .doc = "principal point x"});
    v(s.cy, {.name = "cy", .unit = "px", .min = -1e5, .max = 1e5, .doc = "principal point y"});
    v(s.k1, {.name = "k1", .unit = "1", .min = -100, .max = 100, .doc = "radial distortion k1"});
    v(s.k2, {.name = "k2", .unit = "1", .min = -100, .max = 100, .doc = "radial distortion k2"});
    v(s.p1, {.name = "p1", .unit = "1", .min = -100, .max = 100, .doc = "tangential distortion p1"});
    v(s.p2, {.name = "p2", .unit = "1", .min = -100, .max = 100, .doc = "tangential distortion p2"});
    v(s.k3, {.name = "k3", .unit = "1", .min = -100, .max = 100, .doc = "radial distortion k3"});
    v(s.pose_convention, {.name = "pose_convention",
                          .doc = "axes of the camera pose the headset reports: opencv (x right, y down, z forward) "
                                 "or gl (x right, y up, -z forward)",
                          .choices = kPoseConventionNames});
  }
};

/// A marker on the robot: which one, how large, and where (a link of the robot model and the
/// marker's pose in that link).
struct MarkerSpec {
  std::string dictionary = "DICT_4X4_50";  // an OpenCV predefined dictionary
  int id = 0;
  double size = 0.1;           // side of the black square [m]
  std::string link = "base_link";
  Vec3 position = Vec3::Zero();  // marker centre in the link [m]
  Vec3 rpy = Vec3::Zero();       // marker orientation in the link [rad]

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.dictionary, {.name = "dictionary", .doc = "OpenCV ArUco dictionary (DICT_4X4_50, DICT_5X5_100, DICT_6X6_250, ...)"});
    v(s.id, {.name = "id", .unit = "1", .min = 0, .max = 1023, .doc = "marker id in the dictionary"});
    v(s.size, {.name = "size", .unit = "m", .min = 0.005, .max = 5, .doc = "side of the black square"});
    v(s.link, {.name = "link", .doc = "robot link the marker is fixed to"});
    v(s.position, {.name = "position", .unit = "m", .min = -10, .max = 10, .doc = "marker centre in the link"});
    v(s.rpy, {.name = "rpy", .unit = "rad", .min = -7, .max = 7,
              .doc = "marker orientation in the link (x right, y up, z out of the face)"});
  }
};

/// What `anchor detect` / `anchor set` store (a YAML file read through the schema machinery).
struct StoredAnchor {
  Anchor::Source source = Anchor::Source::kManual;
  Vec3 position = Vec3::Zero();  // the robot's world origin in the headset frame [m]
  Vec3 rpy = Vec3::Zero();       // the robot's world orientation in the headset frame [rad]
  double residual = -1;          // RMS corner error at the marker's distance [m]; < 0: none
  double reprojection_px = -1;   // RMS corner reprojection error [px]; < 0: none
  double distance = 0;           // camera to marker [m]
  std::string measured;          // UTC time of the measurement (ISO 8601)
  std::string image;             // the image it was measured from
  std::string marker;            // "DICT_4X4_50#0 on base_link, 0.1 m"

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.source, {.name = "source", .doc = "manual (entered by hand) or marker (measured)", .choices = kAnchorSourceNames});
    v(s.position, {.name = "position", .unit = "m", .min = -1000, .max = 1000, .doc = "world origin in the headset frame"});
    v(s.rpy, {.name = "rpy", .unit = "rad", .min = -7, .max = 7, .doc = "world orientation in the headset frame"});
    v(s.residual, {.name = "residual", .unit = "m", .min = -1, .max = 1000, .doc = "RMS corner error at the marker (< 0: none)"});
    v(s.reprojection_px, {.name = "reprojection_px", .unit = "px", .min = -1, .max = 1e6, .doc = "RMS corner reprojection error"});
    v(s.distance, {.name = "distance", .unit = "m", .min = 0, .max = 1000, .doc = "camera to marker"});
    v(s.measured, {.name = "measured", .doc = "when (UTC, ISO 8601)"});
    v(s.image, {.name = "image", .doc = "the camera image it was measured from"});
    v(s.marker, {.name = "marker", .doc = "the marker it was measured from"});
  }
};

using CameraIntrinsicsSchema = BasicRegistry<CameraIntrinsics>;
using MarkerSpecSchema = BasicRegistry<MarkerSpec>;
using StoredAnchorSchema = BasicRegistry<StoredAnchor>;

/// Read over the defaults; InputError with file and line.
CameraIntrinsics load_camera_intrinsics(const std::filesystem::path& file);
MarkerSpec load_marker_spec(const std::filesystem::path& file);
StoredAnchor load_anchor_file(const std::filesystem::path& file);
/// Writes a commented YAML file; InputError naming the file when it cannot.
void save_anchor_file(const std::filesystem::path& file, const StoredAnchor& stored);

/// The anchor a stored file describes (what `serve` publishes).
Anchor to_anchor(const StoredAnchor& stored);
StoredAnchor to_stored(const Anchor& anchor);

/// The names of OpenCV's predefined ArUco dictionaries this build knows.
const std::vector<std::string>& aruco_dictionary_names();

/// One detected marker and its pose in the camera's optical frame.
struct MarkerView {
  Iso3 marker_in_camera = Iso3::Identity();
  std::array<Eigen::Vector2d, 4> corners;  ///< detected, clockwise from the marker's top-left [px]
  double reprojection_px = 0;              ///< RMS of the pose's corner reprojection error
  double distance = 0;                     ///< camera to marker centre [m]
};

/// Detects marker `marker.id` of `marker.dictionary` in the image file (PNG, JPEG, ... whatever
/// OpenCV decodes) and estimates its pose. Throws InputError naming the file when it cannot be
/// read, does not match the camera's size, or does not show that marker (the ids it does show are
/// listed).
MarkerView observe_marker(const std::filesystem::path& image, const CameraIntrinsics& camera, const MarkerSpec& marker);

/// The marker's pose in the robot's world frame: base_pose * link(q) * (position, rpy).
Iso3 marker_in_world(const RobotModel& model, const VecX& q, const Iso3& base_pose, const MarkerSpec& marker);

/// The camera's optical frame (OpenCV axes) in the headset frame, from the pose the headset reports.
Iso3 optical_in_headset(const Iso3& reported_camera_pose, PoseConvention convention);

/// An anchor measured from one view: the robot's world frame in the headset frame,
/// T_headset_world = T_headset_optical * T_optical_marker * T_world_marker^-1.
struct MarkerAnchor {
  Anchor anchor;  ///< source marker; residual = RMS corner error at the marker's distance [m]
  MarkerView view;
};
MarkerAnchor anchor_from_marker(const std::filesystem::path& image, const CameraIntrinsics& camera,
                                const Iso3& reported_camera_pose, const MarkerSpec& marker, const Iso3& marker_world);

/// An existing anchor against a new view: where it puts the marker against where the view sees it.
struct AnchorCheck {
  double position_error = 0;  ///< [m], marker centre
  double angle_error = 0;     ///< [rad], marker orientation
  double reprojection_px = 0; ///< RMS distance of the anchor's predicted corners to the detected ones
  MarkerView view;
};
AnchorCheck check_anchor(const Anchor& anchor, const std::filesystem::path& image, const CameraIntrinsics& camera,
                         const Iso3& reported_camera_pose, const MarkerSpec& marker, const Iso3& marker_world);

}  // namespace hs::mr
