// Where the studio looks from: a perspective view (eye, target, up, field of view) and the named
// presets `operator` (an orbit around the handover space), `participant` (the person's eyes),
// `top`, `side` and `robot-eye` (Floka's gaze frame).
#pragma once

#include "hs/common/scene.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace hs::viz {

struct CameraView {
  Vec3 eye{2.8, -2.2, 2.0};
  Vec3 target{0.8, 0.0, 0.9};
  Vec3 up = Vec3::UnitZ();
  double fov_y = deg_to_rad(45.0);
  double near_plane = 0.03, far_plane = 40.0;

  Eigen::Matrix4f view_matrix() const;
  Eigen::Matrix4f projection(double aspect) const;
};

enum class CameraPreset { kOperator, kParticipant, kTop, kSide, kRobotEye };
inline constexpr std::string_view kCameraPresetNames[] = {"operator", "participant", "top", "side", "robot-eye"};
std::optional<CameraPreset> parse_camera_preset(std::string_view name);

/// The orbit of the operator view: angles and distance around a target (mouse-driven in the GUI).
struct Orbit {
  Vec3 target{1.0, 0.0, 0.85};
  double yaw = deg_to_rad(-62.0);   ///< around z; 0 = the eye in front of the robot, looking back
  double pitch = deg_to_rad(20.0);  ///< above the horizon
  double distance = 3.6;

  CameraView view() const;
};

/// The view of a preset for this scene. `robot_eye` is the pose of the robot's gaze frame (x along
/// the line of sight) when known.
CameraView preset_view(CameraPreset preset, const Scene& scene, const Orbit& orbit,
                       const std::optional<Iso3>& robot_eye);

}  // namespace hs::viz
