// The studio's 3D renderer: draws a Scene into whatever OpenGL 3.3 core context is current (a GLFW
// window or an OSMesa buffer). The visual language is fixed here for every module:
//
//   robot            URDF meshes (primitives where a link has none), grey and white shells
//   floor            grid every 0.25 m, metre lines darker; world axes x red, y green, z blue
//   depth cloud      points coloured by height (blue low .. red high), in the camera's pose
//   person           the simulator's body shapes, or the detected skeleton as a stick figure
//   object           a translucent orange cylinder
//   hand track       init position red, current position green, recent path light green
//   OTPs             static magenta, dynamic light red with its recent history, integrated blue
//   wrist wrenches   force yellow, torque red arrows at the F/T sensors
//   gaze             robot's gaze ray cyan, the person's white
//   traces           base trajectory orange, adaptive trajectory cyan, goal a small white cube
//   labels           short text next to what they name
#pragma once

#include "hs/common/scene.hpp"
#include "hs/model/robot_model.hpp"
#include "hs/params/model.hpp"
#include "hs/viz/camera.hpp"
#include "hs/viz/gl_context.hpp"
#include "hs/viz/image.hpp"

#include <memory>

namespace hs::viz {

enum class CloudColour { kHeight, kDepth, kWhite };

struct RenderOptions {
  bool show_robot = true;
  bool show_cloud = true;
  bool show_person = true;
  bool show_grid = true;
  bool show_labels = true;
  bool show_wrenches = true;
  float point_size = 2.0f;        ///< [px]
  CloudColour cloud_colour = CloudColour::kHeight;
  double force_scale = 0.04;      ///< [m/N] arrow length per newton
  double torque_scale = 0.5;      ///< [m/Nm]
  Eigen::Vector4f background{0.12f, 0.13f, 0.15f, 1.0f};
  int samples = 4;                ///< MSAA samples for off-screen images
};

struct RenderStats {
  int draw_calls = 0;
  long points = 0;
  long triangles = 0;
};

class Renderer {
 public:
  /// Uploads the robot's meshes. Throws std::runtime_error when the context lacks OpenGL 3.3
  /// entry points or a shader does not compile.
  Renderer(const RobotModel& model, const FrameNames& frames, GetProcAddress get_proc);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws into the currently bound framebuffer (viewport width x height).
  void render(const Scene& scene, const CameraView& view, int width, int height, const RenderOptions& options);
  /// Renders into an internal multisampled framebuffer and reads the image back (top row first).
  Image render_image(const Scene& scene, const CameraView& view, int width, int height, const RenderOptions& options);
  /// Reads the currently bound framebuffer (e.g. a window's back buffer) as an image.
  Image read_framebuffer(int width, int height);

  /// The robot's gaze frame in the world for the robot-eye preset, from the scene's link poses.
  std::optional<Iso3> robot_eye(const Scene& scene) const;
  const RenderStats& stats() const { return stats_; }
  std::string gl_description() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  RenderStats stats_;
};

}  // namespace hs::viz
