#include "hs/mr/anchor.hpp"

#include "hs/common/error.hpp"
#include "hs/common/math.hpp"
#include "hs/params/yaml.hpp"

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <ctime>
#include <fstream>
#include <utility>

namespace hs::mr {

namespace {

const std::vector<std::pair<std::string, int>>& dictionaries() {
  static const std::vector<std::pair<std::string, int>> names = {
      {"DICT_4X4_50", cv::aruco::DICT_4X4_50},       {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
      {"DICT_4X4_250", cv::aruco::DICT_4X4_250},     {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
      {"DICT_5X5_50", cv::aruco::DICT_5X5_50},       {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
      {"DICT_5X5_250", cv::aruco::DICT_5X5_250},     {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
      {"DICT_6X6_50", cv::aruco::DICT_6X6_50},       {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
      {"DICT_6X6_250", cv::aruco::DICT_6X6_250},     {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
      {"DICT_7X7_50", cv::aruco::DICT_7X7_50},       {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
      {"DICT_7X7_250", cv::aruco::DICT_7X7_250},     {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
      {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
      {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},   {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
      {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10}, {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
  };
  return names;
}

cv::Ptr<cv::aruco::Dictionary> dictionary(const MarkerSpec& marker, const std::filesystem::path& where) {
  for (const auto& [name, code] : dictionaries()) {
    if (name != marker.dictionary) continue;
    auto dict = cv::aruco::getPredefinedDictionary(code);
    if (marker.id >= dict->bytesList.rows)
      throw InputError({where.string()}, "marker id " + std::to_string(marker.id) + " is not in " + name + " (ids 0.." +
                                             std::to_string(dict->bytesList.rows - 1) + ")");
    return dict;
  }
  std::string known;
  for (const auto& n : aruco_dictionary_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError({where.string()}, "unknown ArUco dictionary '" + marker.dictionary + "' (known: " + known + ")");
}

cv::Matx33d camera_matrix(const CameraIntrinsics& c) { return {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1}; }
std::vector<double> distortion(const CameraIntrinsics& c) { return {c.k1, c.k2, c.p1, c.p2, c.k3}; }

/// The corners in the marker frame, in the order detectMarkers reports them and IPPE_SQUARE wants.
std::vector<cv::Point3d> marker_corners(double size) {
  const double h = size / 2;
  return {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
}

std::vector<cv::Point2d> project(const Iso3& marker_in_camera, const CameraIntrinsics& camera, double size) {
  cv::Matx33d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = marker_in_camera.linear()(i, j);
  cv::Vec3d rvec, tvec(marker_in_camera.translation().x(), marker_in_camera.translation().y(),
                       marker_in_camera.translation().z());
  cv::Rodrigues(r, rvec);
  std::vector<cv::Point2d> out;
  cv::projectPoints(marker_corners(size), rvec, tvec, camera_matrix(camera), distortion(camera), out);
  return out;
}

double rms_distance(const std::vector<cv::Point2d>& a, const std::array<Eigen::Vector2d, 4>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < 4; ++i) sum += std::pow(a[i].x - b[i].x(), 2) + std::pow(a[i].y - b[i].y(), 2);
  return std::sqrt(sum / 4);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

const std::vector<std::string>& aruco_dictionary_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, code] : dictionaries()) out.push_back(name);
    return out;
  }();
  return names;
}

CameraIntrinsics load_camera_intrinsics(const std::filesystem::path& file) {
  return load_yaml_file(file, CameraIntrinsicsSchema{}, CameraIntrinsics{}, "camera setting");
}

MarkerSpec load_marker_spec(const std::filesystem::path& file) {
  MarkerSpec m = load_yaml_file(file, MarkerSpecSchema{}, MarkerSpec{}, "marker setting");
  dictionary(m, file);  // the dictionary and the id exist
  return m;
}

StoredAnchor load_anchor_file(const std::filesystem::path& file) {
  return load_yaml_file(file, StoredAnchorSchema{}, StoredAnchor{}, "anchor setting");
}

void save_anchor_file(const std::filesystem::path& file, const StoredAnchor& stored) {
  std::ofstream out(file);
  if (!out) throw InputError({file.string()}, "cannot write the anchor file");
  out << "# handover-studio anchor (docs/mr_protocol.md, Anchoring): the robot's world frame in the headset's\n"
         "# world frame. `handover-studio anchor show --anchor FILE`; `serve --anchor FILE` publishes it.\n"
      << to_yaml(stored, StoredAnchorSchema{});
  if (!out) throw InputError({file.string()}, "cannot write the anchor file");
}

Anchor to_anchor(const StoredAnchor& s) {
  Anchor a;
  a.source = s.source;
  a.world_in_headset = make_pose(s.position, s.rpy);
  if (s.source == Anchor::Source::kMarker && s.residual >= 0) a.residual = s.residual;
  return a;
}

StoredAnchor to_stored(const Anchor& a) {
  StoredAnchor s;
  s.source = a.source;
  s.position = a.world_in_headset.translation();
  s.rpy = matrix_to_rpy(a.world_in_headset.linear());
  s.residual = a.residual.value_or(-1);
  s.measured = utc_now();
  return s;
}

MarkerView observe_marker(const std::filesystem::path& image, const CameraIntrinsics& camera, const MarkerSpec& marker) {
  const std::string where = image.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image, ec)) throw InputError({where}, "cannot read the camera image: no such file");
  const cv::Mat gray = cv::imread(where, cv::IMREAD_GRAYSCALE);
  if (gray.empty()) throw InputError({where}, "cannot read the camera image: not an image OpenCV can decode (PNG, JPEG, ...)");
  if (gray.cols != camera.width || gray.rows != camera.height)
    throw InputError({where}, "the image is " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                                  " pixels but the camera intrinsics are for " + std::to_string(camera.width) + "x" +
                                  std::to_string(camera.height));
  const auto dict = dictionary(marker, image);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners, rejected;
  std::vector<int> ids;
  cv::aruco::detectMarkers(gray, dict, corners, ids, params, rejected);
  const auto it = std::find(ids.begin(), ids.end(), marker.id);
  if (it == ids.end()) {
    std::string seen;
    for (int id : ids) seen += (seen.empty() ? "" : ", ") + std::to_string(id);
    throw InputError({where}, "marker " + std::to_string(marker.id) + " of " + marker.dictionary + " not found in the image" +
                                  (ids.empty() ? std::string(" (no marker of that dictionary at all)")
                                               : " (it shows " + seen + ")"));
  }
  const auto& found = corners[static_cast<std::size_t>(it - ids.begin())];
  std::vector<cv::Point2d> pts(found.begin(), found.end());
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(marker_corners(marker.size), pts, camera_matrix(camera), distortion(camera), rvec, tvec, false,
                    cv::SOLVEPNP_IPPE_SQUARE))
    throw InputError({where}, "marker " + std::to_string(marker.id) + " found but its pose could not be estimated");
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  MarkerView view;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) view.marker_in_camera.linear()(i, j) = r(i, j);
    view.marker_in_camera.translation()[i] = tvec.at<double>(i);
  }
  for (std::size_t i = 0; i < 4; ++i) view.corners[i] = {pts[i].x, pts[i].y};
  view.reprojection_px = rms_distance(project(view.marker_in_camera, camera, marker.size), view.corners);
  view.distance = view.marker_in_camera.translation().norm();
  return view;
}

Iso3 marker_in_world(const RobotModel& model, const VecX& q, const Iso3& base_pose, const MarkerSpec& marker) {
  if (q.size() != model.num_variables())
    throw InputError({"--q"}, "expected " + std::to_string(model.num_variables()) + " joint values, got " +
                                  std::to_string(q.size()));
  const int link = model.require_link(marker.link);
  return base_pose * model.relative_pose(q, link) * make_pose(marker.position, marker.rpy);
}

Iso3 optical_in_headset(const Iso3& reported, PoseConvention convention) {
  if (convention == PoseConvention::kOpenCv) return reported;
  Iso3 flip = Iso3::Identity();  // GL camera (y up, looking along -z) -> OpenCV optical (y down, z forward)
  flip.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return reported * flip;
}

MarkerAnchor anchor_from_marker(const std::filesystem::path& image, const CameraIntrinsics& camera,
                                const Iso3& reported_camera_pose, const MarkerSpec& marker, const Iso3& marker_world) {
  MarkerAnchor out;
  out.view = observe_marker(image, camera, marker);
  const Iso3 optical = optical_in_headset(reported_camera_pose, camera.pose_convention);
  out.anchor.source = Anchor::Source::kMarker;
  out.anchor.world_in_headset = optical * out.view.marker_in_camera * marker_world.inverse();
  // the pixel error as a length at the marker: what a headset's overlay is off by there
  out.anchor.residual = out.view.reprojection_px * out.view.distance / std::sqrt(camera.fx * camera.fy);
  return out;
}

AnchorCheck check_anchor(const Anchor& anchor, const std::filesystem::path& image, const CameraIntrinsics& camera,
                         const Iso3& reported_camera_pose, const MarkerSpec& marker, const Iso3& marker_world) {
  AnchorCheck out;
  out.view = observe_marker(image, camera, marker);
  const Iso3 optical = optical_in_headset(reported_camera_pose, camera.pose_convention);
  // where the anchor says the marker is, in the camera
  const Iso3 predicted = optical.inverse() * anchor.world_in_headset * marker_world;
  const Iso3 delta = predicted.inverse() * out.view.marker_in_camera;
  out.position_error = (predicted.translation() - out.view.marker_in_camera.translation()).norm();
  out.angle_error = Eigen::AngleAxisd(delta.linear()).angle();
  out.reprojection_px = rms_distance(project(predicted, camera, marker.size), out.view.corners);
  return out;
}

}  // namespace hs::mr
