#include "hs/viz/camera.hpp"

#include <cmath>

namespace hs::viz {

Eigen::Matrix4f CameraView::view_matrix() const {
  const Vec3 f = (target - eye).normalized();
  Vec3 s = f.cross(up);
  if (s.norm() < 1e-9) s = f.cross(Vec3::UnitY());
  s.normalize();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m.cast<float>();
}

Eigen::Matrix4f CameraView::projection(double aspect) const {
  const double t = 1.0 / std::tan(0.5 * fov_y);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = -(far_plane + near_plane) / (far_plane - near_plane);
  p(2, 3) = -2.0 * far_plane * near_plane / (far_plane - near_plane);
  p(3, 2) = -1.0;
  return p.cast<float>();
}

std::optional<CameraPreset> parse_camera_preset(std::string_view name) {
  for (int i = 0; i < 5; ++i)
    if (kCameraPresetNames[i] == name) return static_cast<CameraPreset>(i);
  return std::nullopt;
}

CameraView Orbit::view() const {
  CameraView v;
  v.target = target;
  // yaw 0 puts the eye in front of the robot (+x), looking back at it
  v.eye = target + distance * Vec3(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  return v;
}

CameraView preset_view(CameraPreset preset, const Scene& scene, const Orbit& orbit,
                       const std::optional<Iso3>& robot_eye) {
  CameraView v;
  switch (preset) {
    case CameraPreset::kOperator: return orbit.view();
    case CameraPreset::kTop:
      v.target = Vec3(0.9, 0.0, 0.0);
      v.eye = Vec3(0.9, 0.0, 5.5);
      v.up = Vec3::UnitX();
      return v;
    case CameraPreset::kSide:
      v.target = Vec3(0.9, 0.0, 1.0);
      v.eye = Vec3(0.9, -3.6, 1.15);
      return v;
    case CameraPreset::kParticipant: {
      // from the person's eyes towards the robot's hands
      Vec3 eye(1.75, 0.0, 1.6);
      if (scene.person.face) eye = *scene.person.face;
      else if (scene.person.floor_position) eye = Vec3(scene.person.floor_position->x(), scene.person.floor_position->y(), 1.6);
      const Vec3 base = scene.base_pose.translation();
      v.eye = eye;
      v.target = Vec3(base.x() + 0.55, base.y(), 1.0);
      v.fov_y = deg_to_rad(60.0);
      return v;
    }
    case CameraPreset::kRobotEye: {
      const Iso3 eye = robot_eye ? *robot_eye : make_pose(Vec3(0.55, 0.0, 1.5));
      v.eye = eye.translation();
      v.target = scene.robot_gaze_target ? *scene.robot_gaze_target : Vec3(eye * Vec3(1.0, 0.0, 0.0));
      v.fov_y = deg_to_rad(70.0);
      v.near_plane = 0.12;  // the eyes sit inside the head shell: start beyond it
      return v;
    }
  }
  return v;
}

}  // namespace hs::viz
