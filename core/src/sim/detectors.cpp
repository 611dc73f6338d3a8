#include "hs/sim/detectors.hpp"

#include <cmath>

namespace hs {

namespace {

// In view, near enough and facing the camera.
bool visible(const HumanBody& body, const Iso3& camera_pose, const DepthCamera& cam, double max_distance) {
  const Vec3 p = camera_pose.inverse() * body.chest;
  if (p.z() <= 0.3 || p.norm() > max_distance) return false;
  Eigen::Vector2d px;
  if (!cam.project(p, px) || px.x() < 0 || px.y() < -0.3 * cam.height() || px.x() >= cam.width() ||
      px.y() >= 1.3 * cam.height())
    return false;
  const Vec3 to_camera = (camera_pose.translation() - body.chest).normalized();
  return body.forward().dot(to_camera) > 0.4;  // within ~66 deg of facing the robot
}

}  // namespace

std::optional<SkeletonDetection> detect_skeleton(const HumanBody& b, const Iso3& camera_pose, const std::string& frame,
                                                 const DepthCamera& cam, const SimDetectorParams& params, Rng& rng,
                                                 Seconds stamp, Seconds arrival) {
  if (!visible(b, camera_pose, cam, params.max_distance)) return std::nullopt;
  SkeletonDetection d;
  d.stamp = stamp;
  d.arrival = arrival;
  d.frame = frame;
  const Iso3 to_cam = camera_pose.inverse();
  const auto put = [&](Keypoint k, const Vec3& world) {
    auto& pt = d[k];
    const Vec3 noisy = world + Vec3(rng.normal(), rng.normal(), rng.normal()) * params.keypoint_noise;
    pt.position = to_cam * noisy;
    Eigen::Vector2d px;
    if (!cam.project(to_cam * world, px) || px.x() < 0 || px.y() < 0 || px.x() >= cam.width() || px.y() >= cam.height()) {
      pt.confidence = 0.0f;  // outside the image
      return;
    }
    pt.pixel = (px + Eigen::Vector2d(rng.normal(), rng.normal()) * params.pixel_noise).cast<float>();
    pt.confidence = static_cast<float>(std::clamp(0.95 - 0.05 * std::abs(rng.normal()), 0.5, 1.0));
  };
  put(Keypoint::kNose, b.face);
  put(Keypoint::kNeck, b.neck);
  put(Keypoint::kTorso, b.chest);
  put(Keypoint::kRightShoulder, b.shoulder[0]);
  put(Keypoint::kRightElbow, b.elbow[0]);
  put(Keypoint::kRightWrist, b.wrist[0]);
  put(Keypoint::kRightHand, b.palm[0]);
  put(Keypoint::kLeftShoulder, b.shoulder[1]);
  put(Keypoint::kLeftElbow, b.elbow[1]);
  put(Keypoint::kLeftWrist, b.wrist[1]);
  put(Keypoint::kLeftHand, b.palm[1]);
  put(Keypoint::kRightHip, b.hip[0]);
  put(Keypoint::kLeftHip, b.hip[1]);
  return d;
}

std::optional<FaceDetection> detect_face(const HumanBody& b, const Iso3& camera_pose, const DepthCamera& cam,
                                         const SimDetectorParams& params, Rng& rng, Seconds stamp, Seconds arrival) {
  if (!visible(b, camera_pose, cam, params.max_distance)) return std::nullopt;
  FaceDetection f;
  f.stamp = stamp;
  f.arrival = arrival;
  f.position = b.face + Vec3(rng.normal(), rng.normal(), rng.normal()) * params.keypoint_noise;
  f.gaze = b.gaze;
  f.confidence = 0.9f;
  return f;
}

std::optional<PersonTrack> track_person(const HumanBody& b, const std::optional<PersonTrack>& previous,
                                        const SimDetectorParams& params, Rng& rng, Seconds stamp) {
  const Eigen::Vector2d truth(b.root.x(), b.root.y());
  if (truth.norm() > params.lidar_range) return std::nullopt;
  PersonTrack t;
  t.stamp = stamp;
  t.id = 1;
  t.position = truth + Eigen::Vector2d(rng.normal(), rng.normal()) * params.lidar_noise;
  if (previous && stamp > previous->stamp) {
    const Eigen::Vector2d raw = (t.position - previous->position) / (stamp - previous->stamp);
    t.velocity = 0.5 * previous->velocity + 0.5 * raw;  // the tracker smooths its velocity
  }
  return t;
}

}  // namespace hs
